// Critical time steps.
#include "dem/time_step.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/errors.h"

namespace pavetwin::dem {

double rayleigh_time_step(double radius_m, double density_kg_m3, const Material& m) {
  return std::numbers::pi * radius_m * std::sqrt(density_kg_m3 / m.shear_modulus_Pa()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

CriticalStep critical_time_step(const Particles& p, const ContactModel& model, const std::vector<Wall>& walls) {
  CriticalStep out{std::numeric_limits<double>::infinity(), "nothing (no particles)"};
  const auto& mats = model.materials();
  std::set<std::uint16_t> partners(p.material.begin(), p.material.end());
  for (const auto& w : walls) partners.insert(w.material);
  // Smallest sphere and lightest sphere of each particle material.
  std::vector<double> rmin(mats.size(), std::numeric_limits<double>::infinity());
  std::vector<double> mmin(mats.size(), std::numeric_limits<double>::infinity());
  std::vector<double> rho(mats.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto m = p.material[i];
    if (p.radius[i] < rmin[m]) {
      rmin[m] = p.radius[i];
      // The material's density (a clump's spheres carry the whole body's mass, not their own).
      rho[m] = mats[m].density_kg_m3 > 0.0 ? mats[m].density_kg_m3
                                           : p.mass[i] / (4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3));
    }
    mmin[m] = std::min(mmin[m], p.mass[i]);
  }
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  for (std::uint16_t a = 0; a < mats.size(); ++a) {
    if (!std::isfinite(rmin[a])) continue;
    for (const std::uint16_t b : partners) {
      const PairLaw& law = model.law(a, b);
      double dt = std::numeric_limits<double>::infinity();
      std::string why;
      if (law.normal == NormalLaw::hertz) {
        dt = rayleigh_time_step(rmin[a], rho[a], mats[a]);
        why = fmt::format("Rayleigh step of the smallest '{}' sphere (r = {:.3g} mm)", mats[a].name, rmin[a] * 1e3);
      } else if (law.normal == NormalLaw::evcm) {
        // Unbonded: Hertz on the coats; bonded: the elastic core contact E_eq A_b / L_b (eq. 9) of
        // the lightest sphere on the longest plausible bond, the larger stiffness of the two.
        const double rayleigh = rayleigh_time_step(rmin[a], rho[a], mats[a]);
        const double k_core = law.evcm.core_E_eq_Pa * std::numbers::pi * (rmin[a] + rmax) / 4.0;
        const double bonded = std::sqrt(mmin[a] / k_core);
        dt = std::min(rayleigh, bonded);
        why = rayleigh <= bonded ? fmt::format("Rayleigh step of the smallest '{}' sphere (r = {:.3g} mm)", mats[a].name, rmin[a] * 1e3)
                                 : fmt::format("sqrt(m/k) of the elastic core contact of the lightest '{}' sphere", mats[a].name);
      } else if (law.normal == NormalLaw::linear) {
        dt = std::sqrt(mmin[a] / law.linear.k_n_N_m);
        why = fmt::format("sqrt(m/k_n) of the lightest '{}' sphere against '{}'", mats[a].name, mats[b].name);
      }
      if (dt < out.dt_s) out = {dt, why};
    }
  }
  return out;
}

double check_time_step(double dt_s, const CriticalStep& critical, bool force) {
  const double ratio = dt_s / critical.dt_s;
  if (ratio > 1.0) {
    const std::string msg = fmt::format("time step {:.4g} s is {:.3g} times the critical {:.4g} s ({})", dt_s, ratio,
                                        critical.dt_s, critical.limited_by);
    if (!force) throw InputError(msg + "; use a step below it (0.2 to 0.5 of it is usual) or set force_time_step: true");
    spdlog::warn("{}; running anyway because force_time_step is set", msg);
  }
  return ratio;
}

}  // namespace pavetwin::dem
