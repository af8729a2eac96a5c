// Verlet neighbour lists for polydisperse spheres, built from a cell grid.
//
// A pair (a, b) is listed when the gap between the spheres' reaches is below the skin. Each sphere
// searches only the neighbourhood its own size needs (2 reach + skin) and keeps partners no larger
// than itself, so a bed with a size ratio of 10 costs small stencils for the many small spheres and
// large ones only for the few large spheres. The list is rebuilt when any sphere has moved more than
// half the skin since the last build. Pairs are stored with a < b, grouped by a (CSR), each group
// sorted by b, with the reverse index (pairs by b) for a race-free, deterministic gather of forces.
// The grid also gives the space-filling-curve (Morton) order used to reorder particles.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "dem/vec.h"

namespace pavetwin::dem {

class NeighborList {
 public:
  // Builds the list for centres `x` and reaches `reach` [m] with Verlet skin `skin` [m]. Spheres of
  // the same clump (`clump`, empty without clumps; -1 for free spheres) never pair.
  // `keep` lists pairs (a < b) that must be in the list whatever their distance (EVCM bonds).
  // Pairs with neither sphere in [own.first, own.second) are left out (a domain's ghosts, dem/halo.h).
  void build(std::span<const Vec3> x, std::span<const double> reach, double skin_m,
             std::span<const std::int32_t> clump = {},
             std::span<const std::pair<std::uint32_t, std::uint32_t>> keep = {},
             std::pair<std::size_t, std::size_t> own = {0, static_cast<std::size_t>(-1)});
  // Centres at the last build; the list must be rebuilt once one has moved more than skin/2
  // (squared distance rebuild_distance2()).
  const std::vector<Vec3>& reference_positions() const { return x_at_build_; }
  double rebuild_distance2() const { return 0.25 * skin_m_ * skin_m_; }
  // Morton order of the centres on a grid of cell `cell_m`: order[s] = old slot of new slot s.
  // `code` is scratch (kept by the caller so that reordering does not allocate).
  static void morton_order(std::span<const Vec3> x, double cell_m, std::vector<std::uint32_t>& order,
                           std::vector<std::uint64_t>& code);

  std::size_t pair_count() const { return first_.size(); }
  // Bytes its arrays hold (capacity).
  std::size_t bytes() const;
  const std::vector<std::uint32_t>& first() const { return first_; }
  const std::vector<std::uint32_t>& second() const { return second_; }
  // Pairs k in [row_begin(a), row_begin(a+1)) have first == a.
  const std::vector<std::uint32_t>& row_begin() const { return row_begin_; }
  // Pairs with second == b: col_pairs()[col_begin()[b] .. col_begin()[b+1]).
  const std::vector<std::uint32_t>& col_begin() const { return col_begin_; }
  const std::vector<std::uint32_t>& col_pairs() const { return col_pairs_; }
  // The inverse: pair k is at col_slot()[k] of the column order (col_pairs()[col_slot()[k]] == k).
  const std::vector<std::uint32_t>& col_slot() const { return pair_col_; }
  double cell_size() const { return cell_m_; }
  // Checkpoint support: the list exactly as built, so a restart continues bit for bit.
  void save(class BinaryWriter& w) const;
  void restore(class BinaryReader& r);
  double skin() const { return skin_m_; }
  long long builds() const { return builds_; }

 private:
  std::vector<std::uint32_t> first_, second_;
  std::vector<std::uint32_t> row_begin_, col_begin_, col_pairs_, pair_col_;
  void index_columns();
  std::vector<Vec3> x_at_build_;
  // Grid scratch, kept between builds so a rebuild does not allocate once sizes settle.
  std::vector<std::uint32_t> cell_of_, cell_start_, cell_items_, fill_;
  std::vector<double> sorted_reach_;
  std::vector<std::vector<std::uint32_t>> thread_pairs_;
  double cell_m_ = 0.0;
  double skin_m_ = 0.0;
  long long builds_ = 0;
};

}  // namespace pavetwin::dem
