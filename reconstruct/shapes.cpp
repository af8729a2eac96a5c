// Analytic and random grain shapes (implicit inside tests) and their voxelisation.
#include "reconstruct/shapes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::reconstruct {
namespace {

constexpr double kPi = std::numbers::pi;

double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3d u{n(rng), n(rng), n(rng)};
  const double l = std::sqrt(dot(u, u));
  return {u[0] / l, u[1] / l, u[2] / l};
}

}  // namespace

Shape sphere_shape(double r) {
  return {fmt::format("sphere r={:.4g}", r), [r](const Vec3d& p) { return dot(p, p) <= r * r; }, {r, r, r}, 4.0 / 3.0 * kPi * r * r * r, {}};
}

Shape ellipsoid_shape(double a, double b, double c) {
  return {fmt::format("ellipsoid {:.4g}:{:.4g}:{:.4g}", a, b, c),
          [a, b, c](const Vec3d& p) { return p[0] * p[0] / (a * a) + p[1] * p[1] / (b * b) + p[2] * p[2] / (c * c) <= 1.0; },
          {a, b, c},
          4.0 / 3.0 * kPi * a * b * c, {}};
}

Shape cube_shape(double e) {
  const double h = 0.5 * e;
  return {fmt::format("cube {:.4g}", e), [h](const Vec3d& p) { return std::abs(p[0]) <= h && std::abs(p[1]) <= h && std::abs(p[2]) <= h; }, {h, h, h}, e * e * e, {}};
}

Shape octahedron_shape(double a) {
  return {fmt::format("octahedron {:.4g}", a), [a](const Vec3d& p) { return std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]) <= a; }, {a, a, a},
          4.0 / 3.0 * a * a * a, {}};
}

Shape torus_shape(double R, double r) {
  if (!(r < R)) throw InputError(fmt::format("torus: the tube radius {} must be below the ring radius {}", r, R));
  return {fmt::format("torus R={:.4g} r={:.4g}", R, r),
          [R, r](const Vec3d& p) {
            const double q = std::sqrt(p[0] * p[0] + p[1] * p[1]) - R;
            return q * q + p[2] * p[2] <= r * r;
          },
          {R + r, R + r, r},
          2.0 * kPi * kPi * R * r * r, {}};
}

Shape capsule_shape(double r, double l) {
  return {fmt::format("capsule r={:.4g} half-length={:.4g}", r, l),
          [r, l](const Vec3d& p) {
            const double dz = std::max(0.0, std::abs(p[2]) - l);
            return p[0] * p[0] + p[1] * p[1] + dz * dz <= r * r;
          },
          {r, r, r + l},
          kPi * r * r * 2.0 * l + 4.0 / 3.0 * kPi * r * r * r, {}};
}

Shape dumbbell_shape(double r, double a) {
  if (!(a < r)) throw InputError(fmt::format("dumbbell: the half distance {} must be below the radius {}", a, r));
  const double d = 2.0 * a;
  const double lens = kPi * (4.0 * r + d) * (2.0 * r - d) * (2.0 * r - d) / 12.0;  // overlap of the two balls
  return {fmt::format("dumbbell r={:.4g} half-distance={:.4g}", r, a),
          [r, a](const Vec3d& p) {
            const double xy = p[0] * p[0] + p[1] * p[1];
            return xy + (p[2] - a) * (p[2] - a) <= r * r || xy + (p[2] + a) * (p[2] + a) <= r * r;
          },
          {r, r, r + a},
          2.0 * 4.0 / 3.0 * kPi * r * r * r - lens, {}};
}

Shape rounded_shape(double radius, unsigned seed) {
  // r(u) = R (1 + sum_k w_k cos(f_k u.d_k + phi_k)) over six random waves; amplitudes keep it star-shaped.
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> f(1.0, 3.0), phase(0.0, 2.0 * kPi), w(0.04, 0.09);
  struct Wave { Vec3d d; double f, phi, w; };
  std::vector<Wave> waves;
  for (int k = 0; k < 6; ++k) waves.push_back({random_unit(rng), f(rng), phase(rng), w(rng)});
  double rmax = radius;
  for (const auto& wv : waves) rmax += radius * wv.w;
  auto radial = [radius, waves](const Vec3d& u) {
    double r = 1.0;
    for (const auto& wv : waves) r += wv.w * std::cos(wv.f * dot(u, wv.d) * kPi + wv.phi);
    return radius * r;
  };
  return {fmt::format("rounded R={:.4g} seed={}", radius, seed),
          [radial](const Vec3d& p) {
            const double l = std::sqrt(dot(p, p));
            if (l == 0) return true;
            return l <= radial({p[0] / l, p[1] / l, p[2] / l});
          },
          {rmax, rmax, rmax},
          0.0,
          radial};
}

