// How a domain decomposition cuts space into one box per rank (dem/domain.h): a grid of px x py x pz
// boxes chosen from the bed's extent, cut by recursive quantiles so each box holds the same number of
// particles, or the same work when the particles are weighted by it. The bed is cut into px slabs
// along x at particle-count (weight) quantiles, each slab into py columns along y at the quantiles of
// its own particles, each column into pz boxes along z. Rank
// (ix py + iy) pz + iz owns box (ix, iy, iz); the outer boxes reach to infinity.
// The layout minimises the cut area (the ghost layers' volume is that area times twice the ghost
// width): two ranks cut across the longest extent (slabs), four on a flat mat make a 2 x 2 grid.
// Boxes narrower than the ghost width stay correct (a rank's ghosts are every particle within that
// width of its box) but hold more ghosts than particles.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "dem/vec.h"

namespace pavetwin::dem {

class DomainGrid {
 public:
  // px, py, pz for `ranks` boxes over a bed of this extent [m].
  static std::array<int, 3> choose(int ranks, const Vec3& extent_m);
  DomainGrid() = default;  // one box: every point is rank 0's
  // Cuts at the quantiles of these centres (every rank passes the same, in the same order).
  DomainGrid(const std::array<int, 3>& dims, const std::vector<Vec3>& x);
  // The same layout cut afresh at these centres' quantiles, each centre weighted by `weight` (its
  // particle's work; empty: by count), reusing its buffers (a rebalance).
  void recut(const std::vector<Vec3>& x, const std::vector<double>& weight);
  const std::array<int, 3>& dims() const { return dims_; }
  int boxes() const { return dims_[0] * dims_[1] * dims_[2]; }
  // The rank whose box holds x.
  int owner(const Vec3& x) const;
  // Whether x lies within `width` of rank q's box (or in it).
  bool near(const Vec3& x, int q, double width) const;

 private:
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<double> x_cuts_;               // px - 1, ascending
  std::vector<std::vector<double>> y_cuts_ = std::vector<std::vector<double>>(1);  // per slab: py - 1
  std::vector<std::vector<double>> z_cuts_ = std::vector<std::vector<double>>(1);  // per column (ix py + iy): pz - 1
  // The cutting's scratch: (coordinate, weight) pairs, each slab's points, one slab's columns' (z, weight).
  std::vector<std::pair<double, double>> coordinates_;
  std::vector<std::vector<std::uint32_t>> slabs_;
  std::vector<std::vector<std::pair<double, double>>> columns_;
};

}  // namespace pavetwin::dem
