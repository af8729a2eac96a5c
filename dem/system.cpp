// Time integration, neighbour-list maintenance and force computation of the DEM system.
#include "dem/system.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include "common/errors.h"
#include "dem/binary_io.h"
#include "dem/laws/rolling_resistance.h"

namespace pavetwin::dem {
namespace {

// Below this many items a loop runs on one thread: starting threads would cost more than it saves.
constexpr std::size_t kParallelMin = 512;
// Wall totals and energy terms are summed per block of this many particle slots, the blocks in order,
// and thread ranges start on block boundaries: the sums do not depend on the thread count.
constexpr std::size_t kBlock = 64;

// Evaluates the pair law chosen for the two materials.
[[gnu::always_inline]] inline ContactForce evaluate(const PairLaw& law, const ContactState& c, Vec3& shear) {
  ContactForce f;
  switch (law.normal) {
    case NormalLaw::hertz:
      f = hertz_mindlin(law.hertz, c, shear);
      break;
    case NormalLaw::linear:
      f = linear_spring_dashpot(law.linear, c, shear);
      break;
    case NormalLaw::evcm:  // bonded pairs take their own path; unbonded ones are Hertz-Mindlin on the coats
      f = hertz_mindlin(law.evcm.unbonded, c, shear);
      break;
    case NormalLaw::none:
      return f;
  }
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
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (!(particles_.radius[i] > 0.0) || !std::isfinite(particles_.radius[i])) {
      throw InputError(fmt::format("particle {} has radius {} m; radii must be positive and finite", particles_.id[i],
                                   particles_.radius[i]));
    }
    if (!particles_.x[i].allFinite() || !particles_.v[i].allFinite()) {
      throw InputError(fmt::format("particle {} has a non-finite position or velocity", particles_.id[i]));
    }
  }
  if (options_.skin_m <= 0.0) {
    double rmin = std::numeric_limits<double>::infinity();
    for (double r : particles_.radius) rmin = std::min(rmin, r);
    options_.skin_m = std::isfinite(rmin) ? 0.2 * rmin : 1e-3;
  }
  history_ = model_.any_tangential();
  evcm_ = model_.any_evcm();
  if (history_) wall_shear_.assign(particles_.size() * walls_.size(), Vec3::Zero());
  for (const auto m : particles_.material) {
    for (const Wall& w : walls_) {
      if (model_.law(m, w.material).normal == NormalLaw::evcm && wall_bonds_.empty()) {
        wall_bonds_.assign(particles_.size() * walls_.size(), BondState{});
      }
    }
  }
  if (clumps_.size() > 0 && !particles_.has_clumps()) throw InputError("clumps given without their member spheres");
  index_members();
  update_members();
  rebuild();
  force_time_s_ = time_s_;
  if (options_.track_energy) {
    compute_forces<true>();
  } else {
    compute_forces<false>();
  }
  warn_initial_overlaps();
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

void System::rebuild() {
  Particles& p = particles_;
  const std::size_t n = p.size();
  const bool reorder = options_.reorder_every_builds > 0 && neighbors_.builds() % options_.reorder_every_builds == 0;

  // Keep the touching pairs' springs, in the slots the particles will have after reordering.
  old_first_.clear();
  old_second_.clear();
  old_shear_.clear();
  old_bonds_.clear();
  if (history_) {
    for (std::size_t k = 0; k < neighbors_.pair_count(); ++k) {
      const bool bond = evcm_ && (bonds_[k].bonded || bonds_[k].broken);
      if (touching_[k] == Touch::no && !bond) continue;
      old_first_.push_back(neighbors_.first()[k]);
      old_second_.push_back(neighbors_.second()[k]);
      old_shear_.push_back(shear_[k]);
      if (evcm_) old_bonds_.push_back(bonds_[k]);
    }
  }
  if (reorder && n > 1) {
    const double cell = neighbors_.builds() > 0 ? neighbors_.cell_size() : 2.0 * p.radius[0];
    NeighborList::morton_order(p.x, cell, order_, morton_code_);
    p.permute(order_);
    index_members();
    inverse_.resize(n);
    for (std::size_t s = 0; s < n; ++s) inverse_[order_[s]] = static_cast<std::uint32_t>(s);
    for (std::size_t q = 0; q < old_first_.size(); ++q) {
      std::uint32_t a = inverse_[old_first_[q]], b = inverse_[old_second_[q]];
      if (a > b) {
        std::swap(a, b);
        old_shear_[q] = -old_shear_[q];  // the spring of b relative to a
        if (evcm_) {
          // Seen from the other side: tangential and bending states change sign; the normal and
          // twisting ones (products of two flipped vectors) do not.
          BondState& bs = old_bonds_[q];
          bs.Fs = -bs.Fs;
          bs.uks = -bs.uks;
          bs.Mb = -bs.Mb;
          bs.ukb = -bs.ukb;
          bs.core_shear = -bs.core_shear;
          bs.core_bend = -bs.core_bend;
        }
      }
      old_first_[q] = a;
      old_second_[q] = b;
    }
    if (history_ && !walls_.empty()) {
      const std::size_t w = walls_.size();
      wall_scratch_.resize(wall_shear_.size());
      for (std::size_t s = 0; s < n; ++s) {
        std::copy_n(wall_shear_.begin() + static_cast<long>(order_[s] * w), w, wall_scratch_.begin() + static_cast<long>(s * w));
      }
      wall_shear_.swap(wall_scratch_);
      if (!wall_bonds_.empty()) {
        wall_bond_scratch_.resize(wall_bonds_.size());
        for (std::size_t s = 0; s < n; ++s) {
          std::copy_n(wall_bonds_.begin() + static_cast<long>(order_[s] * w), w,
                      wall_bond_scratch_.begin() + static_cast<long>(s * w));
        }
        wall_bonds_.swap(wall_bond_scratch_);
      }
    }
  }

  keep_pairs_.clear();
  for (std::size_t q = 0; q < old_bonds_.size(); ++q) {
    if (old_bonds_[q].bonded) keep_pairs_.emplace_back(old_first_[q], old_second_[q]);
  }
  neighbors_.build(p.x, p.radius, options_.skin_m, p.clump, keep_pairs_);
  partition_work();
  const std::size_t np = neighbors_.pair_count();
  pair_force_.resize(np);
  pair_torque_second_.resize(np);
  row_force_.resize(particles_.size());
  row_torque_.resize(particles_.size());
  touching_.assign(np, Touch::no);
  if (!history_) return;
  shear_.assign(np, Vec3::Zero());
  if (evcm_) bonds_.assign(np, BondState{});

  // Hand the kept springs to the new pairs: both lists sorted by (first, second).
  old_sorted_.resize(old_first_.size());
  std::iota(old_sorted_.begin(), old_sorted_.end(), 0u);
  if (reorder) {
    std::sort(old_sorted_.begin(), old_sorted_.end(), [this](std::uint32_t a, std::uint32_t b) {
      return old_first_[a] != old_first_[b] ? old_first_[a] < old_first_[b] : old_second_[a] < old_second_[b];
    });
  }
  const auto& first = neighbors_.first();
  const auto& second = neighbors_.second();
  std::size_t k = 0;
  for (const std::uint32_t q : old_sorted_) {
    while (k < np && (first[k] < old_first_[q] || (first[k] == old_first_[q] && second[k] < old_second_[q]))) ++k;
    if (k < np && first[k] == old_first_[q] && second[k] == old_second_[q]) {
      shear_[k] = old_shear_[q];
      touching_[k] = Touch::yes;
      if (evcm_) bonds_[k] = old_bonds_[q];
    }
  }
}

void System::partition_work() {
  // Thread t owns particles [part_[t], part_[t+1]) in the gather and the pairs whose first particle
  // it owns in the pair pass, so each thread mostly reads what it wrote. The split balances the
  // estimated work of each particle: its pairs (a touching one costs about five times a distance
  // check), its gathers and its wall checks. Contacts cluster in space, hence in the Morton order.
  const std::size_t n = particles_.size();
  const int threads = n > kParallelMin ? omp_get_max_threads() : 1;
  const auto& row = neighbors_.row_begin();
  const auto& col = neighbors_.col_begin();
  const auto& second = neighbors_.second();
  const Particles& p = particles_;
  work_.resize(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double w = 1.0 + 0.5 * static_cast<double>(walls_.size()) + static_cast<double>(col[i + 1] - col[i]);
    for (std::uint32_t k = row[i]; k < row[i + 1]; ++k) {
      const std::uint32_t j = second[k];
      const double touch = p.radius[i] + p.radius[j];
      w += (p.x[i] - p.x[j]).squaredNorm() < touch * touch ? 6.0 : 1.0;
    }
    work_[i] = w;
    total += w;
  }
  part_.assign(static_cast<std::size_t>(threads) + 1, n);
  part_[0] = 0;
  double done = 0.0;
  int t = 1;
  for (std::size_t i = 0; i < n && t < threads; ++i) {
    done += work_[i];
    // Ranges start on block boundaries (kBlock), so that no block is shared by two threads.
    if (done >= total * t / threads) part_[static_cast<std::size_t>(t++)] = std::min(n, (i + kBlock) / kBlock * kBlock);
  }
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  block_wall_force_.resize(blocks * walls_.size());
  block_wall_torque_.resize(blocks * walls_.size());
}

template <bool kEnergy>
[[gnu::flatten]] void System::pair_range(std::size_t r, bool& too_deep) {
  // The pair pass over thread range r: the rows of pairs of the particles the range owns.
  Particles& p = particles_;
  const auto& second = neighbors_.second();
  const auto& row = neighbors_.row_begin();
  const double dt = options_.dt_s;
  EnergyBalance e;  // of the block in progress
    for (std::size_t a = part_[r]; a < part_[r + 1]; ++a) {
      if constexpr (kEnergy) {
        if (a % kBlock == 0 && a > part_[r]) {
          block_energy_[a / kBlock - 1] += e;
          e = EnergyBalance{};
        }
      }
      // The row of pairs (a, b > a): the force and torque on a add up here; those on each b are
      // kept in the pair's slot for b's gather.
      Vec3 f_a = Vec3::Zero(), t_a = Vec3::Zero();
      const Vec3 xa = p.x[a], va = p.v[a], wa = p.omega[a];
      const double ra = p.radius[a], ia = p.inv_inertia[a];
      const auto mat_a = p.material[a];
      for (std::uint32_t k = row[a]; k < row[a + 1]; ++k) {
        const std::uint32_t b = second[k];
        const Vec3 d = p.x[b] - xa;
        const double rb = p.radius[b];
        const double touch = ra + rb;
        const double dist2 = d.squaredNorm();
        const bool bonded = evcm_ && bonds_[k].bonded;
        if (dist2 >= touch * touch && !bonded) {
          pair_force_[k].setZero();
          pair_torque_second_[k].setZero();
          touching_[k] = Touch::no;
          if (history_) shear_[k].setZero();
          continue;
        }
        touching_[k] = dist2 < touch * touch ? Touch::yes : Touch::no;
        const double dist = std::sqrt(dist2);
        ContactState c;
        c.normal = d / dist;
        c.overlap_m = touch - dist;
        too_deep = too_deep || c.overlap_m > std::min(ra, rb);
        const PairLaw& law = model_.law(mat_a, p.material[b]);
        const double half_overlap = law.lever_radius ? 0.0 : 0.5 * c.overlap_m;
        const double la = ra - half_overlap, lb = rb - half_overlap;
        c.v_rel = va - p.v[b] + (la * wa + lb * p.omega[b]).cross(c.normal);
        c.omega_rel = wa - p.omega[b];
        c.r_eff_m = ra * rb / touch;
        const double inv_m = p.inv_mass[a] + p.inv_mass[b];  // 0 between two prescribed particles
        c.m_eff_kg = inv_m > 0.0 ? 1.0 / inv_m : 0.0;
        c.inv_inertia_sum = ia + p.inv_inertia[b];
        c.dt_s = dt;
        c.energy = kEnergy;
        Vec3 no_history = Vec3::Zero();
        ContactForce cf;
        bool bond_force = false;
        double viscous_J = 0.0;
        if (law.normal != NormalLaw::evcm) {
          cf = evaluate(law, c, history_ ? shear_[k] : no_history);
        } else if (evcm_step(law.evcm, c, evcm_side(a), evcm_side(b), dist, bonds_[k], viscous_J, cf)) {
          bond_force = true;
        } else if (c.overlap_m > 0.0) {
          // Unbonded: a contact only while the spheres overlap (a bond may just have ended).
          cf = evaluate(law, c, history_ ? shear_[k] : no_history);
        }
        const Vec3 f = cf.force();
        const Vec3 nxf = c.normal.cross(f);
        f_a += f;
        t_a += la * nxf + cf.torque;
        pair_force_[k] = f;
        pair_torque_second_[k] = lb * nxf - cf.torque;
        if constexpr (kEnergy) add_energy(cf, c, bond_force, viscous_J, e);
      }
      row_force_[a] = f_a;
      row_torque_[a] = t_a;
    }
  if constexpr (kEnergy) {
    if (part_[r] < part_[r + 1]) block_energy_[(part_[r + 1] - 1) / kBlock] += e;
  }
  }

template <bool kEnergy>
[[gnu::flatten]] void System::gather_range(std::size_t t, bool& too_deep) {
  // The gather over thread range t: each owned particle's forces, its partners' shares and walls.
  Particles& p = particles_;
  const std::size_t nw = walls_.size();
  const auto& col = neighbors_.col_begin();
  const auto& col_pairs = neighbors_.col_pairs();
  const Vec3 g = options_.gravity;
  const bool has_clumps = p.has_clumps();
  const double dt = options_.dt_s;
    std::size_t wall_contacts = 0;
    EnergyBalance e;  // of the block in progress
    Vec3* wf = nullptr;
    Vec3* wt = nullptr;
    for (std::size_t i = part_[t]; i < part_[t + 1]; ++i) {
      if (i % kBlock == 0 || i == part_[t]) {
        // A new block: its wall sums start from zero; the last block's energy terms are handed in.
        const std::size_t block = i / kBlock;
        wf = block_wall_force_.data() + block * nw;
        wt = block_wall_torque_.data() + block * nw;
        for (std::size_t w = 0; w < nw; ++w) {
          wf[w].setZero();
          wt[w].setZero();
        }
        if constexpr (kEnergy) {
          if (i > part_[t]) {
            block_energy_[block - 1] += e;
            e = EnergyBalance{};
          }
        }
      }
      // A clump's weight acts on its body (its spheres overlap, their masses are the body's).
      Vec3 f = has_clumps && p.clump[i] >= 0 ? Vec3::Zero() : Vec3(p.mass[i] * g);
      Vec3 tq = Vec3::Zero();
      f += row_force_[i];
      tq += row_torque_[i];
      for (std::uint32_t q = col[i]; q < col[i + 1]; ++q) {
        const std::uint32_t k = col_pairs[q];
        f -= pair_force_[k];
        tq += pair_torque_second_[k];
      }
      for (std::size_t w = 0; w < nw; ++w) {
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
        too_deep = too_deep || c.overlap_m > p.radius[i];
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
        Vec3 no_history = Vec3::Zero();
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
          const Vec3 weight = p.mass[i] * g;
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
  }

template <bool kEnergy>
void System::compute_forces() {
  Particles& p = particles_;
  const int teams = static_cast<int>(part_.size()) - 1;
  if constexpr (kEnergy) block_energy_.assign((p.size() + kBlock - 1) / kBlock, EnergyBalance{});
  range_wall_contacts_.resize(static_cast<std::size_t>(std::max(teams, 1)));
  bool too_deep = false;  // an overlap beyond a radius: the step is far too large
  // One range runs without OpenMP: a parallel region of one thread still makes libgomp allocate a
  // team, which costs more than a two-sphere step.
  if (teams > 1) {
#pragma omp parallel num_threads(teams) reduction(|| : too_deep)
    for (auto r = static_cast<std::size_t>(omp_get_thread_num()); r + 1 < part_.size();
         r += static_cast<std::size_t>(omp_get_num_threads())) {
      pair_range<kEnergy>(r, too_deep);
    }
  } else {
    pair_range<kEnergy>(0, too_deep);
  }

  const std::size_t nw = walls_.size();
  const bool has_clumps = p.has_clumps();
  if (teams > 1) {
#pragma omp parallel num_threads(teams) reduction(|| : too_deep)
    for (auto t = static_cast<std::size_t>(omp_get_thread_num()); t + 1 < part_.size();
         t += static_cast<std::size_t>(omp_get_num_threads())) {
      gather_range<kEnergy>(t, too_deep);
    }
  } else {
    gather_range<kEnergy>(0, too_deep);
  }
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
      if (force_time_s_ > time_s_) {
        energy_.wall_work -= 0.5 * ((wall.force + f).dot(wall.velocity) + (wall.torque + tq).dot(wall.omega)) * options_.dt_s;
      }
    }
    wall.force = f;
    wall.torque = tq;
  }
  if (has_clumps) reduce_to_clumps();
  if (too_deep) report_deep_overlap();
}

void System::step() {
  Particles& p = particles_;
  const double dt = options_.dt_s;
  const double half = 0.5 * dt;
  const auto& x_ref = neighbors_.reference_positions();
  const double limit2 = neighbors_.rebuild_distance2();
  const int teams = static_cast<int>(part_.size()) - 1;
  const bool has_clumps = p.has_clumps();
  bool rebuild_needed = x_ref.size() != p.size();
  bool blown_up = false;
  // Clumps first: half kick, drift, free rotation; then their spheres follow.
  for (std::size_t c = 0; c < clumps_.size(); ++c) {
    clumps_.v[c] += half / clumps_.mass[c] * clumps_.force[c];
    clumps_.L[c] += half * clumps_.torque[c];
    clumps_.x[c] += dt * clumps_.v[c];
    rotate_free(clumps_.q[c], clumps_.L[c], clumps_.inertia[c], dt);
  }
  if (has_clumps) update_members();
  // External loads at the step's start (the first kick) and end (the second).
  const bool has_loads = !p.load.empty();
  if (has_loads) {
    evaluate_loads(time_s_, load_force_then_, load_torque_then_);
    evaluate_loads(time_s_ + dt, load_force_now_, load_torque_now_);
  }
  // A half kick of a free sphere by its forces and its load's (`load_force`, `load_torque`: the loads' values).
  auto half_kick = [&](std::size_t i, const Vec3* load_force, const Vec3* load_torque) {
    Vec3 f = p.force[i], tq = p.torque[i];
    if (has_loads && p.load[i] >= 0) {
      f += load_force[p.load[i]];
      tq += load_torque[p.load[i]];
    }
    p.v[i] += half * p.inv_mass[i] * f;
    p.omega[i] += half * p.inv_inertia[i] * tq;
  };
  // Half kick, drift and the neighbour-list check in one pass over each thread's own particles.
  auto kick_drift = [&](std::size_t t, bool& rebuild_needed, bool& blown_up) {
    for (std::size_t i = part_[t]; i < part_[t + 1]; ++i) {
      if (!has_clumps || p.clump[i] < 0) {
        half_kick(i, load_force_then_.data(), load_torque_then_.data());
        p.x[i] += dt * p.v[i];
      }
      const double d2 = (p.x[i] - x_ref[i]).squaredNorm();
      rebuild_needed = rebuild_needed || d2 > limit2;
      blown_up = blown_up || !std::isfinite(d2);
    }
    };
  if (teams > 1) {
#pragma omp parallel num_threads(teams) reduction(|| : rebuild_needed, blown_up)
    for (auto t = static_cast<std::size_t>(omp_get_thread_num()); t + 1 < part_.size();
         t += static_cast<std::size_t>(omp_get_num_threads())) {
      kick_drift(t, rebuild_needed, blown_up);
    }
  } else {
    kick_drift(0, rebuild_needed, blown_up);
  }
  if (blown_up) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.x[i].allFinite()) {
        throw InputError(fmt::format("particle {} has a non-finite position at step {}: the run blew up; "
                                     "reduce the time step ({:.3g} s) below the critical one (or the stiffness)",
                                     p.id[i], step_, dt));
      }
    }
  }
  for (Wall& w : walls_) advance_wall(w, dt);
  if (rebuild_needed) rebuild();
  force_time_s_ = time_s_ + dt;
  if (options_.track_energy) {
    compute_forces<true>();
  } else {
    compute_forces<false>();
  }
  const int teams_now = static_cast<int>(part_.size()) - 1;
  if (has_loads && options_.track_energy) {
    // The loads' work over the step: the trapezoid of their values on the displacement (v at the half step).
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::int32_t k = p.load[i];
      if (k < 0 || (has_clumps && p.clump[i] >= 0)) continue;
      energy_.external_work += 0.5 * dt * ((load_force_then_[k] + load_force_now_[k]).dot(p.v[i]) +
                                           (load_torque_then_[k] + load_torque_now_[k]).dot(p.omega[i]));
    }
  }
  auto kick = [&](std::size_t t) {
    for (std::size_t i = part_[t]; i < part_[t + 1]; ++i) {
      if (!has_clumps || p.clump[i] < 0) half_kick(i, load_force_now_.data(), load_torque_now_.data());
    }
    };
  if (teams_now > 1) {
#pragma omp parallel num_threads(teams_now)
    for (auto t = static_cast<std::size_t>(omp_get_thread_num()); t + 1 < part_.size();
         t += static_cast<std::size_t>(omp_get_num_threads())) {
      kick(t);
    }
  } else {
    kick(0);
  }
  for (std::size_t c = 0; c < clumps_.size(); ++c) {
    clumps_.v[c] += half / clumps_.mass[c] * clumps_.force[c];
    clumps_.L[c] += half * clumps_.torque[c];
  }
  if (has_clumps) update_members();
  time_s_ += dt;
  ++step_;
}

