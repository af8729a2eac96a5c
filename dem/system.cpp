// The DEM system's time step (velocity Verlet with clumps and loads), its set-up and its readings
// (energy, counts, memory, pair probes). The neighbour list's upkeep is in system_rebuild.cpp, the
// force passes in system_forces.cpp, the EVCM bonds in system_bonds.cpp, checkpoints in system_state.cpp.
#include "dem/system.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include "common/errors.h"
#include "dem/system_ranges.h"

namespace pavetwin::dem {

namespace {

// A free sphere's half kick by its force and torque sums and its load's (the loads' values at that
// instant), for both of the step's kick passes. It holds plain pointers and copied constants: through
// captured references the compiler reloaded them at every sphere (a store might have changed them).
struct HalfKick {
  Vec3* v;
  Vec3* omega;
  const Vec3* force;
  const Vec3* torque;
  const double* inv_mass;
  const double* inv_inertia;
  const std::int32_t* load;  // null: no loads
  const Vec3* load_force;
  const Vec3* load_torque;
  double half_dt_s;
  HalfKick(Particles& p, const std::vector<Vec3>& load_force_N, const std::vector<Vec3>& load_torque_Nm, double half_dt)
      : v(p.v.data()),
        omega(p.omega.data()),
        force(p.force.data()),
        torque(p.torque.data()),
        inv_mass(p.inv_mass.data()),
        inv_inertia(p.inv_inertia.data()),
        load(p.load.empty() ? nullptr : p.load.data()),
        load_force(load_force_N.data()),
        load_torque(load_torque_Nm.data()),
        half_dt_s(half_dt) {}
  void operator()(std::size_t i) const {
    Vec3 f = force[i], tq = torque[i];
    if (load != nullptr && load[i] >= 0) {
      f += load_force[load[i]];
      tq += load_torque[load[i]];
    }
    v[i] += half_dt_s * inv_mass[i] * f;
    omega[i] += half_dt_s * inv_inertia[i] * tq;
  }
};

}  // namespace

EnergyBalance& EnergyBalance::operator+=(const EnergyBalance& o) {
  kinetic += o.kinetic;
  rotational += o.rotational;
  potential += o.potential;
  contact_elastic += o.contact_elastic;
  bond_elastic += o.bond_elastic;
  damping += o.damping;
  friction += o.friction;
  rolling += o.rolling;
  bond_viscosity += o.bond_viscosity;
  wall_work += o.wall_work;
  external_work += o.external_work;
  return *this;
}

System::System(ContactModel model, Particles particles, std::vector<Wall> walls, SystemOptions options, Clumps clumps)
    : model_(std::move(model)),
      particles_(std::move(particles)),
      clumps_(std::move(clumps)),
      walls_(std::move(walls)),
      options_(options) {
  if (!(options_.dt_s > 0.0) || !std::isfinite(options_.dt_s)) {
    throw InputError(fmt::format("time step {} s is not positive; give a time step such as 1e-6 s", options_.dt_s));
  }
  if (!(options_.dt_before_bonds_s >= 0.0) || !std::isfinite(options_.dt_before_bonds_s)) {
    throw InputError(fmt::format("time step before the bonds {} s is not positive; give one such as 1e-5 s, or none",
                                 options_.dt_before_bonds_s));
  }
  step_s_ = time_step_at(options_, time_s_);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (!(particles_.radius[i] > 0.0) || !std::isfinite(particles_.radius[i])) {
      throw InputError(fmt::format("particle {} has radius {} m; radii must be positive and finite", particles_.id[i],
                                   particles_.radius[i]));
    }
    if (!particles_.x[i].allFinite() || !particles_.v[i].allFinite()) {
      throw InputError(fmt::format("particle {} has a non-finite position or velocity", particles_.id[i]));
    }
  }
  if (options_.skin_m <= 0.0) options_.skin_m = default_skin_m(particles_);
  model_.prepare_bonds(options_.dt_s);
  history_ = model_.any_tangential();
  evcm_ = model_.any_evcm();
  if (history_) wall_shear_.assign(particles_.size() * walls_.size(), Vec3::Zero());
  if (bonds_to_walls(model_, particles_.material, walls_)) wall_bonds_.assign(particles_.size() * walls_.size(), BondState{});
  if (clumps_.size() > 0 && !particles_.has_clumps()) throw InputError("clumps given without their member spheres");
  halo_ = options_.halo;
  if (options_.ghosts_before + options_.ghosts_after > particles_.size()) {
    throw InputError(fmt::format("{} + {} ghosts among {} particles", options_.ghosts_before, options_.ghosts_after, particles_.size()));
  }
  own_begin_ = options_.ghosts_before;
  own_end_ = particles_.size() - options_.ghosts_after;
  if (halo_ != nullptr && options_.track_energy) {
    own_wall_force_.assign(walls_.size(), Vec3::Zero());
    own_wall_torque_.assign(walls_.size(), Vec3::Zero());
  }
  index_members();
  update_members();
  if (halo_ != nullptr) {
    halo_->redistribute(*this);  // the ghosts, before the first forces
  } else {
    rebuild();
  }
  force_time_s_ = time_s_;
  compute_forces();
  if (options_.warn_overlaps) warn_initial_overlaps();
}

