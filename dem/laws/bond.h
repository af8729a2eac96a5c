// Geometry, stiffness and strength of the EVCM bonds (PHYSICS.md §3, §5; paper eq. 9-26, 31-32).
//
// A bond is a cylinder of length L_b (the centre distance when it forms) and radius R_b = L_b / 2:
// A_b = pi R_b^2, I = pi R_b^4 / 4, J = pi R_b^4 / 2, computed once in bond_geometry(). The paper's
// eq. 17-24 print pi E L_b / 2 and pi E L_b^3 / 32 where the geometry gives A_b / L_b = pi L_b / 4
// and I / L_b = pi L_b^3 / 64 (PHYSICS.md §3 errata): the geometry is used.
#pragma once

#include <cmath>
#include <numbers>

#include "dem/laws/burgers.h"

namespace pavetwin::dem {

struct BondGeometry {
  double length_m = 0.0;  // L_b
  double radius_m = 0.0;  // R_b = L_b / 2
  double area_m2 = 0.0;   // A_b
  double I_m4 = 0.0;      // second moment of area (bending)
  double J_m4 = 0.0;      // polar moment (torsion)
};

inline BondGeometry bond_geometry(double length_m) {
  BondGeometry g;
  g.length_m = length_m;
  g.radius_m = 0.5 * length_m;
  const double r2 = g.radius_m * g.radius_m;
  g.area_m2 = std::numbers::pi * r2;
  g.I_m4 = 0.25 * std::numbers::pi * r2 * r2;
  g.J_m4 = 0.5 * std::numbers::pi * r2 * r2;
  return g;
}

// Elastic bond (eq. 9, 10, 15, 16): K_n = E A/L, K_s = G A/L, K_torsion = G J/L, K_bend = E I/L.
struct ElasticBondStiffness {
  double normal_N_m = 0.0;
  double shear_N_m = 0.0;
  double torsion_Nm_rad = 0.0;
  double bending_Nm_rad = 0.0;
};

inline ElasticBondStiffness elastic_bond_stiffness(const BondGeometry& g, double E_eq_Pa, double G_eq_Pa) {
  return {E_eq_Pa * g.area_m2 / g.length_m, G_eq_Pa * g.area_m2 / g.length_m, G_eq_Pa * g.J_m4 / g.length_m,
          E_eq_Pa * g.I_m4 / g.length_m};
}

// The mortar's Burgers constants (E1, eta1, E2, eta2 [Pa, Pa s]) at one temperature.
struct BurgersMaterial {
  double E1_Pa = 0.0;
  double eta1_Pa_s = 0.0;
  double E2_Pa = 0.0;
  double eta2_Pa_s = 0.0;
  double poisson = 0.35;  // of the mortar (Table 4)
};

// One Burgers element per bond mode (eq. 17-24): the normal mode scales E1, eta1, E2, eta2 by A_b/L_b;
// shear = normal / (2 (1 + nu)); bending scales by I/L_b; torsion = bending / (1 + nu).
// For a mortar-aggregate bond (eq. 25-26) the Maxwell springs use `maxwell_E_eq_Pa` (eq. 11 of mortar
// E1 and the aggregate) instead of E1; pass E1 for mortar-mortar bonds.
struct BurgersModes {
  BurgersConstants normal, shear, bending, torsion;
};

inline BurgersModes burgers_modes(const BondGeometry& g, const BurgersMaterial& m, double maxwell_E_eq_Pa) {
  const double axial = g.area_m2 / g.length_m;
  const double bend = g.I_m4 / g.length_m;
  const double to_shear = 1.0 / (2.0 * (1.0 + m.poisson));
  const double to_torsion = 1.0 / (1.0 + m.poisson);
  BurgersModes out;
  out.normal = {maxwell_E_eq_Pa * axial, m.eta1_Pa_s * axial, m.E2_Pa * axial, m.eta2_Pa_s * axial};
  out.shear = {out.normal.K_m * to_shear, out.normal.C_m * to_shear, out.normal.K_k * to_shear, out.normal.C_k * to_shear};
  out.bending = {maxwell_E_eq_Pa * bend, m.eta1_Pa_s * bend, m.E2_Pa * bend, m.eta2_Pa_s * bend};
  out.torsion = {out.bending.K_m * to_torsion, out.bending.C_m * to_torsion, out.bending.K_k * to_torsion,
                 out.bending.C_k * to_torsion};
  return out;
}

// Peak stresses in a bond (eq. 31-32, with PHYSICS.md §3's erratum on eq. 32: torsion is
// M_t R_b / J = 16 M_t / (pi L_b^3), no trailing R_B). Tension and compression are reported apart:
//   tensile     = F_tension / A_b + |M_bend| R_b / I = 4 F_t/(pi L_b^2) + 32 |M_b|/(pi L_b^3)
//   compressive = F_compression / A_b + |M_bend| R_b / I
//   shear       = |F_shear| / A_b + |M_twist| R_b / J = 4 |F_s|/(pi L_b^2) + 16 |M_t|/(pi L_b^3)
struct BondStresses {
  double tensile_Pa = 0.0;
  double compressive_Pa = 0.0;
  double shear_Pa = 0.0;
};

// The section's factors of those stresses: 1/A_b, R_b/I, R_b/J [1/m^2, 1/m^3] (the step loop derives
// them from L_b without dividing: dem/laws/evcm.h).
struct BondSection {
  double inv_area = 0.0;
  double r_over_I = 0.0;
  double r_over_J = 0.0;
};

inline BondSection bond_section(const BondGeometry& g) { return {1.0 / g.area_m2, g.radius_m / g.I_m4, g.radius_m / g.J_m4}; }

// `normal_tension_N` > 0 pulls the particles together (the bond in tension), < 0 compresses it.
inline BondStresses bond_stresses(const BondSection& k, double normal_tension_N, double shear_N, double bending_Nm,
                                  double twisting_Nm) {
  const double bend = std::abs(bending_Nm) * k.r_over_I;
  BondStresses s;
  s.tensile_Pa = std::max(normal_tension_N, 0.0) * k.inv_area + bend;
  s.compressive_Pa = std::max(-normal_tension_N, 0.0) * k.inv_area + bend;
  s.shear_Pa = std::abs(shear_N) * k.inv_area + std::abs(twisting_Nm) * k.r_over_J;
  return s;
}

inline BondStresses bond_stresses(const BondGeometry& g, double normal_tension_N, double shear_N, double bending_Nm,
                                  double twisting_Nm) {
  return bond_stresses(bond_section(g), normal_tension_N, shear_N, bending_Nm, twisting_Nm);
}

struct BondStrength {
  double tensile_Pa = 0.0;
  double compressive_Pa = 0.0;
  double shear_Pa = 0.0;
};

// True when any stress reaches its strength (eq. 31-32).
inline bool bond_breaks(const BondStresses& s, const BondStrength& k) {
  return s.tensile_Pa >= k.tensile_Pa || s.compressive_Pa >= k.compressive_Pa || s.shear_Pa >= k.shear_Pa;
}

}  // namespace pavetwin::dem
