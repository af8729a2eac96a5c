// Conservation: energy without damping over many collisions, momentum and angular momentum with
// friction and rolling resistance, and results independent of the thread count.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>
#include <omp.h>

#include "dem_fixtures.h"
#include "scene_run.h"
#include "temp_dir.h"
#include "common/config.h"
#include "common/csv_table.h"
#include "dem/scene.h"
#include "dem/simulation.h"

using namespace pavetwin;
using namespace pavetwin::dem;

namespace {

// n spheres of radius r on a jittered lattice in [0, L]^3 with random velocities.
Particles lattice(int per_side, double L, double r, double speed, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Particles p;
  const double a = L / per_side;
  for (int i = 0; i < per_side; ++i) {
    for (int j = 0; j < per_side; ++j) {
      for (int k = 0; k < per_side; ++k) {
        const Vec3 c = Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a) + Vec3(u(rng), u(rng), u(rng)) * 0.1 * (a - 2 * r);
        p.add(c, r * (1.0 + 0.2 * u(rng)), 2500, 0, Vec3(u(rng), u(rng), u(rng)) * speed);
      }
    }
  }
  return p;
}

int touching(const System& s) {
  const auto& p = s.particles();
  int count = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) count += (p.x[i] - p.x[j]).norm() < p.radius[i] + p.radius[j];
    for (const auto& w : s.walls()) {
      WallTouch t;
      count += touch_wall(w, p.x[i], p.radius[i], 0.0, t) && t.overlap_m > 0;
    }
  }
  return count;
}

}  // namespace

TEST_CASE("conservation: undamped energy drifts less than 1e-4 over 1000 collisions", "[dem][conservation]") {
  const double L = 0.04, r = 0.004;
  System s(test::model_with(test::elastic_frictionless()), lattice(3, L, r, 5.0, 1), test::box_walls(L), test::options(1e-7));
  const double e0 = s.energy().total();
  int collisions = 0, prev = touching(s);
  double worst = 0.0;
  while (collisions < 1000) {
    s.step();
    const int now = touching(s);
    collisions += std::max(0, now - prev);
    prev = now;
    worst = std::max(worst, std::abs(s.energy().total() - e0) / e0);
    if (s.time_s() > 2.0) break;
  }
  REQUIRE(collisions >= 1000);
  INFO("collisions " << collisions << " in " << s.time_s() << " s");
  CHECK(worst < 1e-4);
}

TEST_CASE("conservation: momentum and angular momentum with friction and rolling resistance", "[dem][conservation]") {
  InteractionSpec spec;
  spec.restitution = 0.5;
  spec.friction = 0.5;
  spec.rolling = "constant_torque";
  spec.rolling_friction = 0.05;
  // A cloud converging on its centre: many frictional collisions, no walls, no gravity.
  Particles p = lattice(4, 0.05, 0.005, 0.2, 2);
  for (std::size_t i = 0; i < p.size(); ++i) p.v[i] += (Vec3(0.025, 0.025, 0.025) - p.x[i]) * 20.0;
  System s(test::model_with(spec), std::move(p), {}, test::options(1e-6));
  auto momenta = [&s] {
    Vec3 lin = Vec3::Zero(), ang = Vec3::Zero();
    const auto& q = s.particles();
    for (std::size_t i = 0; i < q.size(); ++i) {
      lin += q.mass[i] * q.v[i];
      ang += q.mass[i] * q.x[i].cross(q.v[i]) + q.omega[i] / q.inv_inertia[i];
    }
    return std::pair{lin, ang};
  };
  const auto [l0, a0] = momenta();
  double scale_l = 0.0, scale_a = 0.0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    scale_l += s.particles().mass[i] * s.particles().v[i].norm();
    scale_a += s.particles().mass[i] * s.particles().x[i].norm() * s.particles().v[i].norm();
  }
  s.run(20000);
  REQUIRE(s.energy().dissipated() > 0.0);
  const auto [l1, a1] = momenta();
  CHECK((l1 - l0).norm() < 1e-12 * scale_l);
  CHECK((a1 - a0).norm() < 1e-10 * scale_a);
}