double System::default_skin_m(const Particles& p) {
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : p.radius) rmin = std::min(rmin, r);
  return std::isfinite(rmin) ? 0.2 * rmin : 1e-3;
}

bool System::bonds_to_walls(const ContactModel& model, std::span<const std::uint16_t> materials, const std::vector<Wall>& walls) {
  for (const auto m : materials) {
    for (const Wall& w : walls) {
      if (model.law(m, w.material).normal == NormalLaw::evcm) return true;
    }
  }
  return false;
}

void System::warn_initial_overlaps() const {
  const Particles& p = particles_;
  std::size_t count = 0;
  double worst = 0.0;
  for (std::size_t k = 0; k < neighbors_.pair_count(); ++k) {
    const auto a = neighbors_.first()[k], b = neighbors_.second()[k];
    if (p.has_clumps() && p.clump[a] >= 0 && p.clump[a] == p.clump[b]) continue;
    const double rel = (p.radius[a] + p.radius[b] - (p.x[b] - p.x[a]).norm()) / std::min(p.radius[a], p.radius[b]);
    if (rel > 0.05) {
      ++count;
      worst = std::max(worst, rel);
    }
  }
  if (count > 0) {
    spdlog::warn("{} pairs start overlapping by more than 5 % of a radius (the worst {:.0f} %); they will push apart "
                 "with the elastic energy stored in them",
                 count, 100.0 * worst);
  }
}

