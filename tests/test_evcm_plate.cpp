// The EVCM in the paper's plate test (sec. 4.4, PHYSICS.md §7): two particles of R = 12.75 mm
// pressed between two steel plates closing at 1 mm/s each. All-mortar particles follow the Burgers
// bond; bare aggregate is purely elastic; coated aggregate turns elastic once the cores touch.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include <catch2/catch.hpp>

#include "common/atomic_file.h"
#include "common/config.h"
#include "dem/contact_model.h"
#include "dem/scene.h"
#include "dem/simulation.h"
#include "dem/system.h"

using namespace pavetwin;
using namespace pavetwin::dem;

namespace {

constexpr double kR = 0.01275;  // core radius [m]
const BurgersMaterial kMortar150{15.12e6, 530.09e6, 10.52e6, 2.05e6, 0.35};  // Table 2, 150 C

struct Plate {
  System system;
  double gap0;
};

// Two particles on the x axis, their coats just in contact (1 um of overlap, so the bond forms at
// T_b0 = 0), plates at their outer sides, closing.
System plate_system(double coat, bool mortar_core, double speed) {
  Material particle{"grain", 2650.0, 52e9, 0.3};
  particle.mortar_core = mortar_core;
  const Material steel{"steel", 7800.0, 200e9, 0.3};
  ContactModel model({particle, steel});
  InteractionSpec bond;
  bond.normal = "evcm";
  bond.restitution = 0.3;
  bond.friction = 0.7;
  bond.mortar = kMortar150;
  model.set(0, 0, make_pair_law(bond, particle, particle, "test"));
  InteractionSpec wall;
  wall.restitution = 0.5;
  wall.friction = 0.3;
  model.set(0, 1, make_pair_law(wall, particle, steel, "test"));
  const double r = coat * kR;
  Particles p;
  p.add(Vec3(-r + 5e-7, 0, 0), r, 2650.0, 0);
  p.add(Vec3(r - 5e-7, 0, 0), r, 2650.0, 0);
  if (coat > 1.0) {
    p.set_core(0, kR);
    p.set_core(1, kR);
  }
  std::vector<Wall> walls(2);
  walls[0].material = walls[1].material = 1;
  walls[0].point = Vec3(-2 * r, 0, 0);
  walls[0].axis = Vec3(1, 0, 0);
  walls[0].velocity = Vec3(speed, 0, 0);
  walls[1].point = Vec3(2 * r, 0, 0);
  walls[1].axis = Vec3(-1, 0, 0);
  walls[1].velocity = Vec3(-speed, 0, 0);
  SystemOptions o;
  o.dt_s = 4e-6;
  o.gravity = Vec3::Zero();
  return System(model, p, walls, o);
}

// Force on the bond per unit displacement rate after time t of constant-rate compression:
// integral_0^t G(s) ds of the Burgers normal element.
double ramp_response(const BurgersConstants& k, double t) {
  const double p1 = k.C_m / k.K_m + k.C_m / k.K_k + k.C_k / k.K_k;
  const double p2 = k.C_m * k.C_k / (k.K_m * k.K_k);
  const double q1 = k.C_m, q2 = k.C_m * k.C_k / k.K_k;
  const double A = std::sqrt(p1 * p1 - 4.0 * p2);
  const double r1 = (p1 - A) / (2.0 * p2), r2 = (p1 + A) / (2.0 * p2);
  return ((q1 - q2 * r1) * (1.0 - std::exp(-r1 * t)) / r1 - (q1 - q2 * r2) * (1.0 - std::exp(-r2 * t)) / r2) / A;
}

}  // namespace

