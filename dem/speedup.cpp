// Speed-up settings.
#include "dem/speedup.h"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/units.h"

namespace pavetwin::dem {

std::string SpeedUp::describe() const {
  if (!any()) return "no speed-up (unscaled stiffness, density and time)";
  return fmt::format("speed-up: stiffness x {:g}, density x {:g} (weights kept) of {}, time compressed {:g}x (viscosities / {:g})",
                     stiffness_scale, density_scale, materials.empty() ? "every material" : fmt::format("{}", fmt::join(materials, "+")),
                     time_compression, time_compression) +
         (fines_mass_scale != 1.0 ? fmt::format(", fines below {:g} mm: mass and inertia x {:g} (weights kept)", fines_below_m * 1e3,
                                                fines_mass_scale)
                                  : std::string());
}

std::size_t scale_fines(const SpeedUp& s, const std::vector<Material>& materials, Particles& p) {
  if (s.fines_mass_scale == 1.0) return 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if ((p.has_clumps() && p.clump[i] >= 0) || !s.scales(materials[p.material[i]].name) || 2.0 * p.core(i) >= s.fines_below_m) continue;
    if (p.weight_mass.empty()) p.weight_mass = p.mass;
    p.mass[i] *= s.fines_mass_scale;
    p.inv_mass[i] /= s.fines_mass_scale;
    p.inv_inertia[i] /= s.fines_mass_scale;
    ++count;
  }
  return count;
}

SpeedUp read_speedup(const config::Section& root) {
  SpeedUp s;
  if (const auto sec = root.optional_section("speedup")) {
    s.stiffness_scale = sec->number_or("stiffness_scale", 1.0, config::Range::positive());
    s.density_scale = sec->number_or("density_scale", 1.0, config::Range::positive());
    s.time_compression = sec->number_or("time_compression", 1.0, config::Range::positive());
    s.fines_mass_scale = sec->number_or("fines_mass_scale", 1.0, config::Range{1.0, 1e6, false, false});
    s.fines_below_m = sec->quantity_or("fines_below", units::dims::length, "0 mm", config::Range::non_negative());
    if (s.fines_mass_scale != 1.0 && s.fines_below_m <= 0.0) {
      sec->fail("fines_below", "is required with fines_mass_scale: the aggregate diameter below which spheres count as fines, e.g. 5.6 mm");
    }
    if (sec->has("materials")) s.materials = sec->string_list("materials");
  }
  return s;
}

double inertial_number(double shear_rate_1_s, double diameter_m, double density_kg_m3, double pressure_Pa) {
  return std::abs(shear_rate_1_s) * diameter_m * std::sqrt(density_kg_m3 / pressure_Pa);
}

}  // namespace pavetwin::dem