void System::step() {
  Particles& p = particles_;
  step_s_ = time_step_at(options_, time_s_);
  const double dt = step_s_;
  const double half = 0.5 * dt;
  const auto& x_ref = neighbors_.reference_positions();
  const double limit2 = neighbors_.rebuild_distance2();
  const bool has_clumps = p.has_clumps();
  bool rebuild_needed = x_ref.size() != p.size();
  // Each phase's wall-clock time goes to times_ (`lap` adds the time since the last lap).
  double clock_s = omp_get_wtime();
  auto lap = [&clock_s](double& into) {
    const double now = omp_get_wtime();
    into += now - clock_s;
    clock_s = now;
  };
  // Clumps first: half kick, drift, free rotation; then their spheres follow.
  over_items(clumps_.size(), [&](std::size_t c) {
    clumps_.v[c] += half / clumps_.mass[c] * clumps_.force[c];
    clumps_.L[c] += half * clumps_.torque[c];
    clumps_.x[c] += dt * clumps_.v[c];
    rotate_free(clumps_.q[c], clumps_.L[c], clumps_.inertia[c], dt);
    pose_body(c);
  });
  // External loads at the step's start (the first kick) and end (the second).
  const bool has_loads = !p.load.empty();
  if (has_loads) {
    evaluate_loads(time_s_, load_force_then_, load_torque_then_);
    evaluate_loads(time_s_ + dt, load_force_now_, load_torque_now_);
  }
  // Half kick (by its forces and its load's at the step's start), drift (a clump's member: placed at
  // its body's new pose) and the neighbour-list check in one pass over each thread's own particles.
  // Only the own particles move: ghosts are refreshed from their owners (dem/halo.h), and a clump's
  // members are own particles of the rank of its centre. The arrays are read through local pointers
  // and the constants copied (as in HalfKick).
  auto own_begin = [this](std::size_t t) { return std::max(part_[t], own_begin_); };
  auto own_end = [this](std::size_t t) { return std::min(part_[t + 1], own_end_); };
  auto kick_drift = [&, half, dt, limit2](std::size_t t) {
    const HalfKick kick(p, load_force_then_, load_torque_then_, half);
    Vec3* x = p.x.data();
    const Vec3* v = p.v.data();
    const Vec3* reference = x_ref.data();
    const std::int32_t* clump = has_clumps ? p.clump.data() : nullptr;
    bool far = false, blown = false;
    for (std::size_t i = own_begin(t), end = own_end(t); i < end; ++i) {
      if (clump == nullptr || clump[i] < 0) {
        kick(i);
        x[i] += dt * v[i];
      } else {
        place_member(i);
      }
      const double d2 = (x[i] - reference[i]).squaredNorm();
      far = far || d2 > limit2;
      blown = blown || !std::isfinite(d2);
    }
    return (far ? 1u : 0u) | (blown ? 2u : 0u);
  };
  unsigned moved = over_ranges(part_, kick_drift);
  lap(times_.integrate_s);
  // Under a domain decomposition every rank learns of a rebuild or a blow-up anywhere.
  if (halo_ != nullptr) {
    moved = halo_->any(moved | (rebuild_needed ? 1u : 0u));
    lap(times_.halo_s);
  }
  rebuild_needed = rebuild_needed || (moved & 1u) != 0;
  if ((moved & 2u) != 0) {
    const std::string why = blow_up_fix();
    for (std::size_t i = own_begin_; i < own_end_; ++i) {
      if (!p.x[i].allFinite()) {
        throw InputError(fmt::format("particle {} has a non-finite position at step {}: {}", p.id[i], step_, why));
      }
    }
    throw InputError(fmt::format("a particle of another rank has a non-finite position at step {}: {}", step_, why));
  }
  for (Wall& w : walls_) advance_wall(w, dt);
  lap(times_.integrate_s);
  if (halo_ != nullptr) {
    if (rebuild_needed) {
      halo_->redistribute(*this);
      lap(times_.rebuild_s);
    } else {
      halo_->refresh(*this);
      lap(times_.halo_s);
    }
  } else if (rebuild_needed) {
    rebuild();
    lap(times_.rebuild_s);
  }
  force_time_s_ = time_s_ + dt;
  compute_forces();  // times its own phases
  clock_s = omp_get_wtime();
  if (has_loads && options_.track_energy) {
    // The loads' work over the step: the trapezoid of their values on the displacement (v at the half step).
    for (std::size_t i = own_begin_; i < own_end_; ++i) {
      const std::int32_t k = p.load[i];
      if (k < 0 || (has_clumps && p.clump[i] >= 0)) continue;
      energy_.external_work += 0.5 * dt * ((load_force_then_[k] + load_force_now_[k]).dot(p.v[i]) +
                                           (load_torque_then_[k] + load_torque_now_[k]).dot(p.omega[i]));
    }
  }
  // The bodies' second half kick (their orientation stays), then the spheres': a free sphere by its
  // forces and its load's at the step's end, a clump's member takes its body's new velocity.
  over_items(clumps_.size(), [&](std::size_t c) {
    clumps_.v[c] += half / clumps_.mass[c] * clumps_.force[c];
    clumps_.L[c] += half * clumps_.torque[c];
    body_spin_[c] = clumps_.omega(c, body_rot_[c]);
  });
  over_ranges(part_, [&, half](std::size_t t) {
    const HalfKick kick(p, load_force_now_, load_torque_now_, half);
    const std::int32_t* clump = has_clumps ? p.clump.data() : nullptr;
    for (std::size_t i = own_begin(t), end = own_end(t); i < end; ++i) {
      if (clump == nullptr || clump[i] < 0) {
        kick(i);
      } else {
        place_member(i);
      }
    }
    return 0u;
  });
  time_s_ += dt;
  ++step_;
  lap(times_.integrate_s);
  balance_threads();
  lap(times_.rebuild_s);
}

