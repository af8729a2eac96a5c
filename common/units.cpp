// Unit parsing: a small table of unit symbols with SI prefixes, products, quotients and powers.
#include "common/units.h"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::units {
namespace {

struct Symbol {
  std::string_view name;
  double factor;
  Dimension dim;
  bool prefixable;
};

constexpr double kPi = std::numbers::pi;

constexpr std::array kSymbols{
    Symbol{"m", 1.0, dims::length, true},
    Symbol{"g", 1e-3, dims::mass, true},
    Symbol{"t", 1e3, dims::mass, false},  // tonne
    Symbol{"s", 1.0, dims::time, true},
    Symbol{"sec", 1.0, dims::time, false},
    Symbol{"min", 60.0, dims::time, false},
    Symbol{"h", 3600.0, dims::time, false},
    Symbol{"K", 1.0, dims::temperature, false},
    Symbol{"C", 1.0, dims::temperature, false},  // a difference of 1 K inside compound units
    Symbol{"degC", 1.0, dims::temperature, false},
    Symbol{"\u00b0C", 1.0, dims::temperature, false},
    Symbol{"rad", 1.0, dims::angle, true},
    Symbol{"deg", kPi / 180.0, dims::angle, false},
    Symbol{"\u00b0", kPi / 180.0, dims::angle, false},
    Symbol{"rev", 2.0 * kPi, dims::angle, false},
    Symbol{"rpm", 2.0 * kPi / 60.0, dims::angular_velocity, false},
    Symbol{"Hz", 1.0, dims::frequency, true},
    Symbol{"N", 1.0, dims::force, true},
    Symbol{"Pa", 1.0, dims::pressure, true},
    Symbol{"bar", 1e5, dims::pressure, false},
    Symbol{"J", 1.0, dims::energy, true},
    Symbol{"W", 1.0, dims::energy / dims::time, true},
    Symbol{"L", 1e-3, dims::volume, true},
    Symbol{"%", 0.01, dims::none, false},
};

struct Prefix {
  std::string_view name;
  double factor;
};
constexpr std::array kPrefixes{
    Prefix{"n", 1e-9}, Prefix{"u", 1e-6}, Prefix{"\u00b5", 1e-6}, Prefix{"m", 1e-3}, Prefix{"c", 1e-2},
    Prefix{"d", 1e-1}, Prefix{"h", 1e2},  Prefix{"k", 1e3},       Prefix{"M", 1e6},  Prefix{"G", 1e9},
    Prefix{"T", 1e12},
};

struct NamedDimension {
  Dimension dim;
  std::string_view name;
  std::string_view examples;
};
constexpr std::array kNamed{
    NamedDimension{dims::none, "dimensionless number", "a bare number such as 0.3, or a percentage such as 30 %"},
    NamedDimension{dims::length, "length", "mm, cm, m"},
    NamedDimension{dims::area, "area", "mm^2, m^2"},
    NamedDimension{dims::volume, "volume", "mm^3, cm^3, m^3, L"},
    NamedDimension{dims::mass, "mass", "g, kg, t"},
    NamedDimension{dims::time, "time", "s, ms, min, h"},
    NamedDimension{dims::temperature, "temperature", "C, K"},
    NamedDimension{dims::angle, "angle", "deg, rad"},
    NamedDimension{dims::frequency, "frequency", "Hz, 1/s"},
    NamedDimension{dims::angular_velocity, "angular velocity", "rpm, rad/s, deg/s"},
    NamedDimension{dims::velocity, "velocity", "mm/s, m/s"},
    NamedDimension{dims::acceleration, "acceleration", "m/s^2"},
    NamedDimension{dims::force, "force", "N, kN"},
    NamedDimension{dims::pressure, "pressure or modulus", "Pa, kPa, MPa, GPa"},
    NamedDimension{dims::density, "density", "kg/m^3, g/cm^3"},
    NamedDimension{dims::viscosity, "viscosity", "Pa.s, MPa.s"},
    NamedDimension{dims::stiffness, "stiffness", "N/m, kN/mm"},
    NamedDimension{dims::energy, "energy or torque", "J, N*m"},
    NamedDimension{dims::cooling_rate, "rate of temperature change", "C/s, C/min, K/s"},
};

const NamedDimension* find_named(const Dimension& d) {
  for (const auto& n : kNamed) {
    if (n.dim == d) return &n;
  }
  return nullptr;
}

std::optional<Unit> lookup_symbol(std::string_view sym) {
  for (const auto& s : kSymbols) {
    if (s.name == sym) return Unit{s.factor, 0.0, s.dim};
  }
  for (const auto& p : kPrefixes) {
    if (sym.size() <= p.name.size() || sym.substr(0, p.name.size()) != p.name) continue;
    const std::string_view rest = sym.substr(p.name.size());
    for (const auto& s : kSymbols) {
      if (s.prefixable && s.name == rest) return Unit{p.factor * s.factor, 0.0, s.dim};
    }
  }
  return std::nullopt;
}

std::string_view trim(std::string_view t) {
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  return t;
}

bool is_symbol_byte(unsigned char c) { return std::isalpha(c) || c == '%' || c >= 0x80; }

// "·" (U+00B7) is two bytes in UTF-8.
bool starts_with_middle_dot(std::string_view t) { return t.size() >= 2 && t.substr(0, 2) == "\u00b7"; }

[[noreturn]] void unknown_unit(std::string_view whole, std::string_view why) {
  throw InputError(fmt::format("unknown unit '{}' ({}); write units such as mm, kPa, MPa.s, kg/m^3, "
                               "deg, rpm, C",
                               whole, why));
}

}  // namespace

