// The mat-cooling model against closed forms: a thin slab losing heat by convection cools
// exponentially; a thick mat with its surface held at the air temperature follows the erf solution.
#include <cmath>

#include <catch2/catch.hpp>

#include "common/config.h"
#include "dem/cooling.h"
#include "dem/scene.h"

using namespace pavetwin::dem;

TEST_CASE("cooling: a thin, well-conducting mat on nothing cools exponentially by convection", "[cooling]") {
  CoolingSpec s;
  s.mat_thickness_m = 0.01;
  s.mat_conductivity_W_mK = 1000.0;  // lumped: no gradient through the mat
  s.base_thickness_m = 0.0;          // insulated below
  s.emissivity = 0.0;
  s.convection_W_m2K = 20.0;
  s.cells_per_layer = 4;
  MatCooling m(s);
  const double tau = s.mat_heat_capacity_J_m3K * s.mat_thickness_m / s.convection_W_m2K;
  m.advance_to(tau);
  const double expected = s.air_K + (s.initial_K - s.air_K) * std::exp(-1.0);
  CHECK(m.mean_mat_K() == Approx(expected).epsilon(1e-3));
}

TEST_CASE("cooling: a thick mat with a fixed surface temperature follows the erf solution", "[cooling]") {
  CoolingSpec s;
  s.mat_thickness_m = 1.0;
  s.base_thickness_m = 0.0;
  s.emissivity = 0.0;
  s.convection_W_m2K = 1e7;  // the surface at the air temperature
  s.cells_per_layer = 200;
  MatCooling m(s);
  const double t = 1800.0;
  m.advance_to(t);
  const double alpha = s.mat_conductivity_W_mK / s.mat_heat_capacity_J_m3K;
  for (const double z : {0.02, 0.05, 0.1}) {
    const double expected = s.air_K + (s.initial_K - s.air_K) * std::erf(z / (2.0 * std::sqrt(alpha * t)));
    INFO("depth " << z << " m");
    CHECK(m.at_depth_K(z) == Approx(expected).epsilon(5e-3));
  }
}

TEST_CASE("cooling: a 90 mm mat at 150 C on a cool base loses tens of degrees in the first half hour", "[cooling]") {
  MatCooling m(CoolingSpec{});
  m.advance_to(600.0);
  const double after10 = m.mean_mat_K() - 273.15;
  m.advance_to(1800.0);
  const double after30 = m.mean_mat_K() - 273.15;
  CHECK(after10 < 150.0);
  CHECK(after30 < after10);
  CHECK(after30 > 40.0);
}

TEST_CASE("cooling: a scene's stage takes the mat's temperature at its cooling time", "[cooling]") {
  const auto doc = pavetwin::config::Document::parse(R"(name: cool
materials:
  - {name: grain, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
temperature: 150 C
mortar: {extrapolation: log_linear}
cooling: {mat_thickness: 90 mm, laying_temperature: 150 C, air_temperature: 20 C}
interactions:
  - {between: [grain, grain], normal: evcm, restitution: 0.3, friction: 0.7}
particles:
  region: {shape: box, min: [0 mm, 0 mm, 0 mm], max: [50 mm, 50 mm, 50 mm]}
  groups: [{count: 10, min_diameter: 5 mm, material: grain}]
time: {step_fraction: 0.2}
stages:
  - {name: pass 1, duration: 1 ms, cooling_time: 5 min}
  - {name: pass 2, duration: 1 ms, cooling_time: 20 min}
output: {folder: /tmp/pavetwin_cool}
)",
                                                     "cool.yaml");
  const Scene sc = read_scene(doc);
  MatCooling m(CoolingSpec{});
  m.advance_to(300.0);
  CHECK(sc.stages[0].temperature_K.value() == Approx(m.mean_mat_K()));
  m.advance_to(1200.0);
  CHECK(sc.stages[1].temperature_K.value() == Approx(m.mean_mat_K()));
  CHECK(*sc.stages[1].temperature_K < *sc.stages[0].temperature_K);
}
