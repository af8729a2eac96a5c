// A normal impact of two equal spheres (radius 10 mm) or of one sphere on a wall, run in the DEM, and
// Hertz's theory of it (peak overlap and force, contact time), for the Hertz and stability tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "dem_fixtures.h"

namespace pavetwin::test {

struct Impact {
  double peak_force = 0.0;
  double peak_overlap = 0.0;
  double contact_time = 0.0;
  double rebound_speed = 0.0;  // relative
};

// Two equal spheres approaching head-on at relative speed v, or one sphere onto a wall at v.
inline Impact run_impact(bool wall, double v, const dem::InteractionSpec& spec, double dt, const dem::Material& spheres = sphere_material()) {
  using namespace dem;
  const double r = 0.01;
  const double rho = spheres.density_kg_m3;
  Particles p;
  std::vector<Wall> walls;
  if (wall) {
    p.add(Vec3(0, 0, r * 1.0001), r, rho, 0, Vec3(0, 0, -v));
    Wall w;
    w.material = 1;
    walls.push_back(w);
  } else {
    p.add(Vec3(-r * 1.0001, 0, 0), r, rho, 0, Vec3(0.5 * v, 0, 0));
    p.add(Vec3(r * 1.0001, 0, 0), r, rho, 0, Vec3(-0.5 * v, 0, 0));
  }
  System s(model_with(spec, spheres), std::move(p), std::move(walls), options(dt));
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

inline HertzTheory hertz_theory(double m_eff, double r_eff, double e_eff, double v) {
  const double k = 4.0 / 3.0 * e_eff * std::sqrt(r_eff);
  const double dmax = std::pow(15.0 * m_eff * v * v / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
  // t_c = (2 dmax / v) * integral_0^1 (1 - x^2.5)^-1/2 dx = (2 dmax / v) (2/5) B(2/5, 1/2)
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return {dmax, k * std::pow(dmax, 1.5), 2.0 * dmax / v * integral};
}


}  // namespace pavetwin::test
