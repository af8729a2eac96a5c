// Runs a scene's stages with its outputs: ParaView snapshots (.pvd of .vtp), a CSV history (time,
// energy, contacts, every wall's position and force), the resolved scene, atomic checkpoints, and
// the compaction device's tables (gyrations.csv; passes.csv and sector_voids.csv).
// A run stopped by Ctrl-C writes a checkpoint and throws Cancelled; `resume` continues a killed or
// stopped run from its last checkpoint, bit for bit, trimming outputs written after it.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/config.h"
#include "dem/engine.h"
#include "dem/scene.h"

namespace pavetwin::dem {

struct RunOptions {
  bool resume = false;
  bool progress = true;
  std::filesystem::path output_folder;  // empty: the scene's output folder
  // Stop after this many steps in total (tests of kill and resume); 0: no limit.
  long long max_steps = 0;
  // The engine that runs the scene (dem/engine.h); empty: the scene's System in this process. Under
  // MPI every rank calls run_scene with a decomposed one; the root writes the outputs.
  std::function<std::unique_ptr<Engine>(const Scene&)> engine;
};

struct StageResult {
  std::string name;
  double end_time_s = 0.0;
  bool settled = false;  // settle stages only
};

struct RunSummary {
  std::filesystem::path folder;
  long long steps = 0;            // steps taken in this invocation
  double simulated_s = 0.0;       // simulated time at the end
  double loop_wall_s = 0.0;       // wall time of the time loop
  double particle_steps_per_s = 0.0;
  System::StepTimes step_times;   // the loop's steps by phase (this rank's)
  double device_s = 0.0;          // the loop's gyratory or roller bookkeeping after each step
  double output_s = 0.0;          // the loop's history rows, snapshots and checkpoints
  double dt_s = 0.0;
  double critical_dt_s = 0.0;
  std::string critical_limited_by;
  bool resumed = false;
  bool finished = false;          // false when max_steps stopped it
  std::size_t particles = 0;
  std::vector<StageResult> stages;
  double inertial_number = 0.0;         // the device's estimate (0 without a device)
  std::vector<GyrationRow> gyrations;   // with a gyratory device (also gyrations.csv)
  std::vector<PassRow> passes;          // with a roller (also passes.csv, sector_voids.csv)
  bool stop_height_reached = false;
  System::Memory memory;                // what the system held at the end, per role
  // The gyratory sample's cylinder at the end (mould axis through the base point, base to ram).
  double sample_x_m = 0, sample_y_m = 0, sample_radius_m = 0, sample_bottom_m = 0, sample_top_m = 0;
};

RunSummary run_scene(const Scene& scene, const config::Document& doc, const RunOptions& options);

}  // namespace pavetwin::dem
