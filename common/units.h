// Physical quantities with units, as written in scene, project and table files.
//
// parse_quantity("150 mm", dims::length) returns 0.15 (SI). Every value inside pavetwin is SI
// (m, kg, s, Pa, N, K, rad); this module is the one place where the paper's units ("600 kPa",
// "0.82 deg", "30 rpm", "150 C", "MPa.s") are turned into SI and where a missing or wrong unit is
// refused. Temperatures are kelvin inside; "C" is accepted as an absolute Celsius temperature when
// it is the whole unit, and as a kelvin-sized difference inside a compound unit ("C/min").
// Angles carry their own base dimension (rad) so that "0.82" or "0.82 mm" is not taken for an angle.
#pragma once

#include <string>
#include <string_view>

namespace pavetwin::units {

// Exponents of the base units m, kg, s, K, rad.
struct Dimension {
  int m = 0;
  int kg = 0;
  int s = 0;
  int K = 0;
  int rad = 0;
  friend bool operator==(const Dimension&, const Dimension&) = default;
  constexpr Dimension operator*(const Dimension& o) const { return {m + o.m, kg + o.kg, s + o.s, K + o.K, rad + o.rad}; }
  constexpr Dimension operator/(const Dimension& o) const { return {m - o.m, kg - o.kg, s - o.s, K - o.K, rad - o.rad}; }
  constexpr Dimension pow(int e) const { return {m * e, kg * e, s * e, K * e, rad * e}; }
};

namespace dims {
inline constexpr Dimension none{};
inline constexpr Dimension length{1, 0, 0, 0, 0};
inline constexpr Dimension area{2, 0, 0, 0, 0};
inline constexpr Dimension volume{3, 0, 0, 0, 0};
inline constexpr Dimension mass{0, 1, 0, 0, 0};
inline constexpr Dimension time{0, 0, 1, 0, 0};
inline constexpr Dimension temperature{0, 0, 0, 1, 0};
inline constexpr Dimension angle{0, 0, 0, 0, 1};
inline constexpr Dimension frequency{0, 0, -1, 0, 0};
inline constexpr Dimension angular_velocity{0, 0, -1, 0, 1};
inline constexpr Dimension velocity{1, 0, -1, 0, 0};
inline constexpr Dimension acceleration{1, 0, -2, 0, 0};
inline constexpr Dimension force{1, 1, -2, 0, 0};
inline constexpr Dimension pressure{-1, 1, -2, 0, 0};  // also stress, modulus
inline constexpr Dimension density{-3, 1, 0, 0, 0};
inline constexpr Dimension viscosity{-1, 1, -1, 0, 0};  // Pa·s
inline constexpr Dimension stiffness{0, 1, -2, 0, 0};   // N/m
inline constexpr Dimension energy{2, 1, -2, 0, 0};      // J, also N·m of torque
inline constexpr Dimension cooling_rate{0, 0, -1, 1, 0};
}  // namespace dims

// A parsed value in SI units with its dimension.
struct Quantity {
  double si = 0.0;
  Dimension dim;
};

// A name for a dimension ("pressure") or, for unnamed ones, its expression in base units.
std::string dimension_name(const Dimension& d);
// Unit words a user may write for a dimension, for error messages ("Pa, kPa, MPa, GPa").
std::string example_units(const Dimension& d);
// The SI unit of a dimension as text that parse_unit accepts ("Pa", "kg/m^3", "m^2 kg s^-1").
std::string si_unit(const Dimension& d);

// Parses "<number> <unit>" (space optional). Throws InputError (without file context) on a
// malformed number, NaN or infinity, an unknown unit, or a missing unit when the expected
// dimension is not dimensionless. A dimensionless value may be a bare number or carry "%".
Quantity parse_quantity(std::string_view text);
// As above and checks the dimension; returns the SI value.
double parse_quantity(std::string_view text, const Dimension& expected);

// Factor and dimension of a unit expression such as "kg/m^3", "MPa.s", "N*m", "1/s".
// Celsius ("C", "degC", "°C") alone is refused here: it is affine, see parse_quantity.
struct Unit {
  double factor = 1.0;
  double offset = 0.0;  // SI = value * factor + offset (non-zero only for absolute Celsius)
  Dimension dim;
};
Unit parse_unit(std::string_view text);

}  // namespace pavetwin::units
