// The incremental union of balls on a voxel grid (row spans).
#include "reconstruct/ball_cover.h"

#include <algorithm>
#include <cmath>

namespace pavetwin::reconstruct {

BallCover::BallCover(const VoxelGrain& grain) : g_(grain), count_(grain.mask.size(), 0), grain_voxels_(grain.voxels()) {}

inline bool BallCover::span(const Ball& b, int y, int z, int& x0, int& x1) const {
  if (b.r <= 0) return false;
  const double dy = y - b.c[1], dz = z - b.c[2];
  const double w2 = b.r * b.r - dy * dy - dz * dz;
  if (w2 < 0) return false;
  const double w = std::sqrt(w2);
  x0 = std::max(0, static_cast<int>(std::ceil(b.c[0] - w)));
  x1 = std::min(g_.nx - 1, static_cast<int>(std::floor(b.c[0] + w)));
  return x0 <= x1;
}

bool BallCover::fits(const Ball& b) const {
  return b.r > 0 && b.c[0] - b.r >= -0.5 && b.c[1] - b.r >= -0.5 && b.c[2] - b.r >= -0.5 && b.c[0] + b.r <= g_.nx - 0.5 &&
         b.c[1] + b.r <= g_.ny - 0.5 && b.c[2] + b.r <= g_.nz - 0.5;
}

void BallCover::apply(const Ball& b, int sign) {
  const int y0 = std::max(0, static_cast<int>(std::ceil(b.c[1] - b.r))), y1 = std::min(g_.ny - 1, static_cast<int>(std::floor(b.c[1] + b.r)));
  const int z0 = std::max(0, static_cast<int>(std::ceil(b.c[2] - b.r))), z1 = std::min(g_.nz - 1, static_cast<int>(std::floor(b.c[2] + b.r)));
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y) {
      int x0, x1;
      if (!span(b, y, z, x0, x1)) continue;
      const std::size_t row = g_.index(0, y, z);
      for (int x = x0; x <= x1; ++x) {
        std::uint16_t& n = count_[row + static_cast<std::size_t>(x)];
        const bool was = n > 0;
        n = static_cast<std::uint16_t>(n + sign);
        if (was != (n > 0)) {
          const long d = sign;
          union_voxels_ += d;
          if (g_.mask[row + static_cast<std::size_t>(x)]) overlap_voxels_ += d;
        }
      }
    }
}

double BallCover::uncovered_gain(const Ball& b, int stride) const {
  const int y0 = std::max(0, static_cast<int>(std::ceil(b.c[1] - b.r))), y1 = std::min(g_.ny - 1, static_cast<int>(std::floor(b.c[1] + b.r)));
  const int z0 = std::max(0, static_cast<int>(std::ceil(b.c[2] - b.r))), z1 = std::min(g_.nz - 1, static_cast<int>(std::floor(b.c[2] + b.r)));
  long n = 0;
  for (int z = z0 + (stride - z0 % stride) % stride; z <= z1; z += stride)
    for (int y = y0 + (stride - y0 % stride) % stride; y <= y1; y += stride) {
      int x0, x1;
      if (!span(b, y, z, x0, x1)) continue;
      const std::size_t row = g_.index(0, y, z);
      for (int x = x0 + (stride - x0 % stride) % stride; x <= x1; x += stride) {
        const std::size_t i = row + static_cast<std::size_t>(x);
        n += (g_.mask[i] != 0 && count_[i] == 0);
      }
    }
  return static_cast<double>(n) * stride * stride * stride;
}

template <typename Leave, typename Arrive>
void BallCover::for_each_difference(const Ball& a, const Ball& b, Leave&& leave, Arrive&& arrive) const {
  const double lo_y = std::min(a.c[1] - a.r, b.c[1] - b.r), hi_y = std::max(a.c[1] + a.r, b.c[1] + b.r);
  const double lo_z = std::min(a.c[2] - a.r, b.c[2] - b.r), hi_z = std::max(a.c[2] + a.r, b.c[2] + b.r);
  const int y0 = std::max(0, static_cast<int>(std::ceil(lo_y))), y1 = std::min(g_.ny - 1, static_cast<int>(std::floor(hi_y)));
  const int z0 = std::max(0, static_cast<int>(std::ceil(lo_z))), z1 = std::min(g_.nz - 1, static_cast<int>(std::floor(hi_z)));
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y) {
      int a0 = 0, a1 = -1, b0 = 0, b1 = -1;
      const bool in_a = span(a, y, z, a0, a1), in_b = span(b, y, z, b0, b1);
      if (!in_a && !in_b) continue;
      const std::size_t row = g_.index(0, y, z);
      // In a's span and not b's: leaving; in b's and not a's: arriving; the shared part is skipped.
      for (int x = a0; x <= a1; ++x) {
        if (in_b && x >= b0 && x <= b1) {
          x = b1;
          continue;
        }
        leave(row + static_cast<std::size_t>(x));
      }
      for (int x = b0; x <= b1; ++x) {
        if (in_a && x >= a0 && x <= a1) {
          x = a1;
          continue;
        }
        arrive(row + static_cast<std::size_t>(x));
      }
    }
}

BallCover::Change BallCover::move_change(const Ball& a, const Ball& b) const {
  Change c;
  for_each_difference(
      a, b,
      [&](std::size_t i) {
        if (count_[i] == 1) {
          --c.union_voxels;
          if (g_.mask[i]) --c.overlap_voxels;
        }
      },
      [&](std::size_t i) {
        if (count_[i] == 0) {
          ++c.union_voxels;
          if (g_.mask[i]) ++c.overlap_voxels;
        }
      });
  return c;
}

void BallCover::move(const Ball& a, const Ball& b) {
  const Change c = move_change(a, b);
  for_each_difference(a, b, [&](std::size_t i) { --count_[i]; }, [&](std::size_t i) { ++count_[i]; });
  union_voxels_ += c.union_voxels;
  overlap_voxels_ += c.overlap_voxels;
}

double BallCover::dice_after(const Change& c) const {
  const double both = static_cast<double>(overlap_voxels_ + c.overlap_voxels);
  const double total = static_cast<double>(grain_voxels_ + union_voxels_ + c.union_voxels);
  return total > 0 ? 2.0 * both / total : 0.0;
}

}  // namespace pavetwin::reconstruct
