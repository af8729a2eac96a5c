// Air voids of a sphere packing in cells of a box, by voxel sampling of the union of the spheres:
// a voxel is solid when its centre lies in any sphere, so overlapping coats (and a clump's
// overlapping spheres) count once. The error is of the order of the voxel over the sphere radius;
// compare/ checks it against the exact sphere-slab volumes. Used per gyration and per roller pass.
//
// Besides the whole box, each cell is also measured below the packing's surface: in every vertical
// column of voxels only those at or below the column's highest solid voxel count (the packing under
// its own top surface, as a profilometer or a core's height sees it). A box fixed before compaction
// holds air above the sunk surface afterwards, which the whole-box figure counts as void; the
// below-surface one leaves it out (and the open texture down to the first grain with it).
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

struct VoidVolumes {
  std::vector<double> solid_m3;   // per cell, index (k * ny + j) * nx + i
  std::vector<double> region_m3;  // volume of the region in the cell
  // 0 where the cell holds none of the region (see `measured`).
  double air_void(std::size_t cell) const {
    return region_m3[cell] > 0.0 ? 1.0 - solid_m3[cell] / region_m3[cell] : 0.0;
  }
  bool measured(std::size_t cell) const { return region_m3[cell] > 0.0; }
  // As air_void, but NaN where the cell holds none of the region (for tables that leave it empty).
  double air_void_or_nan(std::size_t cell) const;
  double total_air_void() const;
};

struct VoidCells : VoidVolumes {
  VoidVolumes below_surface;  // the same cells, counting only voxels under each column's top solid voxel
};

// Solid and region volume per cell. Memory: one byte per voxel of the box.
VoidCells void_cells(const Particles& p, const VoidGrid& grid);

}  // namespace pavetwin::dem
