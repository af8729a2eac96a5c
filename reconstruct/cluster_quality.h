// How well a sphere cluster stands for its grain. The Dice overlap scored independently of the voxel
// centres the fit optimised (reconstruct/row_overlap.h: exact along x on rows offset from the centres,
// against the union of the grain's voxel cubes); the share of the cluster outside the grain on voxel
// centres; the cluster's volume and principal moments integrated
// exactly along x over rows at half a voxel in y and z (the union's span in each row is a set of
// intervals); surface deviation against the grain's surface mesh, relative to the grain's
// volume-equivalent diameter. The moment error compares the union's moments with the grain's: it says
// how far the shape differs, since templates carry the grain's own moments.
#pragma once

#include "reconstruct/sphere_cluster.h"
#include "reconstruct/surface_mesh.h"
#include "reconstruct/voxel_grain.h"

namespace pavetwin::reconstruct {

struct ClusterQuality {
  int spheres = 0;
  double volume_ratio = 0;          // cluster volume / grain volume
  double dice = 0;                  // 2 |G ∩ C| / (|G| + |C|), independent rows (row_overlap.h)
  double outside_fraction = 0;      // |C \ G| / |C| on voxel centres
  double mean_deviation = 0;        // mean surface distance / equivalent diameter
  double max_deviation = 0;         // Hausdorff distance / equivalent diameter
  double moment_error = 0;          // largest relative difference of the sorted principal moments
  double seconds = 0;               // the fit's time
};

// The cluster's volume [m^3] and its mass properties at unit density (exact in x, rows h/q apart).
MassProperties cluster_mass_properties(const SphereCluster& c, double row_spacing_m);

// `surface` may be null (no deviation measured: both zero).
ClusterQuality measure_quality(const VoxelGrain& grain, const MassProperties& grain_mass, const SphereCluster& cluster, const TriangleMesh* surface);

}  // namespace pavetwin::reconstruct
