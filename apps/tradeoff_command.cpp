// `pavetwin tradeoff SCENE.yaml --vary KEY=V1,V2,... | --cases NAME:K=V,...;...`: runs a scene once per
// value of one setting (a speed-up knob: speedup.time_compression, speedup.stiffness_scale,
// time.step_fraction, a stage's gyrations, ...), the first value the most accurate, or once as written
// and once per named set of settings (--cases: an unscaled reference scene against each speed-up alone
// and all together), and reports each run's wall time and the error of its outcomes against the
// reference: the final height and air void and the gyrations of a gyratory run; the last pass's air
// void, drum height and tracked particle of a roller run; a followed pair's peak force (the plate
// tests); else where the particles came to rest (the packing's centroid height). Writes tradeoff.csv,
// tradeoff.json and tradeoff.svg (error against time). With --seeds N each value runs N packings
// (particles.seed 1..N): errors are between the means, and each outcome's spread over the seeds says
// how much of an error is a packing's chaos rather than the setting. The reference (issues 9, 18) is
// the first row, an explicit run (--reference KEY=V,...: unscaled physics) or the ladder extrapolated
// to the knob's limit (--extrapolate-to V, as a line in x, x^P or log x: --extrapolate-in), written in
// tradeoff.json and as the CSV's first comment lines. Finished runs are kept (outcome.json): a rerun
// resumes.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "apps/stages.h"
#include "common/atomic_file.h"
#include "common/config.h"
#include "common/csv_table.h"
#include "common/units.h"
#include "common/errors.h"
#include "compare/html_report.h"
#include "compare/ladder_fit.h"
#include "dem/scene.h"
#include "dem/simulation.h"

namespace pavetwin::app {
namespace {

struct TradeoffArgs {
  std::string scene, vary, cases, out = "out/tradeoff";
  int seeds = 1;  // runs per value, with particles.seed = 1, 2, ...: the chaotic spread of a packing
  std::string reference;                 // KEY=V,KEY=V: an explicit reference run (unscaled physics)
  std::optional<double> extrapolate_to;  // or: the knob's limit, the outcomes extrapolated to it
  std::string extrapolate_in = "x";      // the variable the outcomes are a straight line in: x, x^P, log(x)
};

using Settings = std::vector<std::pair<std::string, std::string>>;

// "KEY=V,KEY=V" as pairs.
Settings parse_settings(const std::string& text, const std::string& option) {
  Settings out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw InputError(fmt::format("{}: '{}' is not KEY=VALUE (e.g. {} speedup.stiffness_scale=1,speedup.time_compression=1)", option, item, option));
    }
    out.push_back({item.substr(0, eq), item.substr(eq + 1)});
    start = comma + 1;
  }
  return out;
}

// Sets the scalar at a dotted path ("stages.2.gyrate.gyrations": list indices are numbers).
void set_path(YAML::Node root, const std::string& path, const std::string& value) {
  std::vector<std::string> keys;
  std::size_t start = 0;
  for (std::size_t dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1) keys.push_back(path.substr(start, dot - start));
  keys.push_back(path.substr(start));
  YAML::Node node = root;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const bool index = !keys[i].empty() && std::all_of(keys[i].begin(), keys[i].end(), ::isdigit);
    YAML::Node next = index ? node[std::stoul(keys[i])] : node[keys[i]];
    if (!next.IsDefined() || next.IsNull()) {
      if (index) throw InputError(fmt::format("--vary {}: '{}' is not an item of the list", path, keys[i]));
      node[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next = node[keys[i]];
    }
    node.reset(next);
  }
  node[keys.back()] = value;
}

struct RunOutcome {
  double wall_s = 0;
  std::vector<std::pair<std::string, double>> values;  // outcome name (with unit) -> value
};

