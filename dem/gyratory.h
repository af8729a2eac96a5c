// The Superpave gyratory compactor (paper sec. 5.1, 5.3; PHYSICS.md §7) as a device over a scene's
// walls: a mould cylinder whose axis gyrates (tilted by the internal angle, 0.82 deg, its tilt
// turning about the vertical at 30 rpm without spinning the mould) between a base plate and a ram
// plate that stay horizontal; the ram holds the pressure (600 kPa) by force control.
//
// Stages that say `gyrate: {gyrations: N, stop_height: 55 mm}` run up to N gyrations and stop early
// when the sample height (ram minus base) reaches the stop height. Per gyration the recorder writes
// the height, the ram pressure averaged over the gyration, the air void of the sample (voxel union
// of the coated spheres in the mould below the ram, dem/packing_voids.h) and the temperature.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/config.h"
#include "dem/engine.h"
#include "dem/system.h"
#include "dem/vec.h"

namespace pavetwin::dem {

struct GyratorySpec {
  std::size_t mould = 0, ram = 0, base = 0;  // wall indices
  double tilt_rad = 0.0;                      // internal angle
  double rate_rad_s = 0.0;                    // gyration speed (time compression applied)
  double pressure_Pa = 0.0;                   // on the ram
  double area_m2 = 0.0;                       // the mould's cross-section
  double ram_max_speed_m_s = 0.0;             // servo limit (time compression applied)
  double ram_gain_m_per_Ns = 0.0;             // servo gain (likewise)
  double ram_integral_time_s = 0.0;           // servo integral time (likewise)
  double voxel_m = 0.5e-3;                    // for the air void per gyration
  Vec3 up = Vec3::UnitZ();
  double period_s() const;
};

// Reads the scene's `gyratory:` section; the walls must exist with the right shapes (a cylinder
// mould, plane ram and base). `rate_scale` is the time compression.
GyratorySpec read_gyratory(const config::Section& s, const std::vector<Wall>& walls, double rate_scale, const Vec3& gravity);

struct GyrationRow {
  long gyration = 0;
  double time_s = 0.0;
  double height_m = 0.0;
  double mean_pressure_Pa = 0.0;  // ram force over the area, averaged over the gyration
  double air_void = 0.0;
  double temperature_K = 0.0;     // 0 when the scene has none
  long escaped = 0;               // particle centres outside the mould, below the base or above the ram
};

// Follows a run through its gyrate stages: starts the motion, averages the ram force, writes one row
// per gyration to `file` (CSV, `comment` lines first) and says when a stage is done. Its counters go into checkpoints.
class GyrationRecorder {
 public:
  // `writes`: this process writes the table (rank 0 of a decomposed run).
  GyrationRecorder(GyratorySpec spec, std::filesystem::path file, std::string comment, bool writes = true);
  // At a gyrate stage's start (not again on resume): the mould gyrates, the ram holds the pressure.
  void start(System& s) const;
  // After each step: true when the stage's gyrations are done or the stop height is reached. At a
  // gyration's end it measures the whole bed (collective).
  bool after_step(Engine& e, long max_gyrations, std::optional<double> stop_height_m, double temperature_K);
  void begin_stage();  // counts gyrations of the stage from here
  double height_m(const System& s) const;
  // The stop height was reached: later gyrate stages end at once.
  bool stop_reached() const { return reached_; }
  const std::vector<GyrationRow>& rows() const { return rows_; }
  std::string save() const;
  void restore(std::string_view bytes);
  // Rewrites the whole table (atomically; it holds the rows up to the last gyration).
  void write_table() const;

 private:
  GyratorySpec spec_;
  std::filesystem::path file_;
  std::string comment_;
  bool writes_ = true;
  long done_ = 0;            // gyrations completed in the whole run
  long stage_first_ = 0;     // gyrations completed before this stage
  bool reached_ = false;
  double push_time_ = 0.0;   // integral of the ram force over the gyration in progress [N s]
  double time_ = 0.0;        // its duration so far [s]
  std::vector<GyrationRow> rows_;
};

}  // namespace pavetwin::dem
