// Normal impacts against Hertz theory: peak force, peak overlap and contact time of sphere-sphere
// and sphere-wall impacts; restitution; convergence with the time step.
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "dem/laws/hertz_mindlin.h"
#include "dem_fixtures.h"

using namespace pavetwin;
using namespace pavetwin::dem;

namespace {

struct Impact {
  double peak_force = 0.0;
  double peak_overlap = 0.0;
  double contact_time = 0.0;
  double rebound_speed = 0.0;  // relative
};

// Two equal spheres approaching head-on at relative speed v, or one sphere onto a wall at v.
Impact run_impact(bool wall, double v, const InteractionSpec& spec, double dt) {
  const double r = 0.01;
  Particles p;
  std::vector<Wall> walls;
  if (wall) {
    p.add(Vec3(0, 0, r * 1.0001), r, 2500.0, 0, Vec3(0, 0, -v));
    Wall w;
    w.material = 1;
    walls.push_back(w);
  } else {
    p.add(Vec3(-r * 1.0001, 0, 0), r, 2500.0, 0, Vec3(0.5 * v, 0, 0));
    p.add(Vec3(r * 1.0001, 0, 0), r, 2500.0, 0, Vec3(-0.5 * v, 0, 0));
  }
  System s(test::model_with(spec), std::move(p), std::move(walls), test::options(dt));
  Impact out;
  bool started = false;
  double t_start = 0.0;
  for (long long step = 0; step < 10'000'000; ++step) {
    s.step();
    const auto& q = s.particles();
    const double overlap = wall ? r - q.x[0].z() : 2 * r - (q.x[1] - q.x[0]).norm();
    const double force = q.force[0].norm();
    if (overlap > 0 && !started) {
      started = true;
      // Interpolated start of the contact.
      t_start = s.time_s() - overlap / v;
    }
    if (started) {
      out.peak_force = std::max(out.peak_force, force);
      out.peak_overlap = std::max(out.peak_overlap, overlap);
      if (overlap <= 0) {
        const double rel = wall ? q.v[0].z() : q.v[1].x() - q.v[0].x();
        out.rebound_speed = std::abs(rel);
        // Interpolated end of the contact.
        out.contact_time = s.time_s() + overlap / out.rebound_speed - t_start;
        break;
      }
    }
  }
  return out;
}

struct HertzTheory {
  double peak_overlap, peak_force, contact_time;
};

HertzTheory theory(double m_eff, double r_eff, double e_eff, double v) {
  const double k = 4.0 / 3.0 * e_eff * std::sqrt(r_eff);
  const double dmax = std::pow(15.0 * m_eff * v * v / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
  // t_c = (2 dmax / v) * integral_0^1 (1 - x^2.5)^-1/2 dx = (2 dmax / v) (2/5) B(2/5, 1/2)
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return {dmax, k * std::pow(dmax, 1.5), 2.0 * dmax / v * integral};
}

}  // namespace

TEST_CASE("hertz: sphere-sphere impact matches peak force, overlap and contact time", "[dem][hertz]") {
  const double r = 0.01, v = 1.0;
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const auto mat = test::sphere_material();
  const HertzTheory th = theory(0.5 * m, 0.5 * r, effective_youngs_modulus(mat, mat), v);
  const Impact im = run_impact(false, v, test::elastic_frictionless(), th.contact_time / 400);
  CHECK(im.peak_overlap == Approx(th.peak_overlap).epsilon(0.01));
  CHECK(im.peak_force == Approx(th.peak_force).epsilon(0.01));
  CHECK(im.contact_time == Approx(th.contact_time).epsilon(0.01));
  CHECK(im.rebound_speed == Approx(v).epsilon(1e-4));
}

TEST_CASE("hertz: sphere-wall impact matches peak force, overlap and contact time", "[dem][hertz]") {
  const double r = 0.01, v = 2.0;
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const HertzTheory th = theory(m, r, effective_youngs_modulus(test::sphere_material(), test::wall_material()), v);
  const Impact im = run_impact(true, v, test::elastic_frictionless(), th.contact_time / 400);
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
      const Impact im = run_impact(wall, v, spec, 2e-7);
      INFO("e = " << e << (wall ? " (wall)" : " (pair)"));
      CHECK(im.rebound_speed / v == Approx(e).epsilon(0.01));
    }
  }
}

TEST_CASE("hertz: the restitution does not depend on the impact speed", "[dem][hertz]") {
  InteractionSpec spec = test::elastic_frictionless();
  spec.restitution = 0.5;
  const double slow = run_impact(true, 0.2, spec, 4e-7).rebound_speed / 0.2;
  const double fast = run_impact(true, 5.0, spec, 1e-7).rebound_speed / 5.0;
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
  const HertzTheory th = theory(m, r, effective_youngs_modulus(test::sphere_material(), test::wall_material()), v);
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
