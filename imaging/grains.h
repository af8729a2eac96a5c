// Aggregate grains (and air-void clusters) of a segmented stack, labelled in 3D: the aggregate phase (or the solid of a
// two-phase segmentation) inside the core, split where grains touch by a marker-controlled
// watershed on the exact 3D Euclidean distance transform (markers: the h-maxima of the distance, one
// per grain; h = 1 voxel by default), 6-connected. Per grain: voxels, volume, equivalent diameter,
// centroid, principal axes and their lengths (those of the solid ellipsoid with the same second
// moments), and a sieve size (the intermediate axis: the square opening a grain passes is set by its
// two smaller dimensions). Grains below `min_voxels` are dropped (noise).
//
// Memory: the whole kept stack is held, 14 bytes per voxel (mask, edge flag, label, distance and its
// reconstruction) and about 24 more per grain voxel in the watershed's queues; label_grains() states
// the need (checked again once the grain voxels are counted) and refuses above `max_bytes` rather
// than swap.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "imaging/big_buffer.h"
#include "imaging/slice_stack.h"
#include "imaging/void_profile.h"

namespace pavetwin::imaging {

struct GrainOptions {
  double h_voxels = 1.0;            // h-maxima depth for the markers [voxels of distance]
  long min_voxels = 8;
  bool split = true;                // false: plain connected components
  std::uint64_t max_bytes = 8ull << 30;
};

struct Grain {
  int label = 0;
  long voxels = 0;
  std::array<double, 3> centroid_px{};     // x, y, z (z: slice within the kept range)
  std::array<double, 3> axis_lengths_px{}; // full lengths, largest first
  std::array<std::array<double, 3>, 3> axes{};  // unit directions, matching the lengths
  double equivalent_diameter_px = 0;
  double sieve_px = 0;                     // intermediate axis length
  bool touches_edge = false;               // cut by the core's edge or the stack's ends
};

struct GrainLabels {
  int nx = 0, ny = 0, nz = 0;
  int first_slice = 0;                     // stack index of z = 0
  BigVector<std::int32_t> labels;          // 0: not a grain; x fastest
  std::vector<Grain> grains;
  std::uint64_t bytes_needed = 0;
  std::int32_t at(int x, int y, int z) const { return labels[(static_cast<std::size_t>(z) * ny + y) * nx + x]; }
};

GrainLabels label_grains(const SliceStack& stack, const VoidProfile& phases, const SegmentOptions& segment,
                         const GrainOptions& options = {});
// The same from the phases of the kept slices (phase_volume()); `name` for messages.
GrainLabels label_grains(const std::uint8_t* phase, const VoidProfile& profile, int nx, int ny, const std::string& name,
                         const GrainOptions& options = {});

// The squared exact Euclidean distance to the nearest background voxel (Felzenszwalb-Huttenlocher),
// for a mask of nx*ny*nz bytes (nonzero = foreground). Exposed for tests.
BigVector<float> squared_distance_3d(std::span<const std::uint8_t> mask, int nx, int ny, int nz);

// 6-connected components of a mask of nx*ny*nz bytes (nonzero = foreground) into `labels` (1..N,
// 0 = background; as many as the mask, every one written); returns N.
std::int32_t connected_components(std::span<const std::uint8_t> mask, int nx, int ny, int nz, std::span<std::int32_t> labels);

// Air voids in 3D: the void phase in the core over the kept slices, 6-connected. A cluster that
// reaches both the bottom and the top slice percolates (a drainage path through the sample); one
// that reaches neither end is isolated (closed porosity within the scanned height).
struct VoidCluster {
  long voxels = 0;
  double equivalent_diameter_px = 0;
  bool percolates = false;
  bool touches_end = false;
};
struct VoidConnectivity {
  long void_voxels = 0, percolating_voxels = 0, isolated_voxels = 0;
  std::vector<VoidCluster> clusters;  // largest first
};
VoidConnectivity void_connectivity(const SliceStack& stack, const VoidProfile& phases, const SegmentOptions& segment,
                                   std::uint64_t max_bytes = 8ull << 30);
VoidConnectivity void_connectivity(const std::uint8_t* phase, int nx, int ny, int nz, const std::string& name,
                                   std::uint64_t max_bytes = 8ull << 30);

// Labels as a ParaView image (.vti), with the voxel size as spacing (1 when unknown).
void write_labels_vti(const GrainLabels& g, double voxel_m, const std::filesystem::path& file);

// A label image read back (any .vti with a one-component point array "grain", or its scalars).
struct LabelImage {
  int nx = 0, ny = 0, nz = 0;
  double voxel_m = 1.0;                   // the spacing (cubic voxels only)
  std::array<double, 3> origin_m{};       // centre of voxel (0, 0, 0)
  std::vector<std::int32_t> labels;       // 0: none; x fastest
};
LabelImage read_labels_vti(const std::filesystem::path& file);

}  // namespace pavetwin::imaging
