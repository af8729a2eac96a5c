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

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Angular intervals of circle a covered by disk b, appended to `out` (split where they wrap);
// false when a is inside b entirely (`hidden` set then, ties broken by `later`).
void covered_by(const Disk& a, const Disk& b, bool later, std::vector<std::pair<double, double>>& out, bool& hidden) {
  const double dx = b.x - a.x, dy = b.y - a.y, d = std::hypot(dx, dy);
  if (d >= a.r + b.r) return;                 // apart
  if (d + a.r <= b.r) {                       // a inside b (equal disks: the later one hides)
    if (d + a.r < b.r || later) hidden = true;
    return;
  }
  if (d + b.r <= a.r) return;                 // b inside a: a's boundary is free
  const double phi = std::atan2(dy, dx);
  const double alpha = std::acos(std::clamp((a.r * a.r + d * d - b.r * b.r) / (2.0 * a.r * d), -1.0, 1.0));
  const double lo = std::fmod(phi - alpha + 2 * kTwoPi, kTwoPi), hi = lo + 2.0 * alpha;
  if (hi > kTwoPi) {
    out.push_back({lo, kTwoPi});
    out.push_back({0.0, hi - kTwoPi});
  } else {
    out.push_back({lo, hi});
  }
}

// Twice the Green's integral of circle a's arcs over the parts of [0, 2 pi) that `covered` (sorted)
// leaves free: r (cx sin t - cy cos t + r t) between the arcs' ends.
double free_arcs(const Disk& a, std::vector<std::pair<double, double>>& covered) {
  std::sort(covered.begin(), covered.end());
  auto arc = [&](double t0, double t1) {
    return a.r * (a.x * (std::sin(t1) - std::sin(t0)) - a.y * (std::cos(t1) - std::cos(t0)) + a.r * (t1 - t0));
  };
  double twice = 0.0, at = 0.0;
  for (const auto& [lo, hi] : covered) {
    if (lo > at) twice += arc(at, lo);
    at = std::max(at, hi);
  }
  if (at < kTwoPi) twice += arc(at, kTwoPi);
  return twice;
}

// The complement of `covered` within [0, 2 pi) as intervals (for "inside" sets given as covers of the outside).
std::vector<std::pair<double, double>> complement(std::vector<std::pair<double, double>> iv) {
  std::sort(iv.begin(), iv.end());
  std::vector<std::pair<double, double>> out;
  double at = 0.0;
  for (const auto& [lo, hi] : iv) {
    if (lo > at) out.push_back({at, lo});
    at = std::max(at, hi);
  }
  if (at < kTwoPi) out.push_back({at, kTwoPi});
  return out;
}

// The arcs of circle i that the other disks cover, into `covered`; false when another disk hides it.
bool arcs_covered_by_others(const std::vector<Disk>& disks, std::size_t i, std::vector<std::pair<double, double>>& covered) {
  covered.clear();
  bool hidden = false;
  for (std::size_t j = 0; j < disks.size() && !hidden; ++j) {
    if (j != i && disks[j].r > 0) covered_by(disks[i], disks[j], j < i, covered, hidden);
  }
  return !hidden;
}

// Checks a profile's region and spheres (`what` names the profile, `part` its pieces); returns the
// smallest sphere radius, or the region's height when that is smaller.
double smallest_radius(const std::vector<Sphere>& spheres, const Cylinder& c, int parts, const char* what, const char* part) {
  if (parts < 1 || !(c.top_m > c.bottom_m) || !(c.radius_m > 0)) {
    throw InputError(fmt::format("exact {} profile: needs at least one {}, top above bottom and a positive radius", what, part));
  }
  double rmin = c.top_m - c.bottom_m;
  for (const auto& s : spheres) {
    if (!(s.radius_m > 0)) throw InputError(fmt::format("exact {} profile: a sphere at z = {} m has radius {}", what, s.z_m, s.radius_m));
    rmin = std::min(rmin, s.radius_m);
  }
  return rmin;
}

