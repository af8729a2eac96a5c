// The DEM system's neighbour-list upkeep: rebuilds that carry contact history and bonds to the new
// pairs, Morton reordering, the threads' work split, and the clumps' member index.
#include "dem/system.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <omp.h>

#include "common/errors.h"
#include "dem/headroom.h"
#include "dem/system_ranges.h"

namespace pavetwin::dem {

void System::flip_history(std::size_t q) {
  old_shear_[q] = -old_shear_[q];  // the spring of b relative to a
  if (evcm_) {
    // Seen from the other side: tangential and bending states change sign; the normal and
    // twisting ones (products of two flipped vectors) do not.
    BondState& bs = old_bonds_[q];
    bs.normal = -bs.normal;
    bs.Fs = -bs.Fs;
    bs.uks = -bs.uks;
    bs.Mb = -bs.Mb;
    bs.ukb = -bs.ukb;
    bs.core_shear = -bs.core_shear;
    bs.core_bend = -bs.core_bend;
  }
}

void System::rebuild() {
  Particles& p = particles_;
  const std::size_t n = p.size();
  // Under a domain decomposition the domain orders the particles (ghosts around the own ones).
  const bool reorder = halo_ == nullptr && options_.reorder_every_builds > 0 && neighbors_.builds() % options_.reorder_every_builds == 0;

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
    if (clumps_.size() > 1) order_bodies();
    index_members();
    inverse_.resize(n);
    for (std::size_t s = 0; s < n; ++s) inverse_[order_[s]] = static_cast<std::uint32_t>(s);
    for (std::size_t q = 0; q < old_first_.size(); ++q) {
      std::uint32_t a = inverse_[old_first_[q]], b = inverse_[old_second_[q]];
      if (a > b) {
        std::swap(a, b);
        flip_history(q);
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

  build_with_history(!reorder);
}

void System::build_with_history(bool sorted) {
  Particles& p = particles_;
  keep_pairs_.clear();
  for (std::size_t q = 0; q < old_bonds_.size(); ++q) {
    if (old_bonds_[q].bonded) keep_pairs_.emplace_back(old_first_[q], old_second_[q]);
  }
  const double search_start_s = omp_get_wtime();
  neighbors_.build(p.x, p.radius, options_.skin_m, p.clump, keep_pairs_, {own_begin_, own_end_});
  near_walls_stale_ = true;
  times_.neighbour_search_s += omp_get_wtime() - search_start_s;
  reset_pair_slots();
  const std::size_t np = neighbors_.pair_count();
  assign_grown(touching_, np, Touch::no);
  if (!history_) return;
  assign_grown(shear_, np, Vec3::Zero());
  if (evcm_) {
    assign_grown(bonds_, np, BondState{});
    assign_grown(bonded_, np, Touch::no);
  }

  // Hand the kept springs to the new pairs: both lists sorted by (first, second).
  old_sorted_.resize(old_first_.size());
  std::iota(old_sorted_.begin(), old_sorted_.end(), 0u);
  if (!sorted) {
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
      if (evcm_) {
        bonds_[k] = old_bonds_[q];
        bonded_[k] = bonds_[k].bonded ? Touch::yes : Touch::no;
      }
    }
  }
}

void System::estimate_work() {
  // The estimated work of each particle, for the threads' split: its pairs (pair_work: a touching or
  // bonded one costs about six distance checks), its columns and its wall checks. Computed with the
  // list; a new split between rebuilds reuses it.
  const std::size_t n = particles_.size();
  const auto& row = neighbors_.row_begin();
  const auto& col = neighbors_.col_begin();
  work_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double w = particle_work() + static_cast<double>(col[i + 1] - col[i]);
    for (std::uint32_t k = row[i]; k < row[i + 1]; ++k) w += pair_work(k);
    work_[i] = w;
  }
}

void System::own_work(std::vector<double>& out) const {
  out.assign(own_end_ - own_begin_, particle_work());
  const auto& first = neighbors_.first();
  const auto& second = neighbors_.second();
  for (std::uint32_t k = 0; k < neighbors_.pair_count(); ++k) {
    const std::uint32_t i = first[k], j = second[k];
    const bool own_i = owns(i), own_j = owns(j);
    if (!own_i && !own_j) continue;
    const double w = pair_held(k) ? kRankHeldWork : 1.0;
    if (own_i) out[i - own_begin_] += own_j ? 0.5 * w : w;
    if (own_j) out[j - own_begin_] += own_i ? 0.5 * w : w;
  }
}

bool System::pair_held(std::uint32_t k) const {
  const Particles& p = particles_;
  const std::uint32_t i = neighbors_.first()[k], j = neighbors_.second()[k];
  const double touch = p.radius[i] + p.radius[j];
  return (evcm_ && k < bonded_.size() && bonded_[k] == Touch::yes) || (p.x[i] - p.x[j]).squaredNorm() < touch * touch;
}

double System::pair_work(std::uint32_t k) const { return pair_held(k) ? 6.0 : 1.0; }

void System::partition_work() {
  // Thread t owns particles [part_[t], part_[t+1]) in the owner pass, so each thread mostly reads
  // what it wrote. The split gives each thread its share (thread_share_) of the estimated work of the
  // particles (estimate_work). Contacts cluster in space, hence in the Morton order. Any split on
  // block boundaries gives the same result, so the shares may follow the threads' measured speed.
  const std::size_t n = particles_.size();
  const int threads = n > kParallelMin ? omp_get_max_threads() : 1;
  const double total = std::accumulate(work_.begin(), work_.end(), 0.0);
  if (thread_share_.size() != static_cast<std::size_t>(threads)) {
    const auto& given = options_.thread_shares;
    thread_share_.assign(static_cast<std::size_t>(threads), 1.0 / threads);
    if (given.size() == thread_share_.size()) thread_share_ = given;
  }
  part_.assign(static_cast<std::size_t>(threads) + 1, n);
  part_[0] = 0;
  double done = 0.0, target = total * thread_share_[0];
  std::size_t t = 1;
  for (std::size_t i = 0; i < n && t < static_cast<std::size_t>(threads); ++i) {
    done += work_[i];
    // Ranges start on block boundaries (kBlock), so that no block is shared by two threads.
    if (done >= target) {
      part_[t] = std::max(part_[t - 1], std::min(n, (i + kBlock) / kBlock * kBlock));
      target += total * thread_share_[t++];
    }
  }
  range_work_.assign(static_cast<std::size_t>(threads), 0.0);
  for (std::size_t r = 0; r < static_cast<std::size_t>(threads); ++r) {
    for (std::size_t i = part_[r]; i < part_[r + 1]; ++i) range_work_[r] += work_[i];
  }
  range_time_s_.assign(static_cast<std::size_t>(threads), 0.0);
  steps_timed_ = 0;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  block_wall_force_.resize(blocks * walls_.size());
  block_wall_torque_.resize(blocks * walls_.size());
}

namespace {

// Moves each thread's share halfway towards its measured speed (estimated work per second) and
// returns how far the largest share moved; 0 (shares kept) while a thread has no work or no time.
double follow_speeds(std::vector<double>& share, const std::vector<double>& work, const std::vector<double>& time_s) {
  if (share.size() < 2 || work.size() != share.size() || time_s.size() != share.size()) return 0.0;
  double sum = 0.0;
  for (std::size_t t = 0; t < share.size(); ++t) {
    if (!(time_s[t] > 0.0) || !(work[t] > 0.0)) return 0.0;
    sum += work[t] / time_s[t];
  }
  double moved = 0.0;
  for (std::size_t t = 0; t < share.size(); ++t) {
    const double next = 0.5 * (share[t] + work[t] / time_s[t] / sum);
    moved = std::max(moved, std::abs(next - share[t]));
    share[t] = next;
  }
  return moved;
}

}  // namespace

void System::balance_threads() {
  // Every few hundred steps, each thread's share of the owner pass and its slice of the deferred
  // pass move halfway towards its measured speed in that pass: a core that runs slower (another
  // tenant, interrupts; a slice whose data the other thread wrote) gets less. The two passes each
  // end in a wait, so each is balanced on its own. Only the split changes, never the result.
  if (thread_share_.size() < 2 || !options_.balance_threads || ++steps_timed_ < kBalanceSteps) return;
  const double moved = follow_speeds(thread_share_, range_work_, range_time_s_);
  const double moved_deferred = follow_speeds(defer_share_, defer_work_, defer_time_s_);
  if (moved > 0.005) partition_work();
  if (moved > 0.005 || moved_deferred > 0.005) {
    split_pairs();
  } else {
    std::fill(range_time_s_.begin(), range_time_s_.end(), 0.0);
    std::fill(defer_time_s_.begin(), defer_time_s_.end(), 0.0);
  }
  steps_timed_ = 0;
}

void System::reset_pair_slots() {
  const std::size_t np = neighbors_.pair_count();
  assign_grown(col_force_, np, Vec3::Zero());
  assign_grown(col_torque_, np, Vec3::Zero());
  assign_grown(first_torque_, np, Vec3::Zero());
  acc_force_.resize(particles_.size());
  acc_torque_.resize(particles_.size());
  estimate_work();
  partition_work();
  split_pairs();
}

void System::split_pairs() {
  // Rows are sorted by second and columns by first, so a row's deferred pairs (second beyond the
  // range) are its tail and a column's (first before the range) its head.
  const std::size_t n = particles_.size();
  prefetch_ = n >= kPrefetchMin;
  const auto& row = neighbors_.row_begin();
  const auto& col = neighbors_.col_begin();
  const auto& first = neighbors_.first();
  const auto& second = neighbors_.second();
  const auto& col_pairs = neighbors_.col_pairs();
  const bool all = options_.track_energy;
  const std::size_t ranges = part_.size() - 1;
  row_split_.resize(n);
  col_split_.resize(n);
  reserve_grown(deferred_, neighbors_.pair_count());
  deferred_.clear();
  double deferred_work = 0.0;  // of all deferred pairs, for the deferred pass's slices
  for (std::size_t r = 0; r < ranges; ++r) {
    for (std::size_t i = part_[r]; i < part_[r + 1]; ++i) {
      std::uint32_t k = row[i];
      while (!all && k < row[i + 1] && second[k] < part_[r + 1]) ++k;
      row_split_[i] = k;
      for (; k < row[i + 1]; ++k) {
        deferred_.push_back(k);
        if (!all) deferred_work += pair_work(k);
      }
      std::uint32_t q = all ? col[i + 1] : col[i];
      while (q < col[i + 1] && first[col_pairs[q]] < part_[r]) ++q;
      col_split_[i] = q;
    }
  }
  // The deferred pass: by the owners' ranges when the energy terms need whole blocks, else in slices
  // that follow the threads' speeds in it (none without any).
  const std::size_t nd = deferred_.size();
  defer_time_s_.assign(ranges, 0.0);
  defer_work_.clear();  // no balancing of the deferred pass by owners' ranges
  if (all) {
    defer_part_.resize(ranges + 1);
    for (std::size_t r = 0; r <= ranges; ++r) defer_part_[r] = row[part_[r]];
  } else {
    // Each thread's slice holds its share (defer_share_, following its speed in this pass) of the
    // estimated work (pair_work: a touching or bonded pair costs about six distance checks).
    const std::size_t slices = nd == 0 ? 0 : ranges;
    if (defer_share_.size() != ranges) defer_share_.assign(ranges, 1.0 / static_cast<double>(ranges));
    defer_part_.assign(slices + 1, nd);
    defer_part_[0] = 0;
    defer_work_.assign(slices, 0.0);
    double done = 0.0, target = slices > 1 ? deferred_work * defer_share_[0] : deferred_work;
    std::size_t r = 1;
    for (std::size_t q = 0; q < nd; ++q) {
      const double w = pair_work(deferred_[q]);
      done += w;
      defer_work_[r - 1] += w;
      if (r < slices && done >= target) {
        defer_part_[r] = q + 1;
        target += deferred_work * defer_share_[r++];
      }
    }
  }
  watched_pair_ = ~0u;
  if (options_.watched_pair.size() == 2) {
    // (Under a domain decomposition a rank may lack either; it then does not list their pair.)
    const auto slot_a = find_slot(options_.watched_pair[0]), slot_b = find_slot(options_.watched_pair[1]);
    if (!slot_a || !slot_b) {
      if (halo_ == nullptr) slot_of(options_.watched_pair[slot_a ? 1 : 0]);  // InputError naming the missing one
    } else {
      const std::size_t a = std::min(*slot_a, *slot_b), b = std::max(*slot_a, *slot_b);
      for (std::uint32_t k = row[a]; k < row[a + 1]; ++k) {
        if (second[k] == b) watched_pair_ = k;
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
  body_rot_.resize(clumps_.size());
  body_spin_.resize(clumps_.size());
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

void System::order_bodies() {
  const Particles& p = particles_;
  body_ids_.clear();
  body_index_.assign(clumps_.size(), 0);
  std::vector<std::int32_t>& seen = body_index_;  // 1 once the body is listed
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::int32_t c = p.clump[i];
    if (c < 0 || seen[static_cast<std::size_t>(c)] != 0) continue;
    seen[static_cast<std::size_t>(c)] = 1;
    body_ids_.push_back(clumps_.id[static_cast<std::size_t>(c)]);
  }
  for (std::size_t c = 0; c < clumps_.size(); ++c) {
    if (seen[c] == 0) body_ids_.push_back(clumps_.id[c]);  // a body without spheres keeps its place at the end
  }
  reorder_bodies(body_ids_, "the bodies' reorder");
  // The step's poses follow their bodies (recomputed from the same orientation and momentum: exactly).
  for (std::size_t c = 0; c < clumps_.size(); ++c) pose_body(c);
}

void System::reorder_bodies(std::span<const std::int64_t> ids, const std::string& what, bool remap_members) {
  Particles& p = particles_;
  const std::size_t nc = clumps_.size();
  // The old index of each id: the ids sorted with their indices, then looked up.
  id_slot_.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) id_slot_[c] = {clumps_.id[c], static_cast<std::uint32_t>(c)};
  std::sort(id_slot_.begin(), id_slot_.end());
  body_index_.assign(nc, -1);  // old index -> new
  body_scratch_.clear();
  if (ids.size() != nc) throw InputError(fmt::format("{}: {} bodies named for {}", what, ids.size(), nc));
  for (std::size_t k = 0; k < nc; ++k) {
    const auto at = std::lower_bound(id_slot_.begin(), id_slot_.end(), std::pair<std::int64_t, std::uint32_t>{ids[k], 0u});
    if (at == id_slot_.end() || at->first != ids[k] || body_index_[at->second] >= 0) {
      throw InputError(fmt::format("{}: clump {} is not one of this scene's bodies, or named twice", what, ids[k]));
    }
    body_index_[at->second] = static_cast<std::int32_t>(k);
    body_scratch_.append(clumps_, at->second);
  }
  std::swap(clumps_, body_scratch_);
  for (auto& c : p.clump) {
    if (c >= 0 && remap_members) c = body_index_[static_cast<std::size_t>(c)];
  }
}

void System::update_members() {
  over_items(clumps_.size(), [this](std::size_t c) {
    pose_body(c);
    for (std::uint32_t k = member_begin_[c]; k < member_begin_[c + 1]; ++k) place_member(member_slots_[k]);
  });
}
}  // namespace pavetwin::dem
