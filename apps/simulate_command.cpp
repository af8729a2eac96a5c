// `pavetwin simulate SCENE.yaml`: runs a DEM scene and writes its outputs and a summary.json.
#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "apps/stages.h"
#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"
#include "dem/scene.h"
#include "dem/simulation.h"
#include "dem/laws/bond.h"
#include "dem/time_step.h"
#ifdef PAVETWIN_MPI
#include <mpi.h>

#include "dem/domain_engine.h"
#endif

namespace pavetwin::app {
namespace {

// The mortar in force at the scene's temperature (after time compression) and the Burgers element of
// each bond mode for a bond between two spheres of the mean radius (eq. 17-24), when the scene has
// EVCM laws; null otherwise.
nlohmann::json mortar_summary(const dem::Scene& scene) {
  const auto& mats = scene.model.materials();
  for (std::uint16_t a = 0; a < mats.size(); ++a) {
    for (std::uint16_t b = a; b < mats.size(); ++b) {
      const dem::PairLaw& law = scene.model.law(a, b);
      if (law.normal != dem::NormalLaw::evcm) continue;
      const dem::BurgersMaterial& m = law.evcm.mortar;
      double mean_r = 0.0;
      for (const double r : scene.particles.radius) mean_r += r;
      mean_r /= std::max<std::size_t>(scene.particles.size(), 1);
      const double L = 2.0 * mean_r;
      const dem::BurgersModes modes = dem::burgers_modes(dem::bond_geometry(L), m, m.E1_Pa);
      auto mode = [](const dem::BurgersConstants& k, const char* unit_k, const char* unit_c) {
        return nlohmann::json{{fmt::format("K_maxwell [{}]", unit_k), k.K_m},
                              {fmt::format("C_maxwell [{}]", unit_c), k.C_m},
                              {fmt::format("K_kelvin [{}]", unit_k), k.K_k},
                              {fmt::format("C_kelvin [{}]", unit_c), k.C_k}};
      };
      return {{"between", {mats[a].name, mats[b].name}},
              {"E1_MPa", m.E1_Pa * 1e-6},
              {"eta1_MPa_s", m.eta1_Pa_s * 1e-6},
              {"E2_MPa", m.E2_Pa * 1e-6},
              {"eta2_MPa_s", m.eta2_Pa_s * 1e-6},
              {"poisson_ratio", m.poisson},
              {"viscosities_time_compressed_by", scene.speedup.time_compression},
              {"bond_strengths_MPa",
               {{"tensile", law.evcm.strength.tensile_Pa * 1e-6},
                {"compressive", law.evcm.strength.compressive_Pa * 1e-6},
                {"shear", law.evcm.strength.shear_Pa * 1e-6}}},
              {"bond_modes",
               {{"bond_length_m", L},
                {"note", "a bond between two spheres of the mean radius (K, C scale with L for the forces, L^3 for the moments)"},
                {"normal", mode(modes.normal, "N/m", "N s/m")},
                {"shear", mode(modes.shear, "N/m", "N s/m")},
                {"bending", mode(modes.bending, "N m/rad", "N m s/rad")},
                {"torsion", mode(modes.torsion, "N m/rad", "N m s/rad")}}}};
    }
  }
  return nullptr;
}

// The digital sample (Table 5 or a mix, spheres or a library's grains), per band.
nlohmann::json sample_summary(const dem::SampleInfo& s) {
  nlohmann::json j = {{"source", s.source},
                      {"mix_file", s.mix_file},
                      {"coat_factor", s.coat_factor},
                      {"fines_cutoff_m", s.fines_cutoff_m},
                      {"shapes", s.template_file.empty() ? "spheres" : "templates"},
                      {"template_file", s.template_file},
                      {"template_pick", s.template_pick}};
  for (const auto& b : s.bands) {
    j["bands"].push_back({{"upper_mm", b.upper_m * 1e3},
                          {"lower_mm", b.lower_m * 1e3},
                          {"count", b.count},
                          {"share_of_particle_volume", b.share},
                          {"templates", b.templates},
                          {"templates_in_band", b.templates_in_band}});
  }
  return j;
}

// Where the time loop's wall-clock time went (rank 0's under MPI): the steps' phases, the device's
// bookkeeping and the outputs, each in seconds and as a share of the loop, and the two shares that
// bound thread scaling: the time outside the threaded phases (one thread works, Amdahl's serial
// fraction) and the threads' waiting at the pair passes' ends.
nlohmann::json time_breakdown(const dem::RunSummary& s) {
  const auto& t = s.step_times;
  const double loop = s.loop_wall_s;
  const double known = t.integrate_s + t.rebuild_s + t.pair_forces_s + t.reductions_s + t.halo_s + s.device_s + s.output_s;
  const double threaded = t.integrate_s + t.neighbour_search_s + t.pair_forces_s;
  nlohmann::json j = {{"integrate_s", t.integrate_s},
                      {"rebuild_s", t.rebuild_s},
                      {"neighbour_search_s", t.neighbour_search_s},
                      {"pair_forces_s", t.pair_forces_s},
                      {"reductions_s", t.reductions_s},
                      {"halo_s", t.halo_s},
                      {"device_s", s.device_s},
                      {"output_s", s.output_s},
                      {"other_s", std::max(0.0, loop - known)}};
  j["single_thread_share"] = loop > 0 ? std::clamp(1.0 - threaded / loop, 0.0, 1.0) : 0.0;
  j["pair_pass_wait_share"] = t.pair_capacity_s > 0 ? std::clamp(1.0 - t.pair_busy_s / t.pair_capacity_s, 0.0, 1.0) : 0.0;
  return j;
}

// The number of processes an MPI launcher started this one among (Open MPI, MPICH and Slurm's PMI
// set these), 1 when run on its own.
int launched_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    if (const char* v = std::getenv(name)) {
      try {
        return std::max(1, std::stoi(v));
      } catch (const std::exception&) {
      }
    }
  }
  return 1;
}


