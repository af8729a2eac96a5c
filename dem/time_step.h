// The critical time step of a scene (PHYSICS.md §9): the Rayleigh step of the smallest sphere for
// Hertz contacts, sqrt(m / k_n) of the lightest sphere for linear ones; the smallest over the
// materials in use. A scene's step above it is refused unless forced.
#pragma once

#include <string>
#include <vector>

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

CriticalStep critical_time_step(const Particles& p, const ContactModel& model, const std::vector<Wall>& walls);

// Throws InputError naming both numbers when dt > critical, unless `force`; returns dt / critical.
double check_time_step(double dt_s, const CriticalStep& critical, bool force);

}  // namespace pavetwin::dem
