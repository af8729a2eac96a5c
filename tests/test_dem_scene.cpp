// Scene files, the stage loop with its outputs, servo walls, checkpoints and kill-and-resume.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "dem_fixtures.h"
#include "scene_run.h"
#include "temp_dir.h"

#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"
#include "dem/checkpoint.h"
#include "dem/portable_state.h"
#include "dem/scene.h"
#include "dem/simulation.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using test::scene_error;
using Catch::Matchers::Contains;
using pavetwin::test::fresh_dir;

namespace {

// 150 spheres in a 40 mm box, settled then pressed by a servo lid; soft (52 MPa) for speed.
std::string small_scene(const std::string& extra_stage = "") {
  return R"(name: small
materials:
  - {name: grain, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
interactions:
  - {between: [grain, grain], restitution: 0.3, friction: 0.7, rolling: constant_torque, rolling_friction: 0.01}
  - {between: [grain, steel], restitution: 0.5, friction: 0.3}
particles:
  region: {shape: box, min: [0 mm, 0 mm, 0 mm], max: [40 mm, 40 mm, 29 mm]}
  seed: 3
  groups:
    - {count: 150, min_diameter: 3 mm, max_diameter: 6 mm, material: grain}
walls:
  - {name: floor, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
  - {name: x0, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [1, 0, 0], material: steel}
  - {name: x1, shape: plane, point: [40 mm, 0 mm, 0 mm], normal: [-1, 0, 0], material: steel}
  - {name: y0, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 1, 0], material: steel}
  - {name: y1, shape: plane, point: [0 mm, 40 mm, 0 mm], normal: [0, -1, 0], material: steel}
  - {name: lid, shape: plane, point: [0 mm, 0 mm, 30 mm], normal: [0, 0, -1], material: steel}
time: {step_fraction: 0.2}
stages:
  - {name: fall, duration: 0.15 s}
  - name: press
    duration: 0.15 s
    walls: [{wall: lid, servo: {pressure: 10 kPa, area: 1600 mm^2, max_speed: 0.5 m/s}}]
)" + extra_stage + R"(output: {history_every: 1 ms, snapshot_every: 0.1 s, checkpoint_every: 0.05 s}
)";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}

}  // namespace

TEST_CASE("scene: a scene reads into materials, laws, particles, walls and stages", "[dem][scene]") {
  const Scene sc = read_scene(config::Document::parse(small_scene(), "scene.yaml"));
  CHECK(sc.particles.size() == 150);
  CHECK(sc.walls.size() == 6);
  CHECK(sc.stages.size() == 2);
  CHECK(sc.stages[1].walls[0].servo_force_N.value() == Approx(16.0));
  CHECK(sc.model.law(0, 0).rolling_friction == Approx(0.01));
  CHECK(sc.model.law(0, 1).hertz.friction == Approx(0.3));
  CHECK(sc.options.gravity.z() == Approx(-9.81));
}

TEST_CASE("scene: bad scenes give errors that name the key", "[dem][scene]") {
  CHECK_THAT(scene_error(replace(small_scene(), "friction: 0.3}", "friction: 0.3, frction: 2}")),
             Contains("interactions[1].frction") && Contains("did you mean 'friction'"));
  CHECK_THAT(scene_error(replace(small_scene(), "  - {between: [grain, steel], restitution: 0.5, friction: 0.3}\n", "")),
             Contains("no interaction between 'grain' and 'steel'"));
  CHECK_THAT(scene_error(replace(small_scene(), "step_fraction: 0.2", "step: 1 ms")),
             Contains("time.step") && Contains("critical") && Contains("force_time_step"));
  CHECK_THAT(scene_error(replace(small_scene(), "material: grain}", "material: sand}")),
             Contains("no material 'sand'") && Contains("grain, steel"));
  CHECK_THAT(scene_error(replace(small_scene(), "normal: [0, 0, -1], material: steel}", "normal: [0, 0, 0], material: steel}")),
             Contains("walls[5].normal") && Contains("zero vector"));
  CHECK_THAT(scene_error(replace(small_scene(), "max: [40 mm, 40 mm, 29 mm]", "max: [40 mm, 40 mm, 6 mm]")),
             Contains("particles.region") && Contains("larger"));
  CHECK_THAT(scene_error(replace(small_scene(), "restitution: 0.3,", "restitution: 1.3,")),
             Contains("interactions[0].restitution") && Contains("out of range"));
  CHECK_THAT(scene_error(replace(small_scene(), "{wall: lid,", "{wall: ram,")), Contains("no wall named 'ram'"));
}

TEST_CASE("scene: the servo lid holds its force", "[dem][scene]") {
  const auto dir = fresh_dir("servo");
  const auto doc = config::Document::parse(small_scene(), (dir / "scene.yaml").string());
  const Scene sc = read_scene(doc);
  RunOptions ro;
  ro.progress = false;
  ro.output_folder = dir / "out";
  const RunSummary s = run_scene(sc, doc, ro);
  CHECK(s.finished);
  // Mean lid force over the last 50 ms of the press, from the history.
  std::ifstream in(dir / "out" / "history.csv");
  std::string line;
  std::getline(in, line);
  double sum = 0.0;
  int n = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (std::stod(cells[1]) < 0.25) continue;
    sum += std::stod(cells[cells.size() - 1]);
    ++n;
  }
  REQUIRE(n > 10);
  CHECK(sum / n == Approx(16.0).epsilon(0.02));
  CHECK(std::filesystem::exists(dir / "out" / "particles.pvd"));
  CHECK(std::filesystem::exists(dir / "out" / "small.resolved.yaml"));
  CHECK_THAT(read_file(dir / "out" / "particles.pvd"), Contains("particles_00003.vtp"));
}

