// Cooling of a freshly laid asphalt mat (PHYSICS.md §6, the paper's Fig. 20 / PaveCool): 1-D heat
// conduction through the mat's thickness on a base course, with convection and radiation to the
// air at the top. Finite volumes, explicit steps below the stability limit. It gives the mat's mean
// temperature at a time since laying, for the temperature of a compaction stage.
// All thermal properties are assumptions a scene states (defaults: typical dense asphalt and granular
// base values, documented in docs/physics.md).
#pragma once

#include <vector>

namespace pavetwin::dem {

struct CoolingSpec {
  double mat_thickness_m = 0.09;
  double initial_K = 423.15;          // laying temperature
  double air_K = 293.15;
  double base_K = 293.15;             // base course initial temperature
  double base_thickness_m = 0.3;      // below it the base stays at base_K
  double convection_W_m2K = 15.0;     // surface heat transfer coefficient (wind dependent)
  double emissivity = 0.9;            // 0: no radiation
  double mat_conductivity_W_mK = 1.2;
  double mat_heat_capacity_J_m3K = 2.0e6;   // rho c
  double base_conductivity_W_mK = 1.0;
  double base_heat_capacity_J_m3K = 1.8e6;
  int cells_per_layer = 30;
};

class MatCooling {
 public:
  explicit MatCooling(const CoolingSpec& spec);
  // Advances to `time_s` since laying (no-op if earlier than the current time).
  void advance_to(double time_s);
  double time_s() const { return time_s_; }
  double mean_mat_K() const;
  double surface_K() const { return T_.front(); }
  // Temperature at a depth below the surface [m] (linear between cell centres).
  double at_depth_K(double depth_m) const;

 private:
  void step(double dt);
  CoolingSpec spec_;
  std::vector<double> T_, dz_, k_, rc_;  // per cell, top first: mat cells then base cells
  int mat_cells_;
  double time_s_ = 0.0;
  double dt_max_;
};

}  // namespace pavetwin::dem
