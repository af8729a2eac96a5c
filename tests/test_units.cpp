// Units: the paper's unit words become SI; missing, unknown and wrong units are refused.
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "common/errors.h"
#include "common/units.h"

using namespace pavetwin;
using namespace pavetwin::units;
using Catch::Matchers::Contains;

TEST_CASE("units: the paper's quantities parse to SI", "[units]") {
  CHECK(parse_quantity("150 mm", dims::length) == Approx(0.150));
  CHECK(parse_quantity("600 kPa", dims::pressure) == Approx(600e3));
  CHECK(parse_quantity("0.82 deg", dims::angle) == Approx(0.82 * std::numbers::pi / 180));
  CHECK(parse_quantity("30 rpm", dims::angular_velocity) == Approx(std::numbers::pi));
  CHECK(parse_quantity("150 C", dims::temperature) == Approx(423.15));
  CHECK(parse_quantity("-10 degC", dims::temperature) == Approx(263.15));
  CHECK(parse_quantity("52 GPa", dims::pressure) == Approx(52e9));
  CHECK(parse_quantity("530.09 MPa.s", dims::viscosity) == Approx(530.09e6));
  CHECK(parse_quantity("2.05 MPa*s", dims::viscosity) == Approx(2.05e6));
  CHECK(parse_quantity("7800 kg/m^3", dims::density) == Approx(7800));
  CHECK(parse_quantity("2.65 g/cm3", dims::density) == Approx(2650));
  CHECK(parse_quantity("729.55 cm^3", dims::volume) == Approx(729.55e-6));
  CHECK(parse_quantity("1 mm/s", dims::velocity) == Approx(1e-3));
  CHECK(parse_quantity("9.81 m/s^2", dims::acceleration) == Approx(9.81));
  CHECK(parse_quantity("4.6 kN", dims::force) == Approx(4600));
  CHECK(parse_quantity("1e5 N/m", dims::stiffness) == Approx(1e5));
  CHECK(parse_quantity("2 C/min", dims::cooling_rate) == Approx(2.0 / 60));
  CHECK(parse_quantity("30 %", dims::none) == Approx(0.3));
  CHECK(parse_quantity("0.7", dims::none) == Approx(0.7));
  CHECK(parse_quantity("150mm", dims::length) == Approx(0.150));
  CHECK(parse_quantity("5 1/s", dims::frequency) == Approx(5));
  CHECK(parse_quantity("1 \u00b5m", dims::length) == Approx(1e-6));
  CHECK(parse_quantity("2 h", dims::time) == Approx(7200));
  CHECK(parse_quantity("1 Pa\u00b7s", dims::viscosity) == Approx(1));
}

TEST_CASE("units: a missing unit names the dimension and examples", "[units]") {
  CHECK_THROWS_WITH(parse_quantity("150", dims::length), Contains("has no unit") && Contains("length") && Contains("mm"));
}

TEST_CASE("units: a wrong dimension is refused", "[units]") {
  CHECK_THROWS_WITH(parse_quantity("150 kPa", dims::length), Contains("pressure") && Contains("length"));
  CHECK_THROWS_WITH(parse_quantity("0.82 mm", dims::angle), Contains("angle"));
}

TEST_CASE("units: unknown units, malformed numbers, NaN and infinity are refused", "[units]") {
  CHECK_THROWS_AS(parse_quantity("3 furlongs", dims::length), InputError);
  CHECK_THROWS_WITH(parse_quantity("3 furlongs", dims::length), Contains("unknown unit"));
  CHECK_THROWS_WITH(parse_quantity("abc mm", dims::length), Contains("does not start with a number"));
  CHECK_THROWS_WITH(parse_quantity("nan mm", dims::length), Contains("NaN"));
  CHECK_THROWS_WITH(parse_quantity("inf mm", dims::length), Contains("infinite"));
  CHECK_THROWS_WITH(parse_quantity("", dims::length), Contains("empty"));
  CHECK_THROWS_WITH(parse_quantity("1 kg/", dims::density), Contains("unknown unit"));
}

TEST_CASE("units: dimension names and SI units for messages", "[units]") {
  CHECK(dimension_name(dims::pressure) == "pressure or modulus");
  CHECK(si_unit(dims::density) == "kg/m^3");
  CHECK(si_unit(Dimension{2, 0, -1, 0, 0}) == "m^2 s^-1");
  CHECK(parse_unit("kN/mm").dim == dims::stiffness);
  CHECK(parse_unit("kN/mm").factor == Approx(1e6));
}
