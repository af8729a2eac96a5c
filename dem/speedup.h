// Speed-ups a scene buys with accuracy (PHYSICS.md §9), each an explicit, opt-in setting that every
// output repeats (summary.json, the device CSVs' comments):
// - stiffness_scale s: the Young's modulus of the scaled materials times s (the mortar's Burgers
//   constants are not touched); the critical step grows as 1/sqrt(s), contact overlaps as s^(-2/3).
// - density_scale m: the scaled materials' density times m, gravity divided by m, so weights stay
//   physical and only inertia grows; the critical step grows as sqrt(m).
// The scaled materials are those listed in `materials` (default: all). Wall-only materials (steel,
// base course) are best left out: walls have no mass and no step limit, and a particle-wall
// contact is never stiffer than the scaled particle's side allows.
// - fines_mass_scale k with fines_below D: the spheres whose aggregate (core) diameter is below D
//   get k times their mass and moment of inertia, their weights kept (Particles::weight_mass), so
//   the fines (Table 5's 5.6-2 mm band, half the lab sample's spheres and the lightest) no longer set
//   the time step alone: their Rayleigh and contact steps grow as sqrt(k). Only inertia changes: the
//   fines respond k times slower to the same force (cost measured by `pavetwin tradeoff`).
// - time_compression c: loading runs c times faster (stage durations / c, wall and servo speeds,
//   gyration and rolling rates x c) and every viscosity of the mortar / c, so each Deborah number
//   (relaxation time over loading time) is kept. Settling under gravity is not compressed.
// Inertia grows with m and c: inertial_number() estimates I = gamma_dot d sqrt(rho / P) of a device
// so a run can warn when it leaves the quasi-static regime (I > 1e-2).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "common/config.h"
#include "dem/laws/bond.h"
#include "dem/material.h"
#include "dem/particles.h"

namespace pavetwin::dem {

struct SpeedUp {
  double stiffness_scale = 1.0;
  double density_scale = 1.0;
  double time_compression = 1.0;
  double fines_mass_scale = 1.0;
  double fines_below_m = 0.0;          // aggregate diameter below which fines_mass_scale applies
  std::vector<std::string> materials;  // names of the scaled materials; empty: all

  bool scales(const std::string& material) const {
    return materials.empty() || std::find(materials.begin(), materials.end(), material) != materials.end();
  }

  bool any() const { return stiffness_scale != 1.0 || density_scale != 1.0 || time_compression != 1.0 || fines_mass_scale != 1.0; }
  // The Burgers constants of the compressed time: viscosities / c.
  BurgersMaterial compress(BurgersMaterial m) const {
    m.eta1_Pa_s /= time_compression;
    m.eta2_Pa_s /= time_compression;
    return m;
  }
  // One line for logs and CSV comments.
  std::string describe() const;
};

// Reads the optional `speedup:` section (every key optional, each > 0; fines_mass_scale >= 1 needs
// fines_below).
SpeedUp read_speedup(const config::Section& root);

// Applies fines_mass_scale to the free spheres (not clump members) of the scaled materials whose
// core diameter is below fines_below: mass and inertia x k, the physical mass kept as their weight.
// Returns how many spheres it scaled.
std::size_t scale_fines(const SpeedUp& s, const std::vector<Material>& materials, Particles& p);

// Inertial number I = shear_rate d sqrt(rho / P) [-] of grains of diameter d [m] and density rho
// [kg/m^3] sheared at `shear_rate` [1/s] under the pressure P [Pa].
double inertial_number(double shear_rate_1_s, double diameter_m, double density_kg_m3, double pressure_Pa);

// Above this inertial number a run is no longer quasi-static (GDR MiDi 2004: I < 1e-3 quasi-static,
// dense flow up to about 0.1); the warning threshold.
inline constexpr double kQuasiStaticInertialNumber = 1e-2;

}  // namespace pavetwin::dem
