// Voxel sampling of a sphere packing.
#include "dem/packing_voids.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "common/errors.h"

namespace pavetwin::dem {

double VoidVolumes::air_void_or_nan(std::size_t cell) const {
  return measured(cell) ? air_void(cell) : std::numeric_limits<double>::quiet_NaN();
}

double VoidVolumes::total_air_void() const {
  double s = 0.0, r = 0.0;
  for (std::size_t c = 0; c < solid_m3.size(); ++c) {
    s += solid_m3[c];
    r += region_m3[c];
  }
  return r > 0.0 ? 1.0 - s / r : 0.0;
}

VoidCells void_cells(const Particles& p, const VoidGrid& g) {
  const Vec3 extent = g.max - g.min;
  if (!(extent.minCoeff() > 0.0) || !(g.voxel_m > 0.0) || g.nx < 1 || g.ny < 1 || g.nz < 1) {
    throw InputError("void cells: the box needs a positive size, a positive voxel and at least one cell per axis");
  }
  const auto count = [&](double e) { return std::max<long>(1, std::lround(e / g.voxel_m)); };
  const long vx = count(extent.x()), vy = count(extent.y()), vz = count(extent.z());
  const double hx = extent.x() / static_cast<double>(vx), hy = extent.y() / static_cast<double>(vy),
               hz = extent.z() / static_cast<double>(vz);
  std::vector<std::uint8_t> solid(static_cast<std::size_t>(vx * vy * vz), 0);
  auto clampi = [](long v, long n) { return std::clamp<long>(v, 0, n - 1); };
  for (std::size_t s = 0; s < p.size(); ++s) {
    const Vec3 c = p.x[s];
    const double r = p.radius[s];
    const long i0 = clampi(static_cast<long>(std::floor((c.x() - r - g.min.x()) / hx)), vx);
    const long i1 = clampi(static_cast<long>(std::floor((c.x() + r - g.min.x()) / hx)), vx);
    const long j0 = clampi(static_cast<long>(std::floor((c.y() - r - g.min.y()) / hy)), vy);
    const long j1 = clampi(static_cast<long>(std::floor((c.y() + r - g.min.y()) / hy)), vy);
    const long k0 = clampi(static_cast<long>(std::floor((c.z() - r - g.min.z()) / hz)), vz);
    const long k1 = clampi(static_cast<long>(std::floor((c.z() + r - g.min.z()) / hz)), vz);
    if (c.x() + r < g.min.x() || c.x() - r > g.max.x() || c.y() + r < g.min.y() || c.y() - r > g.max.y() ||
        c.z() + r < g.min.z() || c.z() - r > g.max.z()) {
      continue;
    }
    const double r2 = r * r;
    for (long k = k0; k <= k1; ++k) {
      const double dz = g.min.z() + (static_cast<double>(k) + 0.5) * hz - c.z();
      for (long j = j0; j <= j1; ++j) {
        const double dy = g.min.y() + (static_cast<double>(j) + 0.5) * hy - c.y();
        const double rest = r2 - dz * dz - dy * dy;
        if (rest < 0.0) continue;
        std::uint8_t* row = solid.data() + (k * vy + j) * vx;
        for (long i = i0; i <= i1; ++i) {
          const double dx = g.min.x() + (static_cast<double>(i) + 0.5) * hx - c.x();
          if (dx * dx <= rest) row[i] = 1;
        }
      }
    }
  }
  // Highest solid voxel of each column (-1: none), for the below-surface measure.
  std::vector<long> top(static_cast<std::size_t>(vx * vy), -1);
  for (long k = 0; k < vz; ++k) {
    const std::uint8_t* layer = solid.data() + k * vy * vx;
    for (long c = 0; c < vx * vy; ++c) {
      if (layer[c]) top[static_cast<std::size_t>(c)] = k;
    }
  }
  VoidCells out;
  const std::size_t cells = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny) * static_cast<std::size_t>(g.nz);
  for (VoidVolumes* v : {static_cast<VoidVolumes*>(&out), &out.below_surface}) {
    v->solid_m3.assign(cells, 0.0);
    v->region_m3.assign(cells, 0.0);
  }
  const double voxel_volume = hx * hy * hz;
  const double rc2 = g.cylinder_radius_m * g.cylinder_radius_m;
  for (long k = 0; k < vz; ++k) {
    const auto ck = std::min<long>(g.nz - 1, k * g.nz / vz);
    for (long j = 0; j < vy; ++j) {
      const auto cj = std::min<long>(g.ny - 1, j * g.ny / vy);
      const double y = g.min.y() + (static_cast<double>(j) + 0.5) * hy - g.cylinder_y_m;
      for (long i = 0; i < vx; ++i) {
        if (g.cylinder_radius_m > 0.0) {
          const double x = g.min.x() + (static_cast<double>(i) + 0.5) * hx - g.cylinder_x_m;
          if (x * x + y * y > rc2) continue;
        }
        const auto ci = std::min<long>(g.nx - 1, i * g.nx / vx);
        const std::size_t cell = static_cast<std::size_t>((ck * g.ny + cj) * g.nx + ci);
        const bool is_solid = solid[static_cast<std::size_t>((k * vy + j) * vx + i)] != 0;
        out.region_m3[cell] += voxel_volume;
        if (is_solid) out.solid_m3[cell] += voxel_volume;
        if (k <= top[static_cast<std::size_t>(j * vx + i)]) {
          out.below_surface.region_m3[cell] += voxel_volume;
          if (is_solid) out.below_surface.solid_m3[cell] += voxel_volume;
        }
      }
    }
  }
  return out;
}

}  // namespace pavetwin::dem
