// Damping factors from restitution coefficients for the Hertz contact (dem/laws/hertz_mindlin.h).
//
// With delta = X x0 and t = T t0 (x0, t0 from the impact velocity) the damped Hertz contact
// m* delta'' = -(4/3) E* sqrt(R*) delta^1.5 - eta sqrt(2 E* sqrt(R*) m*) delta^0.25 delta'
// becomes X'' = -X^1.5 - c X^0.25 X' with c = eta sqrt(3/2): the restitution depends on eta only.
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>

#include <fmt/format.h>

#include "common/errors.h"
#include "dem/laws/hertz_mindlin.h"

namespace pavetwin::dem {
namespace {

// Rebound speed of the dimensionless contact entered at X = 0 with X' = 1 (the no-attraction rule
// applied: the force never pulls). RK4 with a step of 1e-4 of the undamped contact time.
double dimensionless_rebound(double c) {
  double x = 0.0, v = 1.0;
  const double h = 2.9432 * 1e-4;
  auto accel = [c](double x_, double v_) {
    if (x_ <= 0.0) return 0.0;
    const double a = -std::pow(x_, 1.5) - c * std::pow(x_, 0.25) * v_;
    return std::min(a, 0.0);
  };
  for (int i = 0; i < 2'000'000; ++i) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0.0 && i > 0) {
      // Linear interpolation of the crossing; the velocity is nearly constant there.
      const double f = x / (x - xn);
      return -(v + f * (vn - v));
    }
    x = xn;
    v = vn;
  }
  return 0.0;
}

}  // namespace

double liggghts_eta_for_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) {
    throw InputError(fmt::format("restitution {} is outside (0, 1]; give a coefficient of restitution such as 0.3", e));
  }
  const double l = std::log(e);
  return -2.0 * std::sqrt(5.0 / 6.0) * l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

double hertz_restitution_for_eta(double eta) { return dimensionless_rebound(eta * std::sqrt(1.5)); }

double hertz_eta_for_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) {
    throw InputError(fmt::format("restitution {} is outside (0, 1]; give a coefficient of restitution such as 0.3", e));
  }
  if (e == 1.0) return 0.0;
  // The bisection integrates some 40 rebounds (a tenth of a second); a scene's pair laws, and a
  // process's scenes, mostly share a few coefficients: each is solved once.
  static std::mutex solved_mutex;
  static std::map<double, double> solved;
  const std::lock_guard lock(solved_mutex);
  if (const auto it = solved.find(e); it != solved.end()) return it->second;
  double lo = 0.0, hi = 1.0;
  while (hertz_restitution_for_eta(hi) > e) hi *= 2.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (hertz_restitution_for_eta(mid) > e ? lo : hi) = mid;
  }
  return solved[e] = 0.5 * (lo + hi);
}

}  // namespace pavetwin::dem

namespace pavetwin::dem {
double linear_zeta_for_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) {
    throw InputError(fmt::format("restitution {} is outside (0, 1]; give a coefficient of restitution such as 0.3", e));
  }
  const double l = std::log(e);
  return -l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}
}  // namespace pavetwin::dem
