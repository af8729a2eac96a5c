// Speed-up settings.
#include "dem/speedup.h"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace pavetwin::dem {

std::string SpeedUp::describe() const {
  if (!any()) return "no speed-up (unscaled stiffness, density and time)";
  return fmt::format("speed-up: stiffness x {:g}, density x {:g} (weights kept) of {}, time compressed {:g}x (viscosities / {:g})",
                     stiffness_scale, density_scale, materials.empty() ? "every material" : fmt::format("{}", fmt::join(materials, "+")),
                     time_compression, time_compression);
}

SpeedUp read_speedup(const config::Section& root) {
  SpeedUp s;
  if (const auto sec = root.optional_section("speedup")) {
    s.stiffness_scale = sec->number_or("stiffness_scale", 1.0, config::Range::positive());
    s.density_scale = sec->number_or("density_scale", 1.0, config::Range::positive());
    s.time_compression = sec->number_or("time_compression", 1.0, config::Range::positive());
    if (sec->has("materials")) s.materials = sec->string_list("materials");
  }
  return s;
}

double inertial_number(double shear_rate_1_s, double diameter_m, double density_kg_m3, double pressure_Pa) {
  return std::abs(shear_rate_1_s) * diameter_m * std::sqrt(density_kg_m3 / pressure_Pa);
}

}  // namespace pavetwin::dem
