// Reconstruction: grains to sphere clusters. Analytic controls (sphere, ellipsoid 2:1:1, cube, capsule,
// dumbbell), irregular grains at about 100 voxels across against the Dice, volume and surface targets,
// the plain baseline, mass properties from the grain, meshes (read, checked, voxelised, exact mass
// properties), degenerate grains, and a template library from a label image that dem/ reads back.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <algorithm>
#include <string>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/cancel.h"
#include "common/config.h"
#include "common/errors.h"
#include "dem/scene.h"
#include "dem/clumps.h"
#include "imaging/grains.h"
#include "reconstruct/cluster_quality.h"
#include "reconstruct/grain_library.h"
#include "reconstruct/shapes.h"
#include "reconstruct/sphere_cluster.h"
#include "reconstruct/surface_mesh.h"
#include "temp_dir.h"

using namespace pavetwin;
using namespace pavetwin::reconstruct;
using Catch::Matchers::Contains;

namespace {

ClusterQuality fit_and_measure(const VoxelGrain& g, ClusterMethod m, int n, bool surface = true, SphereCluster* out = nullptr) {
  ClusterOptions o;
  o.method = m;
  o.max_spheres = n;
  const SphereCluster c = fit_spheres(g, o);
  if (out) *out = c;
  const TriangleMesh mesh = surface ? mesh_of_grain(g) : TriangleMesh{};
  return measure_quality(g, mass_properties(g), c, surface ? &mesh : nullptr);
}

// A closed cube of edge 2 centred at (1, 2, 3) as OFF, 12 outward triangles; `drop` faces left out,
// `flip` turns every face inward.
void write_cube_off(const std::filesystem::path& file, int drop = 0, bool flip = false, bool second = false) {
  std::ofstream f(file);
  const int cubes = second ? 2 : 1;
  f << "OFF\n" << 8 * cubes << " " << 12 * cubes - drop << " 0\n";
  for (int c = 0; c < cubes; ++c)
    for (int i = 0; i < 8; ++i) f << (i & 1 ? 2 : 0) + 0.5 * c << " " << (i & 2 ? 3 : 1) + 0.5 * c << " " << (i & 4 ? 4 : 2) + 0.5 * c << "\n";
  const int tri[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  int written = 0;
  for (int c = 0; c < cubes; ++c)
    for (const auto& t : tri) {
      if (written++ < drop) continue;
      const int o = 8 * c;
      if (flip) f << "3 " << t[0] + o << " " << t[2] + o << " " << t[1] + o << "\n";
      else f << "3 " << t[0] + o << " " << t[1] + o << " " << t[2] + o << "\n";
    }
}

}  // namespace

TEST_CASE("reconstruct: a sphere grain gives one sphere whatever the budget", "[reconstruct]") {
  const VoxelGrain g = voxelize(sphere_shape(1.0), 100);
  for (const auto m : {ClusterMethod::greedy, ClusterMethod::medial}) {
    INFO(method_name(m));
    SphereCluster c;
    const ClusterQuality q = fit_and_measure(g, m, 200, true, &c);
    REQUIRE(c.radii_m.size() == 1);
    CHECK(c.radii_m[0] == Approx(1.0).epsilon(0.01));
    for (int k = 0; k < 3; ++k) CHECK(std::abs(c.centres_m[0][static_cast<std::size_t>(k)]) < 0.5 * g.voxel_m);
    CHECK(q.dice > 0.995);
    CHECK(q.mean_deviation < 0.005);
  }
}

TEST_CASE("reconstruct: analytic controls reach their exact volumes within 1 % at the largest budget", "[reconstruct]") {
  for (const Shape& s : {ellipsoid_shape(1.0, 0.5, 0.5), cube_shape(2.0), capsule_shape(0.5, 0.5), dumbbell_shape(0.6, 0.4)}) {
    const VoxelGrain g = voxelize(s, 100);
    for (const auto m : {ClusterMethod::greedy, ClusterMethod::medial}) {
      INFO(s.name << ", " << method_name(m));
      SphereCluster c;
      const ClusterQuality q = fit_and_measure(g, m, 200, false, &c);
      CHECK(cluster_mass_properties(c, 0.5 * g.voxel_m).volume_m3 / s.exact_volume == Approx(1.0).margin(0.01));
      CHECK(q.dice > 0.97);
    }
  }
}

TEST_CASE("reconstruct: irregular grains at 100 voxels across meet the overlap, volume and surface targets", "[reconstruct]") {
  // Dice >= 0.90 / 0.95 / 0.97 at N = 20 / 50 / 200; volume within 5 % and mean surface deviation
  // within 2 % of the equivalent diameter at N = 50.
  for (const Shape& s : {rounded_shape(1.0, 1), rounded_shape(1.0, 2), crushed_shape(1.0, 2), crushed_shape(1.0, 4)}) {
    const VoxelGrain g = voxelize(s, 100);
    for (const auto m : {ClusterMethod::greedy, ClusterMethod::medial}) {
      INFO(s.name << ", " << method_name(m));
      CHECK(fit_and_measure(g, m, 20, false).dice >= 0.90);
      const ClusterQuality q50 = fit_and_measure(g, m, 50, true);
      CHECK(q50.dice >= 0.95);
      CHECK(q50.volume_ratio == Approx(1.0).margin(0.05));
      CHECK(q50.mean_deviation <= 0.02);
      CHECK(q50.spheres <= 50);
      CHECK(fit_and_measure(g, m, 200, false).dice >= 0.97);
    }
  }
}

TEST_CASE("reconstruct: the set cover beats the plain Euclidean baseline at the same budget", "[reconstruct]") {
  const VoxelGrain g = voxelize(crushed_shape(1.0, 3), 80);
  const ClusterQuality base = fit_and_measure(g, ClusterMethod::euclidean, 50, false);
  const ClusterQuality greedy = fit_and_measure(g, ClusterMethod::greedy, 50, false);
  CHECK(base.spheres == 50);
  CHECK(base.outside_fraction == Approx(0.0).margin(1e-9));  // inscribed balls never leave the grain
  CHECK(greedy.dice > base.dice + 0.03);
  CHECK(std::abs(greedy.volume_ratio - 1.0) < std::abs(base.volume_ratio - 1.0));
}

TEST_CASE("reconstruct: a Dice target stops the cover early", "[reconstruct]") {
  const VoxelGrain g = voxelize(crushed_shape(1.0, 5), 60);
  ClusterOptions o;
  o.max_spheres = 200;
  o.target_dice = 0.93;
  const SphereCluster c = fit_spheres(g, o);
  const ClusterQuality q = measure_quality(g, mass_properties(g), c, nullptr);
  CHECK(q.dice >= 0.93);
  CHECK(c.radii_m.size() < 60);
  ClusterOptions bad;
  bad.target_dice = 1.5;
  CHECK_THROWS_WITH(fit_spheres(g, bad), Contains("Dice target"));
}

TEST_CASE("reconstruct: mass properties come from the grain and templates read back in dem", "[reconstruct]") {
  // Ellipsoid 2:1:1 turned: principal moments (b^2 + c^2) V / 5 etc., whatever the orientation.
  const double a = 1.0, b = 0.5, c = 0.5;
  const Shape e = ellipsoid_shape(a, b, c);
  const VoxelGrain g = voxelize(e, 120);
  const MassProperties m = mass_properties(g);
  const double v = e.exact_volume;
  CHECK(m.volume_m3 == Approx(v).epsilon(0.01));
  CHECK(m.principal_m5[0] == Approx((b * b + c * c) * v / 5).epsilon(0.02));
  CHECK(m.principal_m5[2] == Approx((a * a + b * b) * v / 5).epsilon(0.02));
  CHECK(std::abs(m.axes[0][0]) == Approx(1.0).margin(1e-3));  // the long axis (least moment) is x
  ClusterOptions o;
  o.max_spheres = 30;
  TemplateRecord t;
  t.name = "ellipsoid";
  t.source = g.source;
  t.grain = m;
  t.cluster = fit_spheres(g, o);
  t.quality = measure_quality(g, m, t.cluster, nullptr);
  const auto dir = test::fresh_dir("reconstruct_template");
  write_clump_template(t, dir / "e.json");
  const dem::ClumpTemplate d = dem::load_clump_template(dir / "e.json");
  CHECK(d.radii_m.size() == t.cluster.radii_m.size());
  CHECK(d.volume_m3 == Approx(m.volume_m3));                      // the grain's, not the spheres' sum
  CHECK(d.inertia_per_density_m5.x() == Approx(m.principal_m5[0]));
  // Body frame: the long axis is the body x; the spheres spread along it.
  double spread_x = 0, spread_y = 0;
  for (const auto& p : d.offsets_m) {
    spread_x = std::max(spread_x, std::abs(p.x()));
    spread_y = std::max(spread_y, std::abs(p.y()));
  }
  CHECK(spread_x > 1.5 * spread_y);
}

TEST_CASE("reconstruct: closed meshes are read with exact mass properties and voxelised", "[reconstruct]") {
  const auto dir = test::fresh_dir("reconstruct_meshes");
  write_cube_off(dir / "cube.off");
  const TriangleMesh m = read_mesh(dir / "cube.off");
  CHECK(m.triangles.size() == 12);
  const MassProperties mp = mesh_mass_properties(m);
  CHECK(mp.volume_m3 == Approx(8.0).epsilon(1e-12));
  CHECK(mp.centroid_m[0] == Approx(1.0));
  CHECK(mp.centroid_m[2] == Approx(3.0));
  CHECK(mp.principal_m5[0] == Approx(8.0 * 8.0 / 12.0).epsilon(1e-9));  // V (a^2 + a^2) / 12
  const VoxelGrain g = voxelize_mesh(m, 40);
  CHECK(mass_properties(g).volume_m3 == Approx(8.0).epsilon(0.03));
  // Inward faces are turned outward, and said so.
  write_cube_off(dir / "inward.off", 0, true);
  const TriangleMesh in = read_mesh(dir / "inward.off");
  CHECK(mesh_mass_properties(in).volume_m3 == Approx(8.0));
  CHECK_FALSE(in.notes.empty());
}

TEST_CASE("reconstruct: unusable meshes are refused with the reason", "[reconstruct]") {
  const auto dir = test::fresh_dir("reconstruct_bad_meshes");
  write_cube_off(dir / "open.off", 1);
  CHECK_THROWS_WITH(read_mesh(dir / "open.off"), Contains("open") && Contains("border edges"));
  { std::ofstream(dir / "empty.stl"); }
  CHECK_THROWS_WITH(read_mesh(dir / "empty.stl"), Contains("empty"));
  { std::ofstream(dir / "junk.off") << "not a mesh at all\n"; }
  CHECK_THROWS_WITH(read_mesh(dir / "junk.off"), Contains("not a readable surface"));
  write_cube_off(dir / "two.off", 0, false, true);  // two overlapping cubes in one surface
  CHECK_THROWS_WITH(read_mesh(dir / "two.off"), Contains("intersects itself"));
  CHECK_THROWS_WITH(read_mesh(dir / "missing.stl"), Contains("no such mesh file"));
}

TEST_CASE("reconstruct: degenerate grains get a clear result or error", "[reconstruct]") {
  VoxelGrain one;
  one.nx = one.ny = one.nz = 5;
  one.voxel_m = 1e-4;
  one.source = "one voxel";
  one.mask.assign(125, 0);
  one.mask[one.index(2, 2, 2)] = 1;
  const SphereCluster c = fit_spheres(one, ClusterOptions{});
  REQUIRE(c.radii_m.size() == 1);
  CHECK(4.0 / 3.0 * std::numbers::pi * std::pow(c.radii_m[0], 3) == Approx(1e-12).epsilon(1e-9));  // the voxel's volume
  CHECK_FALSE(c.notes.empty());
  VoxelGrain flat = one;
  flat.nx = flat.ny = 40;
  flat.source = "flat";
  flat.mask.assign(static_cast<std::size_t>(40 * 40 * 5), 0);
  for (int y = 5; y < 35; ++y)
    for (int x = 5; x < 35; ++x) flat.mask[flat.index(x, y, 2)] = 1;
  CHECK_THROWS_WITH(fit_spheres(flat, ClusterOptions{}), Contains("flat") && Contains("thick"));
  ClusterOptions thin;
  thin.min_radius_voxels = 0.5;  // one-voxel spheres would only fill voxel steps: still refused, with why
  CHECK_THROWS_WITH(fit_spheres(flat, thin), Contains("covers enough") && Contains("finer voxel"));
  VoxelGrain empty = one;
  empty.mask.assign(125, 0);
  empty.source = "empty";
  CHECK_THROWS_WITH(fit_spheres(empty, ClusterOptions{}), Contains("no voxels"));
  ClusterOptions none;
  none.max_spheres = 0;
  CHECK_THROWS_WITH(fit_spheres(one, none), Contains("budget"));
  CHECK_THROWS_WITH(parse_method("kmeans"), Contains("greedy, medial or euclidean"));
}

TEST_CASE("reconstruct: a label image becomes a template library", "[reconstruct]") {
  // Two grains inside, one cut by the image's edge and one of 4 voxels.
  imaging::GrainLabels lab;
  lab.nx = 90;
  lab.ny = 50;
  lab.nz = 50;
  lab.labels.assign(static_cast<std::size_t>(lab.nx) * lab.ny * lab.nz, 0);
  auto paint = [&](const Shape& s, int label, int cx, int cy, int cz, int across) {
    const VoxelGrain g = voxelize(s, across, 0);
    for (int z = 0; z < g.nz; ++z)
      for (int y = 0; y < g.ny; ++y)
        for (int x = 0; x < g.nx; ++x) {
          const int X = cx - g.nx / 2 + x, Y = cy - g.ny / 2 + y, Z = cz - g.nz / 2 + z;
          if (g.mask[g.index(x, y, z)] && X >= 0 && Y >= 0 && Z >= 0 && X < lab.nx && Y < lab.ny && Z < lab.nz) {
            lab.labels[(static_cast<std::size_t>(Z) * lab.ny + Y) * lab.nx + X] = label;
          }
        }
  };
  paint(crushed_shape(1.0, 7), 1, 22, 25, 25, 30);
  paint(rounded_shape(1.0, 8), 2, 60, 25, 25, 30);
  paint(sphere_shape(1.0), 3, 85, 25, 25, 16);  // cut by x = 89
  lab.labels[(static_cast<std::size_t>(45) * lab.ny + 45) * lab.nx + 45] = 4;
  const auto dir = test::fresh_dir("reconstruct_library");
  imaging::write_labels_vti(lab, 2e-4, dir / "labels.vti");
  const imaging::LabelImage im = imaging::read_labels_vti(dir / "labels.vti");
  CHECK(im.voxel_m == Approx(2e-4));
  LibraryOptions o;
  o.cluster.max_spheres = 20;
  const LibrarySummary s = build_library(im, "test labels", o, dir / "lib");
  CHECK(s.grains_in_image == 4);
  CHECK(s.left_cut == 1);
  CHECK(s.left_small == 1);
  REQUIRE(s.records.size() == 2);
  for (const auto& r : s.records) {
    INFO(r.name);
    CHECK(r.quality.dice > 0.9);
    const dem::ClumpTemplate t = dem::load_clump_template(dir / "lib" / "templates" / (r.name + ".json"));
    CHECK(t.volume_m3 == Approx(r.grain.volume_m3));
    CHECK(std::filesystem::exists(dir / "lib" / "surfaces" / (r.name + ".vtp")));
  }
  CHECK(std::filesystem::exists(dir / "lib" / "library.csv"));
  CHECK(std::filesystem::exists(dir / "lib" / "library.json"));
  o.min_voxels = 1 << 20;
  CHECK_THROWS_WITH(build_library(im, "test labels", o, dir / "lib2"), Contains("no grain to reconstruct"));
  // Ctrl-C stops the library before anything of it is written.
  LibraryOptions stop;
  stop.progress = false;
  request_cancel();
  CHECK_THROWS_AS(build_library(im, "test labels", stop, dir / "lib3"), Cancelled);
  reset_cancel();
  CHECK_FALSE(std::filesystem::exists(dir / "lib3" / "library.json"));
  // A scene draws its clumps from the library: each body one of its templates, scaled to its size.
  {
    std::ofstream f(dir / "scene.yaml");
    f << "name: from_scan\n"
         "materials:\n  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}\n"
         "interactions:\n  - {between: [aggregate, aggregate], restitution: 0.3, friction: 0.7}\n"
         "particles:\n  region: {shape: box, min: [0 mm, 0 mm, 0 mm], max: [60 mm, 60 mm, 60 mm]}\n  seed: 3\n"
         "  groups:\n    - {count: 20, template: lib/library.json, min_diameter: 6 mm, max_diameter: 8 mm, material: aggregate}\n"
         "time: {step_fraction: 0.2}\nstages:\n  - {name: hold, duration: 1 ms}\noutput: {folder: out/from_scan}\n";
  }
  const auto doc = config::Document::load(dir / "scene.yaml");
  const dem::Scene sc = dem::read_scene(doc);
  REQUIRE(sc.clumps.size() == 20);
  // Both templates are drawn: the clumps' moment ratios (free of scale) take two values.
  std::set<long> ratios;
  for (std::size_t c = 0; c < sc.clumps.size(); ++c) ratios.insert(std::lround(1e4 * sc.clumps.inertia[c].minCoeff() / sc.clumps.inertia[c].maxCoeff()));
  CHECK(ratios.size() == 2);
}

TEST_CASE("reconstruct: a Table 5 sample made of a library's grains keeps its counts, masses and coats", "[reconstruct][compaction]") {
  // Two templates (a crushed grain, a rounded one) as a library; the lab sample at 5 % as clumps.
  const auto dir = test::fresh_dir("reconstruct_table5");
  std::filesystem::create_directories(dir / "lib");
  nlohmann::json index;
  index["format"] = "pavetwin-clump-library/1";
  int k = 0;
  for (const Shape& s : {crushed_shape(1.0, 11), rounded_shape(1.0, 12)}) {
    const VoxelGrain g = voxelize(s, 30, 3, 0.01);
    ClusterOptions o;
    o.max_spheres = 8;
    TemplateRecord t;
    t.name = fmt::format("t{}", k);
    t.grain = mass_properties(g);
    t.cluster = fit_spheres(g, o);
    t.quality = measure_quality(g, t.grain, t.cluster, nullptr);
    write_clump_template(t, dir / "lib" / (t.name + ".json"));
    index["templates"].push_back(t.name + ".json");
    ++k;
  }
  write_file_atomically(dir / "lib" / "library.json", index.dump());
  auto scene = [&](const std::string& extra) {
    const std::string text = "name: t5\nmaterials:\n  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}\n"
                             "interactions:\n  - {between: [aggregate, aggregate], restitution: 0.3, friction: 0.7}\n"
                             "particles:\n  region: {shape: box, min: [0 mm, 0 mm, 0 mm], max: [200 mm, 200 mm, 400 mm]}\n  seed: 4\n"
                             "  table5: {sample: lab, material: aggregate, fraction: 0.05" + extra + "}\n"
                             "time: {step_fraction: 0.2}\nstages:\n  - {name: hold, duration: 1 ms}\noutput: {folder: out/t5}\n";
    write_file_atomically(dir / "scene.yaml", text);
    return dem::read_scene(config::Document::load(dir / "scene.yaml"));
  };
  const dem::Scene spheres = scene("");
  const dem::Scene grains = scene(", template: lib/library.json");
  REQUIRE(spheres.clumps.size() == 0);
  REQUIRE(grains.clumps.size() == spheres.particles.size());  // one grain per Table 5 body
  double sphere_mass = 0, grain_mass = 0;
  for (std::size_t i = 0; i < spheres.particles.size(); ++i) sphere_mass += spheres.particles.mass[i];
  for (std::size_t c = 0; c < grains.clumps.size(); ++c) grain_mass += grains.clumps.mass[c];
  CHECK(grain_mass == Approx(sphere_mass).epsilon(1e-9));  // each grain's coated volume is its sphere's
  // Every grain gets the coat a sphere of its equivalent diameter gets from the sample's lambda: a film
  // of (lambda - 1) d_eq / 2 on each member sphere, whatever the member's size.
  const double lambda = spheres.particles.radius[0] / spheres.particles.core_radius[0];
  CHECK(lambda > 1.05);
  for (std::size_t i = 0; i < grains.particles.size(); ++i) {
    const std::size_t c = static_cast<std::size_t>(grains.particles.clump[i]);
    const double d_eq = std::cbrt(6.0 * grains.clumps.mass[c] / (2650.0 * std::numbers::pi)) / lambda;
    CHECK(grains.particles.radius[i] - grains.particles.core_radius[i] == Approx((lambda - 1.0) * 0.5 * d_eq).epsilon(1e-9));
  }
}
