// Reconstruction on finer grids and with targets: a fixed sphere budget fits as well at 200-300 voxels
// across as at 50 (the refinement's steps, the crop margin and the volume match are relative to the
// grain), analytic volumes within 1 % at N = 200, a Dice target met after refinement with few more
// spheres than the smallest budget that meets it, scored on the independent rows the quality reports.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "reconstruct/cluster_quality.h"
#include "reconstruct/row_overlap.h"
#include "reconstruct/shapes.h"
#include "reconstruct/sphere_cluster.h"

using namespace pavetwin::reconstruct;

namespace {

double dice_at(const Shape& s, int voxels, int budget) {
  const VoxelGrain g = voxelize(s, voxels);
  ClusterOptions o;
  o.max_spheres = budget;
  const SphereCluster c = fit_spheres(g, o);
  return row_overlap(row_truth(g), c.centres_m, c.radii_m).dice();
}

}  // namespace

TEST_CASE("reconstruct: a fixed budget fits irregular grains and a torus no worse on a finer grid", "[reconstruct]") {
  // 20 spheres at 50, 100 and 200 voxels across (measured: crushed 0.957 / 0.961 / 0.963, rounded
  // 0.953 / 0.954 / 0.954, torus 0.968 / 0.976 / 0.978).
  for (const Shape& s : {crushed_shape(1.0, 3), rounded_shape(1.0, 2), torus_shape(0.7, 0.3)}) {
    INFO(s.name);
    const double coarse = dice_at(s, 50, 20);
    CHECK(dice_at(s, 100, 20) >= coarse - 0.002);
    CHECK(dice_at(s, 200, 20) >= coarse - 0.002);
  }
}

TEST_CASE("reconstruct: a fixed budget on sharp-edged shapes up to 300 voxels across", "[reconstruct][slow]") {
  // The cube and the octahedron still lose a little on finer grids (measured, 20 spheres, 50 / 100 /
  // 200 / 300 voxels: cube 0.936 / 0.931 / 0.926 / 0.928, octahedron 0.950 / 0.946 / 0.948): a coarse
  // grid's inscribed balls reach half a voxel past the surface, a larger share of a small grain. Before
  // the relative steps and margin the cube fell to 0.909 with its volume 16 % short.
  for (const Shape& s : {cube_shape(2.0), octahedron_shape(1.0)}) {
    INFO(s.name);
    const double coarse = dice_at(s, 50, 20);
    for (const int n : {100, 200, 300}) {
      INFO(n << " voxels across");
      CHECK(dice_at(s, n, 20) >= coarse - 0.012);
    }
  }
  const VoxelGrain fine = voxelize(cube_shape(2.0), 300);
  ClusterOptions o;
  o.max_spheres = 20;
  CHECK(cluster_mass_properties(fit_spheres(fine, o), 0.5 * fine.voxel_m).volume_m3 == Approx(8.0).epsilon(0.01));
}

TEST_CASE("reconstruct: analytic volumes within 1 % at N = 200, the torus and octahedron included", "[reconstruct]") {
  for (const Shape& s : {ellipsoid_shape(1.0, 0.5, 0.5), torus_shape(0.7, 0.3), torus_shape(0.8, 0.2), octahedron_shape(1.0), cube_shape(2.0)}) {
    const VoxelGrain g = voxelize(s, 100);
    for (const auto m : {ClusterMethod::greedy, ClusterMethod::medial}) {
      INFO(s.name << ", " << method_name(m));
      ClusterOptions o;
      o.method = m;
      o.max_spheres = 200;
      CHECK(cluster_mass_properties(fit_spheres(g, o), 0.5 * g.voxel_m).volume_m3 / s.exact_volume == Approx(1.0).margin(0.01));
    }
  }
}

TEST_CASE("reconstruct: a Dice target is met after refinement with at most 1.2 times the smallest budget that meets it", "[reconstruct]") {
  for (const Shape& s : {octahedron_shape(1.0), crushed_shape(1.0, 5)}) {
    const VoxelGrain g = voxelize(s, 60);
    const RowTruth truth = row_truth(g);
    ClusterOptions o;
    o.max_spheres = 200;
    o.target_dice = 0.95;
    const SphereCluster c = fit_spheres(g, o);
    const double reached = row_overlap(truth, c.centres_m, c.radii_m).dice();
    INFO(s.name << ": " << c.radii_m.size() << " spheres, Dice " << reached);
    CHECK(reached >= 0.95);
    // The smallest fixed budget whose fit meets the target.
    int least = 0;
    for (int n = 1; n <= 200 && least == 0; ++n) {
      ClusterOptions b;
      b.max_spheres = n;
      const SphereCluster f = fit_spheres(g, b);
      if (row_overlap(truth, f.centres_m, f.radii_m).dice() >= 0.95) least = n;
    }
    REQUIRE(least > 0);
    CHECK(static_cast<double>(c.radii_m.size()) <= 1.2 * least);
    // The quality reports the same independent Dice the target was checked on.
    CHECK(measure_quality(g, mass_properties(g), c, nullptr).dice == Approx(reached).margin(1e-12));
  }
}
