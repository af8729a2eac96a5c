// Explicit finite-volume cooling of a mat on a base.
#include "dem/cooling.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::dem {
namespace {
constexpr double kStefanBoltzmann = 5.670374419e-8;  // [W/(m^2 K^4)]
}

MatCooling::MatCooling(const CoolingSpec& s) : spec_(s), mat_cells_(s.cells_per_layer) {
  if (!(s.mat_thickness_m > 0 && s.mat_conductivity_W_mK > 0 && s.mat_heat_capacity_J_m3K > 0 && s.cells_per_layer >= 2)) {
    throw InputError("cooling: the mat needs a positive thickness, conductivity and heat capacity, and 2 cells or more");
  }
  const int base_cells = s.base_thickness_m > 0 && s.base_conductivity_W_mK > 0 ? s.cells_per_layer : 0;
  for (int i = 0; i < mat_cells_; ++i) {
    T_.push_back(s.initial_K);
    dz_.push_back(s.mat_thickness_m / mat_cells_);
    k_.push_back(s.mat_conductivity_W_mK);
    rc_.push_back(s.mat_heat_capacity_J_m3K);
  }
  for (int i = 0; i < base_cells; ++i) {
    T_.push_back(s.base_K);
    dz_.push_back(s.base_thickness_m / base_cells);
    k_.push_back(s.base_conductivity_W_mK);
    rc_.push_back(s.base_heat_capacity_J_m3K);
  }
  // Explicit stability: dt < rho c dz^2 / (2 k) in every cell, and for the surface cell's
  // convection and (linearised) radiation.
  dt_max_ = 1e30;
  for (std::size_t i = 0; i < T_.size(); ++i) dt_max_ = std::min(dt_max_, 0.4 * rc_[i] * dz_[i] * dz_[i] / k_[i]);
  const double h_rad = 4.0 * s.emissivity * kStefanBoltzmann * std::pow(std::max(s.initial_K, s.air_K), 3);
  const double g_surface = 1.0 / (1.0 / (s.convection_W_m2K + h_rad) + 0.5 * dz_[0] / k_[0]);
  dt_max_ = std::min(dt_max_, 0.4 * rc_[0] * dz_[0] / (g_surface + 2.0 * k_[0] / dz_[0]));
}

void MatCooling::step(double dt) {
  const std::size_t n = T_.size();
  std::vector<double> q(n + 1, 0.0);  // heat flux downwards through face i (top of cell i) [W/m^2]
  // Surface: convection and radiation (linearised about the top cell, h_r = e sigma (T^2 + Ta^2)(T + Ta))
  // in series with the half cell between the cell centre and the surface.
  const double T0 = T_[0], Ta = spec_.air_K;
  const double h_surface = spec_.convection_W_m2K + spec_.emissivity * kStefanBoltzmann * (T0 * T0 + Ta * Ta) * (T0 + Ta);
  q[0] = -(T0 - Ta) / (1.0 / h_surface + 0.5 * dz_[0] / k_[0]);
  for (std::size_t i = 1; i < n; ++i) {
    // Series conductance of the two half cells.
    const double g = 1.0 / (0.5 * dz_[i - 1] / k_[i - 1] + 0.5 * dz_[i] / k_[i]);
    q[i] = g * (T_[i - 1] - T_[i]);
  }
  // Bottom: the base's far temperature (or an insulated mat without a base).
  if (static_cast<int>(n) > mat_cells_) q[n] = 2.0 * k_[n - 1] / dz_[n - 1] * (T_[n - 1] - spec_.base_K);
  for (std::size_t i = 0; i < n; ++i) T_[i] += dt * (q[i] - q[i + 1]) / (rc_[i] * dz_[i]);
}

void MatCooling::advance_to(double t) {
  while (time_s_ < t) {
    const double dt = std::min(dt_max_, t - time_s_);
    step(dt);
    time_s_ += dt;
  }
}

double MatCooling::mean_mat_K() const {
  double s = 0.0;
  for (int i = 0; i < mat_cells_; ++i) s += T_[static_cast<std::size_t>(i)];
  return s / mat_cells_;
}

double MatCooling::at_depth_K(double depth) const {
  double z = 0.5 * dz_[0];
  if (depth <= z) return T_[0];
  for (std::size_t i = 1; i < T_.size(); ++i) {
    const double z_next = z + 0.5 * (dz_[i - 1] + dz_[i]);
    if (depth <= z_next) return T_[i - 1] + (T_[i] - T_[i - 1]) * (depth - z) / (z_next - z);
    z = z_next;
  }
  return T_.back();
}

}  // namespace pavetwin::dem
