// The Burgers element (trapezoidal update) against the analytic creep and relaxation of the Burgers
// model, its limits, its stability over step sizes, and its energy balance.
#include <cmath>
#include <limits>
#include <numbers>

#include <catch2/catch.hpp>

#include "dem/laws/burgers.h"

using namespace pavetwin::dem;

namespace {

// The normal mode of a 10 mm bond with Table 2's constants at 150 C (A_b / L_b = pi L_b / 4).
BurgersConstants table2_normal() {
  const double g = std::numbers::pi * 0.01 / 4.0;
  return {15.12e6 * g, 530.09e6 * g, 10.52e6 * g, 2.05e6 * g};
}

// Holds the force at F0 from the first step on and returns the worst relative error of the
// displacement against F0 J(t - h/2) for t >= t_min, over `periods` Maxwell times; `bounded` is false
// on NaN or runaway. (The trapezoidal rule reads the load as rising linearly over the first step;
// J(t - h/2) is the creep of that ramp to second order, exactly for the spring and the dashpot.)
double creep_error(const BurgersConstants& k, double h, double periods, double t_min, bool& bounded) {
  const BurgersStep s = burgers_step(k, h);
  const double F0 = 10.0;
  double F = 0.0, uk = 0.0, u = 0.0, worst = 0.0;
  const double t_end = periods * (std::isfinite(k.C_m) ? k.C_m / k.K_m : 10.0 * k.C_k / k.K_k);
  const double u_max = F0 * burgers_creep(k, t_end);
  bounded = true;
  const auto n = static_cast<long long>(std::ceil(t_end / h));
  for (long long i = 1; i <= n; ++i) {
    // The displacement increment that brings the force to F0 (the update solved for du).
    const double du = F0 / s.inv_x - s.y * F - s.kk_over_a * uk;
    burgers_advance(s, F, uk, du);
    u += du;
    const double t = i * h;
    if (!std::isfinite(u) || std::abs(u) > 1.01 * u_max) bounded = false;
    const double ref = F0 * burgers_creep(k, t - 0.5 * h);
    if (t >= t_min) worst = std::max(worst, std::abs(u - ref) / ref);
  }
  return worst;
}

}  // namespace

TEST_CASE("burgers: creep follows J(t) within 0.5 % over 10 relaxation times", "[burgers]") {
  const BurgersConstants k = table2_normal();
  bool bounded = true;
  CHECK(creep_error(k, 1e-3, 10.0, 0.01, bounded) < 0.005);
  CHECK(bounded);
}

TEST_CASE("burgers: relaxation under held displacement follows G(t)", "[burgers]") {
  const BurgersConstants k = table2_normal();
  const double h = 1e-3, u0 = 1e-4;
  const BurgersStep s = burgers_step(k, h);
  double F = 0.0, uk = 0.0, worst = 0.0;
  const double tau = k.C_m / k.K_m;
  for (long long i = 1; i * h <= 10 * tau; ++i) {
    burgers_advance(s, F, uk, i == 1 ? u0 : 0.0);
    const double t = i * h;
    if (t >= 0.01) worst = std::max(worst, std::abs(F - u0 * burgers_relaxation(k, t)) / (k.K_m * u0));
  }
  CHECK(worst < 0.005);
  CHECK(burgers_relaxation(k, 0.0) == Approx(k.K_m));
}

TEST_CASE("burgers: the limits reproduce the simpler models", "[burgers]") {
  const BurgersConstants b = table2_normal();
  const double inf = std::numeric_limits<double>::infinity();
  bool bounded = true;
  // eta1 -> inf: standard linear solid (creep saturates at 1/K_m + 1/K_k).
  BurgersConstants sls = b;
  sls.C_m = inf;
  CHECK(creep_error(sls, 1e-4, 5.0, 0.01, bounded) < 0.005);
  CHECK(burgers_creep(sls, 1e6) == Approx(1 / b.K_m + 1 / b.K_k));
  // E2 -> inf: Maxwell; relaxation F = K_m u0 exp(-K_m t / C_m).
  BurgersConstants maxwell = b;
  maxwell.K_k = inf;
  const double h = 1e-2, u0 = 1e-4;
  const BurgersStep s = burgers_step(maxwell, h);
  double F = 0.0, uk = 0.0, worst = 0.0;
  for (int i = 1; i * h <= 100.0; ++i) {
    burgers_advance(s, F, uk, i == 1 ? u0 : 0.0);
    worst = std::max(worst, std::abs(F - maxwell.K_m * u0 * std::exp(-maxwell.K_m * i * h / maxwell.C_m)) / (maxwell.K_m * u0));
  }
  CHECK(worst < 0.005);
  CHECK(uk == 0.0);
  // eta2 -> 0: Maxwell with the two springs in series.
  BurgersConstants soft = b;
  soft.C_k = 0.0;
  CHECK(creep_error(soft, 1e-2, 5.0, 0.05, bounded) < 0.005);
  // Elastic: F = K_m u at every step.
  BurgersConstants elastic;
  elastic.K_m = 1e5;
  const BurgersStep e = burgers_step(elastic, 1e-3);
  F = 0.0;
  uk = 0.0;
  double u = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double du = 1e-6 * std::sin(0.1 * i);
    CHECK(burgers_advance(e, F, uk, du) == 0.0);
    u += du;
    CHECK(F == Approx(1e5 * u).margin(1e-12));
  }
}

