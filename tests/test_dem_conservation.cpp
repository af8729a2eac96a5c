// Conservation: energy without damping over many collisions, momentum and angular momentum with
// friction and rolling resistance, and results independent of the thread count.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>
#include <omp.h>

#include "dem_fixtures.h"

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

TEST_CASE("conservation: the same run on 1 and 2 threads gives identical particles", "[dem][conservation]") {
  InteractionSpec spec;
  spec.restitution = 0.3;
  spec.friction = 0.7;
  spec.rolling = "constant_torque";
  spec.rolling_friction = 0.01;
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    dem::SystemOptions o = test::options(2e-6, true);
    o.reorder_every_builds = 2;
    System s(test::model_with(spec), lattice(9, 0.09, 0.004, 0.5, 3), test::box_walls(0.09), o);
    s.run(3000);
    return s.particles();
  };
  const int before = omp_get_max_threads();
  const Particles one = run(1);
  const Particles two = run(2);
  omp_set_num_threads(before);
  REQUIRE(one.size() == 729);
  bool identical = true;
  for (std::size_t i = 0; i < one.size(); ++i) {
    identical = identical && one.id[i] == two.id[i] && one.x[i] == two.x[i] && one.v[i] == two.v[i] && one.omega[i] == two.omega[i];
  }
  CHECK(identical);
}