TEST_CASE("evcm plate: all-mortar particles follow the Burgers bond under constant-rate loading", "[evcm]") {
  const double v = 1e-3;
  System s = plate_system(1.0, true, v);
  REQUIRE(s.bond_count() == 1);
  const BurgersConstants k = burgers_modes(bond_geometry(2 * kR), kMortar150, kMortar150.E1_Pa).normal;
  double worst = 0.0;
  for (int second = 1; second <= 4; ++second) {
    s.run(static_cast<long long>(std::llround(1.0 / 4e-6)));
    // The plates squeeze the bond at 2 v (the plate contacts are far stiffer than the bond).
    const double expected = 2 * v * ramp_response(k, s.time_s());
    const double force = s.pair_force_and_overlap(0, 1).first;
    INFO("t = " << s.time_s() << " s: bond force " << force << " N, Burgers " << expected << " N");
    worst = std::max(worst, std::abs(force - expected) / expected);
  }
  CHECK(worst < 0.02);
}

TEST_CASE("evcm plate: faster loading gives a higher viscoelastic force at the same overlap", "[evcm]") {
  auto force_at_overlap = [](double speed) {
    System s = plate_system(1.0, true, speed);
    while (s.pair_force_and_overlap(0, 1).second < 5e-4) s.step();
    return s.pair_force_and_overlap(0, 1).first;
  };
  const double slow = force_at_overlap(0.5e-3), mid = force_at_overlap(1e-3), fast = force_at_overlap(2e-3);
  CHECK(slow < mid);
  CHECK(mid < fast);
}

TEST_CASE("evcm plate: bare aggregate is purely elastic; coated aggregate stiffens when the cores meet", "[evcm]") {
  // Bare (lambda = 1): the force returns along the same path on unloading.
  System bare = plate_system(1.0, false, 1e-5);
  bare.run(100000);  // 1e-5 m/s for 0.4 s: 8 um of closure
  const auto [f_loaded, overlap_loaded] = bare.pair_force_and_overlap(0, 1);
  CHECK(f_loaded > 0.0);
  for (auto& w : bare.walls()) w.velocity = -w.velocity;
  bare.run(50000);
  const auto [f_half, overlap_half] = bare.pair_force_and_overlap(0, 1);
  // Linear elastic contact (eq. 9): force proportional to the overlap on the way back.
  CHECK(f_half / overlap_half == Approx(f_loaded / overlap_loaded).epsilon(0.02));

  // Coated (lambda = 1.085): the mortar bond carries the load until the cores touch at an overlap of
  // 2 (lambda - 1) R = 2.17 mm; then the elastic core contact adds a much stiffer path.
  System coated = plate_system(1.085, false, 1e-3);
  const double core_contact = 2 * (1.085 - 1.0) * kR;
  double before = 0.0, after = 0.0, f_prev = 0.0, o_prev = 0.0;
  while (coated.pair_force_and_overlap(0, 1).second < core_contact + 2e-4) {
    coated.run(250);
    const auto [f, o] = coated.pair_force_and_overlap(0, 1);
    const double slope = (f - f_prev) / (o - o_prev);
    if (o < core_contact - 2e-4) before = slope;
    if (o > core_contact + 1e-4) after = slope;
    f_prev = f;
    o_prev = o;
  }
  INFO("stiffness before " << before << " N/m, after " << after << " N/m");
  CHECK(after > 100 * before);
}

TEST_CASE("evcm plate: the bundled plate scenes run and write force, overlap and time", "[evcm]") {
  const auto scene_file = std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "scenes" / "plate" / "plate_mortar_1p0mm_s.yaml";
  const auto doc = config::Document::load(scene_file);
  const Scene sc = read_scene(doc);
  RunOptions ro;
  ro.progress = false;
  ro.output_folder = std::filesystem::temp_directory_path() / "pavetwin_plate_scene";
  std::filesystem::remove_all(ro.output_folder);
  const RunSummary s = run_scene(sc, doc, ro);
  CHECK(s.finished);
  const std::string history = read_file(ro.output_folder / "history.csv");
  CHECK_THAT(history, Catch::Matchers::Contains("pair_normal_force [N],pair_overlap [m],bonds"));
  // Peak force at the end of closing (t = 4 s): positive; after opening the bond is in tension or gone.
  double peak = 0.0;
  std::stringstream ss(history);
  std::string line;
  std::getline(ss, line);
  while (std::getline(ss, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    peak = std::max(peak, std::stod(cells[5]));
  }
  CHECK(peak > 100.0);
}
