// What run_scene (dem/simulation.h) drives: the scene's System in this process, or, in the MPI
// build, this rank's part of a decomposed one (dem/domain_engine.h). The walls, the clock and the
// options of system() are every rank's; its particles are this rank's (with ghosts). The calls
// marked collective are made by every rank at the same point of the run, and give every rank the
// same answer, so the ranks take the same decisions (a gyration's end, a settled stage, a stop).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "dem/system.h"

namespace pavetwin::dem {

struct Scene;

class Engine {
 public:
  virtual ~Engine() = default;
  virtual System& system() = 0;
  // This process writes the outputs (rank 0).
  virtual bool root() const = 0;
  // Every particle of the scene, the same on every rank (collective); valid until the next step.
  virtual const Particles& bed() = 0;
  // Over the whole scene (collective).
  virtual EnergyBalance energy() = 0;
  struct Counts {
    std::size_t contacts = 0, wall_contacts = 0, bonds = 0;
  };
  virtual Counts counts() = 0;
  virtual double kinetic_ratio() = 0;  // dem/insertion.h's settle measure
  virtual System::Memory memory() = 0;  // summed over the ranks
  // The position, velocity, spin and contact radius of the particle with stable id `id` (collective).
  struct ParticleState {
    Vec3 x = Vec3::Zero(), v = Vec3::Zero(), omega = Vec3::Zero();
    double radius_m = 0.0;
  };
  virtual ParticleState particle(std::int64_t id) = 0;
  // The watched pair's reading (System::pair_reading; collective): decomposed, the reading of the
  // rank that owns `a`.
  virtual System::PairReading pair_reading(std::int64_t a, std::int64_t b) = 0;
  // True on every rank when `flag` is on some (collective).
  virtual bool any(bool flag) = 0;
  // The root's `bytes` on every rank (collective).
  virtual void share(std::string& bytes) = 0;
  // A ParaView snapshot of the whole bed, written by the root (collective).
  virtual void snapshot(const std::filesystem::path& file, bool contacts) = 0;
  // The state for a checkpoint (collective; the bytes on the root) and whether it is portable
  // (dem/portable_state.h: any rank count reads it) or System::save_state's bit-for-bit form.
  virtual std::string save_state(bool& portable) = 0;
  // Continues from a checkpoint's state of either form; InputError naming `name` when it does not fit.
  virtual void restore_state(std::string_view state, bool portable, const std::string& name) = 0;
};

// The scene's System in this process (the build without MPI, or one rank).
std::unique_ptr<Engine> make_system_engine(const Scene& scene);

}  // namespace pavetwin::dem
