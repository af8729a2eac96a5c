// What a contact law sees of one contact and what it returns. Plain structs, no behaviour: the laws
// are stateless free functions over these (the per-contact history they need is passed to them).
#pragma once

#include <cmath>

#include "dem/vec.h"

namespace pavetwin::dem {

// Kinematics of a contact between body i and body j (j may be a wall: infinite mass and radius).
struct ContactState {
  double overlap_m = 0.0;           // delta = reach_i + reach_j - distance, > 0 in contact [m]
  Vec3 normal = Vec3::UnitZ();      // unit vector from i towards j
  Vec3 v_rel = Vec3::Zero();        // velocity of i relative to j at the contact point [m/s]
  Vec3 omega_rel = Vec3::Zero();    // omega_i - omega_j [rad/s]
  double r_eff_m = 0.0;             // R* = (1/R_i + 1/R_j)^-1 [m]
  double m_eff_kg = 0.0;            // m* = (1/m_i + 1/m_j)^-1 [kg]
  double inv_inertia_sum = 0.0;     // 1/I_i + 1/I_j [1/(kg m^2)], for the rolling-torque limit
  double dt_s = 0.0;                // time step [s]
  bool energy = false;              // fill the energy terms (a compile-time constant where laws inline)
};

// The law's result: force on i (j receives the opposite), split into its elastic and dissipative
// parts so that energy can be accounted, and an extra torque on i (j receives the opposite).
struct ContactForce {
  Vec3 elastic = Vec3::Zero();      // [N]
  Vec3 dissipative = Vec3::Zero();  // [N]
  Vec3 torque = Vec3::Zero();       // rolling resistance, bond moments [N m]
  Vec3 torque_dissipative = Vec3::Zero();  // the dissipative part of `torque` (rolling resistance, bond damping)
  double normal_force_N = 0.0;      // magnitude of the repulsive normal force
  double stored_energy_J = 0.0;     // elastic energy held by the contact's springs
  double slip_J = 0.0;              // spring energy lost to sliding in this step (dem/laws/coulomb.h)
  Vec3 force() const { return elastic + dissipative; }
};

// Turns a contact's vector state (a tangential spring, a bond's shear or bending state) into the
// current tangent plane of normal n, keeping its length (LIGGGHTS' shear rotation).
inline void keep_in_plane(Vec3& v, const Vec3& n) {
  const double off = v.dot(n);
  if (off == 0.0) return;
  const double len2 = v.squaredNorm();
  v -= off * n;
  const double new2 = v.squaredNorm();
  if (new2 > 0.0) v *= std::sqrt(len2 / new2);
}

}  // namespace pavetwin::dem
