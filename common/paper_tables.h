// The paper's Tables 1-6, loaded from data/paper/*.csv (each file names its source), in SI units.
//
// This is the only module that knows the files' layout. Derived quantities that PHYSICS.md §1 reads
// out of Table 5 (the mean sphere diameter of each band and the coat factor implied by the mortar
// volume) are computed here from the printed numbers, not typed in.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pavetwin::paper {

// One row of a gradation table (Tables 1 and 3). Filler and binder rows have no sieve sizes.
struct GradationRow {
  std::string fraction;  // "coarse", "fine", "sand", "filler", "binder"
  std::optional<double> upper_m;
  std::optional<double> lower_m;
  double retained;    // mass fraction retained in this band [-] (0.0163 for 1.63 %)
  double cumulative;  // cumulative mass fraction, as printed [-]
};

struct BurgersRow {
  double temperature_K;
  double E1_Pa;        // Maxwell spring
  double eta1_Pa_s;    // Maxwell dashpot
  double E2_Pa;        // Kelvin spring
  double eta2_Pa_s;    // Kelvin dashpot
};

struct MaterialRow {
  std::string name;  // steel, crushed_stone, aggregate, mortar
  std::optional<double> density_kg_m3;
  std::optional<double> youngs_modulus_Pa;
  double poisson_ratio;
  std::string assumed;  // which values are assumptions, not printed in the paper ("density")
  std::string role;
};

struct InteractionRow {
  std::string pair;  // "particle-particle" or "particle-geometry"
  double static_friction;
  double restitution;
  double rolling_friction;
};

// Table 5 per sieve band of the DEM particles.
struct ParticleBand {
  double upper_m;
  double lower_m;
  double lab_volume_m3;          // aggregate ("original")
  double lab_coated_volume_m3;   // aggregate with its mortar coat ("increased")
  double field_volume_m3;
  double field_coated_volume_m3;
  long lab_count;
  long field_count;
};

struct ParticleTable {
  std::vector<ParticleBand> bands;  // coarse to fine
  double lab_mortar_m3;
  double field_mortar_m3;
  // The printed "Total" row.
  double lab_total_m3, lab_coated_total_m3, field_total_m3, field_coated_total_m3;
  long lab_total_count, field_total_count;
};

struct TrackedPosition {
  std::string step;
  double time_s;
  double temperature_K;
  std::array<double, 3> position_m;
};

struct Tables {
  std::vector<GradationRow> mortar_gradation;     // Table 1
  std::vector<BurgersRow> burgers;                // Table 2, hottest first as printed
  std::vector<GradationRow> aggregate_gradation;  // Table 3
  std::vector<MaterialRow> materials;             // Table 4
  std::vector<InteractionRow> interactions;       // Table 4
  ParticleTable particles;                        // Table 5
  std::vector<TrackedPosition> tracked_particle;  // Table 6

  const MaterialRow& material(const std::string& name) const;
  const InteractionRow& interaction(const std::string& pair) const;
};

// Reads a Burgers table in Table 2's layout (temperature, E1, eta1, E2, eta2 with units) from any
// file: the paper's, or a user's own fits.
std::vector<BurgersRow> load_burgers_table(const std::filesystem::path& file);

// Loads every table from `dir` (normally data/paper); throws InputError naming the file and line.
Tables load_tables(const std::filesystem::path& dir);

// The data folder: $PAVETWIN_DATA if set, else the one the build was configured with.
std::filesystem::path data_dir();

// Mean diameter of `count` equal spheres of total volume `volume_m3`: (6V / (pi N))^(1/3) [m].
double mean_sphere_diameter(double volume_m3, long count);
// Coat factor lambda implied by a mortar volume spread over the coarse aggregate as equal radial
// coats: (1 + V_mortar / V_coarse)^(1/3) (PHYSICS.md §1).
double implied_coat_factor(double mortar_m3, double coarse_m3);

// Derived per-band sphere sizes (PHYSICS.md §1).
struct BandSize {
  double upper_m, lower_m;
  double lab_mean_diameter_m;     // from the aggregate volume and count
  double field_mean_diameter_m;
  double lab_coat_factor;         // (coated / original)^(1/3) of this band
};
std::vector<BandSize> derived_band_sizes(const ParticleTable& t);

}  // namespace pavetwin::paper

namespace pavetwin::paper {
// derived_band_sizes() as the CSV that data/paper/table5_band_sizes.csv holds (mm, 4 decimals).
std::string band_sizes_csv(const std::vector<BandSize>& sizes);
}  // namespace pavetwin::paper
