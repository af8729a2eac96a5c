// `pavetwin generate`: the sphere sizes of the paper's lab or field sample (Table 5, dem/sample_sizes.h)
// or of a user's mix file (dem/mixture.h), reported per band against their targets with the air void;
// pour and settle them with a scene whose particles name `table5` (data/scenes/lab_pour.yaml) or `mix`.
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
#include "dem/mixture.h"
#include "dem/sample_sizes.h"

namespace pavetwin::app {
namespace {

struct GenerateOptions {
  std::string sample = "lab";
  std::string mix;  // a mix file instead of Table 5
  std::optional<double> coat;
  unsigned long long seed = 1;
  std::string out = "out/generate";
};

// Where the sample's counts came from, and the container its loose air void is read in.
struct Source {
  std::string label;            // "lab sample", the mix's name
  std::string target;           // "Table 5", "mix"
  dem::BandTable table;
  double container_m3 = 0.0;    // 0: none to read an air void in
  std::string container;
  nlohmann::json extra;         // the mix's derivation, for report.json
};

Source table5_source(const std::string& sample) {
  const paper::Tables tables = paper::load_tables(paper::data_dir() / "paper");
  const dem::Sample which = sample == "lab" ? dem::Sample::lab : dem::Sample::field;
  Source s{sample + " sample", "Table 5", dem::table5_bands(tables.particles, which), 0.0, {}, {}};
  // Containers of PHYSICS.md §0: the 150 mm mould at the loose height 61.23 mm, the 600 x 400 x 90 mm mat.
  s.container_m3 = which == dem::Sample::lab ? std::numbers::pi * 0.075 * 0.075 * 0.06123 : 0.6 * 0.4 * 0.09;
  s.container = which == dem::Sample::lab ? "150 mm mould at 61.23 mm" : "600 x 400 x 90 mm mat";
  s.extra["sample"] = sample;
  return s;
}

Source mix_source(const std::string& file) {
  const dem::Mixture m = dem::load_mixture(file);
  const dem::MixBands b = dem::mixture_bands(m);
  for (const auto& note : b.notes) spdlog::warn("{}", note);
  Source s{m.name, "mix", b.table, 0.0, {}, {}};
  const double area = m.specimen.footprint_m2();
  const double h0 = b.solid_volume_m3 / area;
  fmt::print("{} ({}): {:.1f} g of mix, {:.2f} cm^3 with no air ({:.2f} mm high in the specimen), binder {:.1f} g, "
             "mortar aggregate {:.1f} g\n",
             m.name, file, b.mix_mass_kg * 1e3, b.solid_volume_m3 * 1e6, h0 * 1e3, b.binder_kg * 1e3, b.mortar_aggregate_kg * 1e3);
  if (m.specimen.height_m) {
    s.container_m3 = area * *m.specimen.height_m;
    s.container = fmt::format("specimen at its {:g} mm height", *m.specimen.height_m * 1e3);
  }
  s.extra["mix"] = {{"file", file},
                    {"name", m.name},
                    {"mix_mass_g", b.mix_mass_kg * 1e3},
                    {"solid_volume_cm3", b.solid_volume_m3 * 1e6},
                    {"height_at_zero_air_void_mm", h0 * 1e3},
                    {"binder_g", b.binder_kg * 1e3},
                    {"mortar_aggregate_g", b.mortar_aggregate_kg * 1e3},
                    {"mortar_volume_cm3", b.table.mortar_m3 * 1e6},
                    {"band_mass_fraction_of_aggregate", b.band_mass_fraction},
                    {"notes", b.notes}};
  return s;
}

int run_generate(const GenerateOptions& opt) {
  const Source src = opt.mix.empty() ? table5_source(opt.sample) : mix_source(opt.mix);
  dem::SampleSpec spec;
  spec.coat_factor = opt.coat;
  spec.seed = opt.seed;
  const dem::SampleSizes s = dem::sample_sizes(src.table, spec);
  fmt::print("{}, coat factor {:.5f} ({})\n", src.label, s.coat_factor, s.coat_derived ? "from the mortar volume" : "given");
  fmt::print("  band [mm]    count ({:>7})   volume [cm^3] ({})   coated [cm^3]   mean d [mm]\n", src.target, src.target);
  std::string csv = "band,diameter [mm],coated_radius [mm]\n";
  nlohmann::json j = src.extra;
  long total = 0;
  for (std::size_t k = 0; k < s.bands.size(); ++k) {
    const auto& b = s.bands[k];
    const double mean_d = std::cbrt(6.0 * b.volume_m3 / (std::numbers::pi * static_cast<double>(b.diameters_m.size())));
    const std::string coated_target = b.table_coated_volume_m3 > 0 ? fmt::format(" ({:8.2f})", b.table_coated_volume_m3 * 1e6) : "";
    fmt::print("  {:4.1f}-{:4.1f}  {:6} ({:7})   {:8.2f} ({:8.2f})     {:8.2f}{}   {:6.2f}\n", b.upper_m * 1e3, b.lower_m * 1e3,
               b.diameters_m.size(), b.table_count, b.volume_m3 * 1e6, b.table_volume_m3 * 1e6, b.coated_volume_m3 * 1e6,
               coated_target, mean_d * 1e3);
    for (double d : b.diameters_m) csv += fmt::format("{},{:.6f},{:.6f}\n", k, d * 1e3, 0.5 * d * s.coat_factor * 1e3);
    nlohmann::json band = {{"upper_mm", b.upper_m * 1e3},
                           {"lower_mm", b.lower_m * 1e3},
                           {"count", b.diameters_m.size()},
                           {"target_count", b.table_count},
                           {"volume_cm3", b.volume_m3 * 1e6},
                           {"target_volume_cm3", b.table_volume_m3 * 1e6},
                           {"coated_volume_cm3", b.coated_volume_m3 * 1e6},
                           {"size_exponent", b.exponent}};
    if (b.table_coated_volume_m3 > 0) band["target_coated_volume_cm3"] = b.table_coated_volume_m3 * 1e6;
    j["bands"].push_back(band);
    total += static_cast<long>(b.diameters_m.size());
  }
  fmt::print("  total {} spheres, coated volume {:.2f} cm^3, mortar {:.2f} cm^3", total, s.coated_volume_m3() * 1e6, s.mortar_m3 * 1e6);
  j["target"] = src.target;
  j["coat_factor"] = s.coat_factor;
  j["coat_factor_derived_from_mortar"] = s.coat_derived;
  j["spheres"] = total;
  j["coated_volume_cm3"] = s.coated_volume_m3() * 1e6;
  if (src.container_m3 > 0) {
    const double air_void = 1.0 - s.coated_volume_m3() / src.container_m3;
    fmt::print("; air void {:.1f} % in the {}", 100 * air_void, src.container);
    j["air_void"] = air_void;
    j["air_void_container"] = src.container;
  }
  fmt::print("\n");
  const std::filesystem::path out = opt.out;
  write_file_atomically(out / "sample_sizes.csv", csv);
  write_file_atomically(out / "report.json", j.dump(2) + "\n");
  spdlog::info("wrote {}", out.string());
  return 0;
}

}  // namespace

void add_generate_command(CLI::App& app, Outcome& outcome) {
  auto opt = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand("generate", "sphere sizes of the paper's lab or field sample (Table 5), or of a mix file's, with the air void");
  auto* sample = sub->add_option("--sample", opt->sample, "lab (3054 spheres) or field (60 321)")->check(CLI::IsMember({"lab", "field"}))->capture_default_str();
  sub->add_option("--mix", opt->mix, "a mix file (data/mixes/*.yaml, docs/formats.md): the sample of its gradation and specimen")
      ->check(CLI::ExistingFile)
      ->excludes(sample);
  sub->add_option("--coat", opt->coat, "coat factor lambda (default: from the mortar volume; the text says 1.08736)")->check(CLI::Range(1.0, 2.0));
  sub->add_option("--seed", opt->seed, "random seed")->capture_default_str();
  sub->add_option("--out", opt->out, "output folder")->capture_default_str();
  sub->footer("To pour and settle the sample, run a scene whose particles name `table5` (data/scenes/lab_pour.yaml) or `mix`.");
  sub->callback([opt, &outcome] { outcome.exit_code = run_generate(*opt); });
}

}  // namespace pavetwin::app
