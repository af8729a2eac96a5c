// `pavetwin tables`: loads the paper's Tables 1-6, prints the checks PHYSICS.md §0-1 asks for (totals,
// derived sphere sizes, coat factor, loose and compacted air voids) and writes them as CSV and JSON.
#include <cmath>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/paper_tables.h"

namespace pavetwin::app {
namespace {

struct TablesOptions {
  std::string data_dir;
  std::string out_dir = "out/paper";
};

// Air void of particles of total volume `particles_m3` in a container of `container_m3`.
double air_void(double particles_m3, double container_m3) { return 1.0 - particles_m3 / container_m3; }

int run_tables(const TablesOptions& opt) {
  const std::filesystem::path dir = opt.data_dir.empty() ? paper::data_dir() / "paper" : std::filesystem::path(opt.data_dir);
  const paper::Tables t = paper::load_tables(dir);
  const auto sizes = paper::derived_band_sizes(t.particles);
  double coarse_lab = 0.0;
  for (const auto& b : t.particles.bands) coarse_lab += b.lab_volume_m3;
  const double lambda = paper::implied_coat_factor(t.particles.lab_mortar_m3, coarse_lab);

  // PHYSICS.md §0: the gyratory sample is 150 mm across, 61.23 mm loose and 55.0 mm compacted;
  // the field mat is 600 x 400 x 90 mm.
  const double mould_area = std::numbers::pi * 0.075 * 0.075;
  const double lab_loose = air_void(t.particles.lab_coated_total_m3, mould_area * 0.06123);
  const double lab_final = air_void(t.particles.lab_coated_total_m3, mould_area * 0.055);
  const double field_loose = air_void(t.particles.field_coated_total_m3, 0.6 * 0.4 * 0.09);

  fmt::print("Table 5 bands: mean sphere diameter (lab, field) and coat factor\n");
  for (const auto& s : sizes) {
    fmt::print("  {:4.1f}-{:4.1f} mm: {:6.2f} mm  {:6.2f} mm  lambda {:.4f}\n", s.upper_m * 1e3, s.lower_m * 1e3,
               s.lab_mean_diameter_m * 1e3, s.field_mean_diameter_m * 1e3, s.lab_coat_factor);
  }
  fmt::print("coat factor implied by the lab mortar volume: {:.4f} (the text says 1.08736)\n", lambda);
  fmt::print("lab sample air void: {:.1f} % loose at 61.23 mm, {:.1f} % at 55.0 mm\n", 100 * lab_loose, 100 * lab_final);
  fmt::print("field mat air void loose (600 x 400 x 90 mm): {:.1f} %\n", 100 * field_loose);

  const std::filesystem::path out = opt.out_dir;
  write_file_atomically(out / "table5_band_sizes.csv", paper::band_sizes_csv(sizes));
  nlohmann::json j;
  j["source_dir"] = dir.string();
  j["coat_factor_implied"] = lambda;
  j["coat_factor_text"] = 1.08736;
  j["lab_air_void_loose"] = lab_loose;
  j["lab_air_void_at_55mm"] = lab_final;
  j["field_air_void_loose"] = field_loose;
  for (const auto& s : sizes) {
    j["bands"].push_back({{"upper_mm", s.upper_m * 1e3},
                          {"lower_mm", s.lower_m * 1e3},
                          {"lab_mean_diameter_mm", s.lab_mean_diameter_m * 1e3},
                          {"field_mean_diameter_mm", s.field_mean_diameter_m * 1e3},
                          {"lab_coat_factor", s.lab_coat_factor}});
  }
  for (const auto& b : t.burgers) {
    j["burgers"].push_back({{"temperature_C", b.temperature_K - 273.15},
                            {"E1_Pa", b.E1_Pa},
                            {"eta1_Pa_s", b.eta1_Pa_s},
                            {"E2_Pa", b.E2_Pa},
                            {"eta2_Pa_s", b.eta2_Pa_s}});
  }
  write_file_atomically(out / "paper_tables.json", j.dump(2) + "\n");
  spdlog::info("wrote {} and {}", (out / "table5_band_sizes.csv").string(), (out / "paper_tables.json").string());
  return 0;
}

}  // namespace

void add_tables_command(CLI::App& app, const GlobalOptions&, Outcome& outcome) {
  auto opt = std::make_shared<TablesOptions>();
  CLI::App* sub = app.add_subcommand("tables", "load the paper's Tables 1-6 and print the derived sizes and air voids");
  sub->add_option("--data", opt->data_dir, "folder with table*.csv (default: the bundled data/paper)");
  sub->add_option("--out", opt->out_dir, "output folder")->capture_default_str();
  sub->callback([opt, &outcome] { outcome.exit_code = run_tables(*opt); });
}

}  // namespace pavetwin::app