TEST_CASE("checkpoint: a restored system continues bit for bit", "[dem][checkpoint]") {
  const Scene sc = read_scene(config::Document::parse(small_scene(), "scene.yaml"));
  System a(sc.model, sc.particles, sc.walls, sc.options);
  a.run(3000);
  System b(sc.model, sc.particles, sc.walls, sc.options);
  b.run(1500);
  const std::string state = b.save_state();
  System c(sc.model, sc.particles, sc.walls, sc.options);
  c.restore_state(state, "memory");
  c.run(1500);
  CHECK(c.save_state() == a.save_state());
}

TEST_CASE("checkpoint: a killed run resumes and ends exactly like an uninterrupted one", "[dem][checkpoint]") {
  const auto dir = fresh_dir("resume");
  const auto doc = config::Document::parse(small_scene(), (dir / "scene.yaml").string());
  const Scene sc = read_scene(doc);
  RunOptions whole;
  whole.progress = false;
  whole.output_folder = dir / "whole";
  run_scene(sc, doc, whole);

  RunOptions killed = whole;
  killed.output_folder = dir / "killed";
  killed.max_steps = 9000;  // stops mid-press without a final checkpoint, like a kill
  const RunSummary k = run_scene(sc, doc, killed);
  REQUIRE_FALSE(k.finished);
  RunOptions resumed = killed;
  resumed.max_steps = 0;
  resumed.resume = true;
  const RunSummary r = run_scene(sc, doc, resumed);
  CHECK(r.resumed);
  CHECK(r.finished);
  CHECK(read_file(dir / "killed" / "checkpoint.bin") == read_file(dir / "whole" / "checkpoint.bin"));
  CHECK(read_file(dir / "killed" / "history.csv") == read_file(dir / "whole" / "history.csv"));
  CHECK(read_file(dir / "killed" / "particles.pvd") == read_file(dir / "whole" / "particles.pvd"));
}

TEST_CASE("scene: the run's time breakdown accounts for its loop", "[dem][scene]") {
  const auto dir = fresh_dir("breakdown");
  const auto doc = config::Document::parse(small_scene(), (dir / "scene.yaml").string());
  RunOptions options;
  options.progress = false;
  options.output_folder = dir / "run";
  const RunSummary s = run_scene(read_scene(doc), doc, options);
  const System::StepTimes& t = s.step_times;
  // Every phase ran (the falling spheres rebuild their list; outputs every millisecond).
  CHECK(t.integrate_s > 0.0);
  CHECK(t.pair_forces_s > 0.0);
  CHECK(t.reductions_s > 0.0);
  CHECK(t.neighbour_search_s > 0.0);
  CHECK(t.rebuild_s >= t.neighbour_search_s);
  CHECK(s.output_s > 0.0);
  CHECK(t.halo_s == 0.0);  // no domain decomposition
  // The threads' busy time fits their capacity, and the phases fit the loop's wall time.
  CHECK(t.pair_busy_s <= t.pair_capacity_s * (1.0 + 1e-9));
  CHECK(t.pair_busy_s > 0.5 * t.pair_forces_s);
  const double phases = t.integrate_s + t.rebuild_s + t.pair_forces_s + t.reductions_s + t.halo_s + s.device_s + s.output_s;
  CHECK(phases <= s.loop_wall_s * (1.0 + 1e-9));
  CHECK(phases > 0.5 * s.loop_wall_s);
}

