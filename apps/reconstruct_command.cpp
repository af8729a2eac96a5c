// `pavetwin reconstruct`: grains to sphere clusters (clump templates) with their measured shape error.
//   pavetwin reconstruct out/grains/labels.vti --spheres 20        a template library from a scan's labels
//   pavetwin reconstruct grain.stl --spheres 10,20,50 --method all a mesh at several budgets and methods
//   pavetwin reconstruct --shape crushed:3 --spheres 20,50,200     an analytic or random control shape
// Meshes and shapes write quality.csv (one row per method and budget) and a template per row; a label
// image writes a library (one method, one budget). Thin over reconstruct/.
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "apps/stages.h"
#include "common/atomic_file.h"
#include "common/csv_table.h"
#include "common/errors.h"
#include "common/units.h"
#include "imaging/grains.h"
#include "reconstruct/grain_library.h"
#include "reconstruct/shapes.h"
#include "reconstruct/surface_mesh.h"

namespace pavetwin::app {
namespace {

std::vector<int> parse_budgets(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    std::size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || n < 1) throw InputError(fmt::format("--spheres: '{}' is not a sphere count of at least 1 (e.g. --spheres 20,50,200)", item));
    out.push_back(n);
  }
  if (out.empty()) throw InputError("--spheres needs at least one count, e.g. --spheres 20");
  return out;
}

std::vector<reconstruct::ClusterMethod> parse_methods(const std::string& text) {
  if (text == "all") return {reconstruct::ClusterMethod::greedy, reconstruct::ClusterMethod::medial, reconstruct::ClusterMethod::euclidean};
  std::vector<reconstruct::ClusterMethod> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(reconstruct::parse_method(item));
  return out;
}

// "NAME" or "NAME:SEED"; the shape's size is its largest dimension.
reconstruct::Shape make_shape(const std::string& spec, double size_m) {
  const auto colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  unsigned seed = 1;
  if (colon != std::string::npos) {
    try {
      seed = static_cast<unsigned>(std::stoul(spec.substr(colon + 1)));
    } catch (const std::exception&) {
      throw InputError(fmt::format("--shape {}: the seed after ':' must be a whole number", spec));
    }
  }
  const double h = 0.5 * size_m;
  if (name == "sphere") return reconstruct::sphere_shape(h);
  if (name == "ellipsoid") return reconstruct::ellipsoid_shape(h, 0.5 * h, 0.5 * h);
  if (name == "cube") return reconstruct::cube_shape(size_m);
  if (name == "octahedron") return reconstruct::octahedron_shape(h);
  if (name == "torus") return reconstruct::torus_shape(0.7 * h, 0.3 * h);
  if (name == "capsule") return reconstruct::capsule_shape(0.5 * h, 0.5 * h);
  if (name == "dumbbell") return reconstruct::dumbbell_shape(0.6 * h, 0.4 * h);
  if (name == "rounded") return reconstruct::rounded_shape(h / 1.3, seed);
  if (name == "crushed") return reconstruct::crushed_shape(h / 1.05, seed);
  throw InputError(fmt::format("--shape: unknown shape '{}': use sphere, ellipsoid (2:1:1), cube, octahedron, torus (ring 0.7, tube 0.3 of the half size), capsule, dumbbell, rounded[:SEED] or crushed[:SEED]", name));
}

bool is_label_image(const std::string& path) { return path.size() > 4 && path.substr(path.size() - 4) == ".vti"; }

