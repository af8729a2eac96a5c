// One grain as a binary voxel volume, and its mass properties taken from the voxels themselves.
//
// The reconstruction works on a grain cropped into its own box with a margin of empty voxels (so that
// spheres may touch the surface and the distance transform sees background all round). Voxel (i, j, k)
// has its centre at origin_m + voxel_m * (i, j, k); all reconstruction geometry is in voxel units.
// Mass properties are those of the union of the voxel cubes (a cube's own moment, h^2/6 per unit volume
// about each axis, included): the clump template takes them from here, never from its spheres.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pavetwin::reconstruct {

using Vec3d = std::array<double, 3>;

struct VoxelGrain {
  int nx = 0, ny = 0, nz = 0;
  double voxel_m = 1.0;            // edge of a voxel [m]
  Vec3d origin_m{};                // centre of voxel (0, 0, 0) [m]
  std::vector<std::uint8_t> mask;  // nonzero inside; x fastest
  std::string source;              // where the grain came from (a label of a scan, a mesh file, a shape)

  std::size_t index(int x, int y, int z) const { return (static_cast<std::size_t>(z) * ny + y) * nx + x; }
  bool inside(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < nx && y < ny && z < nz && mask[index(x, y, z)] != 0;
  }
  long voxels() const;
};

// Volume, centre and principal moments of a solid of unit density (the inertia tensor's eigenvalues
// and its right-handed eigenvectors, smallest moment first).
struct MassProperties {
  double volume_m3 = 0;
  Vec3d centroid_m{};
  Vec3d principal_m5{};                    // principal moments per unit density [m^5]
  std::array<Vec3d, 3> axes{};             // unit axes in the scan frame, matching principal_m5
  double equivalent_diameter_m() const;    // (6 V / pi)^(1/3)
};

MassProperties mass_properties(const VoxelGrain& g);

// The mass properties of a solid of `volume_m3` and `centroid_m` whose second moments about the
// centroid are `covariance` (the integral of (x - c)(x - c)^T over the solid, row-major [m^5]): the
// inertia tensor trace(C) I - C, its eigenvalues smallest first, right-handed axes. Shared by the voxel,
// mesh and sphere-cluster mass properties.
MassProperties mass_properties_from_moments(double volume_m3, const Vec3d& centroid_m, const std::array<double, 9>& covariance);

// The grain re-cropped to its occupied box plus `margin` empty voxels on every side (a margin of at
// least 2 lets spheres reach the surface without leaving the box). Throws InputError when empty.
VoxelGrain cropped(const VoxelGrain& g, int margin);

// The grain on a grid f times coarser: a block of f^3 voxels is inside when more than half of them
// are; the block's centre is the coarse voxel's.
VoxelGrain downsampled(const VoxelGrain& g, int f);

}  // namespace pavetwin::reconstruct