Shape crushed_shape(double radius, unsigned seed, int faces) {
  // Planes n.x <= h(n), tangent to the ellipsoid with semi-axes R (1, 0.8, 0.6) in random directions.
  std::mt19937 rng(seed);
  const Vec3d ax{radius, 0.8 * radius, 0.6 * radius};
  std::vector<std::pair<Vec3d, double>> planes;
  for (int k = 0; k < faces; ++k) {
    const Vec3d n = random_unit(rng);
    const double h = std::sqrt(ax[0] * ax[0] * n[0] * n[0] + ax[1] * ax[1] * n[1] * n[1] + ax[2] * ax[2] * n[2] * n[2]);
    planes.push_back({n, h});
  }
  // Six axis planes a little outside the ellipsoid bound the polyhedron however the draw falls.
  for (int k = 0; k < 3; ++k)
    for (int s = -1; s <= 1; s += 2) {
      Vec3d n{0, 0, 0};
      n[static_cast<std::size_t>(k)] = s;
      planes.push_back({n, 1.05 * ax[static_cast<std::size_t>(k)]});
    }
  // The polyhedron holds the origin; along u it ends at the nearest plane it faces.
  auto radial = [planes](const Vec3d& u) {
    double r = std::numeric_limits<double>::infinity();
    for (const auto& [n, h] : planes) {
      const double c = dot(n, u);
      if (c > 0) r = std::min(r, h / c);
    }
    return r;
  };
  return {fmt::format("crushed R={:.4g} seed={} faces={}", radius, seed, faces),
          [planes](const Vec3d& p) {
            for (const auto& [n, h] : planes)
              if (dot(n, p) > h) return false;
            return true;
          },
          {1.05 * ax[0], 1.05 * ax[1], 1.05 * ax[2]},
          0.0,
          radial};
}

RadialExtent radial_extent(const Shape& s, int directions) {
  if (!s.radial) throw InputError(fmt::format("{}: not a star-shaped grain (no radial function)", s.name));
  RadialExtent e{0.0, 0.0};
  double mean_cube = 0.0;
  for (int k = 0; k < directions; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / directions, q = std::sqrt(1.0 - z * z), phi = k * kPi * (3.0 - std::sqrt(5.0));
    const double rho = s.radial({q * std::cos(phi), q * std::sin(phi), z});
    e.max_radius = std::max(e.max_radius, rho);
    mean_cube += rho * rho * rho / directions;
  }
  e.volume = 4.0 / 3.0 * kPi * mean_cube;
  return e;
}

VoxelGrain voxelize(const Shape& s, int voxels_across, int margin, double unit_m) {
  if (voxels_across < 1) throw InputError(fmt::format("{}: voxels across must be at least 1 (got {})", s.name, voxels_across));
  const double extent = 2.0 * std::max({s.half_extent[0], s.half_extent[1], s.half_extent[2]});
  const double h = extent / voxels_across;
  VoxelGrain g;
  int n[3];
  for (int k = 0; k < 3; ++k) n[k] = static_cast<int>(std::ceil(2.0 * s.half_extent[static_cast<std::size_t>(k)] / h - 1e-9)) + 2 * margin;
  g.nx = n[0];
  g.ny = n[1];
  g.nz = n[2];
  g.voxel_m = h * unit_m;
  g.source = s.name;
  Vec3d o;
  for (int k = 0; k < 3; ++k) o[static_cast<std::size_t>(k)] = -0.5 * (n[k] - 1) * h;
  g.origin_m = {o[0] * unit_m, o[1] * unit_m, o[2] * unit_m};
  g.mask.assign(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0);
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x)
        if (s.inside({o[0] + x * h, o[1] + y * h, o[2] + z * h})) g.mask[g.index(x, y, z)] = 1;
  return g;
}

}  // namespace pavetwin::reconstruct