// Calls f(weight, disks) at the nodes of a 4-point Gauss-Legendre rule on each of `parts` equal
// sub-intervals of [z0, z1], with `disks` the spheres' cross-sections at the node: the integral
// over z of any function of the sections is the sum of weight x value.
template <class F>
void over_sections(const std::vector<Sphere>& spheres, double z0, double z1, int parts, std::vector<Disk>& disks, F&& f) {
  constexpr double kX[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  constexpr double kW[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  const double h = (z1 - z0) / parts;
  for (int p = 0; p < parts; ++p) {
    const double mid = z0 + (p + 0.5) * h;
    for (int q = 0; q < 4; ++q) {
      const double z = mid + 0.5 * h * kX[q];
      disks.clear();
      for (const auto& s : spheres) {
        const double d = z - s.z_m;
        if (std::abs(d) < s.radius_m) disks.push_back({s.x_m, s.y_m, std::sqrt(s.radius_m * s.radius_m - d * d)});
      }
      f(0.5 * h * kW[q], disks);
    }
  }
}

}  // namespace

double union_area(const std::vector<Disk>& disks) {
  double twice_area = 0.0;
  std::vector<std::pair<double, double>> covered;
  for (std::size_t i = 0; i < disks.size(); ++i) {
    if (disks[i].r > 0 && arcs_covered_by_others(disks, i, covered)) twice_area += free_arcs(disks[i], covered);
  }
  return 0.5 * twice_area;
}

double union_area_within(const std::vector<Disk>& disks, const Disk& clip) {
  double twice_area = 0.0;
  std::vector<std::pair<double, double>> covered;
  // The union's free arcs inside the clip: each circle's arcs covered by the others or outside the
  // clip are taken out (outside the clip = covered by the clip's complement: the complement of the
  // arc of circle i inside the clip).
  for (std::size_t i = 0; i < disks.size(); ++i) {
    if (!(disks[i].r > 0) || !arcs_covered_by_others(disks, i, covered)) continue;
    std::vector<std::pair<double, double>> inside;
    bool inside_all = false;
    covered_by(disks[i], clip, false, inside, inside_all);
    const double d = std::hypot(disks[i].x - clip.x, disks[i].y - clip.y);
    if (inside_all || d + disks[i].r <= clip.r) {
      // wholly inside the clip: nothing more to take out
    } else if (inside.empty()) {
      continue;  // wholly outside (or containing the clip): no arc of it bounds the intersection
    } else {
      for (const auto& out : complement(inside)) covered.push_back(out);
    }
    twice_area += free_arcs(disks[i], covered);
  }
  // The clip's arcs inside the union: the clip circle's arcs covered by some disk.
  std::vector<std::pair<double, double>> by_disks;
  bool clip_hidden = false;
  for (const auto& dsk : disks) {
    if (dsk.r > 0) covered_by(clip, dsk, false, by_disks, clip_hidden);
  }
  if (clip_hidden) return std::numbers::pi * clip.r * clip.r;  // the clip lies inside one disk
  // Its arcs inside the union are the complement of its free arcs: full circle minus free.
  std::vector<std::pair<double, double>> free_of_disks = complement(by_disks);
  twice_area += free_arcs(clip, free_of_disks);
  return 0.5 * twice_area;
}

std::vector<double> exact_radial_profile(const std::vector<Sphere>& spheres, const Cylinder& c, int rings) {
  const double rmin = smallest_radius(spheres, c, rings, "radial", "ring");
  const double H = c.top_m - c.bottom_m;
  // The clipped area has a kink where a section's radius crosses a ring's: finer parts than the slabs'.
  const int parts = std::max(1, static_cast<int>(std::ceil(H / (rmin / 32.0))));
  std::vector<double> solid(static_cast<std::size_t>(rings) + 1, 0.0);  // within radius r_k, integrated over z
  std::vector<Disk> disks;
  over_sections(spheres, c.bottom_m, c.top_m, parts, disks, [&](double weight, const std::vector<Disk>& sections) {
    for (int k = 1; k <= rings; ++k) {
      solid[static_cast<std::size_t>(k)] += weight * union_area_within(sections, {c.x_m, c.y_m, c.radius_m * k / rings});
    }
  });
  std::vector<double> out;
  for (int k = 0; k < rings; ++k) {
    const double r0 = c.radius_m * k / rings, r1 = c.radius_m * (k + 1) / rings;
    const double ring_volume = std::numbers::pi * (r1 * r1 - r0 * r0) * H;
    out.push_back(1.0 - (solid[static_cast<std::size_t>(k) + 1] - solid[static_cast<std::size_t>(k)]) / ring_volume);
  }
  return out;
}

std::vector<double> exact_void_profile(const std::vector<Sphere>& spheres, const Cylinder& c, int slabs) {
  const double rmin = smallest_radius(spheres, c, slabs, "void", "slab");
  std::vector<double> out;
  const double dz = (c.top_m - c.bottom_m) / slabs;
  const double area = std::numbers::pi * c.radius_m * c.radius_m;
  const int parts = std::max(1, static_cast<int>(std::ceil(dz / (0.25 * rmin))));
  std::vector<Disk> disks;
  for (int k = 0; k < slabs; ++k) {
    const double z0 = c.bottom_m + k * dz;
    double solid = 0.0;
    over_sections(spheres, z0, z0 + dz, parts, disks, [&](double weight, const std::vector<Disk>& sections) {
      solid += weight * union_area(sections);
    });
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
  for (const auto& s : spheres) ps.push_back({s.x_m - ox, s.y_m - oy, s.z_m - c.bottom_m, s.radius_m, s.core_m, {}});
  std::filesystem::remove_all(folder);  // the scan's own folder: no stale slices of another size
  const imaging::PhantomTruth truth = imaging::write_phantom(ps, po, folder);
  const auto stack = imaging::SliceStack::open(folder, {.glob = "slice_*.tif", .voxel_m = o.voxel_m});
  imaging::SegmentOptions so;
  so.core = imaging::CoreMode::circle;
  so.circle_cx = so.circle_cy = 0.5 * side;
  so.circle_r = c.radius_m / o.voxel_m;
  so.inset_px = 0.0;
  so.trim_ends = false;
  so.envelope = imaging::EnvelopeMode::off;  // the cylinder to the packing's top, as the exact profile's
  so.bins = po.depth;
  so.midpoint = o.thresholds == VirtualScanOptions::Thresholds::lab;
  if (o.thresholds == VirtualScanOptions::Thresholds::known) {
    so.method = imaging::ThresholdMethod::manual;
    so.thresholds = {0.5 * (po.void_grey + po.mortar_grey), 0.5 * (po.mortar_grey + po.aggregate_grey)};
  }
  VirtualScan v;
  v.profile = imaging::segment_stack(stack, so);
  v.options = so;
  v.voxel_m = o.voxel_m;
  for (const auto& s : v.profile.slices) v.void_fraction.push_back(s.void_fraction);
  v.truth = truth.void_fraction;
  return v;
}

}  // namespace pavetwin::compare
