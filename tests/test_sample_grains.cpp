// A scan's grains in the digital sample: a library's templates drawn by size per band (or any), the
// library handed to a scene from outside (simulate --grains, a project's simulate.grains), and the
// phantom's irregular grains packed without overlap.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <set>
#include <string>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"
#include "dem/scene.h"
#include "imaging/phantom_packing.h"
#include "reconstruct/cluster_quality.h"
#include "reconstruct/grain_library.h"
#include "reconstruct/shapes.h"
#include "reconstruct/sphere_cluster.h"
#include "temp_dir.h"

using namespace pavetwin;
using Catch::Matchers::Contains;

namespace {

// A library of a crushed grain scanned at about `small_mm` and a rounded one at about `large_mm`
// (volume-equivalent diameters), as `pavetwin reconstruct` writes it; returns the two diameters.
std::pair<double, double> write_two_size_library(const std::filesystem::path& dir, double small_mm, double large_mm) {
  std::filesystem::create_directories(dir);
  nlohmann::json index;
  index["format"] = "pavetwin-clump-library/1";
  std::vector<double> sizes;
  int k = 0;
  for (const auto& [shape, mm] : {std::pair{reconstruct::crushed_shape(1.0, 11), small_mm}, std::pair{reconstruct::rounded_shape(1.0, 12), large_mm}}) {
    const reconstruct::VoxelGrain unit = reconstruct::voxelize(shape, 24, 3, 1.0);
    const double d_unit = std::cbrt(6.0 * reconstruct::mass_properties(unit).volume_m3 / std::numbers::pi);
    const reconstruct::VoxelGrain g = reconstruct::voxelize(shape, 24, 3, mm * 1e-3 / d_unit);
    reconstruct::ClusterOptions o;
    o.max_spheres = 6;
    reconstruct::TemplateRecord t;
    t.name = fmt::format("t{}", k++);
    t.grain = reconstruct::mass_properties(g);
    t.cluster = reconstruct::fit_spheres(g, o);
    t.quality = reconstruct::measure_quality(g, t.grain, t.cluster, nullptr);
    reconstruct::write_clump_template(t, dir / (t.name + ".json"));
    index["templates"].push_back(t.name + ".json");
    sizes.push_back(std::cbrt(6.0 * t.grain.volume_m3 / std::numbers::pi));
  }
  write_file_atomically(dir / "library.json", index.dump());
  return {sizes[0], sizes[1]};
}

dem::Scene sample_scene(const std::filesystem::path& dir, const std::string& particles, const dem::SceneOverrides& over = {}) {
  const std::string text = "name: grains\nmaterials:\n  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}\n"
                           "interactions:\n  - {between: [aggregate, aggregate], restitution: 0.3, friction: 0.7}\n"
                           "particles:\n  region: {shape: box, min: [0 mm, 0 mm, 0 mm], max: [200 mm, 200 mm, 500 mm]}\n  seed: 4\n" +
                           particles + "time: {step_fraction: 0.2}\nstages:\n  - {name: hold, duration: 1 ms}\noutput: {folder: out/g}\n";
  write_file_atomically(dir / "scene.yaml", text);
  return dem::read_scene(config::Document::load(dir / "scene.yaml"), over);
}

}  // namespace

TEST_CASE("sample grains: each band draws the library's grains of its size, the nearest where it has none", "[sample][reconstruct]") {
  const auto dir = test::fresh_dir("sample_grains_by_size");
  const auto [small, large] = write_two_size_library(dir / "lib", 6.8, 13.6);
  REQUIRE(small > 5.6e-3);
  REQUIRE(small < 8e-3);
  REQUIRE(large > 11.2e-3);
  REQUIRE(large < 16e-3);
  const dem::Scene sc = sample_scene(dir, "  table5: {sample: lab, material: aggregate, fraction: 0.05, template: lib/library.json}\n");
  REQUIRE(sc.sample);
  CHECK(sc.sample->template_pick == "by_size");
  REQUIRE(sc.sample->bands.size() == 5);
  // 16-22.4: none scanned, both nearest; 11.2-16: the large one; 8-11.2: none (both); 5.6-8: the small;
  // 2-5.6: none, both.
  const std::vector<std::pair<std::size_t, bool>> want{{2, false}, {1, true}, {2, false}, {1, true}, {2, false}};
  for (std::size_t k = 0; k < 5; ++k) {
    INFO("band " << k);
    CHECK(sc.sample->bands[k].templates == want[k].first);
    CHECK(sc.sample->bands[k].templates_in_band == want[k].second);
  }
  // The clumps of the 11.2-16 mm and 5.6-8 mm bands have one shape each: their moment ratios (free of
  // scale) take one value per band, and the two differ.
  const double lambda = sc.sample->coat_factor;
  std::set<long> mid_band, fine_band;
  for (std::size_t c = 0; c < sc.clumps.size(); ++c) {
    const double d = std::cbrt(6.0 * sc.clumps.mass[c] / (2650.0 * std::numbers::pi)) / lambda;  // the core's equivalent diameter
    const long ratio = std::lround(1e3 * sc.clumps.inertia[c].minCoeff() / sc.clumps.inertia[c].maxCoeff());
    if (d > 11.2e-3 && d < 16e-3) mid_band.insert(ratio);
    if (d > 5.6e-3 && d < 8e-3) fine_band.insert(ratio);
  }
  CHECK(mid_band.size() == 1);
  CHECK(fine_band.size() == 1);
  CHECK(*mid_band.begin() != *fine_band.begin());
  // template_pick: any draws every template in every band.
  const dem::Scene any =
      sample_scene(dir, "  table5: {sample: lab, material: aggregate, fraction: 0.05, template: lib/library.json, template_pick: any}\n");
  for (const auto& b : any.sample->bands) CHECK(b.templates == 2);
}

