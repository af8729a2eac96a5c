// Hertz normal contact with Mindlin no-slip tangential stiffness, tangential history, Coulomb cap
// and restitution-based viscous damping, as EDEM and LIGGGHTS define them:
//   S_n = 2 E* sqrt(R* delta),  F_n = (2/3) S_n delta = (4/3) E* sqrt(R*) delta^(3/2)
//   S_t = 8 G* sqrt(R* delta),  F_t = -S_t xi  (xi: accumulated tangential displacement)
//   damping  F_nd = -eta_n sqrt(S_n m*) v_n,  F_td = -eta_t sqrt(S_t m*) v_t
//   Coulomb  |F_t| <= mu F_n on the total tangential force (or LIGGGHTS' spring-only cap), see coulomb.h
// The repulsive normal force is never negative (no attraction of unbonded contacts).
// eta from the restitution e: LIGGGHTS/EDEM use eta = -2 sqrt(5/6) ln e / sqrt(ln^2 e + pi^2), which
// is exact only for a linear spring; hertz_eta_for_restitution() solves the Hertz case exactly.
// Not for bonded contacts (EVCM bonds are their own law).
#pragma once

#include <cmath>

#include "dem/laws/contact_state.h"
#include "dem/laws/coulomb.h"

namespace pavetwin::dem {

struct HertzMindlinParams {
  double E_eff_Pa = 0.0;    // E*, eq. 11
  double G_eff_Pa = 0.0;    // G*, eq. 12
  double eta_n = 0.0;       // normal damping factor [-]
  double eta_t = 0.0;       // tangential damping factor [-]
  double friction = 0.0;    // Coulomb mu [-]; 0 with tangential off
  bool tangential = true;   // false: frictionless (no history touched)
  CoulombCap cap = CoulombCap::total;
  // sqrt(S_t / S_n) = sqrt(4 G* / E*), so the tangential damping needs no square root of its own.
  double sqrt_st_over_sn = 0.0;
};

// Damping factor that LIGGGHTS and EDEM derive from a restitution coefficient e in (0, 1].
double liggghts_eta_for_restitution(double e);
// Damping factor for which the Hertz contact above rebounds with exactly restitution e (normal
// impact, velocity-independent), found once by integrating the dimensionless contact equation
// X'' = -X^1.5 - c X^0.25 X'  (c = eta sqrt(3/2)) and bisection; accurate to 1e-6 in e.
double hertz_eta_for_restitution(double e);
// The restitution that the Hertz contact with damping factor eta gives (the inverse of the above).
double hertz_restitution_for_eta(double eta);

// One step of the law. `shear` is the contact's tangential displacement history [m]; it is
// updated in place (rotated into the tangent plane, incremented, capped while sliding).
[[gnu::always_inline]] inline ContactForce hertz_mindlin(const HertzMindlinParams& p, const ContactState& c, Vec3& shear) {
  ContactForce out;
  const Vec3& n = c.normal;
  const double sqrt_rd = std::sqrt(c.r_eff_m * c.overlap_m);
  const double s_n = 2.0 * p.E_eff_Pa * sqrt_rd;
  const double sqrt_snm = std::sqrt(s_n * c.m_eff_kg);
  const double vn = c.v_rel.dot(n);  // > 0 while approaching
  const double fn_el = (2.0 / 3.0) * s_n * c.overlap_m;
  double fn_d = p.eta_n * sqrt_snm * vn;
  if (fn_el + fn_d < 0.0) fn_d = -fn_el;  // no attraction
  out.normal_force_N = fn_el + fn_d;
  out.elastic = -fn_el * n;
  out.dissipative = -fn_d * n;
  out.stored_energy_J = 0.4 * fn_el * c.overlap_m;  // (8/15) E* sqrt(R*) delta^(5/2)
  if (!p.tangential) return out;

  const Vec3 vt = c.v_rel - vn * n;
  keep_in_plane(shear, n);
  shear += vt * c.dt_s;
  const double s_t = 8.0 * p.G_eff_Pa * sqrt_rd;
  coulomb_tangential(s_t, p.eta_t * sqrt_snm * p.sqrt_st_over_sn, p.friction * out.normal_force_N, p.cap, vt, c.dt_s, c.energy, shear, out);
  return out;
}

}  // namespace pavetwin::dem