std::string dimension_name(const Dimension& d) {
  if (const auto* n = find_named(d)) return std::string(n->name);
  return si_unit(d);
}

std::string example_units(const Dimension& d) {
  if (const auto* n = find_named(d)) return std::string(n->examples);
  return si_unit(d);
}

std::string si_unit(const Dimension& d) {
  if (d == dims::pressure) return "Pa";
  if (d == dims::force) return "N";
  if (d == dims::viscosity) return "Pa.s";
  if (d == dims::density) return "kg/m^3";
  if (d == dims::energy) return "J";
  if (d == dims::frequency) return "Hz";
  if (d == dims::stiffness) return "N/m";
  std::string out;
  auto add = [&out](std::string_view sym, int e) {
    if (e == 0) return;
    if (!out.empty()) out += ' ';
    out += sym;
    if (e != 1) out += fmt::format("^{}", e);
  };
  add("m", d.m);
  add("kg", d.kg);
  add("s", d.s);
  add("K", d.K);
  add("rad", d.rad);
  return out;
}

Unit parse_unit(std::string_view text) {
  const std::string_view whole = trim(text);
  if (whole.empty()) return Unit{};
  if (whole == "C" || whole == "degC" || whole == "\u00b0C") return Unit{1.0, 273.15, dims::temperature};

  Unit result;
  std::string_view t = whole;
  bool divide_next = false;
  if (t.size() >= 2 && t[0] == '1' && t[1] == '/') {
    divide_next = true;
    t.remove_prefix(2);
  }
  bool expect_term = true;
  while (!t.empty()) {
    if (!expect_term) {
      if (t.front() == '/') {
        divide_next = true;
        t.remove_prefix(1);
      } else if (t.front() == '*' || t.front() == '.' || t.front() == ' ') {
        t.remove_prefix(1);
      } else if (starts_with_middle_dot(t)) {
        t.remove_prefix(2);
      } else {
        unknown_unit(whole, fmt::format("unexpected '{}'", t.front()));
      }
      t = trim(t);
      expect_term = true;
      continue;
    }
    std::size_t n = 0;
    while (n < t.size() && is_symbol_byte(static_cast<unsigned char>(t[n])) &&
           !starts_with_middle_dot(t.substr(n))) {
      ++n;
    }
    if (n == 0) unknown_unit(whole, "a unit symbol is missing");
    const std::string_view sym = t.substr(0, n);
    t.remove_prefix(n);
    int exponent = 1;
    if (!t.empty() && (t.front() == '^' || std::isdigit(static_cast<unsigned char>(t.front())) || t.front() == '-')) {
      if (t.front() == '^') t.remove_prefix(1);
      const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), exponent);
      if (ec != std::errc()) unknown_unit(whole, fmt::format("bad exponent after '{}'", sym));
      t.remove_prefix(static_cast<std::size_t>(ptr - t.data()));
    }
    const auto u = lookup_symbol(sym);
    if (!u) unknown_unit(whole, fmt::format("'{}' is not a unit pavetwin knows", sym));
    if (divide_next) exponent = -exponent;
    result.factor *= std::pow(u->factor, exponent);
    result.dim = result.dim * u->dim.pow(exponent);
    divide_next = false;
    expect_term = false;
  }
  if (expect_term) unknown_unit(whole, "it ends in an operator");
  return result;
}

Quantity parse_quantity(std::string_view text) {
  const std::string_view t = trim(text);
  if (t.empty()) throw InputError("empty value; write a number with its unit, such as '150 mm'");
  const char* begin = t.data();
  const char* end = t.data() + t.size();
  if (*begin == '+') ++begin;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) throw InputError(fmt::format("'{}' is out of the range of a double", t));
  if (ec != std::errc()) throw InputError(fmt::format("'{}' does not start with a number", t));
  if (std::isnan(value)) throw InputError(fmt::format("'{}' is not a number (NaN); give a finite value", t));
  if (std::isinf(value)) throw InputError(fmt::format("'{}' is infinite; give a finite value", t));
  const Unit u = parse_unit(std::string_view(ptr, static_cast<std::size_t>(end - ptr)));
  return Quantity{value * u.factor + u.offset, u.dim};
}

double parse_quantity(std::string_view text, const Dimension& expected) {
  const Quantity q = parse_quantity(text);
  if (q.dim == expected) return q.si;
  const bool bare = q.dim == dims::none && trim(text).find('%') == std::string_view::npos;
  if (bare) {
    throw InputError(fmt::format("'{}' has no unit; a {} needs one, such as {}", trim(text),
                                 dimension_name(expected), example_units(expected)));
  }
  throw InputError(fmt::format("'{}' is a {}, but a {} is needed ({})", trim(text), dimension_name(q.dim),
                               dimension_name(expected), example_units(expected)));
}

}  // namespace pavetwin::units
