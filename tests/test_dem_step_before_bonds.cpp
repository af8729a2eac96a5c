// time.before_bonds: until the EVCM bonds can form, the steps follow the critical step of the physics
// then in force (the coats' Hertz contacts), and from the bonding time on the bonds' (the scene's
// step); a run that crosses the change resumes bit for bit, and a stage runs to its length in time
// whatever its steps (also after `--resume --new-time-step`).
#include <catch2/catch.hpp>

#include "scene_run.h"
#include "temp_dir.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/atomic_file.h"
#include "dem/scene.h"
#include "dem/simulation.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using test::scene_error;
using Catch::Matchers::Contains;

namespace {

// 30 coated spheres poured into a box; their mortar bonds form at 80 ms, when the heap has landed.
std::string coated_pour(const std::string& time = "{step_fraction: 0.2, before_bonds: {step_fraction: 0.2}}",
                        const std::string& bond_start = "80 ms") {
  return R"(name: coated_pour
materials:
  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 500 MPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
temperature: 150 C
interactions:
  - {between: [aggregate, aggregate], normal: evcm, restitution: 0.3, friction: 0.5, bond_start: )" +
         bond_start + R"(, tensile_strength: 30 kPa, compressive_strength: 300 kPa, shear_strength: 30 kPa}
  - {between: [aggregate, steel], restitution: 0.5, friction: 0.3}
particles:
  region: {shape: box, min: [0 mm, 0 mm, 0 mm], max: [25 mm, 25 mm, 20 mm]}
  seed: 5
  groups: [{count: 30, min_diameter: 4 mm, max_diameter: 6 mm, material: aggregate, coat_factor: 1.1}]
walls:
  - {name: floor, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
  - {name: x0, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [1, 0, 0], material: steel}
  - {name: x1, shape: plane, point: [25 mm, 0 mm, 0 mm], normal: [-1, 0, 0], material: steel}
  - {name: y0, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 1, 0], material: steel}
  - {name: y1, shape: plane, point: [0 mm, 25 mm, 0 mm], normal: [0, -1, 0], material: steel}
time: )" + time + R"(
stages:
  - {name: pour, duration: 100 ms}
output: {history_every: 1 ms, checkpoint_every: 10 ms}
)";
}

}  // namespace

TEST_CASE("before_bonds: the steps follow the unbonded critical step until the bonds form", "[dem][scene][evcm]") {
  const Scene sc = read_scene(config::Document::parse(coated_pour(), "scene.yaml"));
  const double before = sc.options.dt_before_bonds_s, after = sc.options.dt_s;
  // Without bonds the coats' Rayleigh step limits; with them the bonds' Maxwell springs, far shorter.
  CHECK_THAT(sc.critical_before_bonds.limited_by, Contains("Rayleigh"));
  CHECK_THAT(sc.critical.limited_by, !Contains("Rayleigh"));
  CHECK(before == Approx(0.2 * sc.critical_before_bonds.dt_s));
  CHECK(after == Approx(0.2 * sc.critical.dt_s));
  REQUIRE(before > 2.0 * after);
  CHECK(sc.options.bonds_start_s == Approx(0.08));

  System s(sc.model, sc.particles, sc.walls, sc.options);
  long long big = 0, small = 0;
  double first_small_at = -1.0;
  while (s.time_s() < 0.09) {
    const double t = s.time_s();
    s.step();
    if (s.step_s() == before) {
      ++big;
      CHECK(t + before < 0.08);  // no bond can form in a step at the larger step
      CHECK(s.bond_count() == 0);
    } else {
      REQUIRE(s.step_s() == after);
      if (first_small_at < 0.0) first_small_at = t;
      ++small;
    }
  }
  // The change comes within one large step of the bonding time, and the bonds form after it.
  CHECK(first_small_at + before >= 0.08);
  CHECK(first_small_at < 0.08);
  CHECK(big == Approx(0.08 / before).margin(1.0));
  CHECK(s.bond_count() > 10);
  // The same run with one step throughout takes the small step from the start.
  Scene plain = sc;
  plain.options.dt_before_bonds_s = 0.0;
  System q(plain.model, plain.particles, plain.walls, plain.options);
  q.step();
  CHECK(q.step_s() == after);
}

