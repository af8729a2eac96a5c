// Synthetic CT stacks of a packing of coated grains (spheres, or star-shaped irregular grains) with known phases: the ground truth for the imaging tests
// and a sample stack until a real asphalt scan ships. Each sphere is an aggregate core of radius
// `core_m` inside a mortar coat of radius `radius_m`; everything else inside the specimen cylinder
// is air void; outside it is air (and, optionally, a container ring separated by an air gap).
// Partial volume: every voxel is the mean of s^3 sub-samples; then an in-plane Gaussian blur, a
// radial "cupping" of beam hardening (intensity x (1 + b (r/R)^2)), a drift along the height
// (intensity x (1 + d (z/H - 1/2))) and Gaussian noise; then the greys as a scanner stores them:
// scaled to the file's full scale (a 12-bit scan in a 16-bit file: 4095), quantised in steps (a scan
// rescaled to 8 bits in steps of 6), with hot pixels at the file's top value. Optionally a free
// surface: above z_s(x, y) = surface + a sin(2 pi x / L) sin(2 pi y / L) (L: half the frame) all is
// air, and the truth counts the specimen below it only. The exact
// void fraction of every slice inside the specimen is counted from the same sub-samples and
// written beside the slices (truth.csv).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

namespace pavetwin::imaging {

struct PhantomSphere {
  double x_m, y_m, z_m;
  double radius_m;  // the coat (mortar) radius
  double core_m;    // the aggregate core radius (<= radius_m)
  // An irregular grain instead of a sphere: its radius along a unit direction (ux, uy, uz) as a
  // fraction in (0, 1] of the radii above, so the core is |d| <= core_m f(u) and the coat the grain
  // dilated about its centre, |d| <= radius_m f(u). Empty: a sphere.
  std::function<double(double, double, double)> shape;
};

struct PhantomOptions {
  double voxel_m = 0.5e-3;
  int width = 200, height = 200, depth = 60;   // voxels; z of slice k spans [k, k+1) voxels from z = 0
  double core_radius_m = 0.045;                // specimen cylinder about the frame's centre
  double ring_gap_m = 0.0;                     // > 0: a container ring this far outside the specimen
  double ring_thickness_m = 0.003;
  int subsamples = 3;
  double void_grey = 40, mortar_grey = 120, aggregate_grey = 200, ring_grey = 235;
  double blur_px = 0.7;                        // Gaussian sigma, in-plane
  double noise_grey = 8.0;                     // Gaussian sigma
  double beam_hardening = 0.0;                 // b of the cupping
  double vertical_drift = 0.0;                 // d: intensity x (1 + d (z/H - 1/2)), a scanner's drift
  int bits = 8;                                // 8 or 16
  double full_scale = 0;                       // the grey that 255 of the model maps to (0: 255 or 65535)
  double grey_step = 1;                        // stored greys are multiples of this (in the file's greys)
  int hot_pixels = 0;                          // per slice, at the file's top value
  double surface_m = 0;                        // > 0: a free surface at this height, air above
  double surface_amplitude_m = 0;
  std::uint64_t seed = 1;
};

struct PhantomTruth {
  std::vector<double> void_fraction;  // per slice, inside the specimen cylinder
  double total_void = 0;
};

// Writes slice_0000.tif ... and truth.csv into `folder`; returns the truth.
PhantomTruth write_phantom(const std::vector<PhantomSphere>& spheres, const PhantomOptions& options,
                           const std::filesystem::path& folder);

}  // namespace pavetwin::imaging