RunOutcome run_one(const std::filesystem::path& file, const std::string& text, const std::filesystem::path& folder) {
  const auto doc = config::Document::parse(text, file.string());
  const dem::Scene scene = dem::read_scene(doc);
  dem::RunOptions ro;
  ro.progress = false;
  ro.output_folder = folder;
  const auto t0 = std::chrono::steady_clock::now();
  const dem::RunSummary s = dem::run_scene(scene, doc, ro);
  RunOutcome o;
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!s.gyrations.empty()) {
    o.values.push_back({"final height [mm]", s.gyrations.back().height_m * 1e3});
    o.values.push_back({"final air void [%]", 100 * s.gyrations.back().air_void});
    o.values.push_back({"gyrations", static_cast<double>(s.gyrations.size())});
  }
  if (!s.passes.empty()) {
    o.values.push_back({"last pass air void [%]", 100 * s.passes.back().air_void});
    o.values.push_back({"drum height [mm]", s.passes.back().drum_height_m * 1e3});
    o.values.push_back({"tracked particle z [mm]", s.passes.back().tracked.z() * 1e3});
  }
  if (o.values.empty() && std::filesystem::exists(folder / "history.csv")) {
    // A scene that follows a pair (the plate tests): the pair's peak normal force.
    const CsvTable h = CsvTable::load(folder / "history.csv");
    if (h.has_column("pair_normal_force")) {
      double peak = 0;
      for (std::size_t i = 0; i < h.rows(); ++i) peak = std::max(peak, std::abs(h.number(i, "pair_normal_force", units::dims::force)));
      o.values.push_back({"peak pair force [N]", peak});
    }
  }
  if (o.values.empty()) {
    // Any other scene: where its particles came to rest (the centroid height of the packing).
    const CsvTable p = CsvTable::load(folder / "particles_final.csv");
    double z = 0;
    for (std::size_t i = 0; i < p.rows(); ++i) z += p.number(i, "z", units::dims::length);
    o.values.push_back({"mean particle height [mm]", p.rows() ? 1e3 * z / static_cast<double>(p.rows()) : 0.0});
  }
  return o;
}

// Each finished run leaves outcome.json (its scene text, the program that ran it, wall time and
// outcomes) in its folder, so a tradeoff stopped by a failure or a kill reruns only what is missing;
// a run whose scene text or program (a rebuilt binary: its size and modification time) changed is run
// again.
std::string program_stamp() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe", ec);
  if (ec) return "unknown";
  const auto size = std::filesystem::file_size(exe, ec);
  const auto time = std::filesystem::last_write_time(exe, ec).time_since_epoch().count();
  return fmt::format("{} {} {}", exe.string(), size, time);
}
void record_outcome(const std::filesystem::path& folder, const std::string& scene_text, const RunOutcome& o) {
  nlohmann::json j{{"scene", scene_text}, {"program", program_stamp()}, {"wall_time_s", o.wall_s}};
  for (const auto& [name, v] : o.values) j["outcomes"].push_back({{"name", name}, {"value", v}});
  write_file_atomically(folder / "outcome.json", j.dump(2) + "\n");
}
std::optional<RunOutcome> recorded_outcome(const std::filesystem::path& folder, const std::string& scene_text) {
  const auto file = folder / "outcome.json";
  if (!std::filesystem::exists(file)) return std::nullopt;
  try {
    std::ifstream in(file);
    const auto j = nlohmann::json::parse(in);
    if (j.at("scene").get<std::string>() != scene_text || j.at("program").get<std::string>() != program_stamp()) return std::nullopt;
    RunOutcome o;
    o.wall_s = j.at("wall_time_s").get<double>();
    for (const auto& v : j.at("outcomes")) o.values.push_back({v.at("name").get<std::string>(), v.at("value").get<double>()});
    return o;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable (a kill mid-write cannot leave one: it is written atomically): run again
  }
}

