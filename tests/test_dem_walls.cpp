// Walls: the geometry of plane, cylinder and drum contacts, moving and rotating walls, and the
// forces recorded on them.
#include <cmath>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

#include "dem/walls.h"
#include "dem_fixtures.h"

using namespace pavetwin;
using namespace pavetwin::dem;

TEST_CASE("walls: contact geometry of plane, cylinder and drum", "[dem][walls]") {
  WallTouch t;
  Wall plane;
  plane.point = Vec3(0, 0, 1);
  plane.axis = Vec3(0, 0, 1);
  REQUIRE(touch_wall(plane, Vec3(3, 4, 1.5), 0.6, 0.0, t));
  CHECK(t.overlap_m == Approx(0.1));
  CHECK(t.normal.isApprox(Vec3(0, 0, -1)));
  CHECK(t.point.isApprox(Vec3(3, 4, 1)));
  CHECK_FALSE(touch_wall(plane, Vec3(0, 0, 2), 0.5, 0.0, t));
  CHECK(touch_wall(plane, Vec3(0, 0, 2), 0.5, 0.6, t));  // within range

  Wall mould;
  mould.shape = WallShape::cylinder;
  mould.radius_m = 0.075;
  REQUIRE(touch_wall(mould, Vec3(0.07, 0, 0.5), 0.006, 0.0, t));
  CHECK(t.overlap_m == Approx(0.001));
  CHECK(t.normal.isApprox(Vec3(1, 0, 0)));
  CHECK(t.point.isApprox(Vec3(0.075, 0, 0.5)));

  Wall drum;
  drum.shape = WallShape::drum;
  drum.point = Vec3(0, 0, 0.7);
  drum.axis = Vec3(0, 1, 0);
  drum.radius_m = 0.61;
  drum.half_length_m = 0.1;
  REQUIRE(touch_wall(drum, Vec3(0, 0.05, 0.7 - 0.61 - 0.004), 0.005, 0.0, t));
  CHECK(t.overlap_m == Approx(0.001));
  CHECK(t.normal.isApprox(Vec3(0, 0, 1)));
  CHECK_FALSE(touch_wall(drum, Vec3(0, 0.15, 0.7 - 0.61 - 0.004), 0.005, 0.0, t));  // beyond its width
  // Below the edge of its width, outside the radius: the drum reaches a sphere within range, not one just beyond.
  const double below_rim = 0.7 - 0.61 - 0.005 - 0.002;  // 2 mm beyond a 5 mm sphere's reach, radially
  REQUIRE(touch_wall(drum, Vec3(0, 0.1, below_rim), 0.005, 0.0021, t));
  CHECK(t.overlap_m == Approx(-0.002));
  CHECK(t.point.isApprox(Vec3(0, 0.1, 0.7 - 0.61)));
  CHECK_FALSE(touch_wall(drum, Vec3(0, 0.1, below_rim), 0.005, 0.0019, t));
  CHECK_FALSE(touch_wall(drum, Vec3(0, 0.05, below_rim - 0.5), 0.005, 0.0021, t));  // far below the face
}

TEST_CASE("walls: a sphere resting on a floor loads it with its weight", "[dem][walls]") {
  InteractionSpec spec;
  spec.restitution = 0.3;
  spec.friction = 0.5;
  Particles p;
  p.add(Vec3(0, 0, 0.0101), 0.01, 2500, 0);
  Wall floor;
  floor.material = 1;
  System s(test::model_with(spec), p, {floor}, test::options(2e-6, true));
  s.run(100000);
  CHECK(s.walls()[0].force.z() == Approx(-s.particles().mass[0] * 9.81).epsilon(1e-4));
  CHECK(s.walls()[0].force.head<2>().norm() < 1e-9);
}

TEST_CASE("walls: a sphere under a rotating drum rolls at the drum's rim speed", "[dem][walls]") {
  // A sphere pressed between a floor and a drum spinning about a horizontal axis is driven by the
  // drum; with no slip at the drum and a floor it rolls on, its centre moves at half the rim speed.
  InteractionSpec spec;
  spec.restitution = 0.5;
  spec.friction = 0.9;
  Particles p;
  const double r = 0.01;
  p.add(Vec3(0, 0, r), r, 2500, 0);
  Wall floor;
  floor.material = 1;
  Wall drum;
  drum.shape = WallShape::drum;
  drum.material = 1;
  drum.axis = Vec3(0, 1, 0);
  drum.radius_m = 0.3;
  drum.point = Vec3(0, 0, 2 * r + 0.3 - 2e-5);
  drum.half_length_m = 0.05;
  const double w = 1.0;  // rad/s about +y: the rim's bottom moves along -x
  drum.omega = Vec3(0, w, 0);
  System s(test::model_with(spec), p, {floor, drum}, test::options(2e-6, false));
  double max_torque = 0.0;
  for (int k = 0; k < 500; ++k) {
    s.run(100);
    max_torque = std::max(max_torque, std::abs(s.walls()[1].torque.y()));
  }
  const double rim = w * drum.radius_m;
  CHECK(s.particles().v[0].x() == Approx(-0.5 * rim).epsilon(0.02));
  // The sphere's friction resists the drum's spin: a torque against +y on the drum.
  CHECK(max_torque > 0.0);
}