TEST_CASE("conservation: the same run on 1, 2 and 3 threads gives identical particles, walls and energies", "[dem][conservation]") {
  // A lid under force control (a wall that moves under its own total, as the gyratory's ram and the
  // roller's drum do) presses the packing: its total is summed per fixed block of particles, so its
  // motion, the particles and the energy terms are bit for bit the same on any thread count.
  struct Result {
    Particles particles;
    Vec3 lid;
    EnergyBalance energy;
  };
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    dem::SystemOptions o = test::options(2e-6, true);
    o.reorder_every_builds = 2;
    System s(test::model_with(test::frictional_rolling()), lattice(9, 0.09, 0.004, 0.5, 3), test::servo_lid_box(0.09), o);
    s.run(3000);
    return Result{s.particles(), s.walls()[5].point, s.energy()};
  };
  const int before = omp_get_max_threads();
  const Result one = run(1);
  const Result two = run(2);
  const Result three = run(3);
  omp_set_num_threads(before);
  REQUIRE(one.particles.size() == 729);
  CHECK(one.lid.z() < 0.09 - 1e-3);  // the lid came down onto the packing
  for (const Result* other : {&two, &three}) {
    bool identical = true;
    for (std::size_t i = 0; i < one.particles.size(); ++i) {
      const Particles &a = one.particles, &b = other->particles;
      identical = identical && a.id[i] == b.id[i] && a.x[i] == b.x[i] && a.v[i] == b.v[i] && a.omega[i] == b.omega[i];
    }
    CHECK(identical);
    CHECK(one.lid == other->lid);
    CHECK(one.energy.total() == other->energy.total());
    CHECK(one.energy.friction == other->energy.friction);
    CHECK(one.energy.wall_work == other->energy.wall_work);
  }
}

namespace {

// 60 spheres falling into a closed 40 mm box of steel walls, no damping; `law` is the interaction's
// extra keys. Returns the history's largest |E_total - E_0| / E_0 and the friction term / E_0.
std::pair<double, double> box_energy_drift(const std::string& law, double step_fraction, const std::string& name) {
  const std::string scene = R"(name: energy_box
materials:
  - {name: grain, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
interactions:
  - {between: [grain, grain], restitution: 1, )" + law + R"(}
  - {between: [grain, steel], restitution: 1, )" + law + R"(}
particles:
  region: {shape: box, min: [0 mm, 0 mm, 10 mm], max: [40 mm, 40 mm, 39 mm]}
  seed: 3
  groups:
    - {count: 60, min_diameter: 3 mm, max_diameter: 6 mm, material: grain}
walls:
  - {name: floor, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
  - {name: x0, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [1, 0, 0], material: steel}
  - {name: x1, shape: plane, point: [40 mm, 0 mm, 0 mm], normal: [-1, 0, 0], material: steel}
  - {name: y0, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 1, 0], material: steel}
  - {name: y1, shape: plane, point: [0 mm, 40 mm, 0 mm], normal: [0, -1, 0], material: steel}
  - {name: lid, shape: plane, point: [0 mm, 0 mm, 40 mm], normal: [0, 0, -1], material: steel}
time: {step_fraction: )" + std::to_string(step_fraction) + R"(}
track_energy: true
stages:
  - {name: bounce, duration: 0.3 s}
output: {history_every: 1 ms}
)";
  const auto dir = test::fresh_dir("energy_" + name);
  test::run_scene_text(scene, dir);
  const CsvTable h = CsvTable::load(dir / "out" / "history.csv");
  const double e0 = h.number(0, "energy_total", units::dims::energy);
  double worst = 0.0;
  for (std::size_t i = 0; i < h.rows(); ++i) worst = std::max(worst, std::abs(h.number(i, "energy_total", units::dims::energy) - e0) / e0);
  return {worst, h.number(h.rows() - 1, "friction_dissipated", units::dims::energy) / e0};
}

}  // namespace

TEST_CASE("conservation: an undamped box reports its energy balance in the history", "[dem][conservation]") {
  // Frictionless Hertz spheres: the balance closes to the integrator's error, below 1e-4 up to 0.05
  // of the critical step (measured: 2.5e-7 at 0.01, 6.8e-6 at 0.05, 2.7e-4 at the default 0.2).
  for (const double fraction : {0.02, 0.05}) {
    INFO("frictionless Hertz at " << fraction);
    CHECK(box_energy_drift("tangential: none", fraction, "hertz").first < 1e-4);
  }
  CHECK(box_energy_drift("tangential: none", 0.2, "hertz_default").first < 1e-3);
  // Frictional linear springs: most of the energy goes to sliding and the balance, friction term
  // included, still closes below 1e-4 (a constant tangential stiffness: the bookkeeping is exact).
  for (const double fraction : {0.02, 0.05}) {
    INFO("frictional linear at " << fraction);
    const auto [drift, friction] = box_energy_drift("friction: 0.5, normal: linear, normal_stiffness: 2e4 N/m", fraction, "linear");
    CHECK(drift < 1e-4);
    CHECK(friction > 0.5);
  }
}
