// Constant directional torque rolling resistance (EDEM's standard rolling friction, LIGGGHTS' "cdt"):
//   M_r = -mu_r F_n R* w / |w|,  w = rolling part of omega_i - omega_j (torsion excluded).
// The torque is limited so that it stops the relative rolling within the step instead of reversing
// it (the bare model chatters at rest). No history.
#pragma once

#include <algorithm>
#include <cmath>

#include "dem/laws/contact_state.h"

namespace pavetwin::dem {

[[gnu::always_inline]] inline Vec3 rolling_resistance_torque(double mu_r, double normal_force_N, const ContactState& c) {
  const Vec3 w = c.omega_rel - c.omega_rel.dot(c.normal) * c.normal;
  const double w2 = w.squaredNorm();
  if (w2 <= 0.0 || mu_r <= 0.0) return Vec3::Zero();
  const double m = mu_r * normal_force_N * c.r_eff_m;
  // The torque that stops the rolling within the step is |w| / ((1/I_i + 1/I_j) dt); compared in
  // squares, so that the limited torque needs no square root.
  const double stop = c.inv_inertia_sum * c.dt_s;
  if (c.inv_inertia_sum > 0.0 && m * m * stop * stop >= w2) return -w / stop;
  return -(m / std::sqrt(w2)) * w;
}

}  // namespace pavetwin::dem
