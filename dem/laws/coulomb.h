// The tangential force of a spring-dashpot contact under Coulomb's limit, shared by the Hertz-Mindlin
// and the linear laws.
//
//   F_t = -k_t xi - gamma_t v_t,   |F_t| <= mu F_n
//
// Two ways of applying the limit, chosen per interaction (`coulomb_cap`):
// - total (default): the whole tangential force, spring and dashpot, is capped, as LAMMPS' granular
//   styles do, so |F_t| <= mu F_n holds at every step. While sliding, F_t = mu F_n F_t/|F_t| and the
//   spring is set to carry all of it, xi = -F_t / k_t. (LAMMPS keeps xi = -(F_t + gamma_t v_t) / k_t
//   instead; with Mindlin's stiffness growing with the overlap that spring, preloaded against the
//   slip at the onset of an impact, turns the friction force forwards for a while: measured on a
//   sliding impact, a tangential impulse of 0.31 mu instead of mu.)
// - liggghts (LIGGGHTS 3.8, EDEM): only the spring is compared with mu F_n; while it slides it is
//   shortened to the limit and the dashpot is off, while it sticks the dashpot is added uncapped, so
//   |F_t| exceeds mu F_n at the onset of sliding (kept for side-by-side benches with LIGGGHTS).
//
// Energy bookkeeping: the integrator's work of a force over a step is the trapezoid of its values at
// the step's ends, so the energy the tangential force takes from the relative motion over the
// displacement d = v_t dt is -(F_prev + F) . d / 2, where F_prev = -k_t xi_prev + dashpot (the kept
// spring of the last step; the dashpot taken at this step's velocity). Less the change of the stored
// 0.5 k_t |xi|^2, that is what the contact dissipated: the dashpot's -dashpot . d while sticking
// (`dissipative`), the rest by sliding (`slip_J`). Exact for a constant k_t without damping, in
// sticking, sliding and the transitions; with damping the dashpot's change over a step adds an O(dt)
// error; Mindlin's k_t, which grows with the overlap, adds the incremental model's own
// non-conservation (docs/physics.md, "Energy balance").
#pragma once

#include <cmath>
#include <cstdint>

#include "dem/laws/contact_state.h"

namespace pavetwin::dem {

enum class CoulombCap : std::uint8_t { total, liggghts };

// Adds the tangential force to `out` and updates the history `shear` (already rotated into the
// tangent plane and incremented by v_t dt). k_t > 0 [N/m], gamma_t >= 0 [N s/m], ft_max = mu F_n [N].
[[gnu::always_inline]] inline void coulomb_tangential(double k_t, double gamma_t, double ft_max, CoulombCap cap, const Vec3& vt,
                                                      double dt_s, bool energy, Vec3& shear, ContactForce& out) {
  const Vec3 spring = -k_t * shear;
  const Vec3 dashpot = -gamma_t * vt;
  const Vec3 shear_loaded = shear;  // for the energy terms
  Vec3 total = spring + dashpot;
  bool slid = false;
  if (cap == CoulombCap::total) {
    const double t2 = total.squaredNorm();
    if (t2 > ft_max * ft_max) {
      total *= ft_max / std::sqrt(t2);
      shear = (-1.0 / k_t) * total;
      slid = true;
    }
  } else {
    const double s2 = spring.squaredNorm();
    if (s2 > ft_max * ft_max) {
      const double scale = ft_max / std::sqrt(s2);
      shear *= scale;
      total = spring * scale;
      slid = true;
    }
  }
  if (slid) {
    out.elastic += total;
  } else {
    out.elastic += spring;
    out.dissipative += dashpot;
  }
  if (!energy) return;
  const double kept2 = shear.squaredNorm();
  const Vec3 d = vt * dt_s;
  const Vec3 prev = shear_loaded - d;  // the kept spring of the last step, in today's tangent plane
  const double taken = -0.5 * (dashpot - k_t * prev + total).dot(d) - 0.5 * k_t * (kept2 - prev.squaredNorm());
  out.slip_J += slid ? taken : taken + dashpot.dot(d);
  out.stored_energy_J += 0.5 * k_t * kept2;
}

}  // namespace pavetwin::dem
