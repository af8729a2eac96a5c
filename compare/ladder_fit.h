// The unscaled limit of a speed-up knob from a ladder of runs (issue 18): the outcomes fitted by a
// least-squares straight line in a variable of the knob's value (x, x^P or log x) and evaluated at
// the knob's limit, with the line's standard error there. The variable is the physics' guess at how
// the error scales: a Hertz overlap grows as the stiffness^(-2/3), a second-order integrator's error
// as the step^2, inertial effects roughly as the time compression.
#pragma once

#include <string>
#include <vector>

namespace pavetwin::compare {

struct FitVariable {
  std::string text = "x";
  double power = 1;  // x^power; 0 means log(x)
  double of(double x) const;  // throws InputError where x^P or log x is undefined
};

// "x", "x^P" (P a non-zero number) or "log(x)"; anything else is refused with the forms.
FitVariable parse_fit_variable(const std::string& text);

struct LadderEstimate {
  double value = 0;           // the line at the limit
  double standard_error = 0;  // of the line there: s * sqrt(1/n + (x0 - mean x)^2 / Sxx), s^2 = SSR / (n - 2)
  double slope = 0;           // d outcome / d variable
};

// Least squares through (variable(x_i), y_i), evaluated at variable(limit). Needs three or more
// distinct x (two fix a line but not its uncertainty).
LadderEstimate extrapolate_ladder(const std::vector<double>& x, const std::vector<double>& y, double limit, const FitVariable& variable);

}  // namespace pavetwin::compare
