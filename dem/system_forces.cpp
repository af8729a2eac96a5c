// The DEM system's force computation. Each particle's force is summed in one fixed order whatever
// the thread count: its column (the pairs it is `second` of, by first particle), then its row (the
// pairs it is `first` of, by second particle), then its weight and the walls in order. The owner pass
// of a thread range computes the pairs with both particles in the range and adds each into both
// particles' sums directly; the few pairs that cross into a later range (all pairs, when the energy
// terms are tracked) are deferred: computed first, in their own pass, into the pair's slots, which
// the owner pass reads at their place in that order. Wall totals and energy terms are summed in fixed
// blocks; member forces are reduced to their clumps.
#include "dem/system.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <omp.h>

#include "common/errors.h"
#include "dem/laws/rolling_resistance.h"
#include "dem/system_ranges.h"

namespace pavetwin::dem {
namespace {

// Evaluates the pair law chosen for the two materials.
// The result is built in place (no default-built copy assigned over), and one copy of the
// Hertz-Mindlin law serves both of its uses.
[[gnu::always_inline]] inline ContactForce evaluate(const PairLaw& law, const ContactState& c, Vec3& shear) {
  if (law.normal == NormalLaw::none) return {};
  // Bonded EVCM pairs take their own path; unbonded ones are Hertz-Mindlin on the coats.
  ContactForce f = law.normal == NormalLaw::linear
                       ? linear_spring_dashpot(law.linear, c, shear)
                       : hertz_mindlin(law.normal == NormalLaw::evcm ? law.evcm.unbonded : law.hertz, c, shear);
  if (law.rolling_friction > 0.0) {
    f.torque_dissipative = rolling_resistance_torque(law.rolling_friction, f.normal_force_N, c);
    f.torque += f.torque_dissipative;
  }
  return f;
}

// The energy terms of one contact's force over a step of c.dt_s: its springs' energy, the work of its
// dissipative parts on the relative motion, the slip's loss.
[[gnu::always_inline]] inline void add_energy(const ContactForce& f, const ContactState& c, bool bond, double viscous_J,
                                              EnergyBalance& e) {
  const double force_work = -f.dissipative.dot(c.v_rel) * c.dt_s;
  const double torque_work = -f.torque_dissipative.dot(c.omega_rel) * c.dt_s;
  e.friction += f.slip_J;
  if (bond) {
    e.bond_elastic += f.stored_energy_J;
    e.damping += force_work + torque_work;
    e.bond_viscosity += viscous_J;
  } else {
    e.contact_elastic += f.stored_energy_J;
    e.damping += force_work;
    e.rolling += torque_work;
  }
}

}  // namespace

template <bool kEnergy>
[[gnu::always_inline]] inline bool System::pair_force(std::uint32_t k, const PairSide& s, PairOut& out, EnergyBalance& e) {
  // One listed pair (s.a, b = second[k]): false while apart (its slots are cleared once, when it
  // separates); otherwise its force on `first` and the torques on both.
  Particles& p = particles_;
  const std::uint32_t b = neighbors_.second()[k];
  const Vec3 d = p.x[b] - s.x;
  const double rb = p.radius[b];
  const double touch = s.r + rb;
  const double dist2 = d.squaredNorm();
  const bool bonded = evcm_ && bonded_[k] == Touch::yes;
  if (dist2 >= touch * touch && !bonded) {
    if (touching_[k] != Touch::no) {
      const std::uint32_t q = neighbors_.col_slot()[k];
      col_force_[q].setZero();
      col_torque_[q].setZero();
      first_torque_[k].setZero();
      touching_[k] = Touch::no;
      if (history_) shear_[k].setZero();
    }
    return false;
  }
  touching_[k] = dist2 < touch * touch ? Touch::yes : Touch::bond;
  const double dist = std::sqrt(dist2);
  const double overlap = touch - dist;
  out.too_deep = out.too_deep || (overlap > std::min(s.r, rb) && cores_too_deep(s.a, b, dist));
  const PairLaw& law = model_.law(s.material, p.material[b]);
  const double half_overlap = law.lever_radius ? 0.0 : 0.5 * overlap;
  const double la = s.r - half_overlap, lb = rb - half_overlap;
  // The contact's kinematics. Each path builds its own: the bonds' path hands its copy to the
  // out-of-line evcm_step, which keeps that one in memory, while the Hertz-Mindlin path's (and its
  // law's result) are seen by nothing else and need not be stored (4 % fewer instructions in the
  // owner pass of the bench beds: bench/results/instructions.md).
  auto kinematics = [&]() [[gnu::always_inline]] {
    ContactState c;
    c.normal = (1.0 / dist) * d;
    c.overlap_m = overlap;
    c.v_rel = s.v - p.v[b] + (la * s.omega + lb * p.omega[b]).cross(c.normal);
    c.omega_rel = s.omega - p.omega[b];
    c.r_eff_m = s.r * rb / touch;
    const double inv_m = s.inv_mass + p.inv_mass[b];  // 0 between two prescribed particles
    c.m_eff_kg = inv_m > 0.0 ? 1.0 / inv_m : 0.0;
    c.inv_inertia_sum = s.inv_inertia + p.inv_inertia[b];
    c.dt_s = step_s_;
    c.energy = kEnergy;
    return c;
  };
  Vec3 no_history;  // zeroed only where it serves (no law of the scene keeps a tangential history)
  if (!history_) no_history.setZero();
  Vec3& shear = history_ ? shear_[k] : no_history;
  // The force on `first` and the torques on both; a pair across ranks is computed on both, its
  // energy counts on the owner of its first particle.
  auto finish = [&](const ContactForce& cf, const ContactState& c, bool bond_force, double viscous_J) [[gnu::always_inline]] {
    out.force = cf.force();
    const Vec3 nxf = c.normal.cross(out.force);
    out.torque_first = la * nxf + cf.torque;
    out.torque_second = lb * nxf - cf.torque;
    if constexpr (kEnergy) {
      if (owns(s.a)) add_energy(cf, c, bond_force, viscous_J, e);
    }
  };
  if (law.normal != NormalLaw::evcm) {
    const ContactState c = kinematics();
    finish(evaluate(law, c, shear), c, false, 0.0);
    return true;
  }
  const ContactState c = kinematics();
  ContactForce cf;
  double viscous_J = 0.0;
  const bool bond_force = evcm_step(law.evcm, c, evcm_side(s.a), evcm_side(b), dist, bonds_[k], viscous_J, cf);
  bonded_[k] = bonds_[k].bonded ? Touch::yes : Touch::no;
  // Unbonded: a contact only while the spheres overlap (a bond may just have ended).
  if (!bond_force && overlap > 0.0) cf = evaluate(law, c, shear);
  finish(cf, c, bond_force, viscous_J);
  return true;
}

// How many pairs ahead the pair passes prefetch their partners (bench/README.md, "Where the time goes").
constexpr std::uint32_t kPrefetchAhead = 16;

[[gnu::always_inline]] inline void System::prefetch_partner(std::uint32_t k) const {
  if (k >= neighbors_.pair_count()) return;
  const std::uint32_t b = neighbors_.second()[k];
  const Particles& p = particles_;
  __builtin_prefetch(&p.x[b]);
  __builtin_prefetch(&p.radius[b]);
  __builtin_prefetch(&p.v[b]);
  __builtin_prefetch(&acc_force_[b], 1);
  __builtin_prefetch(&p.omega[b]);
  __builtin_prefetch(&acc_torque_[b], 1);
}

System::PairSide System::pair_side(std::size_t a) const {
  const Particles& p = particles_;
  return {a, p.x[a], p.v[a], p.omega[a], p.radius[a], p.inv_mass[a], p.inv_inertia[a], p.material[a]};
}

template <bool kEnergy>
[[gnu::flatten]] bool System::deferred_range(std::size_t r) {
  // The deferred pairs of slice r: both sides into the pair's slots. Their energy terms go to the
  // block of their first particle (a slice holds whole blocks when the energy is tracked).
  const auto& first = neighbors_.first();
  const auto& col_slot = neighbors_.col_slot();
  PairOut out;
  EnergyBalance e;
  const std::size_t begin = defer_part_[r], end = defer_part_[r + 1];
  if (begin == end) return false;
  PairSide s = pair_side(first[deferred_[begin]]);
  std::size_t block = s.a / kBlock;
  for (std::size_t q = begin; q < end; ++q) {
    const std::uint32_t k = deferred_[q];
    if (prefetch_ && q + kPrefetchAhead < end) prefetch_partner(deferred_[q + kPrefetchAhead]);
    const std::size_t a = first[k];
    if (a != s.a) {
      if constexpr (kEnergy) {
        if (a / kBlock != block) {
          block_energy_[block] += e;
          e = EnergyBalance{};
          block = a / kBlock;
        }
      }
      s = pair_side(a);
    }
    if (!pair_force<kEnergy>(k, s, out, e)) continue;
    col_force_[col_slot[k]] = -out.force;
    col_torque_[col_slot[k]] = out.torque_second;
    first_torque_[k] = out.torque_first;
  }
  if constexpr (kEnergy) block_energy_[block] += e;
  return out.too_deep;
}

template <bool kEnergy>
[[gnu::flatten]] bool System::owner_range(std::size_t t) {
  // Thread range t: its particles' column sums start with the deferred pairs from earlier ranges;
  // then, particle by particle, its own pairs go into both sums and the deferred ones of its row are
  // read; the finished sum takes the weight and the walls.
  Particles& p = particles_;
  const std::size_t nw = walls_.size();
  const auto& row = neighbors_.row_begin();
  const auto& col = neighbors_.col_begin();
  const auto& second = neighbors_.second();
  const auto& col_slot = neighbors_.col_slot();
  const Vec3 g = options_.gravity;
  const bool has_clumps = p.has_clumps();
  const double dt = step_s_;
  const std::size_t begin = part_[t], end = part_[t + 1];
  for (std::size_t i = begin; i < end; ++i) {
    Vec3 f = Vec3::Zero(), tq = Vec3::Zero();
    for (std::uint32_t q = col[i]; q < col_split_[i]; ++q) {
      f += col_force_[q];
      tq += col_torque_[q];
    }
    acc_force_[i] = f;
    acc_torque_[i] = tq;
  }
  PairOut out;
  std::size_t wall_contacts = 0;
  EnergyBalance e;  // of the block in progress
  Vec3* wf = nullptr;
  Vec3* wt = nullptr;
  for (std::size_t i = begin; i < end; ++i) {
    if (i % kBlock == 0 || i == begin) {
      // A new block: its wall sums start from zero; the last block's energy terms are handed in.
      const std::size_t block = i / kBlock;
      wf = block_wall_force_.data() + block * nw;
      wt = block_wall_torque_.data() + block * nw;
      for (std::size_t w = 0; w < nw; ++w) {
        wf[w].setZero();
        wt[w].setZero();
      }
      if constexpr (kEnergy) {
        if (i > begin) {
          block_energy_[block - 1] += e;
          e = EnergyBalance{};
        }
      }
    }
    // The row: pairs within the range first (the list's rows are sorted by second), then the deferred ones.
    Vec3 f_row = Vec3::Zero(), t_row = Vec3::Zero();
    const std::uint32_t split = row_split_[i];
    if (row[i] < split) {
      const PairSide s = pair_side(i);
      for (std::uint32_t k = row[i]; k < split; ++k) {
        if (prefetch_) prefetch_partner(k + kPrefetchAhead);
        if (!pair_force<kEnergy>(k, s, out, e)) continue;
        const std::uint32_t b = second[k];
        f_row += out.force;
        t_row += out.torque_first;
        acc_force_[b] += -out.force;
        acc_torque_[b] += out.torque_second;
        if (k == watched_pair_) {
          col_force_[col_slot[k]] = -out.force;
          col_torque_[col_slot[k]] = out.torque_second;
        }
      }
    }
    for (std::uint32_t k = split; k < row[i + 1]; ++k) {
      f_row += -col_force_[col_slot[k]];
      t_row += first_torque_[k];
    }
    Vec3 f = acc_force_[i] + f_row;
    Vec3 tq = acc_torque_[i] + t_row;
    // A clump's weight acts on its body (its spheres overlap, their masses are the body's).
    if (!has_clumps || p.clump[i] < 0) f += p.gravity_mass(i) * g;
    // A ghost's walls are its owner's to compute (dem/halo.h).
    const std::size_t walls_of_i = owns(i) ? nw : 0;
    const std::uint32_t beyond_reach = near_walls_.empty() ? 0u : ~near_walls_[i];
    for (std::size_t w = 0; w < walls_of_i; ++w) {
      if ((beyond_reach >> w) & 1u) continue;  // apart since the build and until the next one
      const Wall& wall = walls_[w];
      // A mortar bond to the wall holds beyond touching (up to a radius of stretch). The law is
      // looked up here only when some wall law bonds; otherwise once the sphere touches.
      BondState* bond = !wall_bonds_.empty() && model_.law(p.material[i], wall.material).normal == NormalLaw::evcm
                            ? &wall_bonds_[i * nw + w]
                            : nullptr;
      const bool bonded = bond != nullptr && bond->bonded;
      WallTouch touch;
      if (!touch_wall(wall, p.x[i], p.radius[i], bonded ? p.radius[i] : 0.0, touch) || (touch.overlap_m <= 0.0 && !bonded)) {
        if (history_) wall_shear_[i * nw + w].setZero();
        if (bonded) *bond = BondState{0, 1};  // stretched beyond a radius: broken
        continue;
      }
      if (touch.overlap_m > 0.0) ++wall_contacts;
      ContactState c;
      c.normal = touch.normal;
      c.overlap_m = touch.overlap_m;
      out.too_deep = out.too_deep || c.overlap_m - (p.radius[i] - p.core(i)) > p.core(i);
      const PairLaw& law = model_.law(p.material[i], wall.material);
      const double l = p.radius[i] - (law.lever_radius ? 0.0 : 0.5 * c.overlap_m);
      const Vec3 cp = p.x[i] + l * c.normal;
      const Vec3 vw = wall_velocity_at(wall, cp);
      c.v_rel = p.v[i] + p.omega[i].cross(l * c.normal) - vw;
      c.omega_rel = p.omega[i] - wall.omega;
      c.r_eff_m = p.radius[i];
      c.m_eff_kg = p.inv_mass[i] > 0.0 ? p.mass[i] : 0.0;  // a prescribed particle does not respond
      c.inv_inertia_sum = p.inv_inertia[i];
      c.dt_s = dt;
      c.energy = kEnergy;
      Vec3 no_history;
      if (!history_) no_history.setZero();
      ContactForce cf;
      bool bond_force = false;
      double viscous_J = 0.0;
      if (bond != nullptr) bond_force = evcm_step(law.evcm, c, evcm_side(i), EvcmSide{}, p.radius[i] - c.overlap_m, *bond, viscous_J, cf);
      if (!bond_force && c.overlap_m > 0.0) cf = evaluate(law, c, history_ ? wall_shear_[i * nw + w] : no_history);
      const Vec3 fc = cf.force();
      f += fc;
      tq += l * c.normal.cross(fc) + cf.torque;
      wf[w] -= fc;
      wt[w] += (cp - wall.point).cross(-fc) - cf.torque;
      if constexpr (kEnergy) add_energy(cf, c, bond_force, viscous_J, e);
    }
    if constexpr (kEnergy) {
      // A prescribed particle works on the others with the opposite of the contact forces on it:
      // the trapezoid of the last step's force (still in p.force) and this one's, over its motion.
      if (p.inv_mass[i] == 0.0 && force_time_s_ > time_s_) {
        const Vec3 weight = p.gravity_mass(i) * g;
        e.external_work -= 0.5 * ((f + p.force[i] - 2.0 * weight).dot(p.v[i]) + (tq + p.torque[i]).dot(p.omega[i])) * dt;
      }
    }
    p.force[i] = f;
    p.torque[i] = tq;
  }
  range_wall_contacts_[t] = wall_contacts;
  if constexpr (kEnergy) {
    if (part_[t] < part_[t + 1]) block_energy_[(part_[t + 1] - 1) / kBlock] += e;
  }
  return out.too_deep;
}

void System::compute_forces() {
  if (options_.track_energy) {
    forces<true>();
  } else {
    forces<false>();
  }
}

template <bool kEnergy>
void System::forces() {
  if (near_walls_stale_ || walls_moved_from_found()) find_near_walls();
  Particles& p = particles_;
  if constexpr (kEnergy) block_energy_.assign((p.size() + kBlock - 1) / kBlock, EnergyBalance{});
  range_wall_contacts_.resize(std::max<std::size_t>(part_.size() - 1, 1));
  // An overlap beyond a radius: the step is far too large.
  // Each range's and slice's time goes to its thread's speed in that pass (balance_threads); slice r
  // of the deferred pass runs on thread r.
  auto timed = [](std::vector<double>& time_s, std::size_t r, auto&& pass) {
    const double t0 = omp_get_wtime();
    const unsigned flag = pass(r) ? 1u : 0u;
    time_s[r] += omp_get_wtime() - t0;
    return flag;
  };
  const double passes_start_s = omp_get_wtime();
  auto busy_s = [this] {
    return std::accumulate(range_time_s_.begin(), range_time_s_.end(), 0.0) + std::accumulate(defer_time_s_.begin(), defer_time_s_.end(), 0.0);
  };
  const double busy_before_s = busy_s();
  bool too_deep =
      over_ranges(defer_part_, [&](std::size_t r) { return timed(defer_time_s_, r, [this](std::size_t q) { return deferred_range<kEnergy>(q); }); }) != 0;
  const std::size_t nw = walls_.size();
  const bool has_clumps = p.has_clumps();
  too_deep = (over_ranges(part_, [&](std::size_t r) { return timed(range_time_s_, r, [this](std::size_t q) { return owner_range<kEnergy>(q); }); }) != 0) ||
             too_deep;
  const double passes_end_s = omp_get_wtime();
  times_.pair_forces_s += passes_end_s - passes_start_s;
  times_.pair_busy_s += busy_s() - busy_before_s;
  times_.pair_capacity_s += static_cast<double>(std::max<std::size_t>(part_.size(), 2) - 1) * (passes_end_s - passes_start_s);
  const std::size_t blocks = (p.size() + kBlock - 1) / kBlock;
  if constexpr (kEnergy) {
    // The elastic terms are those of this computation; the rest add up over time (in block order).
    energy_.contact_elastic = 0.0;
    energy_.bond_elastic = 0.0;
    for (const EnergyBalance& e : block_energy_) energy_ += e;
  }
  for (std::size_t w = 0; w < nw; ++w) {
    Vec3 f = Vec3::Zero(), tq = Vec3::Zero();
    for (std::size_t b = 0; b < blocks; ++b) {
      f += block_wall_force_[b * nw + w];
      tq += block_wall_torque_[b * nw + w];
    }
    Wall& wall = walls_[w];
    if constexpr (kEnergy) {
      // The wall's work on the particles over the step it just moved: the trapezoid of the force and
      // torque the particles exert on it, last step's and this one's, over its motion (none at set-up).
      // Under a domain decomposition each rank takes its own particles' share (the wall's force is
      // the ranks' sum).
      const Vec3 f_then = halo_ != nullptr ? own_wall_force_[w] : wall.force;
      const Vec3 tq_then = halo_ != nullptr ? own_wall_torque_[w] : wall.torque;
      if (force_time_s_ > time_s_) {
        energy_.wall_work -= 0.5 * ((f_then + f).dot(wall.velocity) + (tq_then + tq).dot(wall.omega)) * step_s_;
      }
      if (halo_ != nullptr) {
        own_wall_force_[w] = f;
        own_wall_torque_[w] = tq;
      }
    }
    wall.force = f;
    wall.torque = tq;
  }
  double sums_end_s = omp_get_wtime();
  times_.reductions_s += sums_end_s - passes_end_s;
  if (halo_ != nullptr) {
    too_deep = halo_->sum_walls(walls_, too_deep ? 1u : 0u) != 0;
    const double halo_end_s = omp_get_wtime();
    times_.halo_s += halo_end_s - sums_end_s;
    sums_end_s = halo_end_s;
  }
  if (has_clumps) {
    reduce_to_clumps();
    times_.reductions_s += omp_get_wtime() - sums_end_s;
  }
  if (too_deep) report_deep_overlap();
}

// The reach is the skin: a sphere moves at most half of it from its reference position before the
// list is rebuilt, and the walls are found again before they move by the other half.
void System::find_near_walls() {
  const Particles& p = particles_;
  const std::size_t nw = walls_.size();
  const auto& x = neighbors_.reference_positions();
  if (nw == 0 || nw > 32 || !wall_bonds_.empty() || x.size() != p.size()) {
    near_walls_.clear();
    near_walls_stale_ = false;
    return;
  }
  const double reach = neighbors_.skin();
  if (near_walls_stale_) {
    // A ball around the reference positions, widened by what a centre moves before the next build.
    Eigen::AlignedBox3d box;
    for (const Vec3& xi : x) box.extend(xi);
    found_centre_ = box.isEmpty() ? Vec3(Vec3::Zero()) : Vec3(box.center());
    double extent2 = 0.0;
    for (const Vec3& xi : x) extent2 = std::max(extent2, (xi - found_centre_).squaredNorm());
    found_extent_m_ = std::sqrt(extent2) + 0.5 * reach;
    near_walls_stale_ = false;
  }
  near_walls_.resize(p.size());
  walls_as_found_.resize(nw);
  for (std::size_t w = 0; w < nw; ++w) walls_as_found_[w] = geometry_of(walls_[w]);
  over_ranges(part_, [&](std::size_t t) {
    for (std::size_t i = part_[t]; i < part_[t + 1]; ++i) {
      std::uint32_t near = 0;
      for (std::size_t w = 0; w < nw; ++w) {
        const Wall& wall = walls_[w];
        // Past a mould's open end a sphere touches nothing, but it may move in: count it near.
        const bool past_open_end = wall.shape == WallShape::cylinder && std::abs((x[i] - wall.point).dot(wall.axis)) > wall.half_length_m;
        WallTouch touch;
        if (past_open_end || touch_wall(wall, x[i], p.radius[i], reach, touch)) near |= 1u << w;
      }
      near_walls_[i] = near;
    }
    return 0u;
  });
}

// Whether some wall may have moved (since its near spheres were found) by 90 % of the half skin that
// find_near_walls leaves it, for centres in the ball of the reference positions.
bool System::walls_moved_from_found() const {
  if (near_walls_.empty()) return false;
  const double limit_m = 0.9 * 0.5 * neighbors_.skin();
  for (std::size_t w = 0; w < walls_as_found_.size(); ++w) {
    const WallGeometry& found = walls_as_found_[w];
    const double extent_m = (found_centre_ - found.point).norm() + found_extent_m_;
    if (geometry_shift_bound_m(found, geometry_of(walls_[w]), extent_m) >= limit_m) return true;
  }
  return false;
}

void System::reduce_to_clumps() {
  const Particles& p = particles_;
  over_items(clumps_.size(), [&](std::size_t c) {
    Vec3 f = clumps_.mass[c] * options_.gravity;
    Vec3 tq = Vec3::Zero();
    for (std::uint32_t k = member_begin_[c]; k < member_begin_[c + 1]; ++k) {
      const std::uint32_t i = member_slots_[k];
      f += p.force[i];
      tq += p.torque[i] + (p.x[i] - clumps_.x[c]).cross(p.force[i]);
    }
    clumps_.force[c] = f;
    clumps_.torque[c] = tq;
  });
}

std::string System::blow_up_fix() const {
  // The critical step is one contact's or bond's; a sphere held by several at once is stiffer (on the
  // small roller with its fines kept, 0.8 of the critical step blew up and 0.5 did not:
  // bench/results/tradeoff.md).
  const bool before_bonds = step_s_ != options_.dt_s;  // time_step_at: the step before the bonds, or dt_s
  return fmt::format("the run blew up at a time step of {:.4g} s{}; lower it ({}: the critical step is one contact's or bond's, and a "
                     "sphere held by several is stiffer) or the stiffness, and continue from the last checkpoint with --resume "
                     "--new-time-step",
                     step_s_, before_bonds ? " (the step before the bonds form)" : "",
                     before_bonds ? "time.before_bonds.step_fraction" : "time.step_fraction");
}

void System::report_deep_overlap() const {
  const std::string found = deep_overlap();
  // Under a domain decomposition every rank stops: the one that found it with the particles' ids.
  const bool anywhere = halo_ != nullptr ? halo_->any(found.empty() ? 0u : 1u) != 0 : !found.empty();
  if (!found.empty()) throw InputError(found);
  if (anywhere) {
    throw InputError(fmt::format("particles of another rank overlap by more than a core radius at step {}: {}", step_ + 1, blow_up_fix()));
  }
}

std::string System::deep_overlap() const {
  const Particles& p = particles_;
  // The constructor's forces are those of the given positions; a step's come after it moved them
  // (force_time_s_ is then a step ahead), so an overlap there is a blow-up, even in the first step.
  const bool initial = force_time_s_ == time_s_;
  const std::string why = initial ? std::string("at the start: the initial positions overlap by more than a radius; "
                                                "place the spheres apart (or outside the walls)")
                                  : fmt::format("at step {}: {}", step_ + 1, blow_up_fix());
  const auto& first = neighbors_.first();
  const auto& second = neighbors_.second();
  for (std::size_t k = 0; k < neighbors_.pair_count(); ++k) {
    const auto a = first[k], b = second[k];
    const double dist = (p.x[b] - p.x[a]).norm();
    if (cores_too_deep(a, b, dist)) {
      return fmt::format("particles {} and {} overlap by {:.3g} m (their cores by {:.3g} m), more than a core radius, {}", p.id[a],
                         p.id[b], p.radius[a] + p.radius[b] - dist, p.core(a) + p.core(b) - dist, why);
    }
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const Wall& w : walls_) {
      WallTouch t;
      if (touch_wall(w, p.x[i], p.radius[i], 0.0, t) && t.overlap_m - (p.radius[i] - p.core(i)) > p.core(i)) {
        return fmt::format("particle {} is {:.3g} m deep in wall '{}', its core more than its radius, {}", p.id[i], t.overlap_m,
                           w.name, why);
      }
    }
  }
  return {};
}
}  // namespace pavetwin::dem
