// The extrapolation of a knob's ladder to its unscaled limit (compare/ladder_fit.h, issue 18):
// exact laws come back exactly, a textbook regression's intercept and its standard error by hand,
// and undefined variables or too few values are refused.
#include <cmath>

#include <catch2/catch.hpp>

#include "common/errors.h"
#include "compare/ladder_fit.h"

using namespace pavetwin;
using namespace pavetwin::compare;

TEST_CASE("ladder fit: a Hertz-like law in stiffness^(-2/3) extrapolates exactly to the unscaled stiffness", "[compare][tradeoff]") {
  const FitVariable v = parse_fit_variable("x^-0.6666667");
  const std::vector<double> k{0.01, 0.02, 0.04, 0.08};
  std::vector<double> h;
  for (const double ki : k) h.push_back(3.0 + 2.0 * std::pow(ki, -0.6666667));
  const LadderEstimate e = extrapolate_ladder(k, h, 1.0, v);
  CHECK(e.value == Approx(5.0).epsilon(1e-12));
  CHECK(e.standard_error < 1e-9);
  CHECK(e.slope == Approx(2.0).epsilon(1e-12));
  // The same points as a straight line in k miss the limit badly (the form matters).
  CHECK(std::abs(extrapolate_ladder(k, h, 1.0, parse_fit_variable("x")).value - 5.0) > 10.0);
}

TEST_CASE("ladder fit: the intercept and its standard error of a textbook regression", "[compare][tradeoff]") {
  // x = 1..4, y = 2, 4, 5, 4: slope 0.7, intercept 2.0, SSR 2.3, s^2 = 1.15,
  // se(intercept) = sqrt(1.15 (1/4 + 2.5^2 / 5)) = sqrt(1.725) (worked by hand).
  const LadderEstimate e = extrapolate_ladder({1, 2, 3, 4}, {2, 4, 5, 4}, 0.0, parse_fit_variable("x"));
  CHECK(e.slope == Approx(0.7));
  CHECK(e.value == Approx(2.0));
  CHECK(e.standard_error == Approx(std::sqrt(1.725)));
  // x^2 (a second-order step error) and log x: exact laws again.
  CHECK(extrapolate_ladder({0.05, 0.1, 0.2}, {1 + 0.0025 * 4, 1 + 0.01 * 4, 1 + 0.04 * 4}, 0.0, parse_fit_variable("x^2")).value ==
        Approx(1.0));
  CHECK(extrapolate_ladder({10, 100, 1000}, {1 + 0.5 * std::log(10.0), 1 + 0.5 * std::log(100.0), 1 + 0.5 * std::log(1000.0)}, 1.0,
                           parse_fit_variable("log(x)"))
            .value == Approx(1.0));
}

TEST_CASE("ladder fit: undefined variables, unknown forms and short ladders are refused", "[compare][tradeoff]") {
  for (const char* bad : {"x^", "x^0", "y", "x^a", "log x", "x^nan"}) CHECK_THROWS_AS(parse_fit_variable(bad), InputError);
  CHECK_THROWS_AS(extrapolate_ladder({0.0, 1, 2}, {1, 2, 3}, 1.0, parse_fit_variable("x^-1")), InputError);
  CHECK_THROWS_AS(extrapolate_ladder({1, 2, 3}, {1, 2, 3}, 0.0, parse_fit_variable("log(x)")), InputError);
  CHECK_THROWS_AS(extrapolate_ladder({1, 2}, {1, 2}, 0.0, parse_fit_variable("x")), InputError);
  CHECK_THROWS_AS(extrapolate_ladder({1, 1, 1}, {1, 2, 3}, 0.0, parse_fit_variable("x")), InputError);
}