#ifdef PAVETWIN_MPI
// MPI for the life of a decomposed run. A rank that fails alone (a file it cannot write, a bug)
// aborts the job, since the others would wait for it in their next collective; a stop that every
// rank agreed on (Ctrl-C, dem/engine.h's any) ends them all normally.
class MpiRun {
 public:
  MpiRun() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    if (rank_ != 0) spdlog::set_level(spdlog::level::err);  // one log: rank 0's
  }
  MpiRun(const MpiRun&) = delete;
  MpiRun& operator=(const MpiRun&) = delete;
  ~MpiRun() { MPI_Finalize(); }
  [[noreturn]] void abort(const std::exception& e) const {
    spdlog::error("rank {}: {}", rank_, e.what());
    MPI_Abort(MPI_COMM_WORLD, dynamic_cast<const InputError*>(&e) != nullptr ? 1 : 2);
    std::abort();
  }

 private:
  int rank_ = 0;
};
#endif

int run_decomposed_or_not(const SimulateOptions& opt, const GlobalOptions& global, int ranks);

}  // namespace

int run_simulate(const SimulateOptions& opt, const GlobalOptions& global) {
  const int ranks = launched_ranks();
#ifdef PAVETWIN_MPI
  if (ranks > 1) {
    MpiRun mpi;
    try {
      return run_decomposed_or_not(opt, global, ranks);
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      mpi.abort(e);
    }
  }
#else
  // N copies of one run would each compute the whole scene and write the same files over each other.
  if (ranks > 1) {
    throw InputError(fmt::format("pavetwin simulate was started as one of {} MPI ranks, but this build has no MPI; build with "
                                 "-DPAVETWIN_MPI=ON (bash scripts/build.sh -DPAVETWIN_MPI=ON, docs/mpi.md), or run it as one "
                                 "process with --threads for the cores",
                                 ranks));
  }
#endif
  return run_decomposed_or_not(opt, global, 1);
}

