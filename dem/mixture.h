// A user's asphalt mixture (a YAML mix file, docs/formats.md "Mix files") and the particle bands a
// digital sample of it holds, derived the way the paper's Table 5 comes from its Table 3
// (PHYSICS.md §1, docs/physics.md "A user's mixture"):
//   - the mix mass M: given, or from the specimen's volume and target air void,
//     M = A h (1 - v_air) / ((1 - b) / rho_agg + b / rho_binder);
//   - each sieve band at or above the particle cut-off is a particle band with the aggregate volume
//     V_k = M (1 - b) (P_upper - P_lower) / rho_agg and the count N_k = round(V_k / (pi/6 d_mid^3)),
//     d_mid the band's middle size (Table 5's mean diameters are its bands' middles: 19.2, 13.6, 9.6,
//     6.8, 3.8 mm);
//   - the aggregate passing the cut-off and the binder are the mortar, V_m = M (1 - b) P_cut / rho_agg
//     + M b / rho_binder, which sets the coat factor (1 + V_m / sum V_k)^(1/3).
// P is the mass fraction of the aggregate passing a sieve, b the binder's mass fraction of the mix.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/config.h"
#include "dem/sample_sizes.h"

namespace pavetwin::dem {

struct Sieve {
  double size_m;
  double passing;  // mass fraction of the aggregate passing [-]
};

struct Specimen {
  // A cylinder (mould_diameter) or a slab (footprint length x width).
  std::optional<double> mould_diameter_m;
  std::optional<double> length_m, width_m;
  std::optional<double> mass_kg;     // of the mix; or from height and air void
  std::optional<double> height_m;    // target (compacted) height
  std::optional<double> air_void;    // at the target height [-]
  double footprint_m2() const;
};

struct Mixture {
  std::string name;
  std::string file;                  // where it was read (for messages)
  std::vector<Sieve> gradation;      // largest sieve first; the first passes 100 %
  double aggregate_density_kg_m3;
  double binder_content;             // mass fraction of the mix [-]
  double binder_density_kg_m3;
  double particles_from_m;           // the particle cut-off: finer aggregate is in the mortar
  Specimen specimen;
};

// Reads a mix file's root section (every value with its unit; unknown keys refused by the caller's
// finish()). Throws InputError naming the file, the key and the fix.
Mixture read_mixture(const config::Section& root, const std::string& file);
Mixture load_mixture(const std::filesystem::path& file);
// A `specimen` section (also a scene's, in place of its mix file's).
Specimen read_specimen(const config::Section& s);

struct MixBands {
  BandTable table;                   // particle bands (counts, volumes) and the mortar volume
  double mix_mass_kg;
  double solid_volume_m3;            // aggregate + binder at zero air void
  std::vector<double> band_mass_fraction;  // of the aggregate, per particle band
  double mortar_aggregate_kg;        // aggregate passing the cut-off (in the mortar)
  double binder_kg;
  std::vector<std::string> notes;    // bands too small for one particle, moved into the mortar
};

MixBands mixture_bands(const Mixture& mix);

}  // namespace pavetwin::dem
