// Quality of a sphere cluster against its grain.
#include "reconstruct/cluster_quality.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/errors.h"
#include "reconstruct/ball_cover.h"
#include "reconstruct/row_overlap.h"

namespace pavetwin::reconstruct {

MassProperties cluster_mass_properties(const SphereCluster& c, double h) {
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < c.radii_m.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], c.centres_m[i][k] - c.radii_m[i]);
      hi[k] = std::max(hi[k], c.centres_m[i][k] + c.radii_m[i]);
    }
  if (c.radii_m.empty()) throw InputError("a sphere cluster without spheres has no volume");
  const int ny = static_cast<int>(std::ceil((hi[1] - lo[1]) / h)), nz = static_cast<int>(std::ceil((hi[2] - lo[2]) / h));
  const double area = h * h;
  double v = 0, sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
  std::vector<std::size_t> near;
  std::vector<std::pair<double, double>> spans;
  for (int iz = 0; iz < nz; ++iz) {
    const double z = lo[2] + (iz + 0.5) * h;
    near.clear();
    for (std::size_t i = 0; i < c.radii_m.size(); ++i)
      if (std::abs(z - c.centres_m[i][2]) < c.radii_m[i]) near.push_back(i);
    for (int iy = 0; iy < ny; ++iy) {
      const double y = lo[1] + (iy + 0.5) * h;
      spans.clear();
      for (std::size_t i : near) {
        const double dy = y - c.centres_m[i][1], dz = z - c.centres_m[i][2];
        const double w2 = c.radii_m[i] * c.radii_m[i] - dy * dy - dz * dz;
        if (w2 > 0) spans.push_back({c.centres_m[i][0] - std::sqrt(w2), c.centres_m[i][0] + std::sqrt(w2)});
      }
      std::sort(spans.begin(), spans.end());
      for (std::size_t k = 0; k < spans.size();) {
        double a = spans[k].first, b = spans[k].second;
        for (++k; k < spans.size() && spans[k].first <= b; ++k) b = std::max(b, spans[k].second);
        const double len = b - a, m1 = 0.5 * (b * b - a * a), m2 = (b * b * b - a * a * a) / 3.0;
        v += area * len;
        sx += area * m1;
        sy += area * len * y;
        sz += area * len * z;
        sxx += area * m2;
        syy += area * len * (y * y + h * h / 12.0);
        szz += area * len * (z * z + h * h / 12.0);
        sxy += area * m1 * y;
        sxz += area * m1 * z;
        syz += area * len * y * z;
      }
    }
  }
  const Vec3d g{sx / v, sy / v, sz / v};
  const double cxx = sxx - v * g[0] * g[0], cyy = syy - v * g[1] * g[1], czz = szz - v * g[2] * g[2];
  const double cxy = sxy - v * g[0] * g[1], cxz = sxz - v * g[0] * g[2], cyz = syz - v * g[1] * g[2];
  return mass_properties_from_moments(v, g, {cxx, cxy, cxz, cxy, cyy, cyz, cxz, cyz, czz});
}

ClusterQuality measure_quality(const VoxelGrain& grain_in, const MassProperties& gm, const SphereCluster& c, const TriangleMesh* surface) {
  ClusterQuality q;
  q.spheres = static_cast<int>(c.radii_m.size());
  q.seconds = c.seconds;
  // Spheres may bulge past the grain's box: the margin holds the largest bulge, so the grid sees every sphere whole.
  const VoxelGrain tight = cropped(grain_in, 0);
  double bulge = 0;
  for (std::size_t i = 0; i < c.radii_m.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      const double lo = tight.origin_m[k] - 0.5 * tight.voxel_m;
      const double hi = lo + (k == 0 ? tight.nx : k == 1 ? tight.ny : tight.nz) * tight.voxel_m;
      bulge = std::max({bulge, lo - (c.centres_m[i][k] - c.radii_m[i]), c.centres_m[i][k] + c.radii_m[i] - hi});
    }
  const VoxelGrain g = cropped(tight, 2 + static_cast<int>(std::ceil(bulge / grain_in.voxel_m)));
  BallCover cover(g);
  for (std::size_t i = 0; i < c.radii_m.size(); ++i) {
    Ball b;
    for (std::size_t k = 0; k < 3; ++k) b.c[k] = (c.centres_m[i][k] - g.origin_m[k]) / g.voxel_m;
    b.r = c.radii_m[i] / g.voxel_m;
    cover.add(b);
  }
  q.dice = row_overlap(surface ? row_truth(*surface, 0.5 * grain_in.voxel_m) : row_truth(grain_in), c.centres_m, c.radii_m).dice();
  q.outside_fraction = cover.union_voxels() > 0 ? 1.0 - static_cast<double>(cover.overlap_voxels()) / static_cast<double>(cover.union_voxels()) : 0.0;
  const MassProperties cm = cluster_mass_properties(c, 0.5 * g.voxel_m);
  q.volume_ratio = cm.volume_m3 / gm.volume_m3;
  for (std::size_t k = 0; k < 3; ++k) q.moment_error = std::max(q.moment_error, std::abs(cm.principal_m5[k] - gm.principal_m5[k]) / gm.principal_m5[k]);
  if (surface) {
    const SurfaceDeviation d = surface_deviation(*surface, c.centres_m, c.radii_m);
    const double deq = gm.equivalent_diameter_m();
    q.mean_deviation = d.mean_m / deq;
    q.max_deviation = d.max_m / deq;
  }
  return q;
}

}  // namespace pavetwin::reconstruct
