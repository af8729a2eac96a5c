// The engine's parallel contract: a run gives byte-identical outputs on any thread count (bundled
// scenes above the one-thread size: the Hertz pour, the roller, the EVCM gyratory, a clump bed), and the step loop
// allocates nothing once the neighbour list has reached its size (counted by tests/allocation_counter.h,
// which replaces the global operator new of this test binary).
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>
#include <omp.h>

#include "allocation_counter.h"
#include "dem_fixtures.h"
#include "temp_dir.h"
#include "common/config.h"
#include "dem/scene.h"
#include "dem/simulation.h"

using namespace pavetwin;
using namespace pavetwin::dem;


namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs a bundled scene (its text with `edit` applied) with every stage cut to `steps` steps, a
// history row every 100 steps and no snapshots, on `threads` threads; returns its history and final packing.
std::string run_short(const std::string& scene_name, int threads, long long steps, const std::string& from = "",
                      const std::string& to = "") {
  // A bundled scene by name, or a bench scene by its path from the repository ("bench/...").
  const std::filesystem::path data(PAVETWIN_TEST_DATA_DIR);
  const auto file = scene_name.starts_with("bench/") ? data / ".." / (scene_name + ".yaml") : data / "scenes" / (scene_name + ".yaml");
  std::string text = read_text(file);
  if (!from.empty()) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  }
  const auto doc = config::Document::parse(text, file.string());
  Scene scene = read_scene(doc);
  const double length = static_cast<double>(steps) * scene.options.dt_s;
  for (Stage& s : scene.stages) {
    s.duration_s = length;
    if (s.settle) s.settle->max_time_s = length;
  }
  scene.output.history_every_s = 0.0;
  scene.output.snapshot_every_s = 0.0;
  scene.output.checkpoint_every_s = 0.0;
  const auto dir = test::fresh_dir("threads_" + file.stem().string() + "_" + std::to_string(threads));
  RunOptions ro;
  ro.progress = false;
  ro.output_folder = dir;
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  run_scene(scene, doc, ro);
  omp_set_num_threads(before);
  return read_text(dir / "history.csv") + read_text(dir / "particles_final.csv");
}

}  // namespace

TEST_CASE("threads: bundled scenes give byte-identical histories and packings on 1 and 2 threads", "[dem][threads]") {
  // The lab pour (3054 Hertz spheres), the roller (1707 spheres, a floating drum moving under its
  // own force), the paper-size gyratory with bonds forming from the start (EVCM bonds, the servo
  // ram, the gyrating mould), the clump bench bed (700 clumps: their kicks, rotations and force
  // reductions split over threads).
  struct Case {
    std::string scene, from, to;
    long long steps;
  };
  for (const Case& c : {Case{"lab_pour", "", "", 1500}, Case{"roller_small", "", "", 1500},
                        Case{"gyratory_lab", "bond_start: 0.5 s", "bond_start: 0 s", 1000},
                        Case{"bench/clump_bed", "", "", 1500}}) {
    INFO(c.scene);
    const std::string one = run_short(c.scene, 1, c.steps, c.from, c.to);
    const std::string two = run_short(c.scene, 2, c.steps, c.from, c.to);
    CHECK(one.size() > 1000);
    CHECK(one == two);
  }
}

TEST_CASE("threads: any split of the particles over the threads gives the same bytes", "[dem][threads]") {
  // The owner pass, the deferred pairs across ranges and the block sums depend on where the ranges
  // start; the result must not. A settling packing under a servo lid (friction, rolling, a wall moving
  // under its own force) on 1 thread against 2 and 3 threads with lopsided fixed splits and with the
  // measured balance; energy tracked (every pair deferred) and not.
  Particles p;
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) {
      for (int k = 0; k < 9; ++k) p.add(Vec3(0.0045 + 0.0085 * i, 0.0045 + 0.0085 * j, 0.0045 + 0.0085 * k), 0.004 + 0.0001 * ((i * 7 + j * 3 + k) % 5), 2500, 0);
    }
  }
  for (const bool energy : {false, true}) {
    auto run = [&](int threads, std::vector<double> shares, bool balance) {
      SystemOptions o = test::options(2e-6, true);
      o.track_energy = energy;
      o.skin_m = 3e-4;
      o.thread_shares = std::move(shares);
      o.balance_threads = balance;
      const int before = omp_get_max_threads();
      omp_set_num_threads(threads);
      System s(test::model_with(test::frictional_rolling()), p, test::servo_lid_box(0.09), o);
      s.run(1500);
      omp_set_num_threads(before);
      std::string bytes = s.save_state();
      const EnergyBalance e = s.energy();
      bytes.append(reinterpret_cast<const char*>(&e), sizeof e);
      return bytes;
    };
    INFO("energy tracked: " << energy);
    const std::string one = run(1, {}, false);
    CHECK(one == run(2, {0.15, 0.85}, false));
    CHECK(one == run(3, {0.6, 0.1, 0.3}, false));
    CHECK(one == run(2, {}, true));
  }
}

TEST_CASE("threads: the step loop allocates nothing once the neighbour list has its size", "[dem][threads]") {
  // Hertz-Mindlin with friction and rolling resistance, gravity, a servo lid pressing the packing,
  // reordering every other rebuild and a small skin (frequent rebuilds), on 2 threads.
  const Particles p = test::lid_packing();
  SystemOptions o = test::options(2e-6, true);
  o.reorder_every_builds = 2;
  o.skin_m = 2e-4;
  const int before = omp_get_max_threads();
  omp_set_num_threads(2);
  System s(test::model_with(test::frictional_rolling()), p, test::servo_lid_box(0.09), o);
  s.run(16000);  // the lid has come down and the packing has settled
  const long long builds = s.neighbors().builds();
  const long long allocations = test::allocations.load();
  s.run(4000);
  const long long during = test::allocations.load() - allocations;
  omp_set_num_threads(before);
  CHECK(s.neighbors().builds() > builds + 5);  // the list was rebuilt (and reordered) meanwhile
  CHECK(during == 0);
}
