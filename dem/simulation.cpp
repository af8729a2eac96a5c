// The stage loop with outputs, checkpoints and resume.
#include "dem/simulation.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/atomic_file.h"
#include "common/cancel.h"
#include "common/errors.h"
#include "common/progress.h"
#include "dem/checkpoint.h"
#include "dem/insertion.h"
#include "dem/time_step.h"
#include "dem/vtk_output.h"

namespace pavetwin::dem {
namespace {

std::string history_header(const System& s, const std::vector<std::int64_t>& pair) {
  std::string h = "step,time [s],kinetic_energy [J],rotational_energy [J],contacts";
  if (pair.size() == 2) h += ",pair_normal_force [N],pair_overlap [m],bonds";
  for (const auto& w : s.walls()) {
    h += fmt::format(",{0}_x [m],{0}_y [m],{0}_z [m],{0}_fx [N],{0}_fy [N],{0}_fz [N]", w.name);
  }
  return h + "\n";
}

std::string history_row(const System& s, const std::vector<std::int64_t>& pair) {
  const EnergyBalance e = s.energy();
  std::string row = fmt::format("{},{:.9g},{:.9g},{:.9g},{}", s.step_count(), s.time_s(), e.kinetic, e.rotational, s.contact_count());
  if (pair.size() == 2) {
    const auto [force, overlap] = s.pair_force_and_overlap(pair[0], pair[1]);
    row += fmt::format(",{:.9g},{:.9g},{}", force, overlap, s.bond_count());
  }
  for (const auto& w : s.walls()) {
    row += fmt::format(",{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", w.point.x(), w.point.y(), w.point.z(), w.force.x(),
                       w.force.y(), w.force.z());
  }
  return row + "\n";
}

// Keeps the header and the rows up to `step` of an existing history (resume after a kill).
void trim_history(const std::filesystem::path& file, long long step) {
  std::ifstream in(file);
  std::string line, out;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      out += line + "\n";
      header = false;
      continue;
    }
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    try {
      if (std::stoll(line.substr(0, comma)) > step) break;
    } catch (const std::exception&) {
      break;  // a row cut by the kill
    }
    out += line + "\n";
  }
  write_file_atomically(file, out);
}

void apply_motions(System& s, const Stage& stage) {
  for (const auto& m : stage.walls) {
    for (auto& w : s.walls()) {
      if (w.name != m.wall) continue;
      if (m.velocity) w.velocity = *m.velocity;
      if (m.omega) w.omega = *m.omega;
      if (m.servo_force_N) {
        w.servo = true;
        w.servo_target_N = *m.servo_force_N;
        w.servo_gain_m_per_Ns = m.servo_gain_m_per_Ns;
        w.servo_max_speed_m_s = m.servo_max_speed_m_s;
      }
      if (m.stop_servo) {
        w.servo = false;
        w.velocity.setZero();
      }
    }
  }
}


}  // namespace