int run_library(const ReconstructArgs& a, const std::vector<int>& budgets, const std::vector<reconstruct::ClusterMethod>& methods) {
  if (budgets.size() != 1 || methods.size() != 1) {
    throw InputError("a template library takes one --spheres count and one --method (several are for meshes and --shape controls)");
  }
  reconstruct::LibraryOptions lo;
  lo.cluster.method = methods[0];
  lo.cluster.max_spheres = budgets[0];
  lo.cluster.target_dice = a.target_dice;
  lo.cluster.min_radius_voxels = a.min_radius_voxels;
  lo.min_voxels = a.min_voxels;
  lo.keep_cut = a.keep_cut;
  lo.surfaces = !a.no_surfaces;
  lo.max_grains = a.max_grains;
  const imaging::LabelImage labels = imaging::read_labels_vti(a.input);
  // The imaging stage's own cut flags (grains cut by the core's edge, not only the image's) when its
  // grains.csv lies beside the labels.
  const auto grains_csv = std::filesystem::path(a.input).parent_path() / "grains.csv";
  if (std::filesystem::exists(grains_csv)) {
    const CsvTable g = CsvTable::load(grains_csv);
    for (std::size_t i = 0; i < g.rows(); ++i)
      if (g.number(i, "cut_by_edge", units::dims::none) != 0) lo.cut_labels.push_back(static_cast<int>(g.number(i, "grain", units::dims::none)));
  }
  const reconstruct::LibrarySummary s = reconstruct::build_library(labels, a.input, lo, a.out);
  double dice = 0, worst = 1;
  for (const auto& r : s.records) {
    dice += r.quality.dice;
    worst = std::min(worst, r.quality.dice);
  }
  fmt::print("{}: {} templates ({} grains labelled; left out: {} below {} voxels, {} cut by the edge, {} over --max-grains); "
             "Dice mean {:.3f}, worst {:.3f}; {:.1f} s; library.csv in {}\n",
             a.input, s.records.size(), s.grains_in_image, s.left_small, a.min_voxels, s.left_cut, s.left_over_max,
             dice / static_cast<double>(s.records.size()), worst, s.seconds, a.out);
  return 0;
}

int run_single(const ReconstructArgs& a, const std::vector<int>& budgets, const std::vector<reconstruct::ClusterMethod>& methods) {
  namespace rc = reconstruct;
  rc::VoxelGrain grain;
  rc::MassProperties mass;
  rc::TriangleMesh surface;
  double exact_volume = 0;
  if (!a.shape.empty()) {
    const rc::Shape s = make_shape(a.shape, units::parse_quantity(a.size, units::dims::length));
    grain = rc::voxelize(s, a.voxels_across);
    mass = rc::mass_properties(grain);
    exact_volume = s.exact_volume;
    if (!a.no_surfaces) surface = rc::mesh_of_grain(grain);
  } else {
    surface = rc::read_mesh(a.input);
    for (const auto& n : surface.notes) spdlog::warn("{}: {}", a.input, n);
    // The file's coordinates in the unit given (STL and friends carry none).
    const double unit_m = units::parse_quantity("1 " + a.mesh_units, units::dims::length);
    for (auto& v : surface.vertices_m)
      for (double& c : v) c *= unit_m;
    mass = rc::mesh_mass_properties(surface);  // from the surface itself, not from its voxels
    grain = rc::voxelize_mesh(surface, a.voxels_across);
    // Aggregate grains are from about 0.06 mm (filler) to a few hundred mm (ballast): outside that,
    // the unit is the likelier mistake.
    const double d = std::cbrt(6.0 * mass.volume_m3 / std::numbers::pi);
    if (d < 0.05e-3 || d > 0.3) {
      spdlog::warn("{}: a grain {:.4g} mm across (volume-equivalent), implausible for aggregate (0.05-300 mm): are its coordinates in "
                   "another unit than {}? give --mesh-units (mm, cm, um, m)",
                   a.input, d * 1e3, a.mesh_units);
    }
  }
  std::filesystem::create_directories(std::filesystem::path(a.out) / "templates");
  std::string csv = "source,method,budget,spheres,dice,volume_ratio,exact_volume_ratio,outside_fraction,mean_surface_deviation_per_diameter,"
                    "max_surface_deviation_per_diameter,principal_moment_error,fit_time [s],candidates,template\n";
  const bool with_surface = !a.no_surfaces;
  for (const auto m : methods)
    for (const int n : budgets) {
      rc::ClusterOptions o;
      o.method = m;
      o.max_spheres = n;
      o.target_dice = a.target_dice;
      o.min_radius_voxels = a.min_radius_voxels;
      const rc::TemplateRecord t = rc::reconstruct_grain(grain, fmt::format("{}_{}", rc::method_name(m), n), o, mass, with_surface ? &surface : nullptr);
      const double exact_ratio = exact_volume > 0 ? rc::cluster_mass_properties(t.cluster, 0.5 * grain.voxel_m).volume_m3 / exact_volume : 0.0;
      const std::string file = "templates/" + t.name + ".json";
      rc::write_clump_template(t, std::filesystem::path(a.out) / file);
      const auto& q = t.quality;
      csv += fmt::format("\"{}\",{},{},{},{:.5f},{:.5f},{},{:.5f},{:.5f},{:.5f},{:.5f},{:.4f},{},{}\n", grain.source, rc::method_name(m), n, q.spheres, q.dice,
                         q.volume_ratio, exact_volume > 0 ? fmt::format("{:.5f}", exact_ratio) : "", q.outside_fraction, q.mean_deviation,
                         q.max_deviation, q.moment_error, q.seconds, t.cluster.candidates, file);
      const std::string deviation = with_surface ? fmt::format("  surface {:.4f} (max {:.4f}) of the diameter", q.mean_deviation, q.max_deviation) : "";
      fmt::print("{:>9} N={:<4} spheres {:>4}  Dice {:.4f}  volume {:.4f}{}  {:.3f} s\n", rc::method_name(m), n, q.spheres, q.dice, q.volume_ratio,
                 deviation, q.seconds);
      for (const auto& note : t.cluster.notes) spdlog::info("{} N={}: {}", rc::method_name(m), n, note);
    }
  write_file_atomically(std::filesystem::path(a.out) / "quality.csv", csv);
  if (with_surface) rc::write_mesh_vtp(surface, std::filesystem::path(a.out) / "surface.vtp");
  fmt::print("{}: {} x {} x {} voxels of {:.4g} mm; quality.csv and templates in {}\n", grain.source, grain.nx, grain.ny, grain.nz, grain.voxel_m * 1e3, a.out);
  return 0;
}

}  // namespace

