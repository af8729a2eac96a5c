// What a scene can say beyond insertion (issue 16, item 5): initial velocity and spin per particle,
// a material per CSV row, fixed and prescribed particles, external loads (constant, sine, table),
// wall paths (oscillation, table), and a one-sphere scene without a sphere-sphere law. Each checked
// against the analytic motion it must produce.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <catch2/catch.hpp>

#include "scene_run.h"
#include "temp_dir.h"

#include "common/config.h"
#include "common/csv_table.h"
#include "common/errors.h"
#include "dem/scene.h"
#include "dem/simulation.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using Catch::Matchers::Contains;

namespace {

const char* kMaterials = R"(materials:
  - {name: glass, density: 2500 kg/m^3, youngs_modulus: 70 GPa, poisson_ratio: 0.25}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
)";

void write(const std::filesystem::path& f, const std::string& text) { std::ofstream(f) << text; }



std::string error_of(const std::filesystem::path& dir, const std::string& scene) {
  write(dir / "scene.yaml", scene);
  try {
    read_scene(config::Document::load(dir / "scene.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("scene inputs: velocities, spins, materials and motion per CSV row", "[dem][scene]") {
  const auto dir = test::fresh_dir("scene_csv");
  // A free sphere flying at 2 m/s spinning at 30 rad/s, a fixed steel sphere far away, no gravity.
  write(dir / "spheres.csv",
        "x [mm],y [mm],z [mm],radius [mm],vx [m/s],vy [m/s],vz [m/s],wx [rad/s],wy [rad/s],wz [rad/s],material,motion\n"
        "0,0,0,5,2,0,0,0,0,30,glass,free\n"
        "0,100,0,20,1,1,1,5,5,5,steel,fixed\n");
  const std::string scene = std::string("name: csv\n") + kMaterials + R"(interactions:
  - {between: [glass, steel], restitution: 0.5}
particles: {file: spheres.csv}
gravity: [0 m/s^2, 0 m/s^2, 0 m/s^2]
time: {step_fraction: 0.2}
stages: [{name: fly, duration: 0.01 s}]
output: {}
)";
  const RunSummary s = test::run_scene_text(scene, dir);
  const CsvTable t = CsvTable::load(dir / "out" / "particles_final.csv");
  CHECK(t.number(0, "x", units::dims::length) == Approx(2.0 * s.simulated_s).epsilon(1e-9));  // 2 m/s
  CHECK(t.number(1, "x", units::dims::length) == Approx(0.0).margin(1e-15));   // fixed: velocity cleared
  CHECK(t.number(1, "y", units::dims::length) == Approx(0.1).epsilon(1e-12));
  // A sphere without a glass-glass law: one glass sphere needs none; two do.
  write(dir / "two.csv", "x [mm],y [mm],z [mm],radius [mm],material\n0,0,0,5,glass\n0,50,0,5,glass\n");
  std::string two = scene;
  two.replace(two.find("spheres.csv"), 11, "two.csv");
  CHECK_THAT(error_of(dir, two), Contains("no interaction between 'glass' and 'glass'"));
  // Bad rows name the file, the row and the column.
  write(dir / "bad.csv", "x [mm],y [mm],z [mm],radius [mm],material,motion\n0,0,0,5,glass,flying\n");
  std::string bad = scene;
  bad.replace(bad.find("spheres.csv"), 11, "bad.csv");
  CHECK_THAT(error_of(dir, bad), Contains("bad.csv") && Contains("motion") && Contains("free, fixed or prescribed"));
  write(dir / "nomat.csv", "x [mm],y [mm],z [mm],radius [mm]\n0,0,0,5\n");
  std::string nomat = scene;
  nomat.replace(nomat.find("spheres.csv"), 11, "nomat.csv");
  CHECK_THAT(error_of(dir, nomat), Contains("material"));
}

TEST_CASE("scene inputs: a prescribed sphere keeps its motion through an impact", "[dem][scene]") {
  const auto dir = test::fresh_dir("scene_prescribed");
  // A prescribed steel sphere moving at 1 m/s hits a resting glass sphere head-on: it keeps 1 m/s; the
  // glass sphere leaves at (1 + e) m/s, as off a wall moving at 1 m/s.
  write(dir / "spheres.csv",
        "x [mm],y [mm],z [mm],radius [mm],vx [m/s],vy [m/s],vz [m/s],material,motion\n"
        "0,0,0,10,1,0,0,steel,prescribed\n"
        "15.5,0,0,5,0,0,0,glass,free\n");
  const std::string scene = std::string("name: prescribed\n") + kMaterials + R"(interactions:
  - {between: [glass, steel], restitution: 0.5, tangential: none}
particles: {file: spheres.csv}
gravity: [0 m/s^2, 0 m/s^2, 0 m/s^2]
time: {step_fraction: 0.01}
track_energy: true
stages: [{name: hit, duration: 0.004 s}]
output: {history_every: 0.1 ms}
)";
  const RunSummary s = test::run_scene_text(scene, dir);
  const CsvTable h = CsvTable::load(dir / "out" / "history.csv");
  const CsvTable t = CsvTable::load(dir / "out" / "particles_final.csv");
  CHECK(t.number(0, "x", units::dims::length) == Approx(s.simulated_s).epsilon(1e-9));
  const double m = 2500 * 4.0 / 3 * std::numbers::pi * std::pow(0.005, 3);
  const double v = std::sqrt(2 * h.number(h.rows() - 1, "kinetic_energy", units::dims::energy) / m);
  CHECK(v == Approx(1.5).epsilon(2e-3));
  // The prescribed sphere's work on the other is in the balance (to the damping's O(dt) bookkeeping:
  // 1.2e-3 of the work at 0.05 of the critical step).
  const double e0 = h.number(0, "energy_total", units::dims::energy);
  const double e1 = h.number(h.rows() - 1, "energy_total", units::dims::energy);
  CHECK(std::abs(e1 - e0) < 1e-3 * 0.5 * m * 1.5 * 1.5);
  CHECK(h.number(h.rows() - 1, "external_work", units::dims::energy) > 0.0);
}

TEST_CASE("scene inputs: external loads, constant, sine and tabulated, give their analytic motion", "[dem][scene]") {
  const auto dir = test::fresh_dir("scene_loads");
  write(dir / "spheres.csv",
        "x [mm],y [mm],z [mm],radius [mm],material\n0,0,0,5,glass\n100,0,0,5,glass\n200,0,0,5,glass\n");
  write(dir / "factor.csv", "time [s],factor\n0,0\n0.01,1\n");
  const double m = 2500 * 4.0 / 3 * std::numbers::pi * std::pow(0.005, 3);
  const std::string scene = std::string("name: loads\n") + kMaterials + R"(interactions:
  - {between: [glass, glass], restitution: 0.5}
particles: {file: spheres.csv}
gravity: [0 m/s^2, 0 m/s^2, 0 m/s^2]
loads:
  - {particles: [0], force: [0 N, 0 N, 1e-3 N], torque: [1e-7 N m, 0 N m, 0 N m]}
  - {particles: [1], force: [0 N, 0 N, 1e-3 N], sine: {frequency: 50 Hz}}
  - {particles: [2], force: [0 N, 0 N, 1e-3 N], table: factor.csv}
time: {step: 1e-6 s}
stages: [{name: push, duration: 0.02 s}]
output: {}
)";
  test::run_scene_text(scene, dir);
  const CsvTable t = CsvTable::load(dir / "out" / "particles_final.csv");
  const double T = 0.02, a = 1e-3 / m, w = 2 * std::numbers::pi * 50;
  CHECK(t.number(0, "z", units::dims::length) == Approx(0.5 * a * T * T).epsilon(1e-6));
  // z(t) = (a / w) (t - sin(w t) / w) for a sin(w t) from rest.
  CHECK(t.number(1, "z", units::dims::length) == Approx(a / w * (T - std::sin(w * T) / w)).epsilon(1e-4));
  // A ramp to 1 over 10 ms, then held: z = a t1^2/6 + a t1^2/2 ... (t1 = 10 ms): a (t1^3/(6 t1)) + v1 (T - t1) + a (T - t1)^2 / 2.
  const double t1 = 0.01, z1 = a * t1 * t1 / 6, v1 = a * t1 / 2;
  CHECK(t.number(2, "z", units::dims::length) == Approx(z1 + v1 * (T - t1) + 0.5 * a * (T - t1) * (T - t1)).epsilon(1e-4));
  std::string bad = scene;
  bad.replace(bad.find("particles: [2]"), 14, "particles: [7]");
  CHECK_THAT(error_of(dir, bad), Contains("loads[2].particles") && Contains("particle 7 does not exist"));
  write(dir / "fixed.csv", "x [mm],y [mm],z [mm],radius [mm],material,motion\n0,0,0,5,glass,fixed\n100,0,0,5,glass,free\n200,0,0,5,glass,free\n");
  std::string on_fixed = scene;
  on_fixed.replace(on_fixed.find("spheres.csv"), 11, "fixed.csv");
  CHECK_THAT(error_of(dir, on_fixed), Contains("particle 0 is fixed or prescribed"));
  std::string neither = scene;
  neither.replace(neither.find("force: [0 N, 0 N, 1e-3 N], torque: [1e-7 N m, 0 N m, 0 N m]"), 59, "sine: {frequency: 1 Hz}");
  CHECK_THAT(error_of(dir, neither), Contains("loads[0]") && Contains("give a force"));
}

