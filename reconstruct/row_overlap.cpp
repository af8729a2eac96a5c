// Exact-in-x overlap of a sphere union and a grain's rows (see the header).
#include "reconstruct/row_overlap.h"

#include <algorithm>
#include <cmath>

namespace pavetwin::reconstruct {
namespace {

using Span = std::pair<double, double>;

// Sorts and merges overlapping spans in place.
void merge(std::vector<Span>& s) {
  std::sort(s.begin(), s.end());
  std::size_t k = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (k > 0 && s[i].first <= s[k - 1].second) {
      s[k - 1].second = std::max(s[k - 1].second, s[i].second);
    } else {
      s[k++] = s[i];
    }
  }
  s.resize(k);
}

// The length both sorted, disjoint span lists cover.
double common(const std::vector<Span>& a, const std::vector<Span>& b) {
  double l = 0;
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    l += std::max(0.0, std::min(a[i].second, b[j].second) - std::max(a[i].first, b[j].first));
    (a[i].second < b[j].second ? i : j)++;
  }
  return l;
}

}  // namespace

RowTruth row_truth(const VoxelGrain& grain) { return row_truth(mesh_of_grain(grain), 0.5 * grain.voxel_m); }

RowOverlap row_overlap(const RowTruth& t, const std::vector<Vec3d>& centres_m, const std::vector<double>& radii_m) {
  RowOverlap out;
  out.grain_m3 = t.grain_m3;
  const double s = t.spacing_m, area = s * s;
  // The rows the cluster crosses (some outside the grain's lattice: no grain there).
  double lo_y = 1e300, hi_y = -1e300, lo_z = 1e300, hi_z = -1e300;
  for (std::size_t i = 0; i < radii_m.size(); ++i) {
    lo_y = std::min(lo_y, centres_m[i][1] - radii_m[i]);
    hi_y = std::max(hi_y, centres_m[i][1] + radii_m[i]);
    lo_z = std::min(lo_z, centres_m[i][2] - radii_m[i]);
    hi_z = std::max(hi_z, centres_m[i][2] + radii_m[i]);
  }
  if (radii_m.empty()) return out;
  const int y0 = static_cast<int>(std::floor((lo_y - t.y0_m) / s)), y1 = static_cast<int>(std::ceil((hi_y - t.y0_m) / s));
  const int z0 = static_cast<int>(std::floor((lo_z - t.z0_m) / s)), z1 = static_cast<int>(std::ceil((hi_z - t.z0_m) / s));
  static const std::vector<Span> kNone;
  std::vector<Span> cluster;
  std::vector<std::size_t> near;
  for (int iz = z0; iz <= z1; ++iz) {
    const double z = t.z0_m + iz * s;
    near.clear();
    for (std::size_t i = 0; i < radii_m.size(); ++i)
      if (std::abs(z - centres_m[i][2]) < radii_m[i]) near.push_back(i);
    if (near.empty()) continue;
    for (int iy = y0; iy <= y1; ++iy) {
      const double y = t.y0_m + iy * s;
      cluster.clear();
      for (const std::size_t i : near) {
        const double dy = y - centres_m[i][1], dz = z - centres_m[i][2];
        const double w2 = radii_m[i] * radii_m[i] - dy * dy - dz * dz;
        if (w2 > 0) cluster.push_back({centres_m[i][0] - std::sqrt(w2), centres_m[i][0] + std::sqrt(w2)});
      }
      if (cluster.empty()) continue;
      merge(cluster);
      for (const auto& [a, b] : cluster) out.cluster_m3 += area * (b - a);
      const bool in = iy >= 0 && iy < t.ny && iz >= 0 && iz < t.nz;
      out.both_m3 += area * common(in ? t.spans[static_cast<std::size_t>(iz) * t.ny + iy] : kNone, cluster);
    }
  }
  return out;
}

}  // namespace pavetwin::reconstruct