namespace {

// The run on this process, as one of `ranks` MPI ranks (1: the scene's System here).
int run_decomposed_or_not(const SimulateOptions& opt, const GlobalOptions& global, int ranks) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const auto doc = config::Document::load(opt.scene);
  dem::SceneOverrides overrides;
  overrides.sample_grains = opt.grains;
  dem::Scene scene = dem::read_scene(doc, overrides);
  scene.options.accept_other_step = opt.new_time_step;
  dem::RunOptions ro;
  ro.resume = opt.resume;
  ro.progress = !global.quiet;
  ro.output_folder = opt.out;
  ro.max_steps = opt.max_steps;
#ifdef PAVETWIN_MPI
  if (ranks > 1) ro.engine = [](const dem::Scene& sc) { return dem::make_domain_engine(MPI_COMM_WORLD, sc); };
#endif
  // Against the scene's critical step: its coldest stage's when a stage is colder than the start.
  const dem::CriticalStep& crit = scene.critical;
  spdlog::info("scene '{}': {} particles, {} walls, time step {:.4g} s ({:.3g} of the critical {:.4g} s: {})", scene.name,
               scene.particles.size(), scene.walls.size(), scene.options.dt_s, scene.options.dt_s / crit.dt_s, crit.dt_s,
               crit.limited_by);
  const dem::CriticalStep& before = scene.critical_before_bonds;
  if (scene.options.dt_before_bonds_s > 0.0) {
    spdlog::info("before the bonds form at {:g} s: time step {:.4g} s ({:.3g} of the critical {:.4g} s without them: {})",
                 scene.options.bonds_start_s, scene.options.dt_before_bonds_s, scene.options.dt_before_bonds_s / before.dt_s,
                 before.dt_s, before.limited_by);
  }
  const dem::RunSummary s = dem::run_scene(scene, doc, ro);
  int rank = 0;
#ifdef PAVETWIN_MPI
  if (ranks > 1) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
#endif
  if (rank != 0) return 0;  // rank 0 writes the summary
  nlohmann::json j;
  j["scene"] = scene.name;
  j["scene_file"] = opt.scene;
  j["particles"] = s.particles;
  j["walls"] = scene.walls.size();
  j["time_step_s"] = s.dt_s;
  j["critical_time_step_s"] = s.critical_dt_s;
  j["critical_time_step_from"] = s.critical_limited_by;
  j["time_step_fraction_of_critical"] = s.dt_s / s.critical_dt_s;
  if (scene.options.dt_before_bonds_s > 0.0) {
    j["before_bonds"] = {{"until_s", scene.options.bonds_start_s},
                         {"time_step_s", scene.options.dt_before_bonds_s},
                         {"critical_time_step_s", before.dt_s},
                         {"critical_time_step_from", before.limited_by},
                         {"time_step_fraction_of_critical", scene.options.dt_before_bonds_s / before.dt_s}};
  }
  j["steps_this_run"] = s.steps;
  j["simulated_time_s"] = s.simulated_s;
  j["loop_wall_time_s"] = s.loop_wall_s;
  j["particle_steps_per_s"] = s.particle_steps_per_s;
  j["time_breakdown"] = time_breakdown(s);
  const auto& m = s.memory;
  j["memory_bytes"] = {{"particles", m.particles},   {"coats", m.coats}, {"clumps", m.clumps}, {"neighbour_list", m.neighbour_list},
                       {"pair_forces", m.pair_forces}, {"tangential_history", m.tangential_history}, {"bonds", m.bonds}, {"total", m.total()}};
  j["threads"] = omp_get_max_threads();  // per rank
  j["ranks"] = ranks;
  j["resumed"] = s.resumed;
  if (scene.temperature_K) j["temperature_C"] = *scene.temperature_K - 273.15;
  if (const auto mortar = mortar_summary(scene); !mortar.is_null()) j["mortar"] = mortar;
  // A temperature outside the mortar table is flagged in every output that reports the run.
  j["temperature_extrapolated"] = scene.temperature_extrapolated;
  if (scene.temperature_extrapolated) spdlog::warn("the mortar's constants are extrapolated outside its table in this run");
  j["finished"] = s.finished;
  // Speed-ups bought (PHYSICS.md §9), repeated in every output of the run.
  if (scene.fines_cutoff_m) j["fines_cutoff_m"] = *scene.fines_cutoff_m;
  if (scene.sample) j["sample"] = sample_summary(*scene.sample);
  j["speedup"] = {{"stiffness_scale", scene.speedup.stiffness_scale},
                  {"density_scale", scene.speedup.density_scale},
                  {"time_compression", scene.speedup.time_compression},
                  {"fines_mass_scale", scene.speedup.fines_mass_scale},
                  {"fines_below_m", scene.speedup.fines_below_m},
                  {"materials", scene.speedup.materials},
                  {"description", scene.speedup.describe()}};
  if (scene.gyratory || scene.roller) {
    j["inertial_number"] = s.inertial_number;
    j["quasi_static"] = s.inertial_number <= dem::kQuasiStaticInertialNumber;
  }
  for (const auto& g : s.gyrations) {
    j["gyrations"].push_back({{"gyration", g.gyration},
                              {"height_mm", g.height_m * 1e3},
                              {"mean_ram_pressure_kPa", g.mean_pressure_Pa * 1e-3},
                              {"air_void", g.air_void},
                              {"escaped", g.escaped}});
  }
  if (scene.gyratory) {
    j["stop_height_reached"] = s.stop_height_reached;
    j["sample_cylinder_m"] = {{"x", s.sample_x_m}, {"y", s.sample_y_m}, {"radius", s.sample_radius_m},
                              {"bottom", s.sample_bottom_m}, {"top", s.sample_top_m}};
  }
  for (const auto& p : s.passes) {
    j["passes"].push_back({{"pass", p.pass},
                           {"direction", p.direction},
                           {"mean_drum_contact_force_N", p.mean_contact_force_N},
                           {"steady_drum_contact_force_N", p.steady_contact_force_N},
                           {"drum_load_N", scene.roller->load_N},
                           {"air_void", p.air_void},
                           {"tracked_mm", {p.tracked.x() * 1e3, p.tracked.y() * 1e3, p.tracked.z() * 1e3}}});
  }
  for (const auto& st : s.stages) j["stages"].push_back({{"name", st.name}, {"end_time_s", st.end_time_s}, {"settled", st.settled}});
  write_file_atomically(s.folder / "summary.json", j.dump(2) + "\n");
  spdlog::info("{} steps in {:.2f} s: {:.3g} particle-steps/s on {} rank(s) of {} thread(s); outputs in {}", s.steps, s.loop_wall_s,
               s.particle_steps_per_s, ranks, omp_get_max_threads(), s.folder.string());
  return 0;
}

}  // namespace

