// Inner Voronoi poles of a voxel grain (CGAL's 3D Delaunay triangulation of its surface samples), as
// candidate inscribed balls for the sphere-cluster set cover. Kept in its own translation unit: CGAL
// compiles slowly. Internal to reconstruct/.
#pragma once

#include <vector>

#include "reconstruct/ball_cover.h"

namespace pavetwin::reconstruct {

// Surface samples: the centres of the voxel faces between the grain and the background [voxels].
std::vector<Vec3d> boundary_face_centres(const VoxelGrain& grain);

// One ball per sample whose inner pole lies in the grain: centre at the pole, radius its distance to
// the sample; balls below `min_radius` are left out, and duplicates (centres within 1/4 voxel) merged.
std::vector<Ball> inner_pole_balls(const VoxelGrain& grain, double min_radius);

}  // namespace pavetwin::reconstruct
