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
#include "common/csv_table.h"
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

// Two particles in free space (no walls, no gravity) bonded by mortar, to be pulled apart (`tension`)
// or sheared by the test at a prescribed relative speed; strengths as given.
System pull_system(bool tension, double v, const BondStrength& strength) {
  Material particle{"grain", 2650.0, 52e9, 0.3};
  ContactModel model({particle});
  InteractionSpec bond;
  bond.normal = "evcm";
  bond.restitution = 0.3;
  bond.friction = 0.7;
  bond.mortar = kMortar150;
  bond.strength = strength;
  bond.bond_damping = 0.0;
  model.set(0, 0, make_pair_law(bond, particle, particle, "test"));
  const double r = 1.085 * kR;
  Particles p;
  const Vec3 dv = tension ? Vec3(0.5 * v, 0, 0) : Vec3(0, 0.5 * v, 0);
  // Very dense particles, so the bond's force does not slow the prescribed motion within a step.
  p.add(Vec3(-r + 5e-7, 0, 0), r, 2.65e9, 0, -dv);
  p.add(Vec3(r - 5e-7, 0, 0), r, 2.65e9, 0, dv);
  p.set_core(0, kR);
  p.set_core(1, kR);
  SystemOptions o;
  o.dt_s = 1e-4;
  o.gravity = Vec3::Zero();
  o.watched_pair = {0, 1};
  return System(model, p, {}, o);
}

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
  std::vector<Wall> walls(2);  // plates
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
  o.watched_pair = {0, 1};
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

TEST_CASE("evcm plate: bare aggregate is purely elastic, coated aggregate stiffens when the cores meet", "[evcm]") {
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
  CHECK_THAT(history, Catch::Matchers::Contains("pair_normal_force [N],pair_overlap [m],pair_tangential_force [N]"));
  // Peak force at the end of closing (t = 4 s): positive; after opening the bond is in tension or gone.
  const CsvTable h = CsvTable::load(ro.output_folder / "history.csv");
  double peak = 0.0;
  for (std::size_t i = 0; i < h.rows(); ++i) peak = std::max(peak, h.number(i, "pair_normal_force", units::dims::force));
  CHECK(peak > 100.0);
}

TEST_CASE("evcm: a bond breaks at the tensile, shear and bending loads of eq. 31-32 within 1 %", "[evcm]") {
  const BondStrength strength{20e3, 1e9, 30e3};  // 20 kPa tension, 30 kPa shear (assumed values)
  const double L = 2 * 1.085 * kR - 1e-6;
  const BondGeometry g = bond_geometry(L);
  enum class Load { tension, shear, bending };
  for (const Load load : {Load::tension, Load::shear, Load::bending}) {
    System s = pull_system(load == Load::tension, 2e-4, strength);
    REQUIRE(s.bond_count() == 1);
    double last = 0.0;
    for (int i = 0; i < 2'000'000 && s.bond_count() == 1; ++i) {
      // The bond's load on particle 1: force along x (tension) or y (shear), couple about z (bending).
      const std::size_t one = s.slot_of(1);
      last = load == Load::tension ? -s.particles().force[one].x()
             : load == Load::shear ? -s.particles().force[one].y()
                                   : -s.particles().torque[one].z();
      // Grip: prescribed motions (a displacement-controlled test). Bending: opposite spins of the two
      // equal spheres, so the contact point does not slide and only the bending couple acts.
      for (std::size_t q = 0; q < 2; ++q) {
        const double sign = s.particles().id[q] == 0 ? -1.0 : 1.0;
        const Vec3 v = load == Load::tension ? Vec3(1e-4, 0, 0) : load == Load::shear ? Vec3(0, 1e-4, 0) : Vec3(0, 0, 0);
        const Vec3 w = load == Load::bending ? Vec3(0, 0, 5e-3) : Vec3(0, 0, 0);
        s.particles().v[q] = sign * v;
        s.particles().omega[q] = sign * w;
      }
      s.step();
    }
    REQUIRE(s.bond_count() == 0);
    const double expected = load == Load::tension ? strength.tensile_Pa * g.area_m2
                            : load == Load::shear ? strength.shear_Pa * g.area_m2
                                                  : strength.tensile_Pa * g.I_m4 / g.radius_m;
    INFO("load " << static_cast<int>(load) << ": broke at " << last << ", eq. 31-32 give " << expected);
    CHECK(std::abs(last) == Approx(expected).epsilon(0.01));
  }
}

