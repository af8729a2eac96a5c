// `pavetwin run [PROJECT.yaml]`: the whole pipeline on a project file (default: the bundled sample,
// data/project/sample.yaml): scan (a stack, or a phantom made for the purpose) -> segment -> grains
// -> reconstruct (the grains as sphere clusters: a template library, when the project has a
// `reconstruct` section) -> simulate (the compaction scene) -> compare -> report. Each finished stage
// leaves a marker in its folder; a rerun after a kill skips finished stages and resumes the
// simulation from its checkpoint. The scene decides whether its particles are clumps of the library.
#include <algorithm>
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "apps/stages.h"
#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/paper_tables.h"

namespace pavetwin::app {
namespace {

namespace dims = units::dims;
using config::Range;

struct RunArgs {
  std::string project;
  int threads = 0;
};

// Runs `stage` unless its marker exists; writes the marker when it returns.
void stage(const std::filesystem::path& folder, const std::string& name, const std::function<void()>& work) {
  const auto marker = folder / ".pavetwin_stage_done";
  if (std::filesystem::exists(marker)) {
    spdlog::info("run: stage '{}' is done already ({}), skipped", name, folder.string());
    return;
  }
  spdlog::info("run: stage '{}' -> {}", name, folder.string());
  work();
  write_file_atomically(marker, name + "\n");
}

int run_project(const RunArgs& a, const GlobalOptions& global) {
  const std::filesystem::path file = a.project.empty() ? paper::data_dir() / "project" / "sample.yaml" : std::filesystem::path(a.project);
  const auto doc = config::Document::load(file);
  const config::Section root = doc.root();
  const std::filesystem::path base = file.parent_path();
  auto resolve = [&](const std::string& p) {
    const std::filesystem::path q = p;
    return q.is_relative() ? (base / q).lexically_normal() : q;
  };
  const std::string name = root.string_or("name", file.stem().string());
  const std::filesystem::path out = root.string_or("output", "out/run");
  // The scan: a stack on disk, or a phantom.
  const config::Section scan = root.section("scan");
  SegmentArgs seg;
  PhantomArgs ph;
  const bool phantom = scan.has("phantom");
  if (phantom == scan.has("stack")) scan.fail("stack", "give exactly one of 'stack' (a CT stack) or 'phantom' (a synthetic one)");
  if (phantom) {
    const config::Section p = scan.section("phantom");
    const auto size = p.quantity_list_or("size", dims::none, "[200, 200, 60]");
    if (size.size() != 3) p.fail("size", "needs [width, height, depth] in voxels");
    ph.size = {static_cast<int>(size[0]), static_cast<int>(size[1]), static_cast<int>(size[2])};
    ph.voxel = fmt::format("{} m", p.quantity_or("voxel", dims::length, "0.5 mm", Range::positive()));
    ph.seed = static_cast<unsigned long long>(p.integer_or("seed", 1, Range::at_least(0)));
    ph.count = static_cast<int>(p.integer_or("count", 600, Range::closed(1, 1e7)));
    ph.noise = p.number_or("noise", 8.0, Range::non_negative());
    ph.coat = p.number_or("coat", 1.25, Range{1.0, 2.0, false, false});
    // A project's phantom stands for a scan of real aggregate: irregular grains unless it says spheres.
    static constexpr std::array<std::string_view, 2> kGrains{"irregular", "spheres"};
    ph.grains = p.choice_or("grains", kGrains, "irregular");
    ph.out = (out / "scan").string();
    seg.stack = ph.out;
    seg.glob = "slice_*.tif";
    seg.voxel = ph.voxel;
  } else {
    seg.stack = resolve(scan.string("stack")).string();
    seg.glob = scan.string_or("glob", "");
    if (scan.has("voxel")) seg.voxel = fmt::format("{} m", scan.quantity("voxel", dims::length, Range::positive()));
  }
  static constexpr std::array<std::string_view, 3> kCores{"cylinder", "circle", "none"};
  static constexpr std::array<std::string_view, 3> kMethods{"otsu3", "otsu2", "manual"};
  seg.core = scan.choice_or("core", kCores, phantom ? "circle" : "cylinder");
  if (seg.core == "circle") {
    if (phantom && !scan.has("circle")) {
      // The phantom's specimen: centred, 0.45 of the frame (imaging/phantom.h via `pavetwin phantom`).
      seg.circle = {0.5 * ph.size[0], 0.5 * ph.size[1], 0.45 * std::min(ph.size[0], ph.size[1])};
      seg.inset = 0.0;
    } else {
      seg.circle = scan.quantity_list("circle", dims::none);
      if (seg.circle.size() != 3) scan.fail("circle", "needs [cx, cy, r] in pixels");
    }
  }
  seg.method = scan.choice_or("method", kMethods, "otsu3");
  // A phantom fills its cylinder from bottom to top: it has no outer air to look for.
  static constexpr std::array<std::string_view, 3> kEnvelopes{"auto", "on", "off"};
  seg.envelope = scan.choice_or("envelope", kEnvelopes, phantom ? "off" : "auto");
  seg.uncertainty = scan.boolean_or("uncertainty", true);
  const config::Section cmp = root.section("compare");
  seg.bins = static_cast<int>(cmp.integer_or("bins", 30, Range::closed(1, 10000)));
  const config::Section sim = root.section("simulate");
  SimulateOptions so;
  so.scene = resolve(sim.string("scene")).string();
  so.threads = a.threads;
  // The scan's reconstructed grains as the sample's clumps (by size), or the scene's own particles.
  static constexpr std::array<std::string_view, 2> kSimGrains{"scan", "scene"};
  const bool scan_grains = sim.choice_or("grains", kSimGrains, "scene") == "scan";
  CompareArgs ca;
  ca.bins = seg.bins;
  ca.voxel = fmt::format("{} m", cmp.quantity_or("voxel", dims::length, "0.25 mm", Range::positive()));
  const std::string lab_curve = cmp.has("lab_curve") ? resolve(cmp.string("lab_curve")).string() : std::string();
  std::optional<ReconstructArgs> rec;
  if (const auto r = root.optional_section("reconstruct")) {
    static constexpr std::array<std::string_view, 3> kClusterMethods{"greedy", "medial", "euclidean"};
    rec.emplace();
    rec->spheres = std::to_string(r->integer_or("spheres", 20, Range::closed(1, 10000)));
    rec->method = r->choice_or("method", kClusterMethods, "greedy");
    rec->max_grains = static_cast<int>(r->integer_or("max_grains", 0, Range::at_least(0)));
    rec->min_voxels = static_cast<long>(r->integer_or("min_voxels", 27, Range::at_least(1)));
    rec->target_dice = r->number_or("target_dice", 0.0, Range{0.0, 1.0, true, false});
    rec->input = (out / "grains" / "labels.vti").string();
    rec->out = (out / "reconstruct").string();
  }
  if (scan_grains) {
    if (!rec) sim.fail("grains", "the scan's grains need a reconstruct section in the project (it builds their template library)");
    so.grains = (std::filesystem::path(rec->out) / "library.json").string();
  }
  doc.finish();
  doc.write_resolved(out / (name + ".resolved.yaml"));

  if (phantom) stage(out / "scan", "scan (phantom)", [&] { run_phantom(ph); });
  seg.out = (out / "segment").string();
  stage(seg.out, "segment", [&] { run_segment(seg); });
  SegmentArgs gr = seg;
  gr.out = (out / "grains").string();
  stage(gr.out, "grains", [&] { run_grains(gr); });
  if (rec) stage(rec->out, "reconstruct", [&] { run_reconstruct(*rec); });
  so.out = (out / "simulate").string();
  so.resume = std::filesystem::exists(std::filesystem::path(so.out) / "checkpoint.bin");
  stage(so.out, "simulate", [&] { run_simulate(so, global); });
  ca.lab = seg.out;
  ca.sim = so.out;
  ca.out = (out / "compare").string();
  stage(ca.out, "compare", [&] { run_compare(ca); });
  ReportArgs ra;
  ra.lab = seg.out;
  ra.sim = so.out;
  ra.compare = ca.out;
  ra.out = (out / "report.html").string();
  ra.title = fmt::format("pavetwin: {}", name);
  ra.lab_curve = lab_curve;
  if (phantom) {
    ra.notes.push_back(ph.grains == "irregular"
                           ? "The lab scan is a phantom (a synthetic CT of randomly packed coated grains, rounded and crushed; their true shapes "
                             "in scan/grains_truth.csv), not a real asphalt core."
                           : "The lab scan is a phantom (a synthetic CT of a random coated-sphere packing), not a real asphalt core.");
  }
  if (rec) ra.reconstruct = rec->out;
  ra.grains = gr.out;
  run_report(ra);
  fmt::print("run '{}': report {}\n", name, ra.out);
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, const GlobalOptions& global, Outcome& outcome) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand("run", "the whole pipeline on a project file (default: the bundled sample)");
  sub->add_option("project", a->project, "project file (default: data/project/sample.yaml)");
  sub->add_option("--threads", a->threads, "OpenMP threads for the simulation (default: all cores)");
  sub->callback([a, &global, &outcome] { outcome.exit_code = run_project(*a, global); });
}

}  // namespace pavetwin::app
