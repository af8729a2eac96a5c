// Closed triangle surfaces of grains: read from STL/OBJ/OFF/PLY and checked (closed, manifold, free of
// self-intersections, outward), made from voxel grains (VTK flying edges on the mask, then windowed-sinc
// smoothing), voxelised, their exact mass properties, and the distance between a grain's surface and a
// sphere cluster's. CGAL's polygon-mesh processing and AABB trees do the checks and distances, VTK
// the meshing; both stay inside surface_mesh_cgal.cpp and surface_mesh_vtk.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "reconstruct/voxel_grain.h"

namespace pavetwin::reconstruct {

struct TriangleMesh {
  std::vector<Vec3d> vertices_m;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // outward (counter-clockwise seen from outside)
  std::string source;
  std::vector<std::string> notes;  // repairs made on reading (orientation reversed, duplicate points merged)
};

// Reads a closed surface; InputError naming the file and the defect (empty, not a surface, open with
// N border edges, not manifold, self-intersecting, zero volume) with how to mend it.
TriangleMesh read_mesh(const std::filesystem::path& file);

// The grain's surface (flying edges at the half level of the mask, smoothed), in metres.
TriangleMesh mesh_of_grain(const VoxelGrain& g, int smoothing_iterations = 15);

// The solid voxelised so that its largest extent spans about `voxels_across` voxels (a voxel is inside
// when its centre is; rows are filled by ray parity against an AABB tree).
VoxelGrain voxelize_mesh(const TriangleMesh& m, int voxels_across, int margin = 3);

// The volume the faces enclose, negative when they face inward (signed tetrahedra from the origin).
double signed_volume_m3(const TriangleMesh& m);
// Volume, centroid and principal moments of the closed mesh's solid (signed tetrahedra from the origin).
MassProperties mesh_mass_properties(const TriangleMesh& m);

// Distances between the grain's surface and the cluster's (the union of spheres): from samples on the
// exposed part of each sphere to the mesh, and from the mesh's vertices to the union's boundary.
struct SurfaceDeviation {
  double mean_m = 0;
  double max_m = 0;   // the larger one-sided Hausdorff distance
};
SurfaceDeviation surface_deviation(const TriangleMesh& grain, const std::vector<Vec3d>& centres_m, const std::vector<double>& radii_m);

// ParaView files: the surface (.vtp polygons) and a cluster (.vtp points with a "radius" array).
void write_mesh_vtp(const TriangleMesh& m, const std::filesystem::path& file);
void write_spheres_vtp(const std::vector<Vec3d>& centres_m, const std::vector<double>& radii_m, const std::filesystem::path& file);

}  // namespace pavetwin::reconstruct
