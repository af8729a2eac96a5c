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
// Energy bookkeeping: `elastic` is the spring force as loaded this step (before the limit), whose work
// the stored energy accounts; `dissipative` is the rest of the force (the dashpot and the limit's
// correction); `slip_J` is the spring energy the slip took out (0.5 k_t (|xi_loaded|^2 - |xi|^2)).
#pragma once

#include <cmath>
#include <cstdint>

#include "dem/laws/contact_state.h"

namespace pavetwin::dem {

enum class CoulombCap : std::uint8_t { total, liggghts };

// Adds the tangential force to `out` and updates the history `shear` (already rotated into the
// tangent plane and incremented by v_t dt). k_t > 0 [N/m], gamma_t >= 0 [N s/m], ft_max = mu F_n [N].
[[gnu::always_inline]] inline void coulomb_tangential(double k_t, double gamma_t, double ft_max, CoulombCap cap, const Vec3& vt,
                                                      Vec3& shear, ContactForce& out) {
  const Vec3 spring = -k_t * shear;
  const Vec3 dashpot = -gamma_t * vt;
  const double loaded2 = shear.squaredNorm();
  Vec3 total = spring + dashpot;
  if (cap == CoulombCap::total) {
    const double t2 = total.squaredNorm();
    if (t2 > ft_max * ft_max) {
      total *= ft_max / std::sqrt(t2);
      shear = total / -k_t;
    }
  } else {
    const double s2 = spring.squaredNorm();
    if (s2 > ft_max * ft_max) {
      const double scale = ft_max / std::sqrt(s2);
      shear *= scale;
      total = spring * scale;
    }
  }
  const double kept2 = shear.squaredNorm();
  out.elastic += spring;
  out.dissipative += total - spring;
  out.slip_J += 0.5 * k_t * (loaded2 - kept2);
  out.stored_energy_J += 0.5 * k_t * kept2;
}

}  // namespace pavetwin::dem