TEST_CASE("checkpoint: a corrupt or foreign checkpoint is refused", "[dem][checkpoint]") {
  const auto dir = fresh_dir("corrupt");
  const Scene sc = read_scene(config::Document::parse(small_scene(), "scene.yaml"));
  System a(sc.model, sc.particles, sc.walls, sc.options);
  a.run(10);
  write_checkpoint(dir / "c.bin", Checkpoint{RunProgress{}, a.save_state(), false, {}});
  std::string bytes = read_file(dir / "c.bin");
  bytes[bytes.size() / 2] ^= 0x5a;
  write_file_atomically(dir / "bad.bin", bytes);
  CHECK_THROWS_WITH(read_checkpoint(dir / "bad.bin"), Contains("corrupt"));
  write_file_atomically(dir / "short.bin", bytes.substr(0, 100));
  CHECK_THROWS_WITH(read_checkpoint(dir / "short.bin"), Contains("truncated"));
  Scene other = sc;
  other.particles.add(Vec3(0.02, 0.02, 0.028), 0.001, 2650, 0);
  System b(other.model, other.particles, other.walls, other.options);
  CHECK_THROWS_WITH(b.restore_state(read_checkpoint(dir / "c.bin").state, "c.bin"), Contains("another scene"));
  // Another time step is refused, naming the way to go on at it; the same step in its last bits (a
  // -march=native build's fused multiply-adds) is not another.
  Scene stepped = sc;
  stepped.options.dt_s *= 1.0 + 1e-9;
  System c(stepped.model, stepped.particles, stepped.walls, stepped.options);
  CHECK_THROWS_WITH(c.restore_state(read_checkpoint(dir / "c.bin").state, "c.bin"),
                    Contains("c.bin") && Contains("time step") && Contains("--resume --new-time-step"));
  stepped.options.accept_other_step = true;  // simulate --resume --new-time-step
  System accepted(stepped.model, stepped.particles, stepped.walls, stepped.options);
  accepted.restore_state(read_checkpoint(dir / "c.bin").state, "c.bin");
  CHECK(accepted.time_s() == a.time_s());
  // The same for a decomposed run's (portable) checkpoint.
  const std::string portable = portable_state(a);
  SystemOptions refusing = stepped.options;
  refusing.accept_other_step = false;
  CHECK_THROWS_WITH(read_portable_state(portable, sc.walls, refusing, "p.bin"),
                    Contains("p.bin") && Contains("--resume --new-time-step"));
  CHECK(read_portable_state(portable, sc.walls, stepped.options, "p.bin").time_s == a.time_s());
  Scene rounded = sc;
  rounded.options.dt_s = std::nextafter(sc.options.dt_s, 1.0);
  System d(rounded.model, rounded.particles, rounded.walls, rounded.options);
  d.restore_state(read_checkpoint(dir / "c.bin").state, "c.bin");
  CHECK(d.time_s() == a.time_s());
}

TEST_CASE("checkpoint: a run continued at another time step is still velocity Verlet", "[dem][checkpoint]") {
  // Under gravity alone velocity Verlet is exact whatever the steps: z = z0 + v0 t - g t^2 / 2 and
  // v = v0 - g t. A state that kept half-step velocities (leapfrog's) would be off by g (h1 - h2) / 2
  // after a change of step; the checkpoint keeps full-step ones.
  auto falling = [](double dt_s, bool accept) {
    Particles p;
    p.add(Vec3(0.0, 0.0, 1.0), 0.001, 2500.0, 0, Vec3(0.3, 0.0, 2.0));
    SystemOptions o = test::options(dt_s, true);
    o.accept_other_step = accept;
    return System(test::model_with(test::elastic_frictionless()), std::move(p), {}, o);
  };
  const double h1 = 1e-4, h2 = 3.7e-4;
  System first = falling(h1, false);
  first.run(1000);
  System second = falling(h2, true);
  second.restore_state(first.save_state(), "memory");
  second.run(500);
  const double t = 1000 * h1 + 500 * h2, g = 9.81;
  CHECK(second.time_s() == Approx(t).epsilon(1e-12));
  CHECK(second.step_count() == 1500);
  const Particles& p = second.particles();
  CHECK(p.x[0].z() == Approx(1.0 + 2.0 * t - 0.5 * g * t * t).epsilon(1e-12));
  CHECK(p.v[0].z() == Approx(2.0 - g * t).epsilon(1e-12));
  CHECK(p.x[0].x() == Approx(0.3 * t).epsilon(1e-12));
}