System::EvcmSide System::evcm_side(std::size_t i) const {
  const Particles& p = particles_;
  return {model_.materials()[p.material[i]].mortar_core, p.core(i) < p.radius[i], p.core(i)};
}

[[gnu::noinline]] bool System::evcm_step(const EvcmParams& e, const ContactState& c, const EvcmSide& a, const EvcmSide& b,
                                          double distance, BondState& bond, double& viscous_J, ContactForce& out) const {
  const bool has_mortar = a.coated || b.coated || a.mortar || b.mortar;
  EvcmPair pair;
  pair.distance_m = distance;
  pair.core_reach_m = a.core_m + b.core_m;
  pair.cores_elastic = !a.mortar && !b.mortar;
  pair.both_coated = (a.coated || a.mortar) && (b.coated || b.mortar);
  pair.inertia_eq = 1.0 / c.inv_inertia_sum;
  pair.mortar_bond = has_mortar;
  if (!bond.bonded) {
    if (c.overlap_m <= 0.0) return false;
    if (has_mortar) {
      // Mortar bonds form in the step that reaches T_b0 for every contact, later only if re-bonding
      // is on. Bare aggregate has no bond: its elastic contact forms whenever the spheres touch.
      const bool window = force_time_s_ >= e.bond_start_s && (e.rebond || force_time_s_ < e.bond_start_s + options_.dt_s);
      if (!window || (bond.broken && !e.rebond)) return false;
    }
    bond = BondState{};
    bond.bonded = 1;
    bond.length_m = distance;
  }
  if (!has_mortar && distance >= pair.core_reach_m) {
    bond = BondState{};  // bare aggregate: the elastic contact ended
    return false;
  }
  bool broke = false;
  out = evcm_bonded(e, c, pair, bond, viscous_J, broke);
  return true;
}

