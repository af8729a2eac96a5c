// Normal impacts against Hertz theory: peak force, peak overlap and contact time of sphere-sphere
// and sphere-wall impacts; restitution; convergence with the time step (impacts: hertz_impact.h).
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "dem/laws/hertz_mindlin.h"
#include "dem_fixtures.h"
#include "hertz_impact.h"

using namespace pavetwin;
using namespace pavetwin::dem;


TEST_CASE("hertz: sphere-sphere impact matches peak force, overlap and contact time", "[dem][hertz]") {
  const double r = 0.01, v = 1.0;
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const auto mat = test::sphere_material();
  const test::HertzTheory th = test::hertz_theory(0.5 * m, 0.5 * r, effective_youngs_modulus(mat, mat), v);
  const test::Impact im = test::run_impact(false, v, test::elastic_frictionless(), th.contact_time / 400);
  CHECK(im.peak_overlap == Approx(th.peak_overlap).epsilon(0.01));
  CHECK(im.peak_force == Approx(th.peak_force).epsilon(0.01));
  CHECK(im.contact_time == Approx(th.contact_time).epsilon(0.01));
  CHECK(im.rebound_speed == Approx(v).epsilon(1e-4));
}

TEST_CASE("hertz: sphere-wall impact matches peak force, overlap and contact time", "[dem][hertz]") {
  const double r = 0.01, v = 2.0;
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const test::HertzTheory th = test::hertz_theory(m, r, effective_youngs_modulus(test::sphere_material(), test::wall_material()), v);
  const test::Impact im = test::run_impact(true, v, test::elastic_frictionless(), th.contact_time / 400);
  CHECK(im.peak_overlap == Approx(th.peak_overlap).epsilon(0.01));
  CHECK(im.peak_force == Approx(th.peak_force).epsilon(0.01));
  CHECK(im.contact_time == Approx(th.contact_time).epsilon(0.01));
}

TEST_CASE("hertz: the set restitution is recovered within 1 % over 0.1-0.9", "[dem][hertz]") {
  for (const double e : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    InteractionSpec spec = test::elastic_frictionless();
    spec.restitution = e;
    for (const bool wall : {false, true}) {
      const double v = 1.5;
      const test::Impact im = test::run_impact(wall, v, spec, 2e-7);
      INFO("e = " << e << (wall ? " (wall)" : " (pair)"));
      CHECK(im.rebound_speed / v == Approx(e).epsilon(0.01));
    }
  }
}

TEST_CASE("hertz: the restitution does not depend on the impact speed", "[dem][hertz]") {
  InteractionSpec spec = test::elastic_frictionless();
  spec.restitution = 0.5;
  const double slow = test::run_impact(true, 0.2, spec, 4e-7).rebound_speed / 0.2;
  const double fast = test::run_impact(true, 5.0, spec, 1e-7).rebound_speed / 5.0;
  CHECK(slow == Approx(fast).epsilon(0.01));
}

TEST_CASE("hertz: LIGGGHTS' damping formula is kept for comparisons and differs from exact", "[dem][hertz]") {
  // For e = 0.5 the linear-spring formula gives a Hertz restitution near 0.55, not 0.5.
  const double eta_l = liggghts_eta_for_restitution(0.5);
  const double eta_x = hertz_eta_for_restitution(0.5);
  CHECK(hertz_restitution_for_eta(eta_x) == Approx(0.5).epsilon(1e-4));
  CHECK(hertz_restitution_for_eta(eta_l) > 0.51);
  CHECK(hertz_restitution_for_eta(0.0) == Approx(1.0).epsilon(1e-4));
}

namespace {
// Height of a sphere dropped onto a wall at speed v, read at a fixed time after the impact.
double height_after_impact(double e, double v, double dt, double t_end) {
  InteractionSpec spec = test::elastic_frictionless();
  spec.restitution = e;
  const double r = 0.01;
  Particles p;
  p.add(Vec3(0, 0, r + 0.25 * v * t_end), r, 2500.0, 0, Vec3(0, 0, -v));
  Wall w;
  w.material = 1;
  System s(test::model_with(spec), std::move(p), {w}, test::options(dt));
  const auto steps = static_cast<long long>(std::llround(t_end / dt));
  s.run(steps);
  return s.particles().x[0].z();
}
}  // namespace

TEST_CASE("hertz: halving the time step converges at the scheme's order", "[dem][hertz]") {
  // Velocity Verlet: second order for the elastic contact. The damping force uses the half-step
  // velocity (as LIGGGHTS does), which makes the damped contact at least first order (measured
  // 1.6: the error of the half-step velocity meets the delta^(1/4) damping near the contact's ends).
  const double r = 0.01, v = 1.0;
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const test::HertzTheory th = test::hertz_theory(m, r, effective_youngs_modulus(test::sphere_material(), test::wall_material()), v);
  const double t_end = 8.0 * th.contact_time;
  for (const double e : {1.0, 0.5}) {
    const double ref = height_after_impact(e, v, th.contact_time / 12800, t_end);
    double errs[3];
    for (int k = 0; k < 3; ++k) {
      errs[k] = std::abs(height_after_impact(e, v, th.contact_time / (50.0 * std::pow(2.0, k)), t_end) - ref);
    }
    const double order1 = std::log2(errs[0] / errs[1]);
    const double order2 = std::log2(errs[1] / errs[2]);
    INFO("e = " << e << ": errors " << errs[0] << " " << errs[1] << " " << errs[2]);
    if (e == 1.0) {
      CHECK(order1 == Approx(2.0).margin(0.3));
      CHECK(order2 == Approx(2.0).margin(0.3));
    } else {
      CHECK(order1 > 0.9);
      CHECK(order2 > 0.9);
    }
  }
}