TEST_CASE("before_bonds: a run killed before or after the change resumes bit for bit", "[dem][scene][evcm][checkpoint]") {
  const auto dir = test::fresh_dir("before_bonds_resume");
  const RunSummary whole = test::run_scene_text(coated_pour(), dir / "whole");
  REQUIRE(whole.finished);
  CHECK(whole.simulated_s == Approx(0.1).margin(whole.dt_s));
  const Scene sc = read_scene(config::Document::parse(coated_pour(), "scene.yaml"));
  // Before the bonds (checkpoint at 30 ms, killed at 35 ms) and after them (90 ms, killed at 95 ms).
  const auto steps_before = static_cast<long long>(0.035 / sc.options.dt_before_bonds_s);
  const auto steps_after = static_cast<long long>(0.045 / sc.options.dt_before_bonds_s + 0.015 / sc.options.dt_s);
  for (const long long kill_at : {steps_before, steps_before + steps_after}) {
    INFO("killed at step " << kill_at);
    const auto part = dir / ("killed_" + std::to_string(kill_at));
    CHECK_FALSE(test::run_scene_text(coated_pour(), part, kill_at).finished);
    CHECK(test::run_scene_text(coated_pour(), part, 0, true).resumed);
    CHECK(read_file(part / "out" / "history.csv") == read_file(dir / "whole" / "out" / "history.csv"));
    CHECK(read_file(part / "out" / "checkpoint.bin") == read_file(dir / "whole" / "out" / "checkpoint.bin"));
  }
  // A checkpoint before the change, resumed by a scene with another step before the bonds, is refused.
  const auto other = dir / "other";
  test::run_scene_text(coated_pour(), other, steps_before);
  CHECK_THROWS_WITH(test::run_scene_text(coated_pour("{step_fraction: 0.2, before_bonds: {step_fraction: 0.1}}"), other, 0, true),
                    Contains("checkpoint.bin") && Contains("--resume --new-time-step"));
}

TEST_CASE("before_bonds: bad settings name the key and the fix", "[dem][scene][evcm]") {
  CHECK_THAT(scene_error(coated_pour("{step_fraction: 0.2, before_bonds: {step_fraction: 1.5}}")),
             Contains("before_bonds") && Contains("critical") && Contains("before the bonds form at 0.08 s"));
  CHECK_THAT(scene_error(coated_pour("{step_fraction: 0.2, before_bonds: {}}")), Contains("exactly one of 'step'"));
  CHECK_THAT(scene_error(coated_pour("{step_fraction: 0.2, before_bonds: {step_fraction: 0.2}}", "0 s")),
             Contains("bond_start") && Contains("remove before_bonds"));
  std::string hertz = coated_pour();
  hertz.replace(hertz.find("normal: evcm, "), 14, "");
  const std::string bond_keys = ", bond_start: 80 ms, tensile_strength: 30 kPa, compressive_strength: 300 kPa, shear_strength: 30 kPa";
  hertz.erase(hertz.find(bond_keys), bond_keys.size());
  CHECK_THAT(scene_error(hertz), Contains("no evcm interaction") && Contains("remove before_bonds"));
}

TEST_CASE("before_bonds: a blow-up at the step before the bonds names its setting", "[dem][scene][evcm]") {
  // Forced to 8x the unbonded critical step, the falling spheres land far too deep.
  const auto dir = test::fresh_dir("before_bonds_blow_up");
  const std::string scene = coated_pour("{step_fraction: 0.2, force_time_step: true, before_bonds: {step_fraction: 8}}");
  CHECK_THROWS_WITH(test::run_scene_text(scene, dir), Contains("blew up") && Contains("the step before the bonds form") &&
                                                          Contains("time.before_bonds.step_fraction"));
}

TEST_CASE("stages: a stage resumed at another time step still ends at its length", "[dem][scene][checkpoint]") {
  // The stage counts its length in time: continued at half the step (--resume --new-time-step) after
  // 35 ms of 100, it ends at 100 ms, not 30 ms later (the checkpoint's time) than it should.
  const auto dir = test::fresh_dir("stage_other_step");
  const std::string plain = coated_pour("{step_fraction: 0.2}");
  const Scene sc = read_scene(config::Document::parse(plain, "scene.yaml"));
  test::run_scene_text(plain, dir, static_cast<long long>(0.035 / sc.options.dt_s));
  const std::string halved = coated_pour("{step_fraction: 0.1}");
  const auto doc = config::Document::parse(halved, (dir / "scene.yaml").string());
  Scene finer = read_scene(doc);
  finer.options.accept_other_step = true;
  RunOptions ro;
  ro.progress = false;
  ro.output_folder = dir / "out";
  ro.resume = true;
  const RunSummary r = run_scene(finer, doc, ro);
  CHECK(r.resumed);
  CHECK(r.simulated_s == Approx(0.1).margin(finer.options.dt_s));
  // From the 30 ms checkpoint: 70 ms more at the new step.
  CHECK(r.steps == Approx(0.07 / finer.options.dt_s).margin(2.0));
}