void add_simulate_command(CLI::App& app, const GlobalOptions& global, Outcome& outcome) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate", "run a DEM scene (SCENE.yaml): ParaView series, CSV history, checkpoints");
  sub->add_option("scene", opt->scene, "scene file (see docs/scenes.md and data/scenes/)")->required();
  sub->add_option("--out", opt->out, "output folder (default: the scene's output.folder)");
  CLI::Option* resume = sub->add_flag("--resume", opt->resume, "continue from the output folder's checkpoint.bin");
  sub->add_flag("--new-time-step", opt->new_time_step,
                "with --resume: continue a checkpoint written at another time step at the scene's (after a blow-up, with a "
                "smaller time.step_fraction; or a later stage at a larger one); the run then differs from one that never stopped")
      ->needs(resume);
  sub->add_option("--threads", opt->threads, "OpenMP threads (default: all cores)");
  sub->add_option("--grains", opt->grains, "a template library (pavetwin reconstruct's library.json) whose grains make the scene's "
                                           "Table 5 or mix sample, by size")
      ->check(CLI::ExistingFile);
  sub->add_option("--max-steps", opt->max_steps, "stop after this many steps without a final checkpoint (for tests)");
  sub->callback([opt, &global, &outcome] { outcome.exit_code = run_simulate(*opt, global); });
}

}  // namespace pavetwin::app
