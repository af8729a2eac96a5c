// The engine of one process: the scene's whole System (dem/engine.h).
#include <fmt/format.h>

#include "common/errors.h"
#include "dem/engine.h"
#include "dem/insertion.h"
#include "dem/portable_state.h"
#include "dem/scene.h"
#include "dem/vtk_output.h"

namespace pavetwin::dem {
namespace {

class SystemEngine final : public Engine {
 public:
  explicit SystemEngine(const Scene& scene)
      : scene_(scene), system_(std::make_unique<System>(scene.model, scene.particles, scene.walls, scene.options, scene.clumps)) {}

  System& system() override { return *system_; }
  bool root() const override { return true; }
  // With clumps a copy whose members name their bodies by stable id (the System renumbers them), as
  // a gathered bed does.
  const Particles& bed() override {
    const Particles& p = system_->particles();
    if (!p.has_clumps()) return p;
    bed_ = p;
    for (auto& c : bed_.clump) c = static_cast<std::int32_t>(system_->clumps().id_of(c));
    return bed_;
  }
  EnergyBalance energy() override { return system_->energy(); }
  Counts counts() override { return {system_->contact_count(), system_->wall_contact_count(), system_->bond_count()}; }
  double kinetic_ratio() override { return dem::kinetic_ratio(*system_); }
  System::Memory memory() override { return system_->memory(); }
  ParticleState particle(std::int64_t id) override {
    const std::size_t i = system_->slot_of(id);
    const Particles& p = system_->particles();
    return {p.x[i], p.v[i], p.omega[i], p.radius[i]};
  }
  System::PairReading pair_reading(std::int64_t a, std::int64_t b) override { return system_->pair_reading(a, b); }
  bool any(bool flag) override { return flag; }
  void share(std::string&) override {}
  void snapshot(const std::filesystem::path& file, bool contacts) override { write_particles_vtp(file, *system_, contacts); }
  std::string save_state(bool& portable) override {
    portable = false;
    return system_->save_state();
  }
  void restore_state(std::string_view state, bool portable, const std::string& name) override {
    if (!portable) {
      system_->restore_state(state, name);
      return;
    }
    // A decomposed run's checkpoint: the System is built afresh from its bed and bodies.
    PortableState st = read_portable_state(state, scene_.walls, scene_.options, name);
    if (st.particles.size() != scene_.particles.size() || st.clumps.size() != scene_.clumps.size()) {
      throw InputError(fmt::format("{}: checkpoint of another scene ({} particles, the scene has {}); delete it or use the scene "
                                   "it was written for",
                                   name, st.particles.size(), scene_.particles.size()));
    }
    SystemOptions options = scene_.options;
    options.warn_overlaps = false;
    system_ = std::make_unique<System>(scene_.model, st.particles, st.walls, options, st.clumps);
    apply_portable_state(*system_, st, true);
  }

 private:
  const Scene& scene_;
  std::unique_ptr<System> system_;
  Particles bed_;  // bed()'s copy when the scene has clumps
};

}  // namespace

std::unique_ptr<Engine> make_system_engine(const Scene& scene) { return std::make_unique<SystemEngine>(scene); }

}  // namespace pavetwin::dem
