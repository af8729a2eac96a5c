// Time-step checks, random insertion, and poured packings against known solid fractions.
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "common/errors.h"
#include "dem/insertion.h"
#include "dem/time_step.h"
#include "dem_fixtures.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using Catch::Matchers::Contains;

TEST_CASE("time step: Rayleigh step, and a step above the critical one is refused", "[dem][timestep]") {
  const Material glass = test::sphere_material();
  // pi r sqrt(rho/G) / (0.1631 nu + 0.8766) for r = 1 mm glass.
  const double expected = std::numbers::pi * 1e-3 * std::sqrt(2500.0 / glass.shear_modulus_Pa()) / (0.1631 * 0.25 + 0.8766);
  CHECK(rayleigh_time_step(1e-3, 2500.0, glass) == Approx(expected));
  Particles p;
  p.add(Vec3::Zero(), 1e-3, 2500.0, 0);
  p.add(Vec3(0.01, 0, 0), 5e-3, 2500.0, 0);
  const auto crit = critical_time_step(p, test::model_with(test::elastic_frictionless()), {});
  CHECK(crit.dt_s == Approx(expected));
  CHECK_THAT(crit.limited_by, Contains("Rayleigh") && Contains("glass"));
  CHECK(check_time_step(0.5 * expected, crit, false) == Approx(0.5));
  CHECK_THROWS_WITH(check_time_step(2 * expected, crit, false), Contains("critical") && Contains("force_time_step"));
  CHECK(check_time_step(2 * expected, crit, true) == Approx(2.0));
  InteractionSpec lin;
  lin.normal = "linear";
  lin.tangential = "none";
  lin.k_n_N_m = 1e4;
  const auto crit_lin = critical_time_step(p, test::model_with(lin), {});
  CHECK(crit_lin.dt_s == Approx(std::sqrt(p.mass[0] / 1e4)));
}

TEST_CASE("insertion: spheres do not overlap and stay inside the region", "[dem][insertion]") {
  std::vector<double> radii;
  for (int i = 0; i < 500; ++i) radii.push_back(i % 10 == 0 ? 0.01 : 0.002);
  InsertionRegion cyl;
  cyl.shape = InsertionRegion::Shape::cylinder;
  cyl.radius_m = 0.075;
  cyl.lo = Vec3(0, 0, 0);
  cyl.hi = Vec3(0, 0, 0.1);
  const auto x = insert_random(cyl, radii, 42);
  double worst = 1.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    CHECK(std::hypot(x[i].x(), x[i].y()) <= 0.075 - radii[i] + 1e-12);
    CHECK(x[i].z() >= radii[i] - 1e-12);
    for (std::size_t j = i + 1; j < x.size(); ++j) worst = std::min(worst, (x[i] - x[j]).norm() / (radii[i] + radii[j]));
  }
  CHECK(worst >= 1.0);
  // Deterministic for a seed.
  CHECK(insert_random(cyl, radii, 42) == x);
  InsertionRegion tiny;
  tiny.hi = Vec3(0.01, 0.01, 0.01);
  CHECK_THROWS_WITH(insert_random(tiny, std::vector<double>(100, 0.002), 1), Contains("larger"));
}

TEST_CASE("packing: poured monodisperse spheres settle to a solid fraction of 0.58-0.64", "[dem][packing][slow]") {
  // Soft spheres (stiffness scaled down: the packing depends on friction, not on stiffness, while
  // overlaps stay below 1e-3 of a radius) poured into a box of 15 x 15 diameters.
  const double r = 0.002, side = 0.06;
  Material soft{"soft", 2500.0, 10e6, 0.25};
  ContactModel model({soft, test::wall_material()});
  InteractionSpec spec;
  spec.restitution = 0.3;
  spec.friction = 0.3;
  spec.rolling = "constant_torque";  // without it spheres roll on the surface for seconds
  spec.rolling_friction = 0.01;
  model.set(0, 0, make_pair_law(spec, soft, soft, "test"));
  model.set(0, 1, make_pair_law(spec, soft, model.materials()[1], "test"));
  InsertionRegion box;
  box.hi = Vec3(side, side, 0.2);
  const std::vector<double> radii(4000, r);
  const auto x = insert_random(box, radii, 5);
  Particles p;
  for (const auto& c : x) p.add(c, r, 2500.0, 0);
  const std::vector<Wall> walls = test::box_walls(side, true);
  SystemOptions o;
  // 0.2 of the Rayleigh step: at 0.3 the frictional rotation modes of the densely loaded, strongly
  // damped bottom layers keep jiggling (measured: 80 of 4000 spheres above 1 cm/s after 3 s).
  o.dt_s = 0.2 * critical_time_step(p, model, walls).dt_s;
  System s(std::move(model), std::move(p), walls, o);
  SettleOptions so;
  so.max_time_s = 3.0;
  so.kinetic_ratio = 1e-4;
  const auto result = settle(s, so);
  INFO("kinetic ratio " << result.kinetic_ratio);
  REQUIRE(result.settled);
  // Solid fraction in the core: 3 diameters from the side walls and the floor, below the surface.
  double top = 0.0;
  for (const auto& c : s.particles().x) top = std::max(top, c.z());
  const double m = 6 * r;
  const Vec3 lo(m, m, m), hi(side - m, side - m, top - m);
  long inside = 0;
  for (const auto& c : s.particles().x) inside += (c.array() >= lo.array()).all() && (c.array() <= hi.array()).all();
  const double fraction = inside * 4.0 / 3.0 * std::numbers::pi * r * r * r / (hi - lo).prod();
  INFO("solid fraction " << fraction << " after " << result.time_s << " s; top " << top << " m, core " << lo.transpose() << " to " << hi.transpose());
  CHECK(fraction > 0.58);
  CHECK(fraction < 0.64);
}
