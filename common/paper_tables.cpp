// Loaders for data/paper/table*.csv and the quantities derived from them.
#include "common/paper_tables.h"

#include <cmath>
#include <cstdlib>
#include <numbers>

#include <fmt/format.h>

#include "common/csv_table.h"
#include "common/errors.h"

#ifndef PAVETWIN_DATA_DIR
#error "PAVETWIN_DATA_DIR must be defined by the build"
#endif

namespace pavetwin::paper {
namespace dims = units::dims;

namespace {

std::vector<GradationRow> load_gradation(const std::filesystem::path& file) {
  const auto t = CsvTable::load(file);
  std::vector<GradationRow> rows;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    rows.push_back({t.text(i, "fraction"), t.optional_number(i, "upper", dims::length),
                    t.optional_number(i, "lower", dims::length), t.number(i, "retained", dims::none),
                    t.number(i, "cumulative", dims::none)});
  }
  return rows;
}

long whole(const CsvTable& t, std::size_t row, const char* column) {
  const double v = t.number(row, column, dims::none);
  if (v != std::floor(v) || v < 0) {
    throw InputError(fmt::format("{}: column '{}' must be a whole non-negative count", t.where(row), column));
  }
  return static_cast<long>(v);
}

ParticleTable load_particles(const std::filesystem::path& file) {
  const auto t = CsvTable::load(file);
  ParticleTable p{};
  bool have_mortar = false;
  bool have_total = false;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::string& band = t.text(i, "band");
    if (band == "coarse") {
      p.bands.push_back({t.number(i, "upper", dims::length), t.number(i, "lower", dims::length),
                         t.number(i, "lab_volume", dims::volume), t.number(i, "lab_coated_volume", dims::volume),
                         t.number(i, "field_volume", dims::volume), t.number(i, "field_coated_volume", dims::volume),
                         whole(t, i, "lab_count"), whole(t, i, "field_count")});
    } else if (band == "mortar") {
      p.lab_mortar_m3 = t.number(i, "lab_volume", dims::volume);
      p.field_mortar_m3 = t.number(i, "field_volume", dims::volume);
      have_mortar = true;
    } else if (band == "total") {
      p.lab_total_m3 = t.number(i, "lab_volume", dims::volume);
      p.lab_coated_total_m3 = t.number(i, "lab_coated_volume", dims::volume);
      p.field_total_m3 = t.number(i, "field_volume", dims::volume);
      p.field_coated_total_m3 = t.number(i, "field_coated_volume", dims::volume);
      p.lab_total_count = whole(t, i, "lab_count");
      p.field_total_count = whole(t, i, "field_count");
      have_total = true;
    } else {
      throw InputError(fmt::format("{}: band '{}' is not coarse, mortar or total", t.where(i), band));
    }
  }
  if (p.bands.empty() || !have_mortar || !have_total) {
    throw InputError(fmt::format("{}: needs coarse rows, a mortar row and a total row", file.string()));
  }
  return p;
}

}  // namespace

std::vector<BurgersRow> load_burgers_table(const std::filesystem::path& file) {
  const auto t = CsvTable::load(file);
  std::vector<BurgersRow> rows;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    rows.push_back({t.number(i, "temperature", dims::temperature), t.number(i, "E1", dims::pressure),
                    t.number(i, "eta1", dims::viscosity), t.number(i, "E2", dims::pressure),
                    t.number(i, "eta2", dims::viscosity)});
  }
  return rows;
}

Tables load_tables(const std::filesystem::path& dir) {
  Tables tables;
  tables.mortar_gradation = load_gradation(dir / "table1_mortar_gradation.csv");
  tables.burgers = load_burgers_table(dir / "table2_burgers.csv");
  tables.aggregate_gradation = load_gradation(dir / "table3_aggregate_gradation.csv");
  {
    const auto t = CsvTable::load(dir / "table4_materials.csv");
    for (std::size_t i = 0; i < t.rows(); ++i) {
      tables.materials.push_back({t.text(i, "material"), t.optional_number(i, "density", dims::density),
                                  t.optional_number(i, "youngs_modulus", dims::pressure),
                                  t.number(i, "poisson_ratio", dims::none), t.text(i, "assumed"), t.text(i, "role")});
    }
  }
  {
    const auto t = CsvTable::load(dir / "table4_interactions.csv");
    for (std::size_t i = 0; i < t.rows(); ++i) {
      tables.interactions.push_back({t.text(i, "pair"), t.number(i, "static_friction", dims::none),
                                     t.number(i, "restitution", dims::none), t.number(i, "rolling_friction", dims::none)});
    }
  }
  tables.particles = load_particles(dir / "table5_particles.csv");
  {
    const auto t = CsvTable::load(dir / "table6_tracked_particle.csv");
    for (std::size_t i = 0; i < t.rows(); ++i) {
      tables.tracked_particle.push_back({t.text(i, "step"), t.number(i, "time", dims::time),
                                         t.number(i, "temperature", dims::temperature),
                                         {t.number(i, "x", dims::length), t.number(i, "y", dims::length),
                                          t.number(i, "z", dims::length)}});
    }
  }
  return tables;
}

const MaterialRow& Tables::material(const std::string& name) const {
  for (const auto& m : materials) {
    if (m.name == name) return m;
  }
  throw InputError(fmt::format("Table 4 has no material '{}'", name));
}

const InteractionRow& Tables::interaction(const std::string& pair) const {
  for (const auto& r : interactions) {
    if (r.pair == pair) return r;
  }
  throw InputError(fmt::format("Table 4 has no interaction '{}'", pair));
}

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("PAVETWIN_DATA"); env != nullptr && *env != '\0') return env;
  return PAVETWIN_DATA_DIR;
}

double mean_sphere_diameter(double volume_m3, long count) {
  if (count <= 0) return 0.0;
  return std::cbrt(6.0 * volume_m3 / (std::numbers::pi * static_cast<double>(count)));
}

double implied_coat_factor(double mortar_m3, double coarse_m3) { return std::cbrt(1.0 + mortar_m3 / coarse_m3); }

std::vector<BandSize> derived_band_sizes(const ParticleTable& t) {
  std::vector<BandSize> out;
  for (const auto& b : t.bands) {
    out.push_back({b.upper_m, b.lower_m, mean_sphere_diameter(b.lab_volume_m3, b.lab_count),
                   mean_sphere_diameter(b.field_volume_m3, b.field_count),
                   std::cbrt(b.lab_coated_volume_m3 / b.lab_volume_m3)});
  }
  return out;
}

}  // namespace pavetwin::paper

namespace pavetwin::paper {
std::string band_sizes_csv(const std::vector<BandSize>& sizes) {
  std::string out =
      "# Derived from Table 5 (data/paper/table5_particles.csv) by `pavetwin tables`: mean sphere diameter\n"
      "# d = (6 V / (pi N))^(1/3) of each band's aggregate volume V and count N, and the band's coat factor\n"
      "# (coated / original volume)^(1/3). See docs/physics.md, particles.\n"
      "upper [mm],lower [mm],lab_mean_diameter [mm],field_mean_diameter [mm],lab_coat_factor\n";
  for (const auto& s : sizes) {
    out += fmt::format("{:.1f},{:.1f},{:.4f},{:.4f},{:.5f}\n", s.upper_m * 1e3, s.lower_m * 1e3,
                       s.lab_mean_diameter_m * 1e3, s.field_mean_diameter_m * 1e3, s.lab_coat_factor);
  }
  return out;
}
}  // namespace pavetwin::paper
