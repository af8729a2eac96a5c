// Least-squares extrapolation of a knob's ladder to its limit (see ladder_fit.h).
#include "compare/ladder_fit.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::compare {

double FitVariable::of(double x) const {
  if (power == 1) return x;
  if (power > 0 && x >= 0) return std::pow(x, power);
  if (!(x > 0)) throw InputError(fmt::format("--extrapolate-in {}: the value {:g} must be positive", text, x));
  return power == 0 ? std::log(x) : std::pow(x, power);
}

FitVariable parse_fit_variable(const std::string& text) {
  if (text == "x") return {text, 1};
  if (text == "log(x)") return {text, 0};
  if (text.rfind("x^", 0) == 0) {
    std::size_t used = 0;
    double p = 0;
    try {
      p = std::stod(text.substr(2), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == text.size() - 2 && p != 0 && std::isfinite(p)) return {text, p};
  }
  throw InputError(fmt::format("--extrapolate-in '{}': give x, x^P with P a non-zero number (x^-0.6667: a Hertz overlap against "
                               "the stiffness; x^2: a second-order step error) or log(x)",
                               text));
}

LadderEstimate extrapolate_ladder(const std::vector<double>& x, const std::vector<double>& y, double limit, const FitVariable& variable) {
  if (x.size() != y.size() || x.size() < 3) throw InputError("--extrapolate-to needs a ladder of at least three values to fit a line and its uncertainty");
  const double n = static_cast<double>(x.size()), u0 = variable.of(limit);
  std::vector<double> u;
  for (const double xi : x) u.push_back(variable.of(xi));
  double mu = 0, my = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    mu += u[i] / n;
    my += y[i] / n;
  }
  double suu = 0, suy = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    suu += (u[i] - mu) * (u[i] - mu);
    suy += (u[i] - mu) * (y[i] - my);
  }
  if (!(suu > 0)) throw InputError("--extrapolate-to: the values must differ");
  LadderEstimate e;
  e.slope = suy / suu;
  e.value = my + e.slope * (u0 - mu);
  double ssr = 0;
  for (std::size_t i = 0; i < u.size(); ++i) ssr += std::pow(y[i] - (my + e.slope * (u[i] - mu)), 2);
  e.standard_error = std::sqrt(ssr / (n - 2.0) * (1.0 / n + (u0 - mu) * (u0 - mu) / suu));
  return e;
}

}  // namespace pavetwin::compare