// The mean and the sample standard deviation of runs of one value over seeds.
struct ValueOutcome {
  double wall_s = 0;
  std::vector<std::pair<std::string, double>> mean;
  std::vector<double> spread;
};
ValueOutcome over_seeds(const std::vector<RunOutcome>& runs) {
  ValueOutcome v;
  v.mean = runs[0].values;
  v.spread.assign(v.mean.size(), 0.0);
  const double n = static_cast<double>(runs.size());
  for (std::size_t k = 0; k < v.mean.size(); ++k) {
    double m = 0;
    for (const auto& r : runs) m += r.values[k].second / n;
    double var = 0;
    for (const auto& r : runs) var += (r.values[k].second - m) * (r.values[k].second - m);
    v.mean[k].second = m;
    v.spread[k] = runs.size() > 1 ? std::sqrt(var / (n - 1)) : 0.0;
  }
  for (const auto& r : runs) v.wall_s += r.wall_s / n;
  return v;
}

int run_tradeoff(const TradeoffArgs& a) {
  // The rows: one per value of one knob (--vary KEY=V1,V2,...), or the scene as written and one row
  // per named case of settings (--cases NAME:K=V,K=V;NAME:...: each speed-up alone and all together).
  if (a.vary.empty() == a.cases.empty()) throw InputError("give --vary KEY=V1,V2,... or --cases NAME:K=V,K=V;NAME:..., one of them");
  std::string key = "case";        // the first column's name
  std::vector<std::string> values;  // each row's label
  std::vector<Settings> row_settings;
  if (!a.vary.empty()) {
    const auto eq = a.vary.find('=');
    if (eq == std::string::npos) throw InputError("--vary needs KEY=V1,V2,... (e.g. speedup.time_compression=25,50,100)");
    key = a.vary.substr(0, eq);
    std::string rest = a.vary.substr(eq + 1);
    for (std::size_t c; (c = rest.find(',')) != std::string::npos; rest = rest.substr(c + 1)) values.push_back(rest.substr(0, c));
    values.push_back(rest);
    if (values.size() < 2) throw InputError("--vary needs at least two values, the most accurate first");
    for (const auto& v : values) row_settings.push_back({{key, v}});
  } else {
    values.push_back("as written");
    row_settings.emplace_back();
    std::size_t start = 0;
    while (start <= a.cases.size()) {
      const std::size_t semi = std::min(a.cases.find(';', start), a.cases.size());
      const std::string item = a.cases.substr(start, semi - start);
      const auto colon = item.find(':');
      if (colon == std::string::npos || colon == 0) {
        throw InputError(fmt::format("--cases: '{}' is not NAME:KEY=V,KEY=V (e.g. --cases \"stiffness:speedup.stiffness_scale=0.01;"
                                     "all:speedup.stiffness_scale=0.01,speedup.density_scale=10\")", item));
      }
      values.push_back(item.substr(0, colon));
      row_settings.push_back(parse_settings(item.substr(colon + 1), "--cases"));
      start = semi + 1;
    }
    if (a.extrapolate_to) throw InputError("--extrapolate-to extrapolates one knob's ladder (--vary), not --cases");
  }
  const std::filesystem::path file = a.scene, out = a.out;
  YAML::Node base;
  try {
    base = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}: {}", file.string(), e.what()));
  }
  if (a.seeds < 1) throw InputError(fmt::format("--seeds must be at least 1 (got {})", a.seeds));
  // One setting (or several) over the seeds.
  auto run_setting = [&](const Settings& settings, const std::string& folder) {
    std::vector<RunOutcome> seeded;
    for (int seed = 1; seed <= a.seeds; ++seed) {
      YAML::Node node = YAML::Clone(base);
      for (const auto& [k, v] : settings) set_path(node, k, v);
      if (a.seeds > 1) set_path(node, "particles.seed", std::to_string(seed));
      YAML::Emitter em;
      em << node;
      spdlog::info("tradeoff: {}{}", folder, a.seeds > 1 ? fmt::format(", seed {}", seed) : "");
      const std::filesystem::path run_folder = out / (a.seeds > 1 ? fmt::format("{}_seed{}", folder, seed) : folder);
      if (auto done = recorded_outcome(run_folder, em.c_str())) {
        spdlog::info("tradeoff: {} done already (its outcome.json); delete it to run again", run_folder.string());
        seeded.push_back(std::move(*done));
        continue;
      }
      seeded.push_back(run_one(file, em.c_str(), run_folder));
      record_outcome(run_folder, em.c_str(), seeded.back());
    }
    return over_seeds(seeded);
  };
  // The options are checked before any run: a refusal after an hour of runs helps nobody.
  if (!a.reference.empty() && a.extrapolate_to) throw InputError("give --reference or --extrapolate-to, not both");
  if (a.extrapolate_in != "x" && !a.extrapolate_to) throw InputError("--extrapolate-in needs --extrapolate-to (the knob's limit)");
  const compare::FitVariable fit = compare::parse_fit_variable(a.extrapolate_in);
  std::vector<double> ladder;  // the values as numbers (for --extrapolate-to)
  if (a.extrapolate_to) {
    if (values.size() < 3) throw InputError("--extrapolate-to needs a ladder of at least three values to fit a line and its uncertainty");
    for (const auto& v : values) {
      std::size_t used = 0;
      double d = 0;
      try {
        d = std::stod(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size()) throw InputError(fmt::format("--extrapolate-to: the value '{}' of {} is not a plain number", v, key));
      fit.of(d);  // defined there
      ladder.push_back(d);
    }
    fit.of(*a.extrapolate_to);
  }
  const Settings reference = a.reference.empty() ? Settings{} : parse_settings(a.reference, "--reference");
  std::vector<ValueOutcome> runs;
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::string folder = fmt::format("{}_{}", key, values[i]);
    std::replace(folder.begin(), folder.end(), ' ', '_');
    runs.push_back(run_setting(row_settings[i], folder));
  }
  // The reference the errors are taken against: the first value, an explicit run, or the ladder
  // extrapolated to the knob's limit by a least-squares line (with the line's standard error there).
  ValueOutcome ref = runs[0];
  std::vector<double> ref_error(ref.mean.size(), 0.0);
  std::string ref_text = a.cases.empty() ? fmt::format("the first value, {} = {}", key, values[0]) : "the scene as written";
  nlohmann::json ref_json{{"kind", "first value"}, {"value", values[0]}};
  if (!reference.empty()) {
    ref = run_setting(reference, "reference");
    std::string list;
    for (const auto& [k, v] : reference) list += fmt::format("{}{}={}", list.empty() ? "" : ", ", k, v);
    ref_text = "a run with " + list;
    ref_json = {{"kind", "run"}, {"settings", list}};
  } else if (a.extrapolate_to) {
    for (std::size_t k = 0; k < ref.mean.size(); ++k) {
      std::vector<double> y;
      for (const auto& r : runs) y.push_back(r.mean[k].second);
      const compare::LadderEstimate e = compare::extrapolate_ladder(ladder, y, *a.extrapolate_to, fit);
      ref.mean[k].second = e.value;
      ref_error[k] = e.standard_error;
    }
    ref_text = fmt::format("{} = {:g} by a straight line {}through the {} values (least squares)", key, *a.extrapolate_to,
                           fit.text == "x" ? "" : fmt::format("in {} ", fit.text), values.size());
    ref_json = {{"kind", "extrapolated"}, {"to", *a.extrapolate_to}, {"linear_in", fit.text}};
  }
  for (std::size_t k = 0; k < ref.mean.size(); ++k) {
    ref_json["outcomes"][ref.mean[k].first] = {{"value", ref.mean[k].second}, {"standard_error", ref_error[k]}};
  }
  const bool spread = a.seeds > 1;
  std::string ref_values;
  for (std::size_t k = 0; k < ref.mean.size(); ++k) {
    ref_values += fmt::format("{}{} {:.6g}", k ? "; " : "", ref.mean[k].first, ref.mean[k].second);
    if (ref_error[k] > 0) ref_values += fmt::format(" +- {:.3g} (standard error)", ref_error[k]);
  }
  std::string csv = fmt::format("# reference: {}\n# reference outcomes: {}\n{},wall_time [s]", ref_text, ref_values, key);
  for (const auto& [name, x] : runs[0].mean) {
    csv += fmt::format(",{},error: {}", name, name);
    if (spread) csv += fmt::format(",spread: {}", name);
  }
  csv += "\n";
  nlohmann::json j;
  j["scene"] = file.string();
  j["knob"] = key;
  j["reference"] = ref_json;
  j["seeds"] = a.seeds;
  compare::Chart chart{fmt::format("Error against wall time ({} varied; reference: {})", key, ref_text), "wall time [s]",
                       fmt::format("|error| of {}", runs[0].mean[0].first), {}};
  compare::Series pts{key, {}, {}, "#1f77b4"};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    csv += fmt::format("{},{:.2f}", values[i], runs[i].wall_s);
    nlohmann::json r{{"value", values[i]}, {"wall_time_s", runs[i].wall_s}};
    for (std::size_t k = 0; k < runs[i].mean.size(); ++k) {
      const double x = runs[i].mean[k].second, err = std::abs(x - ref.mean[k].second);
      csv += fmt::format(",{:.6g},{:.6g}", x, err);
      if (spread) csv += fmt::format(",{:.6g}", runs[i].spread[k]);
      r["outcomes"][runs[i].mean[k].first] = {{"value", x}, {"error", err}, {"spread_over_seeds", runs[i].spread[k]}};
    }
    csv += "\n";
    j["runs"].push_back(r);
    pts.x.push_back(runs[i].wall_s);
    pts.y.push_back(std::abs(runs[i].mean[0].second - ref.mean[0].second));
  }
  chart.series.push_back(pts);
  write_file_atomically(out / "tradeoff.csv", csv);
  write_file_atomically(out / "tradeoff.json", j.dump(2) + "\n");
  write_file_atomically(out / "tradeoff.svg", compare::svg_chart(chart) + "\n");
  fmt::print("{}", csv);
  return 0;
}

}  // namespace