TEST_CASE("scene: physics a scene does not declare holds no memory", "[dem][scene]") {
  auto memory_of = [](const std::filesystem::path& file, const std::string& replace_from = "", const std::string& replace_to = "") {
    std::string text = read_file(file);
    if (!replace_from.empty()) {
      const auto at = text.find(replace_from);
      REQUIRE(at != std::string::npos);
      text.replace(at, replace_from.size(), replace_to);
    }
    const auto doc = config::Document::parse(text, file.string());
    const Scene sc = read_scene(doc);
    System s(sc.model, sc.particles, sc.walls, sc.options, sc.clumps);
    s.run(20);
    return s.memory();
  };
  const auto fixtures = std::filesystem::path(PAVETWIN_TEST_FIXTURES_DIR);
  const auto scenes = std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "scenes";
  // Frictional spheres: tangential springs, nothing else.
  const System::Memory friction = memory_of(fixtures / "tiny_pour.yaml");
  CHECK(friction.tangential_history > 0);
  CHECK(friction.bonds == 0);
  CHECK(friction.clumps == 0);
  CHECK(friction.coats == 0);
  // Frictionless: no springs either.
  const std::string pair = "{between: [aggregate, aggregate], restitution: 0.3, friction: 0.7}";
  const std::string wall = "{between: [aggregate, steel], restitution: 0.5, friction: 0.3}";
  std::string text = read_file(fixtures / "tiny_pour.yaml");
  text.replace(text.find(pair), pair.size(), "{between: [aggregate, aggregate], restitution: 0.3, tangential: none}");
  text.replace(text.find(wall), wall.size(), "{between: [aggregate, steel], restitution: 0.5, tangential: none}");
  const auto dir = test::fresh_dir("scene_memory");
  write_file_atomically(dir / "frictionless.yaml", text);
  const System::Memory bare = memory_of(dir / "frictionless.yaml");
  CHECK(bare.tangential_history == 0);
  CHECK(bare.bonds == 0);
  CHECK(bare.total() < friction.total());
  // Clumps and EVCM bonds hold their arrays only where declared.
  CHECK(memory_of(scenes / "clump_pour.yaml").clumps > 0);
  const System::Memory plate = memory_of(scenes / "plate" / "plate_mortar_1p0mm_s.yaml");
  CHECK(plate.bonds > 0);
  CHECK(plate.clumps == 0);
}

TEST_CASE("scene: the step fraction and the reported critical step are the coldest stage's", "[dem][scene]") {
  const auto scenes = std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "scenes";
  // The field mat, whose step the mortar bonds' Maxwell spring sets (on the small mat the elastic
  // core contact sets it, at any temperature); case 2's pass 2 at 100 C (bench/paper/run_paper.sh).
  std::string text = read_file(scenes / "roller_field.yaml");
  const Scene hot = read_scene(config::Document::parse(text, "roller_field.yaml"));
  text = replace(text, "{name: pass 2, pass: backward}", "{name: pass 2, pass: backward, temperature: 100 C}");
  const Scene cold = read_scene(config::Document::parse(text, "roller_field_case2.yaml"));
  // The stiffer mortar of the colder pass sets a smaller critical step, and the scene's says so.
  CHECK(cold.critical.dt_s < 0.9 * hot.critical.dt_s);
  CHECK_THAT(cold.critical.limited_by, Contains("pass 2") && Contains("100 C"));
  CHECK(cold.options.dt_s == Approx(*cold.step_fraction * cold.critical.dt_s).epsilon(1e-12));
  CHECK(hot.options.dt_s == Approx(*hot.step_fraction * hot.critical.dt_s).epsilon(1e-12));
}