void System::report_deep_overlap() const {
  const Particles& p = particles_;
  // The constructor's forces are those of the given positions; a step's come after it moved them
  // (force_time_s_ is then a step ahead), so an overlap there is a blow-up, even in the first step.
  const bool initial = force_time_s_ == time_s_;
  const std::string why = initial ? std::string("at the start: the initial positions overlap by more than a radius; "
                                                "place the spheres apart (or outside the walls)")
                                  : fmt::format("at step {}: the run blew up; reduce the time step ({:.3g} s) below the critical "
                                                "one (or the stiffness)",
                                                step_ + 1, options_.dt_s);
  const auto& first = neighbors_.first();
  const auto& second = neighbors_.second();
  for (std::size_t k = 0; k < neighbors_.pair_count(); ++k) {
    const auto a = first[k], b = second[k];
    const double overlap = p.radius[a] + p.radius[b] - (p.x[b] - p.x[a]).norm();
    if (overlap > std::min(p.radius[a], p.radius[b])) {
      throw InputError(fmt::format("particles {} and {} overlap by {:.3g} m, more than a radius, {}", p.id[a], p.id[b],
                                   overlap, why));
    }
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const Wall& w : walls_) {
      WallTouch t;
      if (touch_wall(w, p.x[i], p.radius[i], 0.0, t) && t.overlap_m > p.radius[i]) {
        throw InputError(fmt::format("particle {} is {:.3g} m deep in wall '{}', more than its radius, {}", p.id[i],
                                     t.overlap_m, w.name, why));
      }
    }
  }
}

