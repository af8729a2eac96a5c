// The critical time step of a scene (PHYSICS.md §9), the smallest over every stiffness the scene holds:
// - Hertz contacts: the Rayleigh step of the smallest sphere of each material, shortened by
//   sqrt(E*_aa / E*_ab) against a stiffer partner (a steel wall, a stiffer material);
// - linear contacts: sqrt(m / k_n) of the lightest sphere;
// - EVCM: the unbonded Hertz contact as above; the elastic core contact (eq. 9); the mortar bonds'
//   Maxwell springs (eq. 17-24, the stiffest temperature of the scene) in the normal mode
//   sqrt(m / K_n), the shear mode with the sphere's rotation sqrt(m / (3.5 K_s)) and bending
//   sqrt(I / K_bend), on the longest plausible bond (the smallest sphere on the largest);
// - clump members: the mass a contact on a member sees, 1 / (1/M + d^2 / I_min) (d: the member's
//   offset from the body's centre), where it is below the member sphere's own mass.
// A scene's step above it is refused unless forced.
#pragma once

#include <string>
#include <vector>

#include "dem/clumps.h"
#include "dem/contact_model.h"
#include "dem/particles.h"
#include "dem/walls.h"

namespace pavetwin::dem {

struct CriticalStep {
  double dt_s = 0.0;          // infinite when nothing limits it (no particles)
  std::string limited_by;     // what sets it, for messages
};

// Rayleigh wave step pi r sqrt(rho / G) / (0.1631 nu + 0.8766) [s].
double rayleigh_time_step(double radius_m, double density_kg_m3, const Material& m);

// With `before_bonds`, the step of the physics in force before the EVCM bonds form (the first
// bond_start, ContactModel::first_bond_start_s): the mortar bonds' springs and the elastic core
// contact of coated spheres (which acts only inside a bond) are left out; bare aggregate's elastic
// contact, which forms whenever two bare spheres touch, stays.
CriticalStep critical_time_step(const Particles& p, const ContactModel& model, const std::vector<Wall>& walls,
                                const Clumps& clumps = {}, bool before_bonds = false);

// Throws InputError naming both numbers when dt > critical, unless `force` (then warns); warns above
// half of it (a sphere held by several contacts or bonds is stiffer than the one the estimate sees);
// returns dt / critical.
double check_time_step(double dt_s, const CriticalStep& critical, bool force);

}  // namespace pavetwin::dem
