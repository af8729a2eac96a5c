// The incremental union of balls on a voxel grid (row spans).
#include "reconstruct/ball_cover.h"

#include <algorithm>
#include <cmath>

namespace pavetwin::reconstruct {
namespace {

// Rows (y, z) inside the grid that the balls of positive radius among `a` and `b` can cross.
struct Rows {
  int y0 = 0, y1 = -1, z0 = 0, z1 = -1;
};
Rows rows_of(const Ball& a, const Ball& b, int ny, int nz) {
  double lo_y = 1e300, hi_y = -1e300, lo_z = 1e300, hi_z = -1e300;
  for (const Ball* s : {&a, &b}) {
    if (s->r <= 0) continue;
    lo_y = std::min(lo_y, s->c[1] - s->r);
    hi_y = std::max(hi_y, s->c[1] + s->r);
    lo_z = std::min(lo_z, s->c[2] - s->r);
    hi_z = std::max(hi_z, s->c[2] + s->r);
  }
  if (lo_y > hi_y) return {};
  return {std::max(0, static_cast<int>(std::ceil(lo_y))), std::min(ny - 1, static_cast<int>(std::floor(hi_y))),
          std::max(0, static_cast<int>(std::ceil(lo_z))), std::min(nz - 1, static_cast<int>(std::floor(hi_z)))};
}

const Ball kNone{{0, 0, 0}, 0};

}  // namespace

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

void BallCover::add(const Ball& b) { move(kNone, b); }
void BallCover::remove(const Ball& b) { move(b, kNone); }

double BallCover::uncovered_gain(const Ball& b, int stride) const {
  const Rows r = rows_of(b, kNone, g_.ny, g_.nz);
  long n = 0;
  for (int z = r.z0 + (stride - r.z0 % stride) % stride; z <= r.z1; z += stride)
    for (int y = r.y0 + (stride - r.y0 % stride) % stride; y <= r.y1; y += stride) {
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
  const Rows r = rows_of(a, b, g_.ny, g_.nz);
  for (int z = r.z0; z <= r.z1; ++z)
    for (int y = r.y0; y <= r.y1; ++y) {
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
  // The counts and the totals in one walk over the voxels between the two spans.
  for_each_difference(
      a, b,
      [&](std::size_t i) {
        if (--count_[i] == 0) {
          --union_voxels_;
          if (g_.mask[i]) --overlap_voxels_;
        }
      },
      [&](std::size_t i) {
        if (count_[i]++ == 0) {
          ++union_voxels_;
          if (g_.mask[i]) ++overlap_voxels_;
        }
      });
}

double BallCover::dice_after(const Change& c) const {
  const double both = static_cast<double>(overlap_voxels_ + c.overlap_voxels);
  const double total = static_cast<double>(grain_voxels_ + union_voxels_ + c.union_voxels);
  return total > 0 ? 2.0 * both / total : 0.0;
}

}  // namespace pavetwin::reconstruct
