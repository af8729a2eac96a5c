// The DEM system's checkpoint: the whole dynamic state as bytes and back, bit for bit.
#include "dem/system.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/errors.h"
#include "dem/binary_io.h"
#include "dem/state_io.h"

namespace pavetwin::dem {

namespace {
// Version 11 adds the bodies' ids in their current order (a reorder renumbers them); version 10,
// whose bodies are in the scene's order, is still read.
constexpr std::uint32_t kStateVersion = 11;
}

void check_checkpoint_step(double checkpoint_dt_s, double scene_dt_s, bool accept, const std::string& name) {
  if (same_time_step(checkpoint_dt_s, scene_dt_s)) return;
  if (!accept) {
    throw InputError(fmt::format("{}: checkpoint written at a time step of {:.10g} s, the scene's is {:.10g} s; delete it, use the "
                                 "scene it was written for, or continue it at the new step with --resume --new-time-step",
                                 name, checkpoint_dt_s, scene_dt_s));
  }
  spdlog::warn("{}: written at a time step of {:.10g} s; continuing at the scene's {:.10g} s (--new-time-step): the run no longer "
               "repeats one that never stopped",
               name, checkpoint_dt_s, scene_dt_s);
}

std::string System::save_state() const {
  BinaryWriter w;
  w.put(kStateVersion);
  w.put<std::uint64_t>(particles_.size());
  w.put<std::uint64_t>(walls_.size());
  w.put(time_step_at(options_, time_s_));  // the step the run takes next
  w.put(time_s_);
  w.put(step_);
  const Particles& p = particles_;
  w.put(p.x);
  w.put(p.v);
  w.put(p.omega);
  w.put(p.force);
  w.put(p.torque);
  w.put(p.radius);
  w.put(p.mass);
  w.put(p.weight_mass);
  w.put(p.inv_mass);
  w.put(p.inv_inertia);
  w.put(p.material);
  w.put(p.id);
  w.put(p.clump);
  w.put(p.load);
  w.put(p.body_offset);
  w.put<std::uint64_t>(clumps_.size());
  w.put(clumps_.id);
  w.put(clumps_.x);
  w.put(clumps_.v);
  w.put(clumps_.L);
  w.put(clumps_.force);
  w.put(clumps_.torque);
  for (const Quat& q : clumps_.q) {
    w.put(Vec3(q.x(), q.y(), q.z()));
    w.put(q.w());
  }
  for (const Wall& wall : walls_) put_wall_state(w, wall);
  neighbors_.save(w);
  w.put(shear_);
  w.put(wall_shear_);
  w.put(touching_);
  for (const auto* bonds : {&bonds_, &wall_bonds_}) {
    w.put<std::uint64_t>(bonds->size());
    for (const BondState& b : *bonds) put_bond(w, b);
  }
  w.put(particles_.core_radius);
  for (const double v : {energy_.contact_elastic, energy_.bond_elastic, energy_.damping, energy_.friction, energy_.rolling,
                         energy_.bond_viscosity, energy_.wall_work, energy_.external_work}) {
    w.put(v);
  }
  return w.bytes();
}

void System::restore_state(std::string_view bytes, const std::string& name) {
  BinaryReader r(bytes, name);
  const auto version = r.get<std::uint32_t>();
  if (version != kStateVersion && version != 10) throw InputError(fmt::format("{}: checkpoint of another version", name));
  const auto n = r.get<std::uint64_t>();
  const auto nw = r.get<std::uint64_t>();
  const double dt = r.get<double>();
  if (n != particles_.size() || nw != walls_.size()) {
    throw InputError(fmt::format("{}: checkpoint of another scene ({} particles, {} walls; this scene has {}, {}); delete it or "
                                 "use the scene it was written for",
                                 name, n, nw, particles_.size(), walls_.size()));
  }
  time_s_ = r.get<double>();
  check_checkpoint_step(dt, time_step_at(options_, time_s_), options_.accept_other_step, name);
  step_s_ = time_step_at(options_, time_s_);
  step_ = r.get<long long>();
  Particles& p = particles_;
  r.get(p.x);
  r.get(p.v);
  r.get(p.omega);
  r.get(p.force);
  r.get(p.torque);
  r.get(p.radius);
  r.get(p.mass);
  r.get(p.weight_mass);
  r.get(p.inv_mass);
  r.get(p.inv_inertia);
  r.get(p.material);
  r.get(p.id);
  r.get(p.clump);
  r.get(p.load);
  r.get(p.body_offset);
  if (r.get<std::uint64_t>() != clumps_.size()) throw InputError(fmt::format("{}: checkpoint of another scene (clumps)", name));
  if (version >= 11) {
    r.get(body_ids_);
    reorder_bodies(body_ids_, name, false);  // the members' indices were saved in this order
  }
  r.get(clumps_.x);
  r.get(clumps_.v);
  r.get(clumps_.L);
  r.get(clumps_.force);
  r.get(clumps_.torque);
  for (Quat& q : clumps_.q) {
    const Vec3 xyz = r.get<Vec3>();
    q = Quat(r.get<double>(), xyz.x(), xyz.y(), xyz.z());
  }
  index_members();
  for (Wall& wall : walls_) get_wall_state(r, wall);
  neighbors_.restore(r);
  near_walls_stale_ = true;
  r.get(shear_);
  r.get(wall_shear_);
  r.get(touching_);
  for (auto* bonds : {&bonds_, &wall_bonds_}) {
    bonds->resize(r.get<std::uint64_t>());
    for (BondState& b : *bonds) b = get_bond(r);
  }
  bonded_.resize(bonds_.size());
  for (std::size_t k = 0; k < bonds_.size(); ++k) bonded_[k] = bonds_[k].bonded ? Touch::yes : Touch::no;
  r.get(particles_.core_radius);
  for (double* v : {&energy_.contact_elastic, &energy_.bond_elastic, &energy_.damping, &energy_.friction, &energy_.rolling,
                    &energy_.bond_viscosity, &energy_.wall_work, &energy_.external_work}) {
    *v = r.get<double>();
  }
  if (!r.done()) throw InputError(fmt::format("{}: checkpoint has trailing bytes; it is not one of this build", name));
  reset_pair_slots();  // the next force pass fills those of touching pairs
}
}  // namespace pavetwin::dem
