// Reconstruction on finer grids and with targets: a fixed sphere budget fits as well at 200-300 voxels
// across as at 50 (coarse to fine; the refinement's steps, the crop margin and the volume match
// relative to the grain), analytic volumes within 1 % at N = 200, a Dice target met after refinement with few more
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

// The Dice of a fixed budget's fit at each grid, all scored against the same truth: the rows of the
// finest grid's surface (an independent, finer sampling than any coarser fit saw).
std::vector<double> dice_over_grids(const Shape& s, const std::vector<int>& grids, int budget) {
  const RowTruth truth = row_truth(voxelize(s, grids.back()));
  std::vector<double> out;
  for (const int n : grids) {
    ClusterOptions o;
    o.max_spheres = budget;
    const SphereCluster c = fit_spheres(voxelize(s, n), o);
    out.push_back(row_overlap(truth, c.centres_m, c.radii_m).dice());
  }
  return out;
}

}  // namespace

TEST_CASE("reconstruct: a fixed budget fits no worse on a finer grid, up to 200 voxels across", "[reconstruct]") {
  // 20 spheres at 50, 100 and 200 voxels across, scored against the 200-voxel surface.
  for (const Shape& s : {cube_shape(2.0), octahedron_shape(1.0), crushed_shape(1.0, 3), rounded_shape(1.0, 2), torus_shape(0.7, 0.3)}) {
    const auto d = dice_over_grids(s, {50, 100, 200}, 20);
    INFO(s.name << ": " << d[0] << " " << d[1] << " " << d[2]);
    CHECK(d[1] >= d[0] - 0.002);
    CHECK(d[2] >= d[0] - 0.002);
  }
}

TEST_CASE("reconstruct: a fixed budget fits no worse at 300 voxels across than at 50", "[reconstruct][slow]") {
  for (const Shape& s : {cube_shape(2.0), octahedron_shape(1.0), crushed_shape(1.0, 3), rounded_shape(1.0, 2)}) {
    const auto d = dice_over_grids(s, {50, 300}, 20);
    INFO(s.name << ": " << d[0] << " " << d[1]);
    CHECK(d[1] >= d[0] - 0.002);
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