void System::index_members() {
  const Particles& p = particles_;
  member_slots_.clear();
  if (!p.has_clumps()) {
    member_begin_.clear();
    return;
  }
  member_begin_.assign(clumps_.size() + 1, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.clump[i] >= 0) ++member_begin_[static_cast<std::size_t>(p.clump[i]) + 1];
  }
  for (std::size_t c = 0; c < clumps_.size(); ++c) member_begin_[c + 1] += member_begin_[c];
  member_slots_.resize(member_begin_.back());
  member_fill_.assign(member_begin_.begin(), member_begin_.end() - 1);
  auto& fill = member_fill_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.clump[i] >= 0) member_slots_[fill[static_cast<std::size_t>(p.clump[i])]++] = static_cast<std::uint32_t>(i);
  }
}

void System::update_members() {
  Particles& p = particles_;
  for (std::size_t c = 0; c < clumps_.size(); ++c) {
    const Mat3 R = clumps_.q[c].toRotationMatrix();
    const Vec3 w = clumps_.omega(c);
    for (std::uint32_t k = member_begin_[c]; k < member_begin_[c + 1]; ++k) {
      const std::uint32_t i = member_slots_[k];
      const Vec3 arm = R * p.body_offset[i];
      p.x[i] = clumps_.x[c] + arm;
      p.v[i] = clumps_.v[c] + w.cross(arm);
      p.omega[i] = w;
    }
  }
}

