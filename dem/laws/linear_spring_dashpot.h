// Linear spring-dashpot contact (Cundall-Strack): F_n = k_n delta + gamma_n v_n with
// gamma_n = 2 zeta sqrt(k_n m*), zeta = -ln e / sqrt(ln^2 e + pi^2) (exact restitution e for this law);
// tangential spring k_t with history and Coulomb's limit (coulomb.h). Critical time step sqrt(m/k_n) (PHYSICS.md §9).
// Cheaper and easier to reason about than Hertz; use it for scaled-stiffness studies.
#pragma once

#include <cmath>

#include "dem/laws/contact_state.h"
#include "dem/laws/coulomb.h"

namespace pavetwin::dem {

struct LinearParams {
  double k_n_N_m = 0.0;   // normal stiffness [N/m]
  double k_t_N_m = 0.0;   // tangential stiffness [N/m]
  double zeta = 0.0;      // damping ratio [-], applied to normal and tangential
  double friction = 0.0;  // Coulomb mu
  bool tangential = true;
  CoulombCap cap = CoulombCap::total;
};

// Damping ratio giving restitution e for the linear spring-dashpot.
double linear_zeta_for_restitution(double e);

[[gnu::always_inline]] inline ContactForce linear_spring_dashpot(const LinearParams& p, const ContactState& c, Vec3& shear) {
  ContactForce out;
  const Vec3& n = c.normal;
  const double vn = c.v_rel.dot(n);
  const double fn_el = p.k_n_N_m * c.overlap_m;
  double fn_d = 2.0 * p.zeta * std::sqrt(p.k_n_N_m * c.m_eff_kg) * vn;
  if (fn_el + fn_d < 0.0) fn_d = -fn_el;  // no attraction
  out.normal_force_N = fn_el + fn_d;
  out.elastic = -fn_el * n;
  out.dissipative = -fn_d * n;
  out.stored_energy_J = 0.5 * fn_el * c.overlap_m;
  if (!p.tangential) return out;

  const Vec3 vt = c.v_rel - vn * n;
  keep_in_plane(shear, n);
  shear += vt * c.dt_s;
  coulomb_tangential(p.k_t_N_m, 2.0 * p.zeta * std::sqrt(p.k_t_N_m * c.m_eff_kg), p.friction * out.normal_force_N, p.cap, vt,
                     c.dt_s, c.energy, shear, out);
  return out;
}

}  // namespace pavetwin::dem