RunSummary run_scene(const Scene& scene, const config::Document& doc, const RunOptions& options) {
  RunSummary summary;
  summary.folder = options.output_folder.empty() ? scene.output.folder : options.output_folder;
  const auto& folder = summary.folder;
  std::filesystem::create_directories(folder);
  doc.write_resolved(folder / (scene.name + ".resolved.yaml"));

  System sys(scene.model, scene.particles, scene.walls, scene.options, scene.clumps);
  const CriticalStep crit = critical_time_step(sys.particles(), sys.model(), sys.walls());
  summary.dt_s = scene.options.dt_s;
  summary.critical_dt_s = crit.dt_s;
  summary.critical_limited_by = crit.limited_by;
  summary.particles = sys.particles().size();
  const double dt = scene.options.dt_s;

  const auto checkpoint = folder / "checkpoint.bin";
  const auto history = folder / "history.csv";
  PvdSeries pvd(folder / "particles.pvd");
  RunProgress progress;
  if (options.resume && std::filesystem::exists(checkpoint)) {
    read_checkpoint(checkpoint, sys, progress);
    pvd.load();
    pvd.truncate_after(sys.time_s());
    trim_history(history, sys.step_count());
    summary.resumed = true;
    spdlog::info("resumed from {} at t = {:.6g} s (step {})", checkpoint.string(), sys.time_s(), sys.step_count());
  } else {
    write_file_atomically(history, history_header(sys, scene.output.pair) + history_row(sys, scene.output.pair));
    const auto snap = folder / fmt::format("particles_{:05}.vtp", progress.snapshots++);
    write_particles_vtp(snap, sys, scene.output.contacts);
    pvd.add(sys.time_s(), snap);
    progress.next_snapshot_s = scene.output.snapshot_every_s;
    progress.next_history_s = scene.output.history_every_s;
    progress.next_checkpoint_s = scene.output.checkpoint_every_s;
  }
  std::ofstream history_out(history, std::ios::app);

  const long long first_step = sys.step_count();
  const auto t0 = std::chrono::steady_clock::now();
  auto snapshot = [&] {
    const auto snap = folder / fmt::format("particles_{:05}.vtp", progress.snapshots++);
    write_particles_vtp(snap, sys, scene.output.contacts);
    pvd.add(sys.time_s(), snap);
  };
  auto save = [&] {
    history_out.flush();
    write_checkpoint(checkpoint, sys, progress);
  };
  bool stopped = false;
  for (; progress.stage < scene.stages.size() && !stopped; ++progress.stage, progress.stage_started = false) {
    const Stage& stage = scene.stages[progress.stage];
    if (stage.temperature_K) {
      const auto at = scene.mortar_table->at(*stage.temperature_K, scene.extrapolation);
      if (at.extrapolated) spdlog::warn("stage '{}': {:.1f} C is outside the mortar table; its constants are extrapolated",
                                        stage.name, *stage.temperature_K - 273.15);
      sys.set_mortar(at.burgers, *stage.temperature_K);
    }
    if (!progress.stage_started) {
      apply_motions(sys, stage);
      progress.stage_started = true;
      progress.stage_start_s = sys.time_s();
    }
    const double length = stage.settle ? stage.settle->max_time_s : stage.duration_s;
    const auto stage_steps = static_cast<long long>(std::llround(length / dt));
    const long long start_step = static_cast<long long>(std::llround(progress.stage_start_s / dt));
    Progress bar(fmt::format("{}: {}", scene.name, stage.name), static_cast<double>(stage_steps), "steps", options.progress);
    StageResult result{stage.name, 0.0, false};
    while (sys.step_count() - start_step < stage_steps) {
      sys.step();
      const long long taken = sys.step_count() - start_step;
      const bool every_100 = sys.step_count() % 100 == 0;
      if (scene.output.history_every_s > 0 ? sys.time_s() >= progress.next_history_s - 0.5 * dt : every_100) {
        history_out << history_row(sys, scene.output.pair);
        progress.next_history_s += scene.output.history_every_s;
      }
      if (scene.output.snapshot_every_s > 0 && sys.time_s() >= progress.next_snapshot_s - 0.5 * dt) {
        snapshot();
        progress.next_snapshot_s += scene.output.snapshot_every_s;
      }
      if (scene.output.checkpoint_every_s > 0 && sys.time_s() >= progress.next_checkpoint_s - 0.5 * dt) {
        progress.next_checkpoint_s += scene.output.checkpoint_every_s;
        save();
      }
      if (every_100) bar.update(static_cast<double>(taken));
      if (stage.settle && taken % stage.settle->check_every == 0 && kinetic_ratio(sys) < stage.settle->kinetic_ratio) {
        result.settled = true;
        break;
      }
      if (every_100 && cancel_requested()) {
        save();
        throw Cancelled(fmt::format("stopped at t = {:.6g} s; checkpoint {}; continue with --resume", sys.time_s(),
                                    checkpoint.string()));
      }
      if (options.max_steps > 0 && sys.step_count() - first_step >= options.max_steps) {
        stopped = true;
        break;
      }
    }
    bar.finish();
    if (stopped) break;
    if (stage.settle && !result.settled) {
      spdlog::warn("stage '{}' did not settle within {} s (kinetic ratio {:.3g} > {:.3g})", stage.name, length,
                   kinetic_ratio(sys), stage.settle->kinetic_ratio);
    }
    result.end_time_s = sys.time_s();
    summary.stages.push_back(result);
    spdlog::info("stage '{}' done at t = {:.6g} s", stage.name, sys.time_s());
  }
  summary.loop_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.steps = sys.step_count() - first_step;
  summary.simulated_s = sys.time_s();
  summary.finished = !stopped;
  summary.particle_steps_per_s =
      summary.loop_wall_s > 0 ? static_cast<double>(summary.steps) * static_cast<double>(summary.particles) / summary.loop_wall_s : 0.0;
  if (stopped) {
    // Where a killed run would be: the last checkpoint stays as it was written.
    return summary;
  }
  history_out << history_row(sys, scene.output.pair);
  history_out.flush();
  snapshot();
  save();
  return summary;
}

}  // namespace pavetwin::dem