TEST_CASE("scene inputs: a wall oscillates and follows a table, and a resumed run continues its path", "[dem][scene]") {
  const auto dir = test::fresh_dir("scene_path");
  write(dir / "path.csv", "time [s],x [mm],y [mm],z [mm]\n0,0,0,0\n0.02,0,0,5\n0.04,0,0,5\n");
  const std::string scene = std::string("name: path\n") + kMaterials + R"(interactions:
  - {between: [glass, steel], restitution: 0.5}
particles:
  region: {shape: box, min: [0 mm, 0 mm, 20 mm], max: [10 mm, 10 mm, 30 mm]}
  groups: [{count: 1, min_diameter: 4 mm, material: glass, velocity: [0.1 m/s, 0 m/s, 0 m/s], angular_velocity: [0 rad/s, 0 rad/s, 7 rad/s]}]
gravity: [0 m/s^2, 0 m/s^2, 0 m/s^2]
walls:
  - {name: shaker, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
time: {step: 1e-6 s}
stages:
  - {name: shake, duration: 0.025 s, walls: [{wall: shaker, oscillation: {amplitude: [0 mm, 0 mm, 2 mm], frequency: 20 Hz, phase: 90 deg}}]}
  - {name: table, duration: 0.03 s, walls: [{wall: shaker, path: path.csv}]}
output: {history_every: 1 ms, checkpoint_every: 5 ms}
)";
  test::run_scene_text(scene, dir);
  const CsvTable h = CsvTable::load(dir / "out" / "history.csv");
  auto wall_z_at = [&](double t) {
    for (std::size_t i = 0; i < h.rows(); ++i) {
      if (std::abs(h.number(i, "time", units::dims::time) - t) < 5e-6) return h.number(i, "shaker_z", units::dims::length);
    }
    FAIL("no row at t = " << t);
    return 0.0;
  };
  // Oscillation about the stage's start: z = A (sin(2 pi f t + 90 deg) - sin(90 deg)) from z = 0.
  for (const double t : {0.005, 0.012, 0.02}) {
    CHECK(wall_z_at(t) == Approx(0.002 * (std::cos(2 * std::numbers::pi * 20 * t) - 1)).margin(1e-12));
  }
  // Then the table from where the oscillation left it (t = 25 ms: z0 = A (cos(pi) - 1) = -4 mm).
  const double z0 = 0.002 * (std::cos(2 * std::numbers::pi * 20 * 0.025) - 1);
  CHECK(wall_z_at(0.035) == Approx(z0 + 0.0025).margin(1e-12));
  CHECK(wall_z_at(0.055) == Approx(z0 + 0.005).margin(1e-12));
  // The group's initial velocity and spin.
  const CsvTable t = CsvTable::load(dir / "out" / "particles_final.csv");
  CHECK(t.number(0, "x", units::dims::length) > 0.0);
  // Killed in the table stage and resumed: the same history.
  const auto dir2 = test::fresh_dir("scene_path_resume");
  write(dir2 / "path.csv", "time [s],x [mm],y [mm],z [mm]\n0,0,0,0\n0.02,0,0,5\n0.04,0,0,5\n");
  test::run_scene_text(scene, dir2, 33000);
  test::run_scene_text(scene, dir2, 0, true);
  const CsvTable h2 = CsvTable::load(dir2 / "out" / "history.csv");
  REQUIRE(h2.rows() == h.rows());
  for (std::size_t i = 0; i < h.rows(); ++i) CHECK(h2.text(i, "shaker_z") == h.text(i, "shaker_z"));
  // Bad input.
  std::string both = scene;
  both.replace(both.find("path: path.csv}"), 15, "path: path.csv, velocity: [0 m/s, 0 m/s, 1 m/s]}");
  CHECK_THAT(error_of(dir, both), Contains("one motion"));
  write(dir / "back.csv", "time [s],x [mm],y [mm],z [mm]\n0,0,0,0\n0,0,0,5\n");
  std::string back = scene;
  back.replace(back.find("path: path.csv"), 14, "path: back.csv");
  CHECK_THAT(error_of(dir, back), Contains("back.csv") && Contains("must increase"));
}

