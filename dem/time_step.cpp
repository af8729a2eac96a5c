// Critical time steps.
#include "dem/time_step.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/errors.h"
#include "dem/laws/bond.h"

namespace pavetwin::dem {

double rayleigh_time_step(double radius_m, double density_kg_m3, const Material& m) {
  return std::numbers::pi * radius_m * std::sqrt(density_kg_m3 / m.shear_modulus_Pa()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

namespace {

// The mass a contact on sphere i sees: its own for a free sphere; for a clump member the body's mass
// reduced by the turn a force at the member's offset gives the body.
double contact_mass(const Particles& p, const Clumps& clumps, std::size_t i) {
  if (!p.has_clumps() || p.clump[i] < 0 || clumps.size() == 0) return p.mass[i];
  const auto c = static_cast<std::size_t>(p.clump[i]);
  const double i_min = clumps.inertia[c].minCoeff();
  const double d2 = p.body_offset[i].squaredNorm();
  return 1.0 / (1.0 / clumps.mass[c] + (i_min > 0.0 ? d2 / i_min : 0.0));
}

struct Limit {
  double dt_s;
  std::string why;
};

// The mortar bond's three limits (normal, shear with rotation, bending) for the lightest sphere of a
// material on the longest plausible bond L = r_min + r_max, with Maxwell modulus E [Pa].
Limit bond_limit(double E_Pa, double poisson, double mass_kg, double radius_m, double r_max_m, const std::string& name) {
  const BondGeometry g = bond_geometry(radius_m + r_max_m);
  const double k_n = E_Pa * g.area_m2 / g.length_m;
  const double k_s = k_n / (2.0 * (1.0 + poisson));
  const double k_b = E_Pa * g.I_m4 / g.length_m;
  const double inertia = 0.4 * mass_kg * radius_m * radius_m;
  const double normal = std::sqrt(mass_kg / k_n), shear = std::sqrt(mass_kg / (3.5 * k_s)), bending = std::sqrt(inertia / k_b);
  const double dt = std::min({normal, shear, bending});
  const char* mode = dt == normal ? "normal" : dt == shear ? "shear" : "bending";
  return {dt, fmt::format("the mortar bonds' Maxwell spring (E1 = {:.3g} MPa, {} mode) on the lightest '{}' sphere", E_Pa * 1e-6,
                          mode, name)};
}

}  // namespace

CriticalStep critical_time_step(const Particles& p, const ContactModel& model, const std::vector<Wall>& walls,
                                const Clumps& clumps, bool before_bonds) {
  CriticalStep out{std::numeric_limits<double>::infinity(), "nothing (no particles)"};
  const auto& mats = model.materials();
  std::set<std::uint16_t> partners(p.material.begin(), p.material.end());
  for (const auto& w : walls) partners.insert(w.material);
  // Materials that only walls are made of.
  std::vector<bool> wall_only(mats.size(), false);
  for (const auto& w : walls) wall_only[w.material] = true;
  for (const auto m : p.material) wall_only[m] = false;
  // Per particle material: the smallest sphere (its radius and the density of its material), the
  // lightest contact mass and its sphere's radius, and whether any sphere has a mortar coat.
  const std::size_t nm = mats.size();
  // rmin: the sphere of the shortest Rayleigh step r sqrt(rho), the inertia of mass-scaled fines included.
  std::vector<double> rmin(nm, std::numeric_limits<double>::infinity()), rho(nm, 0.0), rkey(nm, std::numeric_limits<double>::infinity());
  std::vector<double> fines_factor(nm, 1.0);
  std::vector<double> mmin(nm, std::numeric_limits<double>::infinity()), r_of_mmin(nm, 0.0);
  std::vector<bool> coated(nm, false), bare(nm, false);  // any sphere with a mortar coat or core; any without
  double rmax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto m = p.material[i];
    rmax = std::max(rmax, p.radius[i]);
    if (p.prescribed(i)) continue;  // a prescribed sphere does not respond: its partners set the step
    const bool mortar = p.core(i) < p.radius[i] || mats[m].mortar_core;
    coated[m] = coated[m] || mortar;
    bare[m] = bare[m] || !mortar;
    const double own = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
    // Above 1 for the fines of fines_mass_scale (exactly 1 otherwise).
    const double scaled = p.mass[i] / p.gravity_mass(i);
    const double key = p.radius[i] * std::sqrt(scaled);  // sqrt(1) = 1 exactly: unscaled spheres keep r
    if (key < rkey[m]) {
      rkey[m] = key;
      rmin[m] = p.radius[i];
      fines_factor[m] = scaled;
      // The material's density (a clump's spheres carry the whole body's mass, not their own).
      rho[m] = mats[m].density_kg_m3 > 0.0 ? mats[m].density_kg_m3 * scaled : p.mass[i] / own;
    }
    const double mc = contact_mass(p, clumps, i);
    if (mc < mmin[m]) {
      mmin[m] = mc;
      r_of_mmin[m] = p.radius[i];
    }
  }
  // A clump member lighter in contact than its own sphere shortens the Rayleigh step by sqrt(m_c / m).
  std::vector<double> clump_factor(nm, 1.0);
  if (p.has_clumps()) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto m = p.material[i];
      if (p.prescribed(i)) continue;
      const double own = rho[m] * 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
      if (own > 0.0) clump_factor[m] = std::min(clump_factor[m], std::sqrt(std::min(1.0, contact_mass(p, clumps, i) / own)));
    }
  }
  auto consider = [&out](const Limit& l) {
    if (l.dt_s < out.dt_s) out = {l.dt_s, l.why};
  };
  for (std::uint16_t a = 0; a < nm; ++a) {
    if (!std::isfinite(rmin[a])) continue;
    // The Rayleigh step against partner b, shortened where the pair's Hertz contact is faster than
    // the material's own: by sqrt(E*_aa / E*_ab) against another particle material and by
    // sqrt(sqrt(2) E*_aa / E*_ab) against a wall (infinite mass and radius: omega^2 = E* sqrt(R* delta) / m*).
    auto rayleigh_against = [&](std::uint16_t b) -> Limit {
      const double own = effective_youngs_modulus(mats[a], mats[a]);
      const double pair = effective_youngs_modulus(mats[a], mats[b]);
      double ratio = own / pair;
      if (wall_only[b]) ratio *= std::numbers::sqrt2;
      const double stiffer = ratio < 1.0 ? std::sqrt(ratio) : 1.0;
      const double dt = rayleigh_time_step(rmin[a], rho[a], mats[a]) * stiffer * clump_factor[a];
      std::string why = p.weight_mass.empty()
                            ? fmt::format("Rayleigh step of the smallest '{}' sphere (r = {:.3g} mm)", mats[a].name, rmin[a] * 1e3)
                            : fmt::format("Rayleigh step of the '{}' sphere with the shortest one (r = {:.3g} mm, its mass x {:g} by "
                                          "fines_mass_scale)",
                                          mats[a].name, rmin[a] * 1e3, fines_factor[a]);
      if (stiffer < 1.0) why += fmt::format(" against the stiffer '{}' (x {:.3g})", mats[b].name, stiffer);
      if (clump_factor[a] < 1.0) why += fmt::format(", a clump member's contact mass (x {:.3g})", clump_factor[a]);
      return {dt, why};
    };
    for (const std::uint16_t b : partners) {
      const PairLaw& law = model.law(a, b);
      if (law.normal == NormalLaw::hertz) {
        consider(rayleigh_against(b));
      } else if (law.normal == NormalLaw::evcm) {
        consider(rayleigh_against(b));
        // The elastic core contact E_eq A_b / L_b (eq. 9) of the lightest sphere on the longest bond;
        // before the bonds form only between bare spheres (coated cores meet inside a bond).
        const bool cores_meet = !before_bonds || (bare[a] && bare[b]);
        if (!mats[a].mortar_core && !mats[b].mortar_core && cores_meet) {
          const double k_core = law.evcm.core_E_eq_Pa * std::numbers::pi * (rmin[a] + rmax) / 4.0;
          consider({std::sqrt(mmin[a] / k_core),
                    fmt::format("sqrt(m/k) of the elastic core contact of the lightest '{}' sphere", mats[a].name)});
        }
        if (!before_bonds && (coated[a] || coated[b])) {
          // Mortar bonds: E1 between coats, eq. 25's E_eq against bare aggregate; the stiffer.
          const double E = std::max(law.evcm.mortar.E1_Pa, law.evcm.maxwell_E_eq_Pa);
          consider(bond_limit(E, law.evcm.mortar.poisson, mmin[a], r_of_mmin[a], rmax, mats[a].name));
        }
      } else if (law.normal == NormalLaw::linear) {
        consider({std::sqrt(mmin[a] / law.linear.k_n_N_m),
                  fmt::format("sqrt(m/k_n) of the lightest '{}' sphere against '{}'", mats[a].name, mats[b].name)});
      }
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
  } else if (ratio > 0.5) {
    // The critical step is one contact's or bond's; a sphere held by several at once is stiffer.
    spdlog::warn("time step {:.4g} s is {:.3g} of the critical {:.4g} s ({}): the critical step is one contact's or bond's, and a "
                 "sphere held by several is stiffer; with bonds, 0.8 of it blew up on the small roller (bench/results/tradeoff.md), "
                 "0.2 to 0.3 is usual",
                 dt_s, ratio, critical.dt_s, critical.limited_by);
  }
  return ratio;
}

}  // namespace pavetwin::dem
