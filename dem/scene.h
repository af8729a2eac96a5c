// A DEM scene file (YAML, see docs/scenes.md): materials, interactions per material pair,
// particles (inserted at random from size groups or Table 5, or read from a CSV file), walls, gravity,
// the time step, speed-ups, a compaction device (gyratory compactor or roller), neighbour-list
// settings, stages (settle, run for a duration with wall motions, gyrate, or a roller pass) and
// output settings. read_scene() turns the file into the parts of a System; every value is checked
// by the common reader (units, ranges, unknown keys) and the resolved file is kept.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/config.h"
#include "dem/contact_model.h"
#include "dem/gyratory.h"
#include "dem/insertion.h"
#include "dem/mortar_temperature.h"
#include "dem/roller.h"
#include "dem/speedup.h"
#include "dem/system.h"
#include "dem/time_step.h"

namespace pavetwin::dem {

// A change of one wall's motion at the start of a stage.
struct WallMotion {
  std::string wall;
  std::optional<Vec3> velocity;   // [m/s]
  std::optional<Vec3> omega;      // [rad/s]
  std::optional<double> servo_force_N;  // start force control holding this force (pressure x area)
  double servo_gain_m_per_Ns = 0.0;
  double servo_max_speed_m_s = 0.0;
  bool stop_servo = false;
  // A prescribed path from the stage's start: a sine (oscillation) or a table of offsets (path file).
  std::shared_ptr<const TimeFunction> path;
  // Whether the entry sets the wall's motion (velocity, path or servo): a path ends when another does.
  bool sets_motion() const { return velocity || path || servo_force_N; }
};

struct Stage {
  std::string name;
  std::optional<double> temperature_K;     // the mortar's temperature from this stage on
  double duration_s = 0.0;                 // run this long (time compression applied), or
  std::optional<SettleOptions> settle;     // run until settled, or
  long gyrations = 0;                      // gyrate (the scene's gyratory device) this many times,
  std::optional<double> stop_height_m;     //   stopping early at this sample height, or
  int pass = 0;                            // +1 / -1: one roller pass forward / backward
  std::vector<WallMotion> walls;
};

struct OutputSettings {
  std::filesystem::path folder;
  double snapshot_every_s = 0.0;    // ParaView snapshots; 0: first and last only
  double history_every_s = 0.0;     // CSV history rows; 0: every 100 steps
  double checkpoint_every_s = 0.0;  // 0: only at the end
  bool contacts = false;            // write contacts as lines in the snapshots
  std::vector<std::int64_t> pair;   // two particle ids whose normal force and overlap go into the history
  std::vector<std::int64_t> track;  // particle ids whose position, velocity and spin go into the history
};

// The digital sample a scene's particles were drawn from (a Table 5 sample or a user's mix), kept
// for the run's summary and report.
struct SampleBand {
  double upper_m, lower_m;
  long count;
  double share;              // of the particles' aggregate volume [-]
  std::size_t templates;     // library templates the band's grains were drawn from; 0: spheres
  bool templates_in_band;    // they fall in the band (false: none did, the nearest sizes were taken)
};
struct SampleInfo {
  std::string source;        // "Table 5 lab", or the mix's name
  std::string mix_file;      // empty for Table 5
  double coat_factor;
  double fines_cutoff_m;     // the speed-up's cut-off (0: none)
  std::string template_file; // empty: spheres
  std::string template_pick; // "by_size" or "any"
  std::vector<SampleBand> bands;
};

struct Scene {
  std::string name;
  std::filesystem::path file;
  ContactModel model{{}};
  Particles particles;
  Clumps clumps;  // rigid bodies whose member spheres are in `particles`; empty without templates
  std::vector<Wall> walls;
  SystemOptions options;
  bool force_time_step = false;
  std::optional<double> step_fraction;  // time step as a fraction of the critical one
  // The smallest critical step over the temperatures the scene runs at (its own and every stage's):
  // the one `step_fraction` and the checks refer to (dt_s 0 in a Scene not read from a file).
  CriticalStep critical;
  // time.before_bonds: the critical step of the physics before the EVCM bonds form (no bonds, no
  // coated core contacts), which the steps before them (options.dt_before_bonds_s, until
  // options.bonds_start_s) are checked against; dt_s 0 without the key.
  CriticalStep critical_before_bonds;
  SpeedUp speedup;
  std::optional<double> fines_cutoff_m;  // a sample's cut-off (bands at or below it in the mortar)
  std::optional<SampleInfo> sample;      // when the particles are a Table 5 sample or a mix's
  std::optional<GyratorySpec> gyratory;
  std::optional<RollerSpec> roller;
  std::vector<Stage> stages;
  OutputSettings output;
  // The mortar over temperature (Table 2 unless the scene names a table), when a temperature is set.
  std::optional<MortarTable> mortar_table;
  Extrapolation extrapolation = Extrapolation::none;
  std::optional<double> temperature_K;
  bool temperature_extrapolated = false;  // some stage runs outside the table (warned in outputs)
};

// What a caller may set in place of the scene file's own keys.
struct SceneOverrides {
  // A template library (a scan's grains, `pavetwin reconstruct`) for the scene's Table 5 or mix
  // sample, in place of its `template` key (`simulate --grains`, a project's `simulate.grains`).
  std::filesystem::path sample_grains;
};

// Reads and validates a scene; relative paths in it are resolved against the scene's folder.
// The Document is kept by the caller to write the resolved file next to the outputs.
Scene read_scene(const config::Document& doc, const SceneOverrides& overrides = {});

// Reads spheres from a CSV with columns x, y, z, radius (units in brackets, or the `_m` suffix of
// the shared benchmark beds) and, optionally, vx, vy, vz [velocity], wx, wy, wz [angular velocity],
// material (a name of the scene's; default `material`, which may then be absent) and motion (free, fixed or
// prescribed: the velocity and spin kept whatever the forces).
void read_particle_file(const std::filesystem::path& file, std::optional<std::uint16_t> material, const ContactModel& model,
                        Particles& out);

}  // namespace pavetwin::dem
