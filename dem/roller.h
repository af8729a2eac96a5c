// The roller (paper sec. 5.4; PHYSICS.md §7) as a device over a scene's walls: a drum wall rolling
// without slip along x over the mat (omega = up x v / R, so the lowest line of the drum is at rest),
// free to move vertically as a body of the drum's mass under its static load, passing forth and
// back. Stages that say `pass: forward` or `pass: backward` run one pass (travel / speed).
//
// Before the first pass and after each one the recorder measures the air void of every cell of the
// mat: slices (9 of 10 mm) by sectors across the width (LL, CL, CR, RR), by voxel union
// (dem/packing_voids.h), over the whole fixed box and below the mat's surface (the box fixed before
// rolling holds air above the sunk surface afterwards); the drum's vertical contact force averaged over the pass against its load;
// and the position of the tracked particle (the one nearest a given point at the start, Table 6).
#pragma once

#include <cstddef>
#include <cstdint>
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

struct RollerSpec {
  std::size_t drum = 0;              // wall index
  double speed_m_s = 0.0;            // along +x forward (time compression applied)
  double load_N = 0.0;               // static load on the drum slice
  double mass_kg = 0.0;              // its mass for the vertical motion (physical: walls are not mass-scaled)
  double travel_m = 0.0;             // per pass
  Vec3 mat_min = Vec3::Zero(), mat_max = Vec3::Zero();  // the mat box (measure region)
  int slices = 9;
  std::vector<std::string> sectors{"LL", "CL", "CR", "RR"};  // across y, from -y to +y
  // Per sector: whether the drum covers at least half its width (the drum rolls along x, so this
  // holds for the whole run; the paper's CL and CR).
  std::vector<bool> under_drum;
  double voxel_m = 1e-3;
  std::optional<Vec3> track_point;
  Vec3 up = Vec3::UnitZ();
  double pass_duration_s() const { return travel_m / speed_m_s; }
};

// Reads the scene's `roller:` section; the drum must be a drum wall with its axis along y.
// `gravity` is the physical one (its norm gives the drum's default mass, load / g).
RollerSpec read_roller(const config::Section& s, const std::vector<Wall>& walls, double rate_scale,
                       const Vec3& gravity);

struct PassRow {
  int pass = 0;                      // 0: before the first pass
  int direction = 0;                 // +1 forward, -1 backward, 0 for pass 0
  double mean_contact_force_N = 0.0; // drum's vertical contact force averaged over the pass
  double steady_contact_force_N = 0.0;  // ... over its middle half (no entry or exit transient)
  double drum_height_m = 0.0;        // drum centre at the end
  Vec3 tracked = Vec3::Zero();       // tracked particle's centre
  double air_void = 0.0;             // whole measured mat (the fixed box)
  double temperature_K = 0.0;
  std::vector<double> cell_air_void; // slice-major: slice k (bottom up), sector j -> k * sectors + j
  // The same below the mat's surface (packing_voids.h); NaN where not measured: a cell wholly above
  // the surface, or a row restored from a checkpoint written before this measure existed.
  double air_void_below_surface = 0.0;
  std::vector<double> cell_air_void_below_surface;
};

class RollerRecorder {
 public:
  // `writes`: this process writes the tables (rank 0 of a decomposed run).
  RollerRecorder(RollerSpec spec, std::filesystem::path folder, std::string comment, bool writes = true);
  // At a pass stage's start (not again on resume). The first call also records pass 0 and places
  // the drum on the mat (its surface touching the highest sphere under it). Collective.
  void start_pass(Engine& e, int direction, double temperature_K);
  void after_step(const System& s);
  // At the pass's end: measures and rewrites passes.csv and sector_voids.csv atomically. Collective.
  void end_pass(Engine& e, double temperature_K);
  const std::vector<PassRow>& rows() const { return rows_; }
  const RollerSpec& spec() const { return spec_; }
  std::string save() const;
  void restore(std::string_view bytes);

 private:
  PassRow measure(Engine& e, int pass, int direction, double temperature_K) const;
  void write_tables() const;
  void place_drum_on_mat(Engine& e) const;

  RollerSpec spec_;
  std::filesystem::path folder_;
  std::string comment_;
  bool writes_ = true;
  std::int64_t tracked_id_ = -1;
  int direction_ = 0;
  double force_time_ = 0.0, time_ = 0.0;
  double steady_force_time_ = 0.0, steady_time_ = 0.0;
  std::vector<PassRow> rows_;
};

}  // namespace pavetwin::dem
