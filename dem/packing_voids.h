// Air voids of a sphere packing in cells of a box, by voxel sampling of the union of the spheres:
// a voxel is solid when its centre lies in any sphere, so overlapping coats (and a clump's
// overlapping spheres) count once. The error is of the order of the voxel over the sphere radius;
// compare/ checks it against the exact sphere-slab volumes. Used per gyration and per roller pass.
#pragma once

#include <cstddef>
#include <vector>

#include "dem/particles.h"
#include "dem/vec.h"

namespace pavetwin::dem {

struct VoidGrid {
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();  // the box [m]
  int nx = 1, ny = 1, nz = 1;                   // cells along x, y, z
  double voxel_m = 0.5e-3;                       // sampling voxel edge [m]
  // Optional: only voxels whose centre is within this radius of the vertical line through
  // (cylinder_x, cylinder_y) count (a mould's cross-section); <= 0: the whole box.
  double cylinder_radius_m = 0.0;
  double cylinder_x_m = 0.0, cylinder_y_m = 0.0;
};

struct VoidCells {
  std::vector<double> solid_m3;   // per cell, index (k * ny + j) * nx + i
  std::vector<double> region_m3;  // volume of the region in the cell
  double air_void(std::size_t cell) const {
    return region_m3[cell] > 0.0 ? 1.0 - solid_m3[cell] / region_m3[cell] : 0.0;
  }
  double total_air_void() const;
};

// Solid and region volume per cell. Memory: one byte per voxel of the box.
VoidCells void_cells(const Particles& p, const VoidGrid& grid);

}  // namespace pavetwin::dem