System::Memory System::memory() const {
  const Particles& p = particles_;
  Memory m;
  m.particles = held_bytes(p.x) + held_bytes(p.v) + held_bytes(p.omega) + held_bytes(p.force) + held_bytes(p.torque) + held_bytes(p.radius) +
                held_bytes(p.mass) + held_bytes(p.inv_mass) + held_bytes(p.inv_inertia) + held_bytes(p.material) + held_bytes(p.id) +
                held_bytes(order_) + held_bytes(inverse_) + held_bytes(morton_code_) + held_bytes(part_) + held_bytes(work_);
  m.coats = held_bytes(p.core_radius);
  m.clumps = held_bytes(p.clump) + held_bytes(p.body_offset) + held_bytes(clumps_.x) + held_bytes(clumps_.v) + held_bytes(clumps_.q) +
             held_bytes(clumps_.L) + held_bytes(clumps_.force) + held_bytes(clumps_.torque) + held_bytes(clumps_.mass) +
             held_bytes(clumps_.inertia) + held_bytes(clumps_.id) + held_bytes(member_begin_) + held_bytes(member_slots_) + held_bytes(member_fill_);
  m.neighbour_list = neighbors_.bytes() + held_bytes(old_first_) + held_bytes(old_second_) + held_bytes(old_sorted_) + held_bytes(touching_);
  m.pair_forces = held_bytes(pair_force_) + held_bytes(pair_torque_second_) + held_bytes(row_force_) + held_bytes(row_torque_) +
                  held_bytes(wall_scratch_) + held_bytes(block_wall_force_) + held_bytes(block_wall_torque_);
  m.tangential_history = held_bytes(shear_) + held_bytes(wall_shear_) + held_bytes(old_shear_);
  m.bonds = held_bytes(bonds_) + held_bytes(wall_bonds_) + held_bytes(old_bonds_) + held_bytes(keep_pairs_);
  return m;
}

