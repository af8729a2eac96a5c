// The Burgers element of the EVCM mortar bonds (PHYSICS.md §3-4; paper eq. 17-24): a Maxwell
// spring K_m and dashpot C_m in series with a Kelvin unit (spring K_k parallel to dashpot C_k).
// One element per bond mode (normal, shear, bending, torsion) with its own constants.
//
// Update over a step h, driven by the mode's displacement increment du, integrated with the
// trapezoidal (Crank-Nicolson) rule as PFC's Burgers contact does. With a = C_k/h + K_k/2 and
// b = C_k/h - K_k/2, the discrete relations
//   Kelvin:  a u_k' = b u_k + (F' + F)/2
//   total:   du = (F' - F)/K_m + h (F' + F)/(2 C_m) + (u_k' - u_k)
// give  F' = [du + F (1/K_m - h/(2C_m) - 1/(2a)) + K_k u_k / a] / (1/K_m + h/(2C_m) + 1/(2a)).
// The scheme is unconditionally stable in the viscous parts for any h against C/K. Limits: C_m = inf
// (no flow: standard linear solid), K_k = inf (rigid Kelvin: Maxwell), C_k = 0 (Kelvin spring only:
// Maxwell with springs in series), both (elastic spring K_m). Dissipation per step is never negative.
// Derivation and checks: docs/physics.md, "Burgers element".
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

#include "dem/vec.h"

