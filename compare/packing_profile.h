// Air-void profiles of a simulated packing, the simulation's half of the comparison:
// - exact: the union of the coated spheres cut by horizontal slabs, inside a vertical cylinder (the
//   mould). The cross-section at height z is a union of disks whose area is exact (Green's theorem
//   over the arcs of each circle that no other disk covers); the slab's volume integrates it with
//   composite 4-point Gauss-Legendre rules on sub-intervals no longer than a quarter of the smallest
//   radius. Overlapping coats and a clump's spheres count once.
// - virtual scan: the packing rasterised into CT slices at a chosen voxel size (imaging's phantom:
//   partial volume, no noise unless asked) and measured by imaging's own segmentation and profile,
//   so lab and simulation go through one yardstick.
#pragma once

#include <string>
#include <vector>

#include "imaging/void_profile.h"

namespace pavetwin::compare {

struct Sphere {
  double x_m, y_m, z_m, radius_m, core_m;  // coat radius and aggregate core radius
};

struct Disk {
  double x, y, r;
};

// Exact area of a union of disks.
double union_area(const std::vector<Disk>& disks);
// Exact area of the part of a union of disks inside the disk `clip` (Green's theorem over the
// union's free arcs inside the clip and the clip's arcs inside the union).
double union_area_within(const std::vector<Disk>& disks, const Disk& clip);

struct Cylinder {
  double x_m = 0, y_m = 0, radius_m = 0;  // vertical axis
  double bottom_m = 0, top_m = 0;
};

// Void fraction of each of `slabs` equal slabs of the cylinder, exact up to quadrature (spheres are
// taken whole; those poking out of the cylinder are counted inside it: a DEM packing lies within its
// mould up to overlaps).
std::vector<double> exact_void_profile(const std::vector<Sphere>& spheres, const Cylinder& region, int slabs);

// Void fraction in `rings` rings of equal width about the cylinder's axis over its whole height,
// exact up to quadrature (the radial profile of the simulated sample; sub-intervals of 1/32 of the
// smallest radius, as the clipped area has kinks where a section's radius crosses a ring's).
std::vector<double> exact_radial_profile(const std::vector<Sphere>& spheres, const Cylinder& region, int rings);

struct VirtualScanOptions {
  double voxel_m = 0.5e-3;
  double noise_grey = 0.0;
  double blur_px = 0.0;
  int subsamples = 3;
  // How the virtual slices are thresholded: multi-Otsu alone (`otsu`, the default), with the lab
  // stack's peak-midpoint step (`lab`), or at the midpoints of the phantom's known phase greys
  // (`known`). The default leaves the peak step out: a simulated coat can be thinner than a voxel,
  // and then its partial-volume bump poses as a phase peak (measured: 2.7 points per slice at 0.3 mm
  // voxels on 0.15-0.3 mm coats, against 0.26 for Otsu alone).
  enum class Thresholds { otsu, lab, known } thresholds = Thresholds::otsu;
};

// The void fraction per voxel slice of the virtual scan (one slice per voxel layer from bottom to
// top); written as a phantom stack into `folder`, which is emptied first.
struct VirtualScan {
  std::vector<double> void_fraction;   // measured by imaging's segmentation
  std::vector<double> truth;           // the phantom's own count (same voxels' sub-samples)
  double voxel_m = 0;
  imaging::SegmentOptions options;     // how the slices were segmented (the one place these choices live)
  imaging::VoidProfile profile;        // the segmentation itself: rings, sectors, thresholds for the report
};
VirtualScan virtual_scan(const std::vector<Sphere>& spheres, const Cylinder& region, const VirtualScanOptions& options,
                         const std::string& folder);

}  // namespace pavetwin::compare