void System::reduce_to_clumps() {
  const Particles& p = particles_;
  for (std::size_t c = 0; c < clumps_.size(); ++c) {
    Vec3 f = clumps_.mass[c] * options_.gravity;
    Vec3 tq = Vec3::Zero();
    for (std::uint32_t k = member_begin_[c]; k < member_begin_[c + 1]; ++k) {
      const std::uint32_t i = member_slots_[k];
      f += p.force[i];
      tq += p.torque[i] + (p.x[i] - clumps_.x[c]).cross(p.force[i]);
    }
    clumps_.force[c] = f;
    clumps_.torque[c] = tq;
  }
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
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Clump members count in their body; prescribed particles are driven, like walls.
    if ((p.has_clumps() && p.clump[i] >= 0) || p.inv_mass[i] == 0.0) continue;
    e.kinetic += 0.5 * p.mass[i] * p.v[i].squaredNorm();
    e.rotational += 0.5 * p.omega[i].squaredNorm() / p.inv_inertia[i];
    e.potential -= p.mass[i] * options_.gravity.dot(p.x[i]);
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
  return static_cast<std::size_t>(std::count(touching_.begin(), touching_.end(), Touch::yes));
}

std::size_t System::wall_contact_count() const {
  return std::accumulate(range_wall_contacts_.begin(), range_wall_contacts_.end(), std::size_t{0});
}

