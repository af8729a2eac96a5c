// Exact and virtual-scan void profiles of packings.
#include "compare/packing_profile.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>

#include "common/errors.h"
#include "imaging/phantom.h"
#include "imaging/slice_stack.h"
#include "imaging/void_profile.h"

namespace pavetwin::compare {

double union_area(const std::vector<Disk>& disks) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double twice_area = 0.0;
  std::vector<std::pair<double, double>> covered;
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const Disk& a = disks[i];
    if (!(a.r > 0)) continue;
    covered.clear();
    bool hidden = false;
    for (std::size_t j = 0; j < disks.size() && !hidden; ++j) {
      if (j == i || !(disks[j].r > 0)) continue;
      const Disk& b = disks[j];
      const double dx = b.x - a.x, dy = b.y - a.y, d = std::hypot(dx, dy);
      if (d >= a.r + b.r) continue;                 // apart
      if (d + a.r <= b.r) {                          // a inside b (equal disks: the later one hides)
        if (d + a.r < b.r || j < i) hidden = true;
        continue;
      }
      if (d + b.r <= a.r) continue;                  // b inside a: a's boundary is free
      const double phi = std::atan2(dy, dx);
      const double alpha = std::acos(std::clamp((a.r * a.r + d * d - b.r * b.r) / (2.0 * a.r * d), -1.0, 1.0));
      double lo = phi - alpha, hi = phi + alpha;
      // Intervals in [0, 2 pi), split where they wrap.
      lo = std::fmod(lo + 2 * kTwoPi, kTwoPi);
      hi = lo + 2.0 * alpha;
      if (hi > kTwoPi) {
        covered.push_back({lo, kTwoPi});
        covered.push_back({0.0, hi - kTwoPi});
      } else {
        covered.push_back({lo, hi});
      }
    }
    if (hidden) continue;
    std::sort(covered.begin(), covered.end());
    // The free arcs of a's circle contribute r (cx sin t - cy cos t + r t) between their ends.
    auto arc = [&](double t0, double t1) {
      return a.r * (a.x * (std::sin(t1) - std::sin(t0)) - a.y * (std::cos(t1) - std::cos(t0)) + a.r * (t1 - t0));
    };
    double at = 0.0;
    for (const auto& [lo, hi] : covered) {
      if (lo > at) twice_area += arc(at, lo);
      at = std::max(at, hi);
    }
    if (at < kTwoPi) twice_area += arc(at, kTwoPi);
  }
  return 0.5 * twice_area;
}

std::vector<double> exact_void_profile(const std::vector<Sphere>& spheres, const Cylinder& c, int slabs) {
  if (slabs < 1 || !(c.top_m > c.bottom_m) || !(c.radius_m > 0)) {
    throw InputError("exact void profile: needs at least one slab, top above bottom and a positive radius");
  }
  double rmin = c.top_m - c.bottom_m;
  for (const auto& s : spheres) {
    if (!(s.radius_m > 0)) throw InputError(fmt::format("exact void profile: a sphere at z = {} m has radius {}", s.z_m, s.radius_m));
    rmin = std::min(rmin, s.radius_m);
  }
  // 4-point Gauss-Legendre on [-1, 1].
  constexpr double kX[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  constexpr double kW[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  std::vector<double> out;
  const double dz = (c.top_m - c.bottom_m) / slabs;
  const double area = std::numbers::pi * c.radius_m * c.radius_m;
  std::vector<Disk> disks;
  for (int k = 0; k < slabs; ++k) {
    const double z0 = c.bottom_m + k * dz;
    const int parts = std::max(1, static_cast<int>(std::ceil(dz / (0.25 * rmin))));
    const double h = dz / parts;
    double solid = 0.0;
    for (int p = 0; p < parts; ++p) {
      const double mid = z0 + (p + 0.5) * h;
      for (int q = 0; q < 4; ++q) {
        const double z = mid + 0.5 * h * kX[q];
        disks.clear();
        for (const auto& s : spheres) {
          const double d = z - s.z_m;
          if (std::abs(d) < s.radius_m) disks.push_back({s.x_m, s.y_m, std::sqrt(s.radius_m * s.radius_m - d * d)});
        }
        solid += 0.5 * h * kW[q] * union_area(disks);
      }
    }
    out.push_back(1.0 - solid / (area * dz));
  }
  return out;
}

VirtualScan virtual_scan(const std::vector<Sphere>& spheres, const Cylinder& c, const VirtualScanOptions& o, const std::string& folder) {
  imaging::PhantomOptions po;
  po.voxel_m = o.voxel_m;
  // The frame holds the cylinder with two voxels to spare; z from the cylinder's bottom.
  const int side = static_cast<int>(std::ceil(2.0 * c.radius_m / o.voxel_m)) + 4;
  po.width = po.height = side;
  po.depth = std::max(1, static_cast<int>(std::lround((c.top_m - c.bottom_m) / o.voxel_m)));
  po.core_radius_m = c.radius_m;
  po.noise_grey = o.noise_grey;
  po.blur_px = o.blur_px;
  po.subsamples = o.subsamples;
  const double ox = c.x_m - 0.5 * side * o.voxel_m, oy = c.y_m - 0.5 * side * o.voxel_m;
  std::vector<imaging::PhantomSphere> ps;
  for (const auto& s : spheres) ps.push_back({s.x_m - ox, s.y_m - oy, s.z_m - c.bottom_m, s.radius_m, s.core_m});
  std::filesystem::remove_all(folder);  // the scan's own folder: no stale slices of another size
  const imaging::PhantomTruth truth = imaging::write_phantom(ps, po, folder);
  const auto stack = imaging::SliceStack::open(folder, {.glob = "slice_*.tif", .voxel_m = o.voxel_m});
  imaging::SegmentOptions so;
  so.core = imaging::CoreMode::circle;
  so.circle_cx = so.circle_cy = 0.5 * side;
  so.circle_r = c.radius_m / o.voxel_m;
  so.inset_px = 0.0;
  so.trim_ends = false;
  so.bins = po.depth;
  so.midpoint = o.thresholds == VirtualScanOptions::Thresholds::lab;
  if (o.thresholds == VirtualScanOptions::Thresholds::known) {
    so.method = imaging::ThresholdMethod::manual;
    so.thresholds = {0.5 * (po.void_grey + po.mortar_grey), 0.5 * (po.mortar_grey + po.aggregate_grey)};
  }
  const imaging::VoidProfile p = imaging::segment_stack(stack, so);
  VirtualScan v;
  v.voxel_m = o.voxel_m;
  for (const auto& s : p.slices) v.void_fraction.push_back(s.void_fraction);
  v.truth = truth.void_fraction;
  return v;
}

}  // namespace pavetwin::compare
