// `pavetwin generate`: the sphere sizes of the paper's lab or field sample (Table 5, dem/sample_sizes.h),
// reported per band against Table 5 with the loose air void; pour and settle them with a scene whose
// particles name `table5` (data/scenes/lab_pour.yaml).
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/paper_tables.h"
#include "dem/sample_sizes.h"

namespace pavetwin::app {
namespace {

struct GenerateOptions {
  std::string sample = "lab";
  std::optional<double> coat;
  unsigned long long seed = 1;
  std::string out = "out/generate";
};

int run_generate(const GenerateOptions& opt) {
  const paper::Tables tables = paper::load_tables(paper::data_dir() / "paper");
  dem::SampleSpec spec;
  spec.sample = opt.sample == "lab" ? dem::Sample::lab : dem::Sample::field;
  spec.coat_factor = opt.coat;
  spec.seed = opt.seed;
  const dem::SampleSizes s = dem::sample_sizes(tables.particles, spec);
  // Containers of PHYSICS.md §0: the 150 mm mould at the loose height 61.23 mm, the 600 x 400 x 90 mm mat.
  const double container = spec.sample == dem::Sample::lab ? std::numbers::pi * 0.075 * 0.075 * 0.06123 : 0.6 * 0.4 * 0.09;
  const double air_void = 1.0 - s.coated_volume_m3() / container;
  fmt::print("{} sample, coat factor {:.5f} ({})\n", opt.sample, s.coat_factor, s.coat_derived ? "from the mortar volume" : "given");
  fmt::print("  band [mm]    count   volume [cm^3] (Table 5)   coated [cm^3] (Table 5)   mean d [mm]\n");
  std::string csv = "band,diameter [mm],coated_radius [mm]\n";
  nlohmann::json j;
  long total = 0;
  for (std::size_t k = 0; k < s.bands.size(); ++k) {
    const auto& b = s.bands[k];
    const double mean_d = std::cbrt(6.0 * b.volume_m3 / (std::numbers::pi * static_cast<double>(b.diameters_m.size())));
    fmt::print("  {:4.1f}-{:4.1f}  {:6}   {:8.2f} ({:8.2f})        {:8.2f} ({:8.2f})        {:6.2f}\n", b.upper_m * 1e3,
               b.lower_m * 1e3, b.diameters_m.size(), b.volume_m3 * 1e6, b.table_volume_m3 * 1e6, b.coated_volume_m3 * 1e6,
               b.table_coated_volume_m3 * 1e6, mean_d * 1e3);
    for (double d : b.diameters_m) csv += fmt::format("{},{:.6f},{:.6f}\n", k, d * 1e3, 0.5 * d * s.coat_factor * 1e3);
    j["bands"].push_back({{"upper_mm", b.upper_m * 1e3},
                          {"lower_mm", b.lower_m * 1e3},
                          {"count", b.diameters_m.size()},
                          {"table5_count", b.table_count},
                          {"volume_cm3", b.volume_m3 * 1e6},
                          {"table5_volume_cm3", b.table_volume_m3 * 1e6},
                          {"coated_volume_cm3", b.coated_volume_m3 * 1e6},
                          {"table5_coated_volume_cm3", b.table_coated_volume_m3 * 1e6},
                          {"size_exponent", b.exponent}});
    total += static_cast<long>(b.diameters_m.size());
  }
  fmt::print("  total {} spheres, coated volume {:.2f} cm^3; loose air void {:.1f} % in the {}\n", total,
             s.coated_volume_m3() * 1e6, 100 * air_void,
             spec.sample == dem::Sample::lab ? "150 mm mould at 61.23 mm" : "600 x 400 x 90 mm mat");
  j["sample"] = opt.sample;
  j["coat_factor"] = s.coat_factor;
  j["coat_factor_derived_from_mortar"] = s.coat_derived;
  j["spheres"] = total;
  j["coated_volume_cm3"] = s.coated_volume_m3() * 1e6;
  j["loose_air_void"] = air_void;
  const std::filesystem::path out = opt.out;
  write_file_atomically(out / "sample_sizes.csv", csv);
  write_file_atomically(out / "report.json", j.dump(2) + "\n");
  spdlog::info("wrote {}", out.string());
  return 0;
}

}  // namespace

void add_generate_command(CLI::App& app, Outcome& outcome) {
  auto opt = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand("generate", "sphere sizes of the paper's lab or field sample (Table 5) with the loose air void");
  sub->add_option("--sample", opt->sample, "lab (3054 spheres) or field (60 321)")->check(CLI::IsMember({"lab", "field"}))->capture_default_str();
  sub->add_option("--coat", opt->coat, "coat factor lambda (default: from the mortar volume; the text says 1.08736)")->check(CLI::Range(1.0, 2.0));
  sub->add_option("--seed", opt->seed, "random seed")->capture_default_str();
  sub->add_option("--out", opt->out, "output folder")->capture_default_str();
  sub->footer("To pour and settle the sample, run a scene whose particles name `table5`, e.g. data/scenes/lab_pour.yaml.");
  sub->callback([opt, &outcome] { outcome.exit_code = run_generate(*opt); });
}

}  // namespace pavetwin::app
