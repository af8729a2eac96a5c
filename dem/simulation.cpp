// The stage loop with outputs, checkpoints and resume.
#include "dem/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/atomic_file.h"
#include "common/cancel.h"
#include "common/errors.h"
#include "common/progress.h"
#include "dem/checkpoint.h"
#include "dem/engine.h"
#include "dem/insertion.h"
#include "dem/time_step.h"
#include "dem/vtk_output.h"

namespace pavetwin::dem {
namespace {

std::string history_header(const System& s, const OutputSettings& out) {
  const auto& pair = out.pair;
  std::string h = "step,time [s],kinetic_energy [J],rotational_energy [J],contacts,wall_contacts";
  if (s.options().track_energy) {
    h += ",gravity_potential [J],contact_elastic [J],bond_elastic [J],damping_dissipated [J],friction_dissipated [J],"
         "rolling_dissipated [J],bond_viscous_dissipated [J],wall_work [J],external_work [J],energy_total [J]";
  }
  if (pair.size() == 2) {
    h += ",pair_normal_force [N],pair_overlap [m],pair_tangential_force [N],pair_bending_moment [N m],"
         "pair_torsion_moment [N m],bonds";
  }
  for (const auto id : out.track) {
    h += fmt::format(",p{0}_x [m],p{0}_y [m],p{0}_z [m],p{0}_vx [m/s],p{0}_vy [m/s],p{0}_vz [m/s],p{0}_wx [rad/s],p{0}_wy [rad/s],"
                     "p{0}_wz [rad/s]",
                     id);
  }
  for (const auto& w : s.walls()) {
    h += fmt::format(",{0}_x [m],{0}_y [m],{0}_z [m],{0}_fx [N],{0}_fy [N],{0}_fz [N]", w.name);
  }
  return h + "\n";
}

// A row of the history (collective: the energies, counts and tracked particles are the whole scene's).
std::string history_row(Engine& engine, const OutputSettings& out) {
  const System& s = engine.system();
  const auto& pair = out.pair;
  const EnergyBalance e = engine.energy();
  const Engine::Counts counts = engine.counts();
  std::string row = fmt::format("{},{:.9g},{:.9g},{:.9g},{},{}", s.step_count(), s.time_s(), e.kinetic, e.rotational,
                                counts.contacts, counts.wall_contacts);
  if (s.options().track_energy) {
    row += fmt::format(",{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g}", e.potential,
                       e.contact_elastic, e.bond_elastic, e.damping, e.friction, e.rolling, e.bond_viscosity, e.wall_work,
                       e.external_work, e.total());
  }
  if (pair.size() == 2) {
    const System::PairReading r = engine.pair_reading(pair[0], pair[1]);
    row += fmt::format(",{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}", r.normal_force_N, r.overlap_m, r.tangential_force_N,
                       r.bending_moment_Nm, r.torsion_moment_Nm, counts.bonds);
  }
  for (const auto id : out.track) {
    const Engine::ParticleState p = engine.particle(id);
    row += fmt::format(",{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g}", p.x.x(), p.x.y(), p.x.z(), p.v.x(),
                       p.v.y(), p.v.z(), p.omega.x(), p.omega.y(), p.omega.z());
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

// The paths the stages up to `index` left on the walls, without restarting them (resume: the time
// along each path is in the checkpoint).
void reattach_paths(System& s, const Scene& scene, std::size_t index) {
  for (std::size_t k = 0; k <= index && k < scene.stages.size(); ++k) {
    for (const auto& m : scene.stages[k].walls) {
      if (!m.sets_motion()) continue;
      for (auto& w : s.walls()) {
        if (w.name == m.wall) w.path = m.path;
      }
    }
  }
}

void apply_motions(System& s, const Stage& stage) {
  for (const auto& m : stage.walls) {
    for (auto& w : s.walls()) {
      if (w.name != m.wall) continue;
      if (m.sets_motion()) {
        w.path = m.path;
        w.path_time_s = 0.0;
        if (m.path) w.velocity.setZero();
      }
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

// The mortar temperature in force at stage `index`: the last stage up to it that sets one, else
// the scene's (0 when the scene has none).
double temperature_at(const Scene& scene, std::size_t index) {
  for (std::size_t k = index + 1; k-- > 0;) {
    if (scene.stages[k].temperature_K) return *scene.stages[k].temperature_K;
  }
  return scene.temperature_K.value_or(0.0);
}

double mean_diameter_m(const Particles& p) {
  double sum = 0.0;
  for (const double r : p.radius) sum += 2.0 * r;
  return p.size() > 0 ? sum / static_cast<double>(p.size()) : 0.0;
}

double max_density(const ContactModel& model) {
  double rho = 0.0;
  for (const auto& m : model.materials()) rho = std::max(rho, m.density_kg_m3);
  return rho;
}

// Inertial number of the device's loading (dem/speedup.h): the gyratory's shear rate is the tilt
// times the gyration rate under the ram pressure; the roller's is the drum's rotation rate under
// its load spread over the drum's width and a contact arc of a tenth of its radius (an estimate).
double device_inertial_number(const Scene& scene, const System& sys, const Particles& bed) {
  const double d = mean_diameter_m(bed);
  const double rho = max_density(sys.model());
  if (scene.gyratory) {
    return inertial_number(scene.gyratory->tilt_rad * scene.gyratory->rate_rad_s, d, rho, scene.gyratory->pressure_Pa);
  }
  if (scene.roller) {
    const Wall& drum = sys.walls()[scene.roller->drum];
    const double width = std::isfinite(drum.half_length_m) ? 2.0 * drum.half_length_m : 0.2;
    const double pressure = scene.roller->load_N / (width * 0.1 * drum.radius_m);
    return inertial_number(scene.roller->speed_m_s / drum.radius_m, d, rho, pressure);
  }
  return 0.0;
}

}  // namespace

RunSummary run_scene(const Scene& scene, const config::Document& doc, const RunOptions& options) {
  RunSummary summary;
  summary.folder = options.output_folder.empty() ? scene.output.folder : options.output_folder;
  const auto& folder = summary.folder;
  std::unique_ptr<Engine> engine = options.engine ? options.engine(scene) : make_system_engine(scene);
  const bool root = engine->root();
  if (root) {
    std::filesystem::create_directories(folder);
    doc.write_resolved(folder / (scene.name + ".resolved.yaml"));
  }
  const Particles& start = engine->bed();  // the whole bed at the start (gathered once)
  // The scene's own (over its stages' temperatures) when it has one; otherwise the bed's at the start
  // (the gathered bed's members name their bodies by id, which is their index among the scene's).
  const CriticalStep crit = scene.critical.dt_s > 0.0 ? scene.critical
                                                      : critical_time_step(start, engine->system().model(), engine->system().walls(), scene.clumps);
  summary.critical_dt_s = crit.dt_s;
  summary.critical_limited_by = crit.limited_by;
  summary.dt_s = scene.options.dt_s;
  summary.particles = scene.particles.size();

  // The compaction device's recorder, when the scene has one.
  const std::string comment = fmt::format("# scene {}; {}{}\n", scene.name, scene.speedup.describe(),
                                          scene.temperature_extrapolated ? "; mortar constants EXTRAPOLATED outside their table" : "");
  std::optional<GyrationRecorder> gyratory;
  std::optional<RollerRecorder> roller;
  if (scene.gyratory) gyratory.emplace(*scene.gyratory, folder / "gyrations.csv", comment, root);
  if (scene.roller) roller.emplace(*scene.roller, folder, comment, root);
  auto device_state = [&] { return gyratory ? gyratory->save() : roller ? roller->save() : std::string(); };
  if (scene.gyratory || scene.roller) {
    summary.inertial_number = device_inertial_number(scene, engine->system(), start);
    if (root && summary.inertial_number > kQuasiStaticInertialNumber) {
      spdlog::warn("inertial number {:.2g} > {:g}: the loading is no longer quasi-static ({}); lower the time compression "
                   "or the density scale",
                   summary.inertial_number, kQuasiStaticInertialNumber, scene.speedup.describe());
    }
  }

  const auto checkpoint = folder / "checkpoint.bin";
  const auto history = folder / "history.csv";
  PvdSeries pvd(folder / "particles.pvd");
  RunProgress progress;
  auto snapshot = [&] {
    const auto snap = folder / fmt::format("particles_{:05}.vtp", progress.snapshots++);
    engine->snapshot(snap, scene.output.contacts);
    if (root) pvd.add(engine->system().time_s(), snap);
  };
  // Whether to resume is the root's finding (only it reads the folder); the checkpoint's bytes travel from it.
  std::string saved;
  if (root && options.resume && std::filesystem::exists(checkpoint)) {
    saved = read_file(checkpoint);
    if (saved.empty()) throw InputError(fmt::format("{}: the checkpoint is empty; delete it to start over", checkpoint.string()));
  }
  engine->share(saved);
  if (!saved.empty()) {
    const Checkpoint c = parse_checkpoint(saved, checkpoint.string());
    saved = {};
    engine->restore_state(c.state, c.portable, checkpoint.string());
    progress = c.progress;
    if (gyratory) {
      gyratory->restore(c.device);
      gyratory->write_table();
    }
    if (roller) roller->restore(c.device);
    System& sys = engine->system();
    reattach_paths(sys, scene, progress.stage);
    if (root) {
      pvd.load();
      pvd.truncate_after(sys.time_s());
      trim_history(history, sys.step_count());
    }
    summary.resumed = true;
    if (root) spdlog::info("resumed from {} at t = {:.6g} s (step {})", checkpoint.string(), sys.time_s(), sys.step_count());
  } else {
    const std::string row = history_row(*engine, scene.output);
    if (root) write_file_atomically(history, history_header(engine->system(), scene.output) + row);
    snapshot();
    progress.next_snapshot_s = scene.output.snapshot_every_s;
    progress.next_history_s = scene.output.history_every_s;
    progress.next_checkpoint_s = scene.output.checkpoint_every_s;
    if (gyratory) gyratory->write_table();
  }
  System& sys = engine->system();  // after a restore, which may build it afresh
  std::ofstream history_out;
  if (root) history_out.open(history, std::ios::app);
  auto history_line = [&] {
    const std::string row = history_row(*engine, scene.output);
    if (root) history_out << row;
  };

  const long long first_step = sys.step_count();
  const auto t0 = std::chrono::steady_clock::now();
  sys.reset_step_times();
  // Wall-clock seconds of the loop's device and output work (the steps' own phases: System::step_times).
  auto since = [](std::chrono::steady_clock::time_point from) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count();
  };
  auto save = [&] {
    Checkpoint c;
    c.state = engine->save_state(c.portable);
    if (!root) return;
    history_out.flush();
    pvd.flush();
    c.progress = progress;
    c.device = device_state();
    write_checkpoint(checkpoint, c);
  };
  bool stopped = false;
  for (; progress.stage < scene.stages.size() && !stopped; ++progress.stage, progress.stage_started = false) {
    const Stage& stage = scene.stages[progress.stage];
    const double temperature_K = temperature_at(scene, progress.stage);
    // On resume the temperature of the stage (or the last stage before it that set one) is set again.
    if (stage.temperature_K || (summary.resumed && scene.mortar_table && temperature_K != scene.temperature_K.value_or(0.0))) {
      const auto at = scene.mortar_table->at(temperature_K, scene.extrapolation);
      if (root && at.extrapolated) spdlog::warn("stage '{}': {:.1f} C is outside the mortar table; its constants are extrapolated",
                                                stage.name, temperature_K - 273.15);
      sys.set_mortar(scene.speedup.compress(at.burgers), temperature_K);
    }
    if (!progress.stage_started) {
      apply_motions(sys, stage);
      if (stage.gyrations > 0) {
        gyratory->start(sys);
        gyratory->begin_stage();
      }
      if (stage.pass != 0) roller->start_pass(*engine, stage.pass, temperature_K);
      progress.stage_started = true;
      progress.stage_start_s = sys.time_s();
    }
    const double length = stage.settle ? stage.settle->max_time_s : stage.duration_s;
    // The stage's steps so far, counted in steps of dt: a stage runs by time, so one whose step
    // changes (time.before_bonds) or that resumes at another (--new-time-step) still ends at its length.
    auto steps_in = [&](double dt) { return static_cast<long long>(std::llround((sys.time_s() - progress.stage_start_s) / dt)); };
    auto stage_steps = [&](double dt) { return static_cast<long long>(std::llround(length / dt)); };
    Progress bar(fmt::format("{}: {}", scene.name, stage.name), length * 1e3, "simulated ms", options.progress && root);
    StageResult result{stage.name, 0.0, false};
    while (true) {
      const double next_dt = time_step_at(sys.options(), sys.time_s());
      if (steps_in(next_dt) >= stage_steps(next_dt)) break;
      sys.step();
      const double dt = sys.step_s();
      const auto device_start = std::chrono::steady_clock::now();
      // The device sees every step before any checkpoint of it, so a resumed run sums the same.
      if (stage.gyrations > 0 && gyratory->after_step(*engine, stage.gyrations, stage.stop_height_m, temperature_K)) break;
      if (stage.pass != 0) roller->after_step(sys);
      const auto output_start = std::chrono::steady_clock::now();
      summary.device_s += std::chrono::duration<double>(output_start - device_start).count();
      const long long taken = steps_in(dt);
      const bool every_100 = sys.step_count() % 100 == 0;
      if (scene.output.history_every_s > 0 ? sys.time_s() >= progress.next_history_s - 0.5 * dt : every_100) {
        history_line();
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
      summary.output_s += since(output_start);
      if (every_100) bar.update((sys.time_s() - progress.stage_start_s) * 1e3);
      if (stage.settle && taken % stage.settle->check_every == 0 && static_cast<double>(taken) * dt >= stage.settle->min_time_s &&
          engine->kinetic_ratio() < stage.settle->kinetic_ratio) {
        result.settled = true;
        break;
      }
      if (every_100 && engine->any(cancel_requested())) {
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
      const double ratio = engine->kinetic_ratio();
      if (root) spdlog::warn("stage '{}' did not settle within {} s (kinetic ratio {:.3g} > {:.3g})", stage.name, length, ratio,
                             stage.settle->kinetic_ratio);
    }
    if (stage.pass != 0) roller->end_pass(*engine, temperature_K);
    result.end_time_s = sys.time_s();
    summary.stages.push_back(result);
    if (root) spdlog::info("stage '{}' done at t = {:.6g} s", stage.name, sys.time_s());
  }
  summary.loop_wall_s = since(t0);
  summary.step_times = sys.step_times();
  summary.steps = sys.step_count() - first_step;
  summary.simulated_s = sys.time_s();
  summary.finished = !stopped;
  if (gyratory) {
    summary.gyrations = gyratory->rows();
    summary.stop_height_reached = gyratory->stop_reached();
    const auto& g = *scene.gyratory;
    const Vec3 base = sys.walls()[g.base].point;
    summary.sample_x_m = base.x();
    summary.sample_y_m = base.y();
    summary.sample_radius_m = sys.walls()[g.mould].radius_m;
    summary.sample_bottom_m = base.dot(g.up);
    summary.sample_top_m = sys.walls()[g.ram].point.dot(g.up);
  }
  if (roller) summary.passes = roller->rows();
  summary.memory = engine->memory();
  summary.particle_steps_per_s =
      summary.loop_wall_s > 0 ? static_cast<double>(summary.steps) * static_cast<double>(summary.particles) / summary.loop_wall_s : 0.0;
  if (stopped) {
    // Where a killed run would be: the last checkpoint stays as it was written.
    return summary;
  }
  history_line();
  if (root) history_out.flush();
  snapshot();
  // The final packing as a table (compare/ reads it): coats and aggregate cores, velocities and spins.
  const Particles& p = engine->bed();
  if (root) {
    std::string packing =
        "id,x [m],y [m],z [m],radius [m],core_radius [m],clump,vx [m/s],vy [m/s],vz [m/s],wx [rad/s],wy [rad/s],wz [rad/s]\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
      packing += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g}\n", p.id[i],
                             p.x[i].x(), p.x[i].y(), p.x[i].z(), p.radius[i], p.core(i), p.clump.empty() ? -1 : p.clump[i],
                             p.v[i].x(), p.v[i].y(), p.v[i].z(), p.omega[i].x(), p.omega[i].y(), p.omega[i].z());
    }
    write_file_atomically(folder / "particles_final.csv", packing);
  }
  save();
  return summary;
}

}  // namespace pavetwin::dem
