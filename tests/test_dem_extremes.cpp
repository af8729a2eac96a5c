// Degenerate and extreme inputs of the DEM engine: no particles, one, all in one cell, a particle
// leaving the domain, a huge size ratio, a blown-up run, and bad particles.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "common/errors.h"
#include "dem_fixtures.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using Catch::Matchers::Contains;

TEST_CASE("extremes: zero and one particle run", "[dem][extremes]") {
  System none(test::model_with(test::elastic_frictionless()), Particles{}, test::box_walls(0.1), test::options(1e-6, true));
  none.run(100);
  CHECK(none.step_count() == 100);
  CHECK(none.energy().kinetic == 0.0);
  Particles one;
  one.add(Vec3(0.05, 0.05, 0.05), 0.005, 2500, 0);
  System s(test::model_with(test::elastic_frictionless()), one, {}, test::options(1e-4, true));
  s.run(1000);
  // Free fall: z = z0 - g t^2 / 2 exactly for velocity Verlet.
  CHECK(s.particles().x[0].z() == Approx(0.05 - 0.5 * 9.81 * 0.1 * 0.1).epsilon(1e-12));
}

TEST_CASE("extremes: a particle leaving the domain keeps the others' neighbour search bounded", "[dem][extremes]") {
  Particles p;
  for (int i = 0; i < 600; ++i) p.add(Vec3(0.01 * (i % 10), 0.01 * ((i / 10) % 10), 0.01 * (i / 100)), 0.004, 2500, 0);
  p.v[0] = Vec3(1e4, 0, 0);  // 10 km/s away
  System s(test::model_with(test::elastic_frictionless()), p, {}, test::options(1e-5, false));
  s.run(2000);
  CHECK(s.particles().x[s.slot_of(0)].x() > 100.0);
  CHECK(s.neighbors().pair_count() < 10000);
}

TEST_CASE("extremes: size ratio 100 and all particles in one cell", "[dem][extremes]") {
  InteractionSpec spec;
  spec.restitution = 0.5;
  spec.friction = 0.5;
  Particles p;
  p.add(Vec3(0, 0, 0.1), 0.1, 2500, 0);  // a boulder resting on the floor, r = 100 mm
  // 50 grains of r = 1 mm (ratio 100) in a small stack just above its top: all in the boulder's cell.
  for (int i = 0; i < 50; ++i) {
    p.add(Vec3(-0.0042 + 0.0021 * (i % 5), -0.0042 + 0.0021 * ((i / 5) % 5), 0.2012 + 0.0021 * (i / 25)), 0.001, 2500, 0);
  }
  Wall floor;
  floor.material = 1;
  System s(test::model_with(spec), p, {floor}, test::options(5e-7, true));
  s.run(40000);
  for (const auto& x : s.particles().x) CHECK(x.allFinite());
  CHECK(s.contact_count() > 0);
}

TEST_CASE("extremes: a forced step far above the critical one stops with the particle and the step", "[dem][extremes]") {
  Particles p;
  p.add(Vec3(0, 0, 0.0099), 0.01, 2500, 0, Vec3(0, 0, -10));
  Wall floor;
  floor.material = 1;
  System s(test::model_with(test::elastic_frictionless()), p, {floor}, test::options(1e-3, true));
  CHECK_THROWS_WITH(s.run(100000), Contains("particle 0") && Contains("at step") && Contains("time step"));
}

TEST_CASE("extremes: non-positive, NaN radii and non-finite positions are refused", "[dem][extremes]") {
  const auto model = test::model_with(test::elastic_frictionless());
  Particles neg;
  neg.add(Vec3::Zero(), 0.01, 2500, 0);
  neg.radius[0] = -0.01;
  CHECK_THROWS_WITH(System(model, neg, {}, test::options(1e-6)), Contains("particle 0") && Contains("radius"));
  Particles nan;
  nan.add(Vec3::Zero(), 0.01, 2500, 0);
  nan.radius[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(System(model, nan, {}, test::options(1e-6)), Contains("radius"));
  Particles far;
  far.add(Vec3(std::numeric_limits<double>::infinity(), 0, 0), 0.01, 2500, 0);
  CHECK_THROWS_WITH(System(model, far, {}, test::options(1e-6)), Contains("non-finite"));
  CHECK_THROWS_WITH(System(model, Particles{}, {}, test::options(0.0)), Contains("time step"));
}

TEST_CASE("extremes: spheres spawned overlapping by half a radius separate without exploding", "[dem][extremes]") {
  InteractionSpec spec;
  spec.restitution = 0.3;
  spec.friction = 0.5;
  Particles p;
  const double r = 0.005;
  p.add(Vec3(0, 0, 0), r, 2500, 0);
  p.add(Vec3(1.5 * r, 0, 0), r, 2500, 0);  // overlap 0.5 r
  System s(test::model_with(spec), p, {}, test::options(1e-7, false));
  s.run(20000);
  const double speed = (s.particles().v[1] - s.particles().v[0]).norm();
  // Bounded by the stored elastic energy released: v <= sqrt(2 E / m*).
  const double m = s.particles().mass[0];
  const double e_eff = effective_youngs_modulus(test::sphere_material(), test::sphere_material());
  const double stored = 8.0 / 15.0 * e_eff * std::sqrt(0.5 * r) * std::pow(0.5 * r, 2.5);
  CHECK(speed <= std::sqrt(2 * stored / (0.5 * m)) * 1.001);
  CHECK((s.particles().x[1] - s.particles().x[0]).norm() > 2 * r);
}
