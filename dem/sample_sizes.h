// Sphere sizes of a digital sample (PHYSICS.md §1): per sieve band, a given number of particles with
// diameters inside the band whose total volume is the band's aggregate volume, then the mortar coat:
// radius x lambda, with lambda fixed (the text's 1.08736, the plate test's 1.085) or derived from the
// mortar volume, (1 + V_mortar / V_coarse)^(1/3). The bands' counts and volumes come from the paper's
// Table 5 (table5_bands) or from a user's mixture (dem/mixture.h).
//
// Within a band the diameters are d = d_lo + (d_hi - d_lo) u^p with u uniform (seeded) and the
// exponent p found by bisection so that the drawn set has exactly the band's volume: the counts are
// exact, the volumes match to 1e-9, and every diameter stays inside its band.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/paper_tables.h"

namespace pavetwin::dem {

enum class Sample { lab, field };

// What a sample must hold per band before any sphere is drawn.
struct BandTarget {
  double upper_m, lower_m;
  double volume_m3;         // of the aggregate cores
  double coated_volume_m3;  // the source's coated volume (Table 5 "increased"); 0 where it has none
  long count;
};
struct BandTable {
  std::vector<BandTarget> bands;  // coarse to fine
  double mortar_m3;               // the mortar the coats hold
};
// Table 5's lab or field columns.
BandTable table5_bands(const paper::ParticleTable& table, Sample sample);

struct SampleSpec {
  std::optional<double> coat_factor;  // empty: derived from the mortar volume
  std::uint64_t seed = 1;
  // A smaller sample of the same gradation (small demo scenes): each band's count times this
  // fraction, rounded, with the band's volume scaled by the count so the mean size is kept.
  double fraction = 1.0;
  // Fines cut-off (a speed-up, PHYSICS.md §9): bands whose upper sieve is at or below it are not
  // particles; their volume joins the mortar, so a derived lambda grows and the coated volume is kept.
  // 0: every band of the table is a particle band.
  double fines_cutoff_m = 0.0;
};

struct BandSample {
  double lower_m, upper_m;
  std::vector<double> diameters_m;     // aggregate (core) diameters
  double volume_m3;                    // of the cores, = Table 5 "original"
  double coated_volume_m3;             // of the coated spheres
  double table_volume_m3;              // the target's (Table 5 "original"), times the count's fraction
  double table_coated_volume_m3;       // the target's (Table 5 "increased"), likewise; 0 where none
  long table_count;                    // the target's count, times the fraction
  double exponent;                     // p of the size distribution in the band
};

struct SampleSizes {
  double coat_factor;
  bool coat_derived;
  std::vector<BandSample> bands;       // coarse to fine (bands below the fines cut-off left out)
  double mortar_m3;                    // the target's mortar volume, plus the cut fines
  // All coated radii with their band index, coarse bands first.
  std::vector<double> coated_radii_m() const;
  std::vector<int> band_of_radius() const;
  double coated_volume_m3() const;
};

// Throws InputError when a band's volume cannot be reached inside its sieve sizes.
SampleSizes sample_sizes(const BandTable& table, const SampleSpec& spec);

}  // namespace pavetwin::dem