namespace pavetwin::dem {

// Constants of one mode [N/m and N s/m, or N m/rad and N m s/rad for the rotational modes].
struct BurgersConstants {
  double K_m = 0.0;
  double C_m = std::numeric_limits<double>::infinity();
  double K_k = std::numeric_limits<double>::infinity();
  double C_k = 0.0;
};

// The step-size dependent factors of the update, computed once per bond and step size.
struct BurgersStep {
  double inv_x = 0.0;     // 1 / (1/K_m + h/(2C_m) + 1/(2a))
  double y = 0.0;         // 1/K_m - h/(2C_m) - 1/(2a)
  double kk_over_a = 0.0; // K_k / a
  double b_over_a = 0.0;  // b / a
  double half_over_a = 0.0;
  double h = 0.0;
  double C_m = 0.0, C_k = 0.0;
  bool kelvin = false;    // false: rigid Kelvin unit (u_k stays 0)
};

inline BurgersStep burgers_step(const BurgersConstants& k, double h) {
  BurgersStep s;
  s.h = h;
  s.C_m = k.C_m;
  s.C_k = k.C_k;
  s.kelvin = std::isfinite(k.K_k);
  const double flow = std::isfinite(k.C_m) ? h / (2.0 * k.C_m) : 0.0;
  double half_inv_a = 0.0;
  if (s.kelvin) {
    const double a = k.C_k / h + 0.5 * k.K_k;
    const double b = k.C_k / h - 0.5 * k.K_k;
    half_inv_a = 0.5 / a;
    s.kk_over_a = k.K_k / a;
    s.b_over_a = b / a;
    s.half_over_a = 0.5 / a;
  }
  s.inv_x = 1.0 / (1.0 / k.K_m + flow + half_inv_a);
  s.y = 1.0 / k.K_m - flow - half_inv_a;
  return s;
}

// Advances one element (force F, Kelvin displacement u_k) by the displacement increment du; returns
// the energy dissipated in its dashpots during the step [J], which is never negative.
template <class T>
inline double burgers_advance(const BurgersStep& s, T& F, T& u_k, const T& du) {
  const T F_new = s.inv_x * (du + s.y * F + s.kk_over_a * u_k);
  const T F_mean = 0.5 * (F_new + F);
  double dissipated = 0.0;
  if (std::isfinite(s.C_m)) {
    if constexpr (std::is_same_v<T, double>) {
      dissipated += F_mean * F_mean * s.h / s.C_m;
    } else {
      dissipated += F_mean.squaredNorm() * s.h / s.C_m;
    }
  }
  if (s.kelvin) {
    const T u_k_new = s.b_over_a * u_k + s.half_over_a * (F_new + F);
    if (s.C_k > 0.0) {
      const T rate = (u_k_new - u_k) / s.h;
      if constexpr (std::is_same_v<T, double>) {
        dissipated += s.C_k * rate * rate * s.h;
      } else {
        dissipated += s.C_k * rate.squaredNorm() * s.h;
      }
    }
    u_k = u_k_new;
  }
  F = F_new;
  return dissipated;
}

// A family of elements whose four constants are each s times those of one unit element (the
// bond modes of eq. 17-24 scale E1, eta1, E2, eta2 by one geometric factor: A_b/L_b or I/L_b, times
// the Poisson factors): with `unit` = burgers_step(unit constants, h), a = s a_unit, b = s b_unit, so
//   F' = inv_x_unit (s (du + K_k/a u_k) + y_unit F),   u_k' = (b/a) u_k + (1/(2 a_unit s)) (F' + F),
// which is burgers_advance(burgers_step(s k, h), ...) up to rounding, without a division per element.
// `inv_s` = 1/s. With `energy`, returns the dashpots' dissipation (else 0).
template <class T>
[[gnu::always_inline]] inline double burgers_advance_scaled(const BurgersStep& unit, double s, double inv_s, T& F, T& u_k,
                                                            const T& du, bool energy) {
  const T F_new = unit.inv_x * (s * (du + unit.kk_over_a * u_k) + unit.y * F);
  double dissipated = 0.0;
  if (unit.kelvin) {
    const T u_k_new = unit.b_over_a * u_k + (unit.half_over_a * inv_s) * (F_new + F);
    if (energy && unit.C_k > 0.0) {
      const T rate = (u_k_new - u_k) / unit.h;
      if constexpr (std::is_same_v<T, double>) {
        dissipated += s * unit.C_k * rate * rate * unit.h;
      } else {
        dissipated += s * unit.C_k * rate.squaredNorm() * unit.h;
      }
    }
    u_k = u_k_new;
  }
  if (energy && std::isfinite(unit.C_m)) {
    const T F_mean = 0.5 * (F_new + F);
    if constexpr (std::is_same_v<T, double>) {
      dissipated += F_mean * F_mean * unit.h * inv_s / unit.C_m;
    } else {
      dissipated += F_mean.squaredNorm() * unit.h * inv_s / unit.C_m;
    }
  }
  F = F_new;
  return dissipated;
}

// Elastic energy held by an element's springs, F^2 / (2 K_m) + K_k u_k^2 / 2 [J].
template <class T>
inline double burgers_stored(const BurgersConstants& k, const T& F, const T& u_k) {
  double f2 = 0.0, u2 = 0.0;
  if constexpr (std::is_same_v<T, double>) {
    f2 = F * F;
    u2 = u_k * u_k;
  } else {
    f2 = F.squaredNorm();
    u2 = u_k.squaredNorm();
  }
  return 0.5 * f2 / k.K_m + (std::isfinite(k.K_k) ? 0.5 * k.K_k * u2 : 0.0);
}

// Analytic creep compliance of the element: displacement per unit constant force applied at t = 0,
// J(t) = 1/K_m + t/C_m + (1 - exp(-K_k t / C_k)) / K_k (PHYSICS.md §4).
inline double burgers_creep(const BurgersConstants& k, double t) {
  double j = 1.0 / k.K_m;
  if (std::isfinite(k.C_m)) j += t / k.C_m;
  if (std::isfinite(k.K_k)) j += k.C_k > 0.0 ? (1.0 - std::exp(-k.K_k * t / k.C_k)) / k.K_k : 1.0 / k.K_k;
  return j;
}

// Analytic relaxation: force per unit displacement held from t = 0 (finite C_m, K_k, C_k > 0).
// From p0 F + p1 F' + p2 F'' = q1 u' + q2 u'' with p1 = C_m/K_m + C_m/K_k + C_k/K_k,
// p2 = C_m C_k/(K_m K_k), q1 = C_m, q2 = C_m C_k/K_k:
// G(t) = [(q1 - q2 r1) e^{-r1 t} - (q1 - q2 r2) e^{-r2 t}] / A, r1,2 = (p1 -+ A)/(2 p2), A = sqrt(p1^2 - 4 p2).
inline double burgers_relaxation(const BurgersConstants& k, double t) {
  const double p1 = k.C_m / k.K_m + k.C_m / k.K_k + k.C_k / k.K_k;
  const double p2 = k.C_m * k.C_k / (k.K_m * k.K_k);
  const double q1 = k.C_m, q2 = k.C_m * k.C_k / k.K_k;
  const double A = std::sqrt(p1 * p1 - 4.0 * p2);
  const double r1 = (p1 - A) / (2.0 * p2), r2 = (p1 + A) / (2.0 * p2);
  return ((q1 - q2 * r1) * std::exp(-r1 * t) - (q1 - q2 * r2) * std::exp(-r2 * t)) / A;
}

}  // namespace pavetwin::dem