void add_tradeoff_command(CLI::App& app, Outcome& outcome) {
  auto a = std::make_shared<TradeoffArgs>();
  CLI::App* sub = app.add_subcommand("tradeoff", "run a scene once per value of a setting and report time against the error of its outcomes");
  sub->add_option("scene", a->scene, "scene file")->required();
  sub->add_option("--vary", a->vary, "KEY=V1,V2,... (the first the most accurate), e.g. speedup.time_compression=25,50,100");
  sub->add_option("--cases", a->cases, "NAME:K=V,K=V;NAME:...: the scene as written (the reference) and each named case of settings, "
                                       "e.g. each speed-up alone and all together");
  sub->add_option("--seeds", a->seeds, "runs per value with particles.seed 1..N: errors are of the means, spreads their standard deviation");
  sub->add_option("--reference", a->reference, "KEY=V,KEY=V: the errors against a run of the scene with these settings (unscaled "
                                               "physics: speedup.stiffness_scale=1,speedup.time_compression=1) instead of the first value");
  sub->add_option("--extrapolate-to", a->extrapolate_to, "the knob's unscaled value (1 for a scale): the errors against the outcomes "
                                                         "extrapolated there by a line through three or more values, with its standard error");
  sub->add_option("--extrapolate-in", a->extrapolate_in, "the variable the line is straight in: x (default), x^P (x^-0.6667 for the "
                                                         "stiffness: a Hertz overlap; x^2 for the step) or log(x)");
  sub->add_option("--out", a->out, "output folder");
  sub->callback([a, &outcome] { outcome.exit_code = run_tradeoff(*a); });
}

}  // namespace pavetwin::app