int run_reconstruct(const ReconstructArgs& a) {
  if (a.input.empty() == a.shape.empty()) throw InputError("reconstruct needs one input: a label image (.vti), a mesh (STL, OBJ, OFF, PLY) or --shape NAME");
  const std::vector<int> budgets = parse_budgets(a.spheres);
  const std::vector<reconstruct::ClusterMethod> methods = parse_methods(a.method);
  if (!a.input.empty() && is_label_image(a.input)) return run_library(a, budgets, methods);
  return run_single(a, budgets, methods);
}

void add_reconstruct_command(CLI::App& app, Outcome& outcome) {
  auto a = std::make_shared<ReconstructArgs>();
  CLI::App* sub = app.add_subcommand("reconstruct", "grains -> clusters of overlapping spheres (clump templates) with a measured shape error");
  sub->add_option("input", a->input, "label image from `pavetwin grains` (labels.vti), or a closed mesh (STL, OBJ, OFF, PLY)");
  sub->add_option("--shape", a->shape, "a control shape instead: sphere, ellipsoid, cube, octahedron, torus, capsule, dumbbell, rounded[:SEED], crushed[:SEED]");
  sub->add_option("--size", a->size, "largest dimension of a --shape, with its unit")->capture_default_str();
  sub->add_option("--spheres", a->spheres, "sphere budget N, or several for meshes and shapes (20,50,200)")->capture_default_str();
  sub->add_option("--method", a->method, "greedy (distance ridge), medial (CGAL Voronoi poles), euclidean (plain baseline), or all")->capture_default_str();
  sub->add_option("--target-dice", a->target_dice, "stop adding spheres once the Dice overlap reaches this (0: use the budget)")->capture_default_str();
  sub->add_option("--min-radius", a->min_radius_voxels, "smallest sphere kept [voxels]")->capture_default_str();
  sub->add_option("--voxels-across", a->voxels_across, "voxels across a mesh or shape's largest dimension")->capture_default_str();
  sub->add_option("--mesh-units", a->mesh_units, "the unit of a mesh's coordinates (m, mm, cm, um): STL, OBJ, OFF and PLY carry none")
      ->check(CLI::IsMember({"m", "mm", "cm", "um"}))
      ->capture_default_str();
  sub->add_option("--min-voxels", a->min_voxels, "labels: smaller grains are left out")->capture_default_str();
  sub->add_option("--max-grains", a->max_grains, "labels: only the largest this many grains (0: all)")->capture_default_str();
  sub->add_flag("--keep-cut", a->keep_cut, "labels: also grains cut by the image's edge");
  sub->add_flag("--no-surfaces", a->no_surfaces, "do not mesh the grains (no surface deviation, no surface .vtp)");
  sub->add_option("--out", a->out, "output folder")->capture_default_str();
  sub->callback([a, &outcome] { outcome.exit_code = run_reconstruct(*a); });
}

}  // namespace pavetwin::app
