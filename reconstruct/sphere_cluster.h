// Grains to clusters of overlapping spheres, with a sphere budget or an overlap target.
//
// Three methods behind one call, sharing one selection and one refinement:
//  - greedy: candidate balls on the ridge of the grain's exact 3D distance transform (voxels where the
//    distance climbs at less than `ridge_slope` toward every neighbour: centres of nearly maximal
//    inscribed balls, radius = the distance to the nearest background voxel centre), chosen by a lazy greedy set cover that takes, each
//    time, the ball covering most of the grain not yet covered (its gain only falls as the cover grows,
//    so stale gains are upper bounds and only the top one is recomputed: the local update);
//  - medial: candidate balls from CGAL's Delaunay triangulation of the grain's surface samples (the
//    voxel faces between grain and background): each sample's inner Voronoi pole, the farthest
//    circumcentre of its incident cells that lies in the grain, with the empty circumsphere's radius
//    (Amenta, Choi and Kolluri's power crust poles); then the same set cover;
//  - euclidean: the plain baseline (CLUMP's "Euclidean" approach, Angelidakis et al. 2021): each time
//    the deepest grain voxel not yet covered, with its full inscribed radius; no gain, no refinement.
// greedy and medial then refine every centre and radius by hill climbing on the Dice overlap (steps
// from a fiftieth of the grain's size, at least a voxel, halving to a quarter voxel: a fixed budget
// fits as well on a fine grid as on a coarse one), so spheres may bulge a little where that fills more
// than it spills, and drop spheres below `min_radius_voxels`. With a Dice target the cluster is the
// fewest balls of the cover's order whose refined cluster meets it on the independent overlap of
// row_overlap.h (doubling, then bisection), the budget its cap. Last, every radius is grown by one
// delta (bisected) so that the union holds the grain's voxel volume: inscribed balls leave the cusps
// between them empty (an ellipsoid fell 1 %, a torus 2-3 % short of its volume). A sphere is added (and kept) only while it covers anew at least
// `min_new_fraction` of its volume and a layer `min_new_layer_voxels` thick over its cross-section (less
// only fills the voxel steps of the surface), so a sphere grain gives one sphere however large the budget.
// A grain thinner than the minimum radius is refused, except a grain of a few voxels, which gets one
// sphere of its own volume (and says so). Not for meshes directly: voxelise them first (surface_mesh.h).
#pragma once

#include <string>
#include <vector>

#include "reconstruct/voxel_grain.h"

namespace pavetwin::reconstruct {

enum class ClusterMethod { greedy, medial, euclidean };
const char* method_name(ClusterMethod m);
// "greedy", "medial" or "euclidean"; InputError naming the choices otherwise.
ClusterMethod parse_method(const std::string& name);

struct ClusterOptions {
  ClusterMethod method = ClusterMethod::greedy;
  int max_spheres = 50;              // the budget N
  double target_dice = 0;            // the fewest spheres (up to the budget) that reach it after refinement (0: the budget)
  double min_radius_voxels = 1.0;    // smaller spheres are dropped
  double min_new_fraction = 0.01;    // of its volume a new sphere must cover anew
  double min_new_layer_voxels = 0.5; // and at least a layer this thick over its cross-section [voxels]
  double ridge_slope = 0.75;         // greedy: the distance's climb per voxel that still counts as ridge
  bool refine = true;                // greedy and medial only
  bool match_volume = true;          // greedy and medial: every radius grown by one delta so the union holds the grain's volume
  int refine_rounds = 3;             // hill-climbing sweeps per step size
};

struct SphereCluster {
  ClusterMethod method = ClusterMethod::greedy;
  std::vector<Vec3d> centres_m;      // in the scan's frame [m]
  std::vector<double> radii_m;
  double seconds = 0;                // fitting time, one thread
  long candidates = 0;               // candidate balls offered to the selection
  std::vector<std::string> notes;    // what the user should know (an equivalent sphere, a budget not used)
};

SphereCluster fit_spheres(const VoxelGrain& grain, const ClusterOptions& options);

}  // namespace pavetwin::reconstruct