TEST_CASE("sample grains: a library handed to the scene replaces its spheres, and needs a sample", "[sample][reconstruct]") {
  const auto dir = test::fresh_dir("sample_grains_override");
  write_two_size_library(dir / "lib", 6.8, 13.6);
  dem::SceneOverrides over;
  over.sample_grains = dir / "lib" / "library.json";
  const dem::Scene spheres = sample_scene(dir, "  table5: {sample: lab, material: aggregate, fraction: 0.05}\n");
  const dem::Scene grains = sample_scene(dir, "  table5: {sample: lab, material: aggregate, fraction: 0.05}\n", over);
  CHECK(spheres.clumps.size() == 0);
  CHECK(grains.clumps.size() == spheres.particles.size());
  CHECK(grains.sample->template_file == over.sample_grains.string());
  CHECK_THROWS_WITH(sample_scene(dir, "  groups: [{count: 3, min_diameter: 5 mm, material: aggregate}]\n", over),
                    Contains("no Table 5 or mix sample"));
}

TEST_CASE("phantom: irregular grains are packed without overlap, or refused with the fix", "[imaging][sample]") {
  std::vector<reconstruct::Shape> shapes;
  std::vector<imaging::StarGrain> grains;
  for (unsigned i = 0; i < 40; ++i) shapes.push_back(i % 2 ? reconstruct::crushed_shape(1.0, 7 + i) : reconstruct::rounded_shape(1.0, 7 + i));
  for (const auto& s : shapes) {
    // The bounding radius 2 mm; the radial function as a fraction of the shape's largest radius.
    const double rmax = reconstruct::radial_extent(s, 2000).max_radius;
    grains.push_back({2e-3, [&s, rmax](double x, double y, double z) { return std::min(1.0, s.radial({x, y, z}) / rmax); }});
  }
  const imaging::PackingCylinder cyl{0.0, 0.0, 10e-3, 0.0, 12e-3};
  const auto centres = imaging::pack_star_grains(grains, cyl, 3);
  REQUIRE(centres.size() == grains.size());
  // No point of a fine grid lies in two grains; every grain is inside the cylinder.
  auto in = [&](std::size_t g, double x, double y, double z) {
    const double dx = x - centres[g][0], dy = y - centres[g][1], dz = z - centres[g][2];
    const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (l >= 2e-3) return false;
    return l < 1e-12 || l < 2e-3 * grains[g].shape(dx / l, dy / l, dz / l);
  };
  long shared = 0, inside = 0;
  const double h = 0.15e-3;
  for (double z = 0; z < 12e-3; z += h)
    for (double y = -10e-3; y < 10e-3; y += h)
      for (double x = -10e-3; x < 10e-3; x += h) {
        int n = 0;
        for (std::size_t g = 0; g < grains.size(); ++g) n += in(g, x, y, z);
        shared += n > 1;
        inside += n > 0;
      }
  // The surface test samples 400 points a grain: a contact may cross by less than the points' spacing.
  CHECK(static_cast<double>(shared) < 2e-3 * static_cast<double>(inside));
  for (const auto& c : centres) {
    CHECK(std::hypot(c[0], c[1]) <= 8e-3 + 1e-12);
    CHECK(c[2] >= 2e-3);
    CHECK(c[2] <= 10e-3);
  }
  // Too many grains for the cylinder: the count placed and the fix.
  std::vector<imaging::StarGrain> many(400, grains[0]);
  CHECK_THROWS_WITH(imaging::pack_star_grains(many, cyl, 3, 200), Contains("of 400 grains") && Contains("fewer or smaller"));
}
