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

#include "dem/laws/bond.h"
#include "dem/laws/contact_state.h"
#include "dem/laws/hertz_mindlin.h"

namespace pavetwin::dem {

struct EvcmParams {
  BurgersMaterial mortar;          // at the current temperature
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

// One step of a bonded pair; returns the force and couple on A and whether the bond broke (then
// the state is cleared to an unbonded one). `dissipated` gains the Burgers dashpots' energy.
inline ContactForce evcm_bonded(const EvcmParams& p, const ContactState& c, const EvcmPair& pair, BondState& b,
                                double& dissipated, bool& broke) {
  ContactForce out;
  const Vec3& n = c.normal;
  const double h = c.dt_s;
  const double vn = c.v_rel.dot(n);
  const Vec3 vt = c.v_rel - vn * n;
  const double wn = c.omega_rel.dot(n);
  const Vec3 wt = c.omega_rel - wn * n;
  keep_in_plane(b.Fs, n);
  keep_in_plane(b.uks, n);
  keep_in_plane(b.Mb, n);
  keep_in_plane(b.ukb, n);
  keep_in_plane(b.core_shear, n);
  keep_in_plane(b.core_bend, n);

  const BondGeometry g = bond_geometry(b.length_m);
  BurgersModes m;
  if (pair.mortar_bond) {
    m = burgers_modes(g, p.mortar, pair.both_coated ? p.mortar.E1_Pa : p.maxwell_E_eq_Pa);
    dissipated += burgers_advance(burgers_step(m.normal, h), b.Fn, b.ukn, vn * h);
    dissipated += burgers_advance(burgers_step(m.shear, h), b.Fs, b.uks, Vec3(vt * h));
    dissipated += burgers_advance(burgers_step(m.bending, h), b.Mb, b.ukb, Vec3(wt * h));
    dissipated += burgers_advance(burgers_step(m.torsion, h), b.Mt, b.ukt, wn * h);
    // Bond damping (eq. 33-36) with the Maxwell springs as the modes' stiffness.
    const double beta = p.bond_damping;
    const double fn_d = beta * std::sqrt(2.0 * m.normal.K_m * c.m_eff_kg) * vn;
    const Vec3 ft_d = beta * std::sqrt(2.0 * m.shear.K_m * c.m_eff_kg) * vt;
    const double mt_d = beta * std::sqrt(2.0 * pair.inertia_eq * m.torsion.K_m) * wn;
    const Vec3 mb_d = beta * std::sqrt(2.0 * pair.inertia_eq * m.bending.K_m) * wt;
    out.elastic = -b.Fn * n - b.Fs;
    out.dissipative = -fn_d * n - ft_d;
    out.torque = -b.Mb - b.Mt * n - mb_d - mt_d * n;
    out.torque_dissipative = -mb_d - mt_d * n;
    out.normal_force_N = b.Fn;
    out.stored_energy_J = burgers_stored(m.normal, b.Fn, b.ukn) + burgers_stored(m.shear, b.Fs, b.uks) +
                          burgers_stored(m.bending, b.Mb, b.ukb) + burgers_stored(m.torsion, b.Mt, b.ukt);
  }

  // Elastic core contact in parallel (eq. 7-10) once the aggregate cores touch.
  if (pair.cores_elastic && pair.distance_m < pair.core_reach_m) {
    const double kn = p.core_E_eq_Pa * g.area_m2 / g.length_m;
    const double ks = p.core_G_eq_Pa * g.area_m2 / g.length_m;
    const double fn = kn * (pair.core_reach_m - pair.distance_m);
    b.core_shear += vt * h;
    out.elastic += -fn * n;
    out.stored_energy_J += 0.5 * fn * (pair.core_reach_m - pair.distance_m);
    // Coulomb slip of the core contact (no dashpot: both caps agree).
    coulomb_tangential(ks, 0.0, p.friction * fn, CoulombCap::total, vt, h, c.energy, b.core_shear, out);
    // Elastic moments (eq. 13-16), incremental: K_torq = G_eq J / L_b, K_bend = E_eq I / L_b.
    const double k_twist = p.core_G_eq_Pa * g.J_m4 / g.length_m, k_bend = p.core_E_eq_Pa * g.I_m4 / g.length_m;
    b.core_twist -= k_twist * wn * h;
    b.core_bend -= k_bend * wt * h;
    out.torque += b.core_bend + b.core_twist * n;
    out.normal_force_N += fn;
    out.stored_energy_J += 0.5 * b.core_twist * b.core_twist / k_twist + 0.5 * b.core_bend.squaredNorm() / k_bend;
  } else {
    b.core_shear.setZero();
    b.core_bend.setZero();
    b.core_twist = 0.0;
  }

  // Breakage (eq. 31-32): tension is -F_n.
  broke = false;
  if (pair.mortar_bond) {
    const BondStresses s = bond_stresses(g, -b.Fn, b.Fs.norm(), b.Mb.norm(), b.Mt);
    broke = bond_breaks(s, p.strength);
  }
  if (broke) {
    const std::uint8_t was_broken = 1;
    b = BondState{};
    b.broken = was_broken;
  }
  return out;
}

}  // namespace pavetwin::dem