std::size_t System::bond_count() const {
  std::size_t n = 0;
  for (const auto& b : bonds_) n += b.bonded;
  for (const auto& b : wall_bonds_) n += b.bonded;
  return n;
}

System::PairReading System::pair_reading(std::int64_t ida, std::int64_t idb) const {
  std::size_t a = slot_of(ida), b = slot_of(idb);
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
    const Vec3& f = pair_force_[k];
    out.normal_force_N = -f.dot(n);
    out.tangential_force_N = (f - f.dot(n) * n).norm();
    // The couple on a beyond the force's moment: pair_torque_second_ = l_b n x f - couple.
    const double lb = p.radius[b] - (model_.law(p.material[a], p.material[b]).lever_radius ? 0.0 : 0.5 * out.overlap_m);
    const Vec3 couple = lb * n.cross(f) - pair_torque_second_[k];
    out.torsion_moment_Nm = sign * couple.dot(n);
    out.bending_moment_Nm = (couple - couple.dot(n) * n).norm();
    break;
  }
  return out;
}

std::size_t System::slot_of(std::int64_t id) const {
  const auto it = std::find(particles_.id.begin(), particles_.id.end(), id);
  if (it == particles_.id.end()) throw InputError(fmt::format("no particle with id {}", id));
  return static_cast<std::size_t>(it - particles_.id.begin());
}

namespace {
constexpr std::uint32_t kStateVersion = 8;
}

