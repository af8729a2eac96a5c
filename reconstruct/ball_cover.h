// The union of a set of balls on a grain's voxel grid, kept incrementally: how many balls cover each
// voxel centre, and from that the voxels of the union and of the union inside the grain. Adding,
// removing and moving one ball touch only the rows it crosses (each row's covered span is an
// interval, so a move visits only the voxels between the old and new spans). The selection (which
// ball covers most of what is still uncovered) and the refinement (does this move raise the Dice
// overlap) both run on it. Geometry in voxel units: voxel (i, j, k) is the point (i, j, k).
#pragma once

#include <cstdint>
#include <vector>

#include "reconstruct/voxel_grain.h"

namespace pavetwin::reconstruct {

struct Ball {
  Vec3d c{};       // centre [voxels]
  double r = 0;    // radius [voxels]
};

class BallCover {
 public:
  explicit BallCover(const VoxelGrain& grain);

  void add(const Ball& b);
  void remove(const Ball& b);
  // Grain voxels inside `b` that no ball covers yet, estimated on the lattice of every `stride`-th
  // voxel in x, y and z (times stride^3); stride 1 counts exactly.
  double uncovered_gain(const Ball& b, int stride) const;
  // What moving one ball from `a` to `b` would change: voxels of the union, and of the union in the grain.
  struct Change {
    long union_voxels = 0;
    long overlap_voxels = 0;
  };
  Change move_change(const Ball& a, const Ball& b) const;
  // Moves one ball from `a` to `b` (touching only the voxels between the two). Adding and removing
  // are moves from and to a ball of no radius.
  void move(const Ball& a, const Ball& b);
  // Whether `b` stays inside the grid (the margin of empty voxels is where a ball may bulge).
  bool fits(const Ball& b) const;

  long grain_voxels() const { return grain_voxels_; }
  long union_voxels() const { return union_voxels_; }
  long overlap_voxels() const { return overlap_voxels_; }
  // 2 |grain ∩ union| / (|grain| + |union|) on the voxel centres.
  double dice() const { return dice_after({}); }
  double dice_after(const Change& c) const;
  bool covered(std::size_t voxel) const { return count_[voxel] > 0; }

 private:
  // The covered span [x0, x1] of row (y, z); false when the ball misses the row.
  bool span(const Ball& b, int y, int z, int& x0, int& x1) const;
  // Calls leave(voxel) for the voxels in a and not in b, arrive(voxel) for those in b and not in a.
  template <typename Leave, typename Arrive>
  void for_each_difference(const Ball& a, const Ball& b, Leave&& leave, Arrive&& arrive) const;

  const VoxelGrain& g_;
  std::vector<std::uint16_t> count_;
  long grain_voxels_ = 0, union_voxels_ = 0, overlap_voxels_ = 0;
};

}  // namespace pavetwin::reconstruct