System::Memory System::memory() const {
  const Particles& p = particles_;
  Memory m;
  m.particles = held_bytes(p.x) + held_bytes(p.v) + held_bytes(p.omega) + held_bytes(p.force) + held_bytes(p.torque) + held_bytes(p.radius) +
                held_bytes(p.mass) + held_bytes(p.weight_mass) + held_bytes(p.inv_mass) + held_bytes(p.inv_inertia) + held_bytes(p.material) + held_bytes(p.id) +
                held_bytes(order_) + held_bytes(inverse_) + held_bytes(morton_code_) + held_bytes(part_) + held_bytes(work_) +
                held_bytes(thread_share_) + held_bytes(range_work_) + held_bytes(range_time_s_) + held_bytes(defer_share_) +
                held_bytes(defer_work_) + held_bytes(defer_time_s_);
  m.coats = held_bytes(p.core_radius);
  m.clumps = held_bytes(p.clump) + held_bytes(p.body_offset) + held_bytes(clumps_.x) + held_bytes(clumps_.v) + held_bytes(clumps_.q) +
             held_bytes(clumps_.L) + held_bytes(clumps_.force) + held_bytes(clumps_.torque) + held_bytes(clumps_.mass) +
             held_bytes(clumps_.inertia) + held_bytes(clumps_.id) + held_bytes(member_begin_) + held_bytes(member_slots_) + held_bytes(member_fill_);
  m.neighbour_list = neighbors_.bytes() + held_bytes(near_walls_) + held_bytes(walls_as_found_) + held_bytes(old_first_) + held_bytes(old_second_) + held_bytes(old_sorted_) + held_bytes(touching_);
  m.pair_forces = held_bytes(col_force_) + held_bytes(col_torque_) + held_bytes(first_torque_) + held_bytes(acc_force_) +
                  held_bytes(acc_torque_) + held_bytes(deferred_) + held_bytes(defer_part_) + held_bytes(row_split_) + held_bytes(col_split_) +
                  held_bytes(wall_scratch_) + held_bytes(block_wall_force_) + held_bytes(block_wall_torque_);
  m.tangential_history = held_bytes(shear_) + held_bytes(wall_shear_) + held_bytes(old_shear_);
  m.bonds = held_bytes(bonds_) + held_bytes(bonded_) + held_bytes(wall_bonds_) + held_bytes(old_bonds_) + held_bytes(keep_pairs_);
  return m;
}

void System::evaluate_loads(double t_s, std::vector<Vec3>& force, std::vector<Vec3>& torque) const {
  const auto& loads = options_.loads;
  force.resize(loads.size());
  torque.resize(loads.size());
  for (std::size_t k = 0; k < loads.size(); ++k) {
    const double f = loads[k].factor_at(t_s);
    force[k] = f * loads[k].force_N;
    torque[k] = f * loads[k].torque_Nm;
  }
}

void System::run(long long steps) {
  for (long long s = 0; s < steps; ++s) step();
}

EnergyBalance System::energy() const {
  EnergyBalance e;
  const Particles& p = particles_;
  for (std::size_t i = own_begin_; i < own_end_; ++i) {
    // Clump members count in their body; prescribed particles are driven, like walls.
    if ((p.has_clumps() && p.clump[i] >= 0) || p.inv_mass[i] == 0.0) continue;
    e.kinetic += 0.5 * p.mass[i] * p.v[i].squaredNorm();
    e.rotational += 0.5 * p.omega[i].squaredNorm() / p.inv_inertia[i];
    e.potential -= p.gravity_mass(i) * options_.gravity.dot(p.x[i]);
  }
  for (std::size_t c = 0; c < clumps_.size(); ++c) {
    e.kinetic += 0.5 * clumps_.mass[c] * clumps_.v[c].squaredNorm();
    e.rotational += 0.5 * clumps_.L[c].dot(clumps_.omega(c));
    e.potential -= clumps_.mass[c] * options_.gravity.dot(clumps_.x[c]);
  }
  e += energy_;
  return e;
}

