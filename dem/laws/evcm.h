// The Elastic Viscoelastic Contact Model (EVCM) of the paper, for one pair of coated particles
// (PHYSICS.md §2-5; paper eq. 1-6, 9-26, 31-36).
//
// Reaches: coat S_c = lambda_A R_A + lambda_B R_B (the particles' radii), core S_a = R_A + R_B.
// - Not bonded (before the bonding time T_b0, after breakage, or a new contact without re-bonding):
//   Hertz-Mindlin on the coats (the unbonded contact of §5).
// - Bonded: one Burgers element per mode (normal, shear, bending, torsion) with the bond's geometry
//   (L_b = centre distance when it formed), driven by the relative displacement and rotation
//   increments; bond damping (eq. 33-36); the bond carries tension beyond S_c until it breaks by
//   eq. 31-32. When both cores are aggregate and d < S_a, an elastic core contact (eq. 7-10:
//   K_n = E_eq A_b / L_b, K_s = G_eq A_b / L_b, Coulomb slip) acts in parallel, so the force is
//   continuous when the cores meet; with elastic bending and torsion moments (eq. 13-16:
//   K_bend = E_eq I / L_b, K_torq = G_eq J / L_b, incremental). A mortar core has no elastic contact.
// - Mortar-aggregate bonds (one side bare, lambda = 1): the Maxwell springs use E_eq of the mortar's
//   E1 and the aggregate (eq. 25-26).
// Sign convention: the normal force F_n > 0 compresses the bond; the force on A is -F_n n.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>

#include "dem/laws/bond.h"
#include "dem/laws/contact_state.h"
#include "dem/laws/hertz_mindlin.h"