std::string System::save_state() const {
  BinaryWriter w;
  w.put(kStateVersion);
  w.put<std::uint64_t>(particles_.size());
  w.put<std::uint64_t>(walls_.size());
  w.put(options_.dt_s);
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
  w.put(p.inv_mass);
  w.put(p.inv_inertia);
  w.put(p.material);
  w.put(p.id);
  w.put(p.clump);
  w.put(p.load);
  w.put(p.body_offset);
  w.put<std::uint64_t>(clumps_.size());
  w.put(clumps_.x);
  w.put(clumps_.v);
  w.put(clumps_.L);
  w.put(clumps_.force);
  w.put(clumps_.torque);
  for (const Quat& q : clumps_.q) {
    w.put(Vec3(q.x(), q.y(), q.z()));
    w.put(q.w());
  }
  for (const Wall& wall : walls_) {
    w.put(wall.point);
    w.put(wall.axis);
    w.put(wall.velocity);
    w.put(wall.omega);
    w.put(wall.servo);
    w.put(wall.servo_target_N);
    w.put(wall.servo_gain_m_per_Ns);
    w.put(wall.servo_max_speed_m_s);
    w.put(wall.servo_integral_time_s);
    w.put(wall.servo_integral_Ns);
    w.put(wall.force);
    w.put(wall.torque);
    w.put(wall.gyrating);
    w.put(wall.gyration_up);
    w.put(wall.gyration_ref);
    for (const double v : {wall.gyration_tilt_rad, wall.gyration_rate_rad_s, wall.gyration_phase_rad}) w.put(v);
    w.put(wall.floating);
    w.put(wall.float_axis);
    w.put(wall.float_mass_kg);
    w.put(wall.float_load_N);
    w.put(wall.path_time_s);
  }
  neighbors_.save(w);
  w.put(shear_);
  w.put(wall_shear_);
  w.put(touching_);
  for (const auto* bonds : {&bonds_, &wall_bonds_}) {
    w.put<std::uint64_t>(bonds->size());
    for (const BondState& b : *bonds) {
      w.put(b.bonded);
      w.put(b.broken);
      for (const double v : {b.length_m, b.Fn, b.ukn, b.Mt, b.ukt, b.core_twist}) w.put(v);
      for (const Vec3& v : {b.Fs, b.uks, b.Mb, b.ukb, b.core_shear, b.core_bend}) w.put(v);
    }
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
  if (r.get<std::uint32_t>() != kStateVersion) throw InputError(fmt::format("{}: checkpoint of another version", name));
  const auto n = r.get<std::uint64_t>();
  const auto nw = r.get<std::uint64_t>();
  const double dt = r.get<double>();
  if (n != particles_.size() || nw != walls_.size() || dt != options_.dt_s) {
    throw InputError(fmt::format("{}: checkpoint of another scene ({} particles, {} walls, step {} s; this scene has {}, {}, {} s); "
                                 "delete it or use the scene it was written for",
                                 name, n, nw, dt, particles_.size(), walls_.size(), options_.dt_s));
  }
  time_s_ = r.get<double>();
  step_ = r.get<long long>();
  Particles& p = particles_;
  r.get(p.x);
  r.get(p.v);
  r.get(p.omega);
  r.get(p.force);
  r.get(p.torque);
  r.get(p.radius);
  r.get(p.mass);
  r.get(p.inv_mass);
  r.get(p.inv_inertia);
  r.get(p.material);
  r.get(p.id);
  r.get(p.clump);
  r.get(p.load);
  r.get(p.body_offset);
  if (r.get<std::uint64_t>() != clumps_.size()) throw InputError(fmt::format("{}: checkpoint of another scene (clumps)", name));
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
  for (Wall& wall : walls_) {
    wall.point = r.get<Vec3>();
    wall.axis = r.get<Vec3>();
    wall.velocity = r.get<Vec3>();
    wall.omega = r.get<Vec3>();
    wall.servo = r.get<bool>();
    wall.servo_target_N = r.get<double>();
    wall.servo_gain_m_per_Ns = r.get<double>();
    wall.servo_max_speed_m_s = r.get<double>();
    wall.servo_integral_time_s = r.get<double>();
    wall.servo_integral_Ns = r.get<double>();
    wall.force = r.get<Vec3>();
    wall.torque = r.get<Vec3>();
    wall.gyrating = r.get<bool>();
    wall.gyration_up = r.get<Vec3>();
    wall.gyration_ref = r.get<Vec3>();
    for (double* v : {&wall.gyration_tilt_rad, &wall.gyration_rate_rad_s, &wall.gyration_phase_rad}) *v = r.get<double>();
    wall.floating = r.get<bool>();
    wall.float_axis = r.get<Vec3>();
    wall.float_mass_kg = r.get<double>();
    wall.float_load_N = r.get<double>();
    wall.path_time_s = r.get<double>();
  }
  neighbors_.restore(r);
  r.get(shear_);
  r.get(wall_shear_);
  r.get(touching_);
  for (auto* bonds : {&bonds_, &wall_bonds_}) {
    bonds->resize(r.get<std::uint64_t>());
    for (BondState& b : *bonds) {
      b.bonded = r.get<std::uint8_t>();
      b.broken = r.get<std::uint8_t>();
      for (double* v : {&b.length_m, &b.Fn, &b.ukn, &b.Mt, &b.ukt, &b.core_twist}) *v = r.get<double>();
      for (Vec3* v : {&b.Fs, &b.uks, &b.Mb, &b.ukb, &b.core_shear, &b.core_bend}) *v = r.get<Vec3>();
    }
  }
  r.get(particles_.core_radius);
  for (double* v : {&energy_.contact_elastic, &energy_.bond_elastic, &energy_.damping, &energy_.friction, &energy_.rolling,
                    &energy_.bond_viscosity, &energy_.wall_work, &energy_.external_work}) {
    *v = r.get<double>();
  }
  if (!r.done()) throw InputError(fmt::format("{}: checkpoint has trailing bytes; it is not one of this build", name));
  const std::size_t np = neighbors_.pair_count();
  pair_force_.resize(np);
  pair_torque_second_.resize(np);
  row_force_.resize(particles_.size());
  row_torque_.resize(particles_.size());
}

}  // namespace pavetwin::dem