std::size_t System::contact_count() const {
  // Under a domain decomposition a pair across ranks counts on the lower rank (bond_count's rule).
  if (options_.halo == nullptr) return static_cast<std::size_t>(std::count(touching_.begin(), touching_.end(), Touch::yes));
  const auto& first = neighbors_.first();
  std::size_t n = 0;
  for (std::size_t k = 0; k < touching_.size(); ++k) n += touching_[k] == Touch::yes && owns(first[k]);
  return n;
}

std::size_t System::wall_contact_count() const {
  return std::accumulate(range_wall_contacts_.begin(), range_wall_contacts_.end(), std::size_t{0});
}

std::size_t System::bond_count() const {
  // Under a domain decomposition each bond counts on one rank: the owner of its first particle (of a
  // pair across ranks, the lower rank's), and of a wall bond its particle's.
  std::size_t n = 0;
  const auto& first = neighbors_.first();
  for (std::size_t k = 0; k < bonds_.size(); ++k) n += bonds_[k].bonded && owns(first[k]);
  const std::size_t nw = walls_.size();
  for (std::size_t k = 0; k < wall_bonds_.size(); ++k) n += wall_bonds_[k].bonded && owns(k / nw);
  return n;
}

System::PairReading System::pair_reading(std::int64_t ida, std::int64_t idb) const {
  const auto& w = options_.watched_pair;
  if (w.size() != 2 || !((w[0] == ida && w[1] == idb) || (w[0] == idb && w[1] == ida))) {
    throw InputError(fmt::format("pair ({}, {}) is not watched: only the pair named in the options' watched_pair (a scene's "
                                 "output.pair) has its force kept",
                                 ida, idb));
  }
  // Under a domain decomposition a rank may hold neither or one of them (dem/engine.h takes the
  // reading of the rank that owns the first).
  const auto slot_a = halo_ != nullptr ? find_slot(ida) : slot_of(ida), slot_b = halo_ != nullptr ? find_slot(idb) : slot_of(idb);
  if (!slot_a || !slot_b) return {.seen = false};
  std::size_t a = *slot_a, b = *slot_b;
  const double sign = a > b ? -1.0 : 1.0;  // the torsion as seen by the first-named particle
  if (a > b) std::swap(a, b);
  const Particles& p = particles_;
  const Vec3 d = p.x[b] - p.x[a];
  PairReading out;
  out.overlap_m = p.radius[a] + p.radius[b] - d.norm();
  const auto& row = neighbors_.row_begin();
  for (std::uint32_t k = row[a]; k < row[a + 1]; ++k) {
    if (neighbors_.second()[k] != b) continue;
    const Vec3 n = d.normalized();
    const std::uint32_t q = neighbors_.col_slot()[k];
    const Vec3 f = -col_force_[q];  // on a
    out.normal_force_N = -f.dot(n);
    out.tangential_force_N = (f - f.dot(n) * n).norm();
    // The couple on a beyond the force's moment: col_torque_ = l_b n x f - couple.
    const double lb = p.radius[b] - (model_.law(p.material[a], p.material[b]).lever_radius ? 0.0 : 0.5 * out.overlap_m);
    const Vec3 couple = lb * n.cross(f) - col_torque_[q];
    out.torsion_moment_Nm = sign * couple.dot(n);
    out.bending_moment_Nm = (couple - couple.dot(n) * n).norm();
    break;
  }
  return out;
}

std::optional<std::size_t> System::find_slot(std::int64_t id) const {
  const auto it = std::find(particles_.id.begin(), particles_.id.end(), id);
  if (it == particles_.id.end()) return std::nullopt;
  return static_cast<std::size_t>(it - particles_.id.begin());
}

std::size_t System::slot_of(std::int64_t id) const {
  const auto slot = find_slot(id);
  if (!slot) throw InputError(fmt::format("no particle with id {}", id));
  return *slot;
}
}  // namespace pavetwin::dem
