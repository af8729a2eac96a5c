// The Dice overlap of a union of spheres against a grain, scored independently of the voxel centres
// that the fit optimises: both solids are cut by rows along x on a lattice in y and z at half the
// voxel, offset from the voxel centres, and each row's lengths (the grain's spans inside its surface
// mesh by ray parity, the spheres' merged chords, their intersection) are exact along x.
// Dice = 2 |G ∩ C| / (|G| + |C|). The grain's surface is its mesh (the input mesh, or the voxels'
// smoothed iso-surface, surface_mesh.h), not the voxel cubes, whose staircase would cost a perfect
// sphere 0.007 at 100 voxels across. Scored on the voxel centres it was fitted to, a cluster read
// 0.001-0.005 high.
#pragma once

#include <utility>
#include <vector>

#include "reconstruct/surface_mesh.h"

namespace pavetwin::reconstruct {

// The grain's rows: row (iy, iz) runs along x at y = y0 + iy s, z = z0 + iz s.
struct RowTruth {
  double y0_m = 0, z0_m = 0, spacing_m = 0;
  int ny = 0, nz = 0;
  std::vector<std::vector<std::pair<double, double>>> spans;  // per row iz * ny + iy, sorted, disjoint
  double grain_m3 = 0;
};

// Rows through a closed surface at `spacing_m` (CGAL AABB tree, surface_mesh_cgal.cpp).
RowTruth row_truth(const TriangleMesh& surface, double spacing_m);
// The voxel grain's rows: its smoothed iso-surface (mesh_of_grain) at half its voxel.
RowTruth row_truth(const VoxelGrain& grain);

struct RowOverlap {
  double grain_m3 = 0, cluster_m3 = 0, both_m3 = 0;
  double dice() const { return grain_m3 + cluster_m3 > 0 ? 2.0 * both_m3 / (grain_m3 + cluster_m3) : 0.0; }
};

RowOverlap row_overlap(const RowTruth& truth, const std::vector<Vec3d>& centres_m, const std::vector<double>& radii_m);

}  // namespace pavetwin::reconstruct
