// Voxel grains: counts, crops and mass properties.
#include "reconstruct/voxel_grain.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::reconstruct {

long VoxelGrain::voxels() const { return static_cast<long>(std::count_if(mask.begin(), mask.end(), [](std::uint8_t m) { return m != 0; })); }

double MassProperties::equivalent_diameter_m() const { return std::cbrt(6.0 * volume_m3 / std::numbers::pi); }

MassProperties mass_properties_from_moments(double volume_m3, const Vec3d& centroid_m, const std::array<double, 9>& c) {
  Eigen::Matrix3d t;
  const double trace = c[0] + c[4] + c[8];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) t(r, k) = (r == k ? trace : 0.0) - c[static_cast<std::size_t>(3 * r + k)];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(t);
  Eigen::Matrix3d v = es.eigenvectors();  // eigenvalues ascending
  if (v.determinant() < 0) v.col(2) = -v.col(2);
  MassProperties m;
  m.volume_m3 = volume_m3;
  m.centroid_m = centroid_m;
  for (int k = 0; k < 3; ++k) {
    m.principal_m5[static_cast<std::size_t>(k)] = es.eigenvalues()(k);
    m.axes[static_cast<std::size_t>(k)] = {v(0, k), v(1, k), v(2, k)};
  }
  return m;
}

MassProperties mass_properties(const VoxelGrain& g) {
  const double h = g.voxel_m;
  double n = 0, sx = 0, sy = 0, sz = 0;
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        if (!g.mask[g.index(x, y, z)]) continue;
        n += 1;
        sx += x;
        sy += y;
        sz += z;
      }
  if (n == 0) throw InputError(fmt::format("{}: the grain has no voxels", g.source));
  const double cx = sx / n, cy = sy / n, cz = sz / n;
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;  // second moments about the centroid [voxel^2]
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        if (!g.mask[g.index(x, y, z)]) continue;
        const double dx = x - cx, dy = y - cy, dz = z - cz;
        xx += dx * dx;
        yy += dy * dy;
        zz += dz * dz;
        xy += dx * dy;
        xz += dx * dz;
        yz += dy * dz;
      }
  // Each voxel cube adds its own second moment, 1/12 per axis.
  const double self = n / 12.0;
  xx += self;
  yy += self;
  zz += self;
  const double h5 = std::pow(h, 5);
  const std::array<double, 9> covariance{xx * h5, xy * h5, xz * h5, xy * h5, yy * h5, yz * h5, xz * h5, yz * h5, zz * h5};
  return mass_properties_from_moments(n * h * h * h, {g.origin_m[0] + cx * h, g.origin_m[1] + cy * h, g.origin_m[2] + cz * h}, covariance);
}

VoxelGrain cropped(const VoxelGrain& g, int margin) {
  int lo[3] = {g.nx, g.ny, g.nz}, hi[3] = {-1, -1, -1};
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        if (!g.mask[g.index(x, y, z)]) continue;
        const int p[3] = {x, y, z};
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], p[k]);
          hi[k] = std::max(hi[k], p[k]);
        }
      }
  if (hi[0] < 0) throw InputError(fmt::format("{}: the grain has no voxels", g.source));
  VoxelGrain c;
  c.nx = hi[0] - lo[0] + 1 + 2 * margin;
  c.ny = hi[1] - lo[1] + 1 + 2 * margin;
  c.nz = hi[2] - lo[2] + 1 + 2 * margin;
  c.voxel_m = g.voxel_m;
  c.source = g.source;
  for (int k = 0; k < 3; ++k) c.origin_m[static_cast<std::size_t>(k)] = g.origin_m[static_cast<std::size_t>(k)] + (lo[k] - margin) * g.voxel_m;
  c.mask.assign(static_cast<std::size_t>(c.nx) * c.ny * c.nz, 0);
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int x = lo[0]; x <= hi[0]; ++x)
        if (g.mask[g.index(x, y, z)]) c.mask[c.index(x - lo[0] + margin, y - lo[1] + margin, z - lo[2] + margin)] = 1;
  return c;
}

VoxelGrain downsampled(const VoxelGrain& g, int f) {
  if (f < 1) throw InputError(fmt::format("{}: a downsampling factor must be at least 1 (got {})", g.source, f));
  VoxelGrain c;
  c.nx = (g.nx + f - 1) / f;
  c.ny = (g.ny + f - 1) / f;
  c.nz = (g.nz + f - 1) / f;
  c.voxel_m = g.voxel_m * f;
  c.source = g.source;
  for (std::size_t k = 0; k < 3; ++k) c.origin_m[k] = g.origin_m[k] + 0.5 * (f - 1) * g.voxel_m;
  c.mask.assign(static_cast<std::size_t>(c.nx) * c.ny * c.nz, 0);
  std::vector<int> count(c.mask.size(), 0);
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x)
        if (g.mask[g.index(x, y, z)]) ++count[c.index(x / f, y / f, z / f)];
  // A block is inside when more than half of its voxels are (blocks past the grid's edge count as
  // outside there).
  for (std::size_t i = 0; i < count.size(); ++i) c.mask[i] = 2 * count[i] > f * f * f ? 1 : 0;
  return c;
}

}  // namespace pavetwin::reconstruct