namespace pavetwin::dem {

// What all bonds of one EVCM law share at a temperature and time step. The four modes' Burgers
// constants (eq. 17-24) are the mortar's E1, eta1, E2, eta2 times one geometric factor each
// (A_b/L_b, A_b/L_b/(2(1+nu)), I/L_b, I/L_b/(1+nu)), so one update of the unit element serves every
// mode of every bond (burgers_advance_scaled): for mortar-mortar bonds (E1 in the Maxwell spring)
// and for mortar-aggregate ones (eq. 25's E_eq). Prepared by bond_units() when the step or the
// temperature changes (ContactModel::prepare_bonds, update_mortar).
struct BondUnits {
  BurgersStep coated, mortar_aggregate;             // unit updates [per m of geometric factor]
  double K_m_coated_Pa = 0.0, K_m_mortar_aggregate_Pa = 0.0, K_k_Pa = 0.0;
  double to_shear = 0.0, to_torsion = 0.0;          // 1/(2(1+nu)), 1/(1+nu)
  double sqrt_to_shear = 0.0, sqrt_to_torsion = 0.0;
};

inline BondUnits bond_units(const BurgersMaterial& m, double maxwell_E_eq_Pa, double dt_s) {
  BondUnits u;
  u.coated = burgers_step({m.E1_Pa, m.eta1_Pa_s, m.E2_Pa, m.eta2_Pa_s}, dt_s);
  u.mortar_aggregate = burgers_step({maxwell_E_eq_Pa, m.eta1_Pa_s, m.E2_Pa, m.eta2_Pa_s}, dt_s);
  u.K_m_coated_Pa = m.E1_Pa;
  u.K_m_mortar_aggregate_Pa = maxwell_E_eq_Pa;
  u.K_k_Pa = m.E2_Pa;
  u.to_shear = 1.0 / (2.0 * (1.0 + m.poisson));
  u.to_torsion = 1.0 / (1.0 + m.poisson);
  u.sqrt_to_shear = std::sqrt(u.to_shear);
  u.sqrt_to_torsion = std::sqrt(u.to_torsion);
  return u;
}

struct EvcmParams {
  BurgersMaterial mortar;          // at the current temperature
  BondUnits units;                 // of `mortar` and the system's time step
  double core_E_eq_Pa = 0.0;       // eq. 11 of the two core materials
  double core_G_eq_Pa = 0.0;       // eq. 12
  double maxwell_E_eq_Pa = 0.0;    // eq. 25: E_eq of mortar E1 and the aggregate (mortar-aggregate bonds)
  double mortar_E_Pa = 0.0;        // the mortar's E1, as of the last temperature update (for eq. 25)
  double aggregate_E_Pa = 0.0, aggregate_nu = 0.3;
  double friction = 0.0;           // core contact and unbonded contact
  double bond_damping = 0.1;       // beta_b (eq. 33-36)
  BondStrength strength{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::infinity()};
  // Strength falls exponentially with temperature (the shape of the paper's Fig. 7):
  // strength(T) = strength_ref exp(-decay (T - T_ref)); decay 0 keeps `strength` as given.
  BondStrength strength_ref = strength;
  double strength_T_ref_K = 0.0;
  double strength_decay_per_K = 0.0;
  double bond_start_s = 0.0;       // T_b0
  bool rebond = false;             // new contacts after T_b0 bond too
  HertzMindlinParams unbonded;     // Hertz-Mindlin on the coats
};

// Per-pair state of the EVCM, kept in the pair table.
struct BondState {
  std::uint8_t bonded = 0;
  std::uint8_t broken = 0;
  double length_m = 0.0;
  Vec3 normal = Vec3::Zero();                       // at the last step, to turn the tangential states with the plane
  double Fn = 0.0, ukn = 0.0;                       // normal Burgers element [N, m]
  Vec3 Fs = Vec3::Zero(), uks = Vec3::Zero();       // shear [N, m]
  Vec3 Mb = Vec3::Zero(), ukb = Vec3::Zero();       // bending [N m, rad]
  double Mt = 0.0, ukt = 0.0;                       // torsion [N m, rad]
  Vec3 core_shear = Vec3::Zero();                   // tangential spring of the elastic core contact [m]
  Vec3 core_bend = Vec3::Zero();                    // its bending moment (eq. 14) [N m]
  double core_twist = 0.0;                          // its torsional moment (eq. 13) [N m]
};

// The geometry of a pair the EVCM needs beyond ContactState.
struct EvcmPair {
  double distance_m = 0.0;
  double core_reach_m = 0.0;       // S_a
  bool cores_elastic = false;      // both cores aggregate
  bool both_coated = true;         // false: a mortar-aggregate bond (eq. 25-26)
  bool mortar_bond = true;         // false: bare aggregate on bare aggregate, the elastic contact only
  double inertia_eq = 0.0;         // (1/I_A + 1/I_B)^-1 [kg m^2], for the moment damping
};

// Turns a bond's tangential states (shear, bending, the core contact's spring and moment) with the
// contact plane: the rotation about n_old x n that takes last step's normal n_old to n keeps their
// lengths and the angles between them; for a vector v in the old plane it is
// v' = v - (v . n) (n_old + n) / (1 + n_old . n), without a square root.
inline void turn_with_normal(BondState& b, const Vec3& n) {
  const Vec3 n_old = b.normal;
  b.normal = n;
  const double cos_turn = n_old.dot(n);
  if (cos_turn == 1.0) return;
  const Vec3 s = (n_old + n) / (1.0 + cos_turn);
  for (Vec3* v : {&b.Fs, &b.uks, &b.Mb, &b.ukb, &b.core_shear, &b.core_bend}) *v -= v->dot(n) * s;
}

// One step of a bonded pair; returns the force and couple on A and whether the bond broke (then
// the state is cleared to an unbonded one). `dissipated` gains the Burgers dashpots' energy, and
// out.stored_energy_J the springs', when c.energy. p.units must be of the step c.dt_s (prepared by
// ContactModel::prepare_bonds).
inline ContactForce evcm_bonded(const EvcmParams& p, const ContactState& c, const EvcmPair& pair, BondState& b,
                                double& dissipated, bool& broke) {
  ContactForce out;
  const Vec3& n = c.normal;
  const double h = c.dt_s;
  const double vn = c.v_rel.dot(n);
  const Vec3 vt = c.v_rel - vn * n;
  const double wn = c.omega_rel.dot(n);
  const Vec3 wt = c.omega_rel - wn * n;
  turn_with_normal(b, n);

  // The bond's geometric factors (bond.h): A_b/L_b = pi L_b/4, I/L_b = pi L_b^3/64, J = 2 I.
  const double L = b.length_m, inv_L = 1.0 / L;
  const double axial = 0.25 * std::numbers::pi * L, bend = axial * L * L * 0.0625;
  const double inv_axial = 4.0 / std::numbers::pi * inv_L, inv_bend = 16.0 * inv_axial * inv_L * inv_L;
  const BondUnits& u = p.units;
  if (pair.mortar_bond) {
    const BurgersStep& unit = pair.both_coated ? u.coated : u.mortar_aggregate;
    const double K_m = pair.both_coated ? u.K_m_coated_Pa : u.K_m_mortar_aggregate_Pa;
    const double shear = axial * u.to_shear, twist = bend * u.to_torsion;
    const double inv_shear = inv_axial / u.to_shear, inv_twist = inv_bend / u.to_torsion;
    dissipated += burgers_advance_scaled(unit, axial, inv_axial, b.Fn, b.ukn, vn * h, c.energy);
    dissipated += burgers_advance_scaled(unit, shear, inv_shear, b.Fs, b.uks, Vec3(vt * h), c.energy);
    dissipated += burgers_advance_scaled(unit, bend, inv_bend, b.Mb, b.ukb, Vec3(wt * h), c.energy);
    dissipated += burgers_advance_scaled(unit, twist, inv_twist, b.Mt, b.ukt, wn * h, c.energy);
    // Bond damping (eq. 33-36) with the Maxwell springs as the modes' stiffness:
    // beta sqrt(2 K_m m*) per translational mode, beta sqrt(2 I_eq K_m) per rotational one.
    const double damp_axial = p.bond_damping * std::sqrt(2.0 * K_m * axial * c.m_eff_kg);
    const double damp_bend = p.bond_damping * std::sqrt(2.0 * pair.inertia_eq * K_m * bend);
    const double fn_d = damp_axial * vn;
    const Vec3 ft_d = damp_axial * u.sqrt_to_shear * vt;
    const double mt_d = damp_bend * u.sqrt_to_torsion * wn;
    const Vec3 mb_d = damp_bend * wt;
    out.elastic = -b.Fn * n - b.Fs;
    out.dissipative = -fn_d * n - ft_d;
    out.torque_dissipative = -mb_d - mt_d * n;
    out.torque = -b.Mb - b.Mt * n + out.torque_dissipative;
    out.normal_force_N = b.Fn;
    if (c.energy) {
      // F^2 / (2 s K_m) + s K_k u_k^2 / 2 per mode (burgers_stored); K_k = inf holds u_k at 0.
      const double kelvin = unit.kelvin ? 0.5 * u.K_k_Pa : 0.0;
      out.stored_energy_J = 0.5 / K_m * (b.Fn * b.Fn * inv_axial + b.Fs.squaredNorm() * inv_shear + b.Mb.squaredNorm() * inv_bend +
                                         b.Mt * b.Mt * inv_twist) +
                            kelvin * (axial * b.ukn * b.ukn + shear * b.uks.squaredNorm() + bend * b.ukb.squaredNorm() +
                                      twist * b.ukt * b.ukt);
    }
  }

  // Elastic core contact in parallel (eq. 7-10) once the aggregate cores touch.
  if (pair.cores_elastic && pair.distance_m < pair.core_reach_m) {
    const double kn = p.core_E_eq_Pa * axial;  // E_eq A_b / L_b
    const double ks = p.core_G_eq_Pa * axial;
    const double fn = kn * (pair.core_reach_m - pair.distance_m);
    b.core_shear += vt * h;
    out.elastic += -fn * n;
    // Coulomb slip of the core contact (no dashpot: both caps agree).
    coulomb_tangential(ks, 0.0, p.friction * fn, CoulombCap::total, vt, h, c.energy, b.core_shear, out);
    // Elastic moments (eq. 13-16), incremental: K_torq = G_eq J / L_b, K_bend = E_eq I / L_b.
    const double k_twist = p.core_G_eq_Pa * 2.0 * bend, k_bend = p.core_E_eq_Pa * bend;
    b.core_twist -= k_twist * wn * h;
    b.core_bend -= k_bend * wt * h;
    out.torque += b.core_bend + b.core_twist * n;
    out.normal_force_N += fn;
    if (c.energy) {
      out.stored_energy_J += 0.5 * fn * (pair.core_reach_m - pair.distance_m) + 0.5 * b.core_twist * b.core_twist / k_twist +
                             0.5 * b.core_bend.squaredNorm() / k_bend;
    }
  } else {
    b.core_shear.setZero();
    b.core_bend.setZero();
    b.core_twist = 0.0;
  }

  // Breakage (eq. 31-32): tension is -F_n; the section's factors from L_b: 1/A_b = 1/(L_b axial),
  // R_b/I = 1/(2 bend), R_b/J = 1/(4 bend).
  broke = false;
  if (pair.mortar_bond) {
    const BondSection section{inv_axial * inv_L, 0.5 * inv_bend, 0.25 * inv_bend};
    broke = bond_breaks(bond_stresses(section, -b.Fn, b.Fs.norm(), b.Mb.norm(), b.Mt), p.strength);
  }
  if (broke) {
    const std::uint8_t was_broken = 1;
    b = BondState{};
    b.broken = was_broken;
  }
  return out;
}

}  // namespace pavetwin::dem