TEST_CASE("evcm plate: the mortar force relaxes during the hold, coated force is continuous at the switch", "[evcm]") {
  System s = plate_system(1.0, true, 1e-3);
  s.run(static_cast<long long>(std::llround(4.0 / 4e-6)));
  const double loaded = s.pair_force_and_overlap(0, 1).first;
  for (auto& w : s.walls()) w.velocity.setZero();
  s.run(static_cast<long long>(std::llround(1.0 / 4e-6)));
  const double held = s.pair_force_and_overlap(0, 1).first;
  INFO("force at the end of loading " << loaded << " N, after 1 s of hold " << held << " N");
  CHECK(held < 0.98 * loaded);  // Maxwell time eta1/E1 = 35 s: about 4 % in 1 s

  // Coated: no jump when the cores meet (the core contact starts from zero overlap).
  System c = plate_system(1.085, false, 1e-3);
  const double core_contact = 2 * (1.085 - 1.0) * kR;
  double prev = c.pair_force_and_overlap(0, 1).first, worst_jump = 0.0, force_at_switch = 0.0;
  while (c.pair_force_and_overlap(0, 1).second < core_contact + 1e-5) {
    c.step();
    const auto [f, o] = c.pair_force_and_overlap(0, 1);
    if (std::abs(o - core_contact) < 2e-5) {
      worst_jump = std::max(worst_jump, std::abs(f - prev));
      force_at_switch = f;
    }
    prev = f;
  }
  INFO("largest step-to-step change near the switch " << worst_jump << " N at a force of " << force_at_switch << " N");
  CHECK(worst_jump < 0.05 * std::max(force_at_switch, 1.0) + 10.0);
}

TEST_CASE("evcm plate: cold (100 C) mortar bonds are stiffer and more viscous than hot (150 C) ones", "[evcm]") {
  const BurgersMaterial cold{40.27e6, 613.50e6, 15.02e6, 3.33e6, 0.35};
  auto force_after = [](System s, const BurgersMaterial& m) {
    s.set_mortar(m, 0.0);  // strengths do not matter here
    s.run(static_cast<long long>(std::llround(1.0 / 4e-6)));
    return s.pair_force_and_overlap(0, 1).first;
  };
  const double hot = force_after(plate_system(1.0, true, 1e-3), kMortar150);
  const double cool = force_after(plate_system(1.0, true, 1e-3), cold);
  CHECK(cool > 1.2 * hot);
}

TEST_CASE("evcm: bond strength falls exponentially with temperature when a decay is given", "[evcm]") {
  const Material grain{"grain", 2650.0, 52e9, 0.3};
  ContactModel model({grain});
  InteractionSpec spec;
  spec.normal = "evcm";
  spec.mortar = kMortar150;
  spec.strength = {20e3, 200e3, 30e3};
  spec.strength_T_ref_K = 373.15;
  spec.strength_decay_per_K = 0.02;
  model.set(0, 0, make_pair_law(spec, grain, grain, "test"));
  model.update_mortar(kMortar150, 373.15);
  CHECK(model.law(0, 0).evcm.strength.tensile_Pa == Approx(20e3));
  model.update_mortar(kMortar150, 423.15);
  CHECK(model.law(0, 0).evcm.strength.tensile_Pa == Approx(20e3 * std::exp(-1.0)));
  CHECK(model.law(0, 0).evcm.strength.shear_Pa == Approx(30e3 * std::exp(-1.0)));
}

TEST_CASE("evcm: the elastic contact of bare aggregate resists bending and twisting (eq. 13-16)", "[evcm]") {
  // Two bare aggregate spheres pressed together (core overlap), one turned relative to the other:
  // the couple is K * angle with K_bend = E_eq I / L_b and K_torq = G_eq J / L_b.
  const Material grain{"grain", 2.65e9, 52e9, 0.3};  // very dense: the prescribed spins hold within a step
  ContactModel model({grain});
  InteractionSpec spec;
  spec.normal = "evcm";
  spec.mortar = kMortar150;
  spec.friction = 0.7;
  model.set(0, 0, make_pair_law(spec, grain, grain, "test"));
  for (const bool twist : {false, true}) {
    Particles p;
    p.add(Vec3(-kR + 5e-7, 0, 0), kR, grain.density_kg_m3, 0);
    p.add(Vec3(kR - 5e-7, 0, 0), kR, grain.density_kg_m3, 0);
    SystemOptions o;
    o.dt_s = 1e-5;
    o.gravity = Vec3::Zero();
    o.watched_pair = {0, 1};
    System s(model, p, {}, o);
    // Opposite spins of equal spheres: the contact point does not slide, so no shear force adds its
    // lever; the relative rotation rate is w.
    const double w = 1e-3;
    const int steps = 1000;
    for (int i = 0; i < steps; ++i) {
      for (std::size_t q = 0; q < 2; ++q) {
        s.particles().v[q].setZero();
        const double sign = s.particles().id[q] == 1 ? 0.5 : -0.5;
        s.particles().omega[q] = sign * (twist ? Vec3(w, 0, 0) : Vec3(0, 0, w));
      }
      s.step();
    }
    const double angle = w * steps * 1e-5;
    const BondGeometry g = bond_geometry(2 * kR - 1e-6);
    const double e_eq = effective_youngs_modulus(grain, grain), g_eq = effective_shear_modulus(grain, grain);
    const double expected = (twist ? g_eq * g.J_m4 : e_eq * g.I_m4) / g.length_m * angle;
    const Vec3 torque = s.particles().torque[s.slot_of(1)];
    INFO((twist ? "twist" : "bend") << ": couple " << torque.transpose() << ", expected " << expected);
    CHECK(std::abs(twist ? torque.x() : torque.z()) == Approx(expected).epsilon(0.02));
  }
}
