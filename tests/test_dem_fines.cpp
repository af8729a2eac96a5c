// The fines' mass scaling (speedup.fines_mass_scale, issue 17): only spheres whose aggregate is
// below fines_below are scaled, their weights stay physical (a resting column presses the floor
// with the physical weight, and the potential energy is the physical one), the critical step grows
// as sqrt(k) where the fines set it, and bad settings are refused with the key and the fix.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "temp_dir.h"
#include "common/config.h"
#include "common/errors.h"
#include "dem/scene.h"
#include "dem/system.h"
#include "dem/time_step.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using Catch::Matchers::Contains;

namespace {

// Two spheres of 4 mm and one of 12 mm diameter resting in a column on a floor; `speedup` is the
// scene's speedup line.
std::string column(const std::string& speedup) {
  return R"(name: fines
)" + speedup + R"(
materials:
  - {name: grain, density: 2650 kg/m^3, youngs_modulus: 50 MPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
interactions:
  - {between: [grain, grain], restitution: 0.2, friction: 0.5}
  - {between: [grain, steel], restitution: 0.2, friction: 0.5}
particles:
  spheres:
    - {centre: [0 mm, 0 mm, 2 mm], radius: 2 mm, material: grain}
    - {centre: [0 mm, 0 mm, 6 mm], radius: 2 mm, material: grain}
    - {centre: [0 mm, 0 mm, 14 mm], radius: 6 mm, material: grain}
walls:
  - {name: floor, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
time: {step_fraction: 0.2}
stages:
  - {name: rest, duration: 0.05 s}
output: {folder: out}
)";
}

Scene scene_of(const std::string& text) {
  const auto dir = test::fresh_dir("fines");
  std::ofstream(dir / "scene.yaml") << text;
  return read_scene(config::Document::load(dir / "scene.yaml"));
}

std::string error_of(const std::string& text) {
  try {
    scene_of(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("fines: mass and inertia of the fines scaled, weights and the big sphere kept", "[dem][speedup]") {
  const Scene plain = scene_of(column(""));
  const Scene scaled = scene_of(column("speedup: {fines_mass_scale: 9, fines_below: 5 mm}"));
  const Particles &a = plain.particles, &b = scaled.particles;
  REQUIRE(b.weight_mass.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    const double k = a.radius[i] < 3e-3 ? 9.0 : 1.0;
    CHECK(b.mass[i] == Approx(k * a.mass[i]).epsilon(1e-14));
    CHECK(b.inv_inertia[i] == Approx(a.inv_inertia[i] / k).epsilon(1e-14));
    CHECK(b.gravity_mass(i) == a.mass[i]);
  }
  CHECK(plain.particles.weight_mass.empty());  // physics a scene does not declare costs nothing
  CHECK_THAT(scaled.speedup.describe(), Contains("fines below 5 mm: mass and inertia x 9"));

  // The fines set the step: it grows by sqrt(9) = 3 unless the big sphere's own step comes first
  // (r sqrt(rho): 6 mm against 2 mm x 3, equal; so exactly 3x).
  const CriticalStep c0 = critical_time_step(a, plain.model, plain.walls, plain.clumps);
  const CriticalStep c1 = critical_time_step(b, scaled.model, scaled.walls, scaled.clumps);
  CHECK(c1.dt_s == Approx(3.0 * c0.dt_s).epsilon(1e-9));
  CHECK_THAT(c1.limited_by, Contains("fines_mass_scale"));

  // At rest the floor carries the physical weight of the column, and the potential energy is the
  // physical one.
  System s(scaled.model, scaled.particles, scaled.walls, scaled.options, scaled.clumps);
  s.run(40000);
  double weight = 0.0, potential = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    weight += a.mass[i] * 9.81;
    potential += a.mass[i] * 9.81 * s.particles().x[i].z();
  }
  CHECK(-s.walls()[0].force.z() == Approx(weight).epsilon(1e-3));
  CHECK(s.energy().potential == Approx(potential).epsilon(1e-9));
}

TEST_CASE("fines: a scale without its size, or with no sphere below it, is refused with the fix", "[dem][speedup]") {
  CHECK_THAT(error_of(column("speedup: {fines_mass_scale: 4}")), Contains("fines_below") && Contains("5.6 mm"));
  CHECK_THAT(error_of(column("speedup: {fines_mass_scale: 4, fines_below: 1 mm}")),
             Contains("no sphere") && Contains("fines_below"));
  CHECK_THAT(error_of(column("speedup: {fines_mass_scale: 0.5, fines_below: 5 mm}")), Contains("fines_mass_scale"));
}

TEST_CASE("fines: a scale of 1 (a tradeoff's reference) with its size scales nothing", "[dem][speedup]") {
  const Scene s = scene_of(column("speedup: {fines_mass_scale: 1, fines_below: 5 mm}"));
  CHECK(s.particles.weight_mass.empty());
  CHECK_FALSE(s.speedup.any());
}