TEST_CASE("scene inputs: a mortar bond to a wall holds below its tensile strength and breaks above it (eq. 31)", "[dem][scene][evcm]") {
  // A coated sphere bonded to a plane at t = 0 is pulled off by a load ramped over 50 ms (quasi-static
  // against the bond's ~1 ms period), then held: the bond, a cylinder of length L (the centre's distance
  // to the plane when it formed) and radius L/2, breaks at F = sigma_t pi L^2 / 4.
  const double r = 0.005, overlap = 5e-5, sigma = 20e3;
  const double L = r - overlap, f_break = sigma * std::numbers::pi * L * L / 4;
  const auto dir = test::fresh_dir("scene_wall_bond");
  write(dir / "ramp.csv", "time [s],factor\n0,0\n0.05,1\n");
  auto scene = [&](double f) {
    return std::string("name: wall_bond\n") + R"(materials:
  - {name: grain, density: 2650 kg/m^3, youngs_modulus: 1 GPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
temperature: 150 C
interactions:
  - {between: [grain, steel], normal: evcm, restitution: 0.5, friction: 0.5, bond_damping: 0.5, tensile_strength: 20 kPa}
particles:
  spheres: [{centre: [0 m, 0 m, )" + std::to_string(r - overlap) + R"( m], radius: 5 mm, material: grain, coat_factor: 1.1}]
gravity: [0 m/s^2, 0 m/s^2, 0 m/s^2]
walls: [{name: plate, shape: plane, point: [0 m, 0 m, 0 m], normal: [0, 0, 1], material: steel}]
loads: [{particles: [0], force: [0 N, 0 N, )" + std::to_string(f) + R"( N], table: ramp.csv}]
time: {step_fraction: 0.2}
stages: [{name: pull, duration: 0.08 s}]
output: {history_every: 1 ms, track: [0]}
)";
  };
  auto lifted = [&](double f) {
    test::run_scene_text(scene(f), dir);
    const CsvTable t = CsvTable::load(dir / "out" / "particles_final.csv");
    return t.number(0, "z", units::dims::length) - (r - overlap);
  };
  CHECK(lifted(0.98 * f_break) < 0.01 * r);  // held: the bond stretches a little (creep included)
  CHECK(lifted(1.02 * f_break) > r);         // broken: the sphere flies off
}