TEST_CASE("walls: a wall that moves onto a sphere at rest meets it, though the sphere was out of its reach at the list's build",
          "[dem][walls]") {
  // The owner pass skips a wall a sphere could not reach at the neighbour list's build, and finds
  // the near spheres again once the wall may have moved by half the skin. Here nothing moves the
  // sphere, so the list is never rebuilt: only that check lets the wall push it.
  InteractionSpec spec;
  spec.restitution = 0.5;
  Particles p;
  const double r = 0.01;
  p.add(Vec3(0, 0, 0), r, 2500, 0);
  Wall pusher;
  pusher.material = 1;
  pusher.point = Vec3(-r - 0.04, 0, 0);  // 40 mm away, 20 skins
  pusher.axis = Vec3(1, 0, 0);
  pusher.velocity = Vec3(1, 0, 0);
  Wall floor;  // a static wall far below, skipped throughout
  floor.material = 1;
  floor.point = Vec3(0, 0, -0.5);
  System s(test::model_with(spec), p, {floor, pusher}, test::options(2e-6, false));
  s.run(19000);  // 38 ms: the wall is still 2 mm short of the sphere
  CHECK(s.particles().v[0].norm() == 0.0);
  s.run(6000);  // 12 ms more: it has met the sphere and thrown it ahead (1 + e of its speed)
  CHECK(s.particles().v[0].x() == Approx(1.5).epsilon(0.05));
  CHECK(std::abs(s.particles().v[0].z()) < 1e-12);
}

TEST_CASE("walls: a sphere past a mould's open end that slides in meets the wall before the list is rebuilt", "[dem][walls]") {
  // Past the end of a mould of finite length a sphere touches nothing, however close to the wall's
  // radius it is; it must still count as near, or it would pass through the wall until the list's
  // next build. The sphere moves 0.4 mm (less than the half skin, 0.5 mm: no rebuild) and its centre
  // crosses the end 0.2 mm in, where it overlaps the wall by 0.1 mm.
  InteractionSpec spec = test::elastic_frictionless();
  Particles p;
  const double r = 0.005, R = 0.05;
  p.add(Vec3(R - r + 1e-4, 0, 0.05 + 2e-4), r, 2500, 0);
  p.v[0] = Vec3(0, 0, -0.1);
  Wall mould;
  mould.shape = WallShape::cylinder;
  mould.material = 1;
  mould.radius_m = R;
  mould.half_length_m = 0.05;
  SystemOptions o = test::options(1e-6, false);
  o.skin_m = 0.001;
  System s(test::model_with(spec), p, {mould}, o);
  s.run(4000);  // 4 ms, 0.4 mm
  CHECK(s.particles().v[0].x() < -1e-3);  // pushed back towards the axis
}

TEST_CASE("walls: the bound on how far a moved wall's distances shift holds for planes, moulds and drums", "[dem][walls]") {
  // geometry_shift_bound_m lets the owner pass keep skipping a moving wall: for rigid moves (a
  // translation and a rotation, as the gyrating mould, the servo ram and the rolling drum make), no
  // centre within the extent may see the wall's distance change by more than the bound.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random_unit = [&] {
    Vec3 v;
    do v = Vec3(u(rng), u(rng), u(rng));
    while (v.norm() < 0.1 || v.norm() > 1.0);
    return Vec3(v.normalized());
  };
  const double extent = 0.15;
  double tightest = 0.0;  // the largest observed shift over its bound
  for (WallShape shape : {WallShape::plane, WallShape::cylinder, WallShape::drum}) {
    for (int move = 0; move < 200; ++move) {
      Wall from;
      from.shape = shape;
      from.point = 0.05 * Vec3(u(rng), u(rng), u(rng));
      from.axis = random_unit();
      from.radius_m = shape == WallShape::plane ? 0.0 : 0.08;
      from.half_length_m = shape == WallShape::drum ? 0.05 : std::numeric_limits<double>::infinity();
      Wall to = from;
      const Eigen::AngleAxisd turn(0.05 * std::abs(u(rng)), random_unit());
      to.axis = turn * from.axis;
      to.point = from.point + 0.003 * Vec3(u(rng), u(rng), u(rng));
      const double bound = geometry_shift_bound_m(geometry_of(from), geometry_of(to), extent);
      for (int k = 0; k < 50; ++k) {
        const Vec3 x = from.point + extent * std::abs(u(rng)) * random_unit();
        WallTouch before, after;
        // A range wide enough that every centre reports its distance.
        REQUIRE(touch_wall(from, x, 0.005, 10.0, before));
        REQUIRE(touch_wall(to, x, 0.005, 10.0, after));
        // Capped at the radius: with its centre inside a drum a sphere's overlap is not a distance.
        const double shift = std::abs(std::min(after.overlap_m, 0.005) - std::min(before.overlap_m, 0.005));
        CHECK(shift <= bound + 1e-12);
        tightest = std::max(tightest, shift / bound);
      }
    }
  }
  CHECK(tightest > 0.5);  // a bound, not an arbitrarily loose one
  Wall plane;
  const WallGeometry at = geometry_of(plane);
  CHECK(geometry_shift_bound_m(at, at, extent) == 0.0);
  Wall lowered = plane;
  lowered.point.z() -= 0.001;
  CHECK(geometry_shift_bound_m(at, geometry_of(lowered), extent) == Approx(0.001));
  Wall wider = plane;
  wider.radius_m = 0.01;
  CHECK(std::isinf(geometry_shift_bound_m(at, geometry_of(wider), extent)));
}