TEST_CASE("burgers: bounded and accurate for steps from 1e-6 s to 10 eta2/E2", "[burgers]") {
  const BurgersConstants k = table2_normal();
  const double tau_k = k.C_k / k.K_k;
  for (const double h : {1e-6, 1e-4, 1e-2, tau_k, 10.0 * tau_k}) {
    bool bounded = true;
    // Short steps: the first seconds; long steps: the whole creep. Accuracy is judged from 20 steps
    // and from 20 Kelvin times on (a step cannot resolve what happens within it).
    const double periods = h < 1e-3 ? 0.05 : 10.0;
    const double err = creep_error(k, h, periods, std::max(20 * h, 20 * tau_k < periods * 35 ? 20 * tau_k : 20 * h), bounded);
    INFO("h = " << h << ", error " << err);
    CHECK(bounded);
    CHECK(err < 0.005);
  }
}

TEST_CASE("burgers: dissipation is never negative and the energy balances", "[burgers]") {
  const BurgersConstants k = table2_normal();
  const double h = 1e-3;
  const BurgersStep s = burgers_step(k, h);
  double F = 0.0, uk = 0.0, work = 0.0, dissipated = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double du = 2e-6 * std::sin(0.01 * i) + 1e-7 * std::cos(0.37 * i);
    const double F0 = F;
    const double d = burgers_advance(s, F, uk, du);
    CHECK(d >= 0.0);
    dissipated += d;
    work += 0.5 * (F + F0) * du;
  }
  const double stored = 0.5 * F * F / k.K_m + 0.5 * k.K_k * uk * uk;
  CHECK(work == Approx(stored + dissipated).epsilon(1e-6));
  // Vector modes (shear, bending) use the same update per component.
  Vec3 Fv = Vec3::Zero(), ukv = Vec3::Zero();
  double Fs = 0.0, uks = 0.0;
  for (int i = 0; i < 100; ++i) {
    burgers_advance(s, Fv, ukv, Vec3(1e-6, 0, 0));
    burgers_advance(s, Fs, uks, 1e-6);
  }
  CHECK(Fv.x() == Approx(Fs));
}

TEST_CASE("burgers: a mode scaled from the unit element advances as its own element does", "[burgers]") {
  // The bond modes' constants are one unit element's times a geometric factor s (eq. 17-24):
  // burgers_advance_scaled(unit, s) must give burgers_advance(burgers_step(s k)) up to rounding,
  // its dissipation included, for Burgers, Maxwell (K_k = inf), standard-solid (C_m = inf) units.
  const double h = 2e-4;
  const BurgersConstants unit_burgers{15.12e6, 530.09e6, 10.52e6, 2.05e6};
  const BurgersConstants unit_maxwell{15.12e6, 530.09e6, std::numeric_limits<double>::infinity(), 0.0};
  const BurgersConstants unit_solid{15.12e6, std::numeric_limits<double>::infinity(), 10.52e6, 2.05e6};
  for (const BurgersConstants& unit : {unit_burgers, unit_maxwell, unit_solid}) {
    for (const double s : {7.85e-3, 3.1e-8, 2.4}) {
      const BurgersConstants scaled{s * unit.K_m, s * unit.C_m, s * unit.K_k, s * unit.C_k};
      const BurgersStep own = burgers_step(scaled, h), shared = burgers_step(unit, h);
      double F1 = 0.0, u1 = 0.0, F2 = 0.0, u2 = 0.0, d1 = 0.0, d2 = 0.0;
      for (int i = 0; i < 2000; ++i) {
        const double du = 1e-6 * std::sin(0.01 * i) * (i < 1000 ? 1.0 : 0.0);
        d1 += burgers_advance(own, F1, u1, du);
        d2 += burgers_advance_scaled(shared, s, 1.0 / s, F2, u2, du, true);
      }
      const double F_scale = std::max(std::abs(F1), 1e-30 + s * unit.K_m * 1e-6);
      CHECK(std::abs(F2 - F1) <= 1e-9 * F_scale);
      CHECK(std::abs(u2 - u1) <= 1e-9 * std::max(std::abs(u1), 1e-12));
      CHECK(std::abs(d2 - d1) <= 1e-9 * std::max(d1, 1e-30));
      CHECK(d1 > 0.0);
    }
  }
}
