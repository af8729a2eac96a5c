// The domain decomposition's boxes (dem/domain_grid.h): the layout from the bed's extent, balanced
// counts (or work, weighted), and every point owned by exactly one box (no MPI needed).
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "dem/domain_grid.h"

using namespace pavetwin::dem;

TEST_CASE("domain grid: two ranks cut across the longest extent, more make the grid of least cut area", "[dem][domain]") {
  using D = std::array<int, 3>;
  CHECK(DomainGrid::choose(1, Vec3(0.6, 0.4, 0.09)) == D{1, 1, 1});
  CHECK(DomainGrid::choose(2, Vec3(0.6, 0.4, 0.09)) == D{2, 1, 1});  // the field mat: slabs along x
  CHECK(DomainGrid::choose(2, Vec3(0.15, 0.15, 0.3)) == D{1, 1, 2});  // a pour column: along z
  CHECK(DomainGrid::choose(4, Vec3(0.6, 0.4, 0.09)) == D{2, 2, 1});  // 2 x 2 cuts 90 000 mm^2, 4 slabs 108 000
  CHECK(DomainGrid::choose(4, Vec3(1.0, 0.05, 0.05)) == D{4, 1, 1});  // a long bar stays in slabs
  CHECK(DomainGrid::choose(8, Vec3(0.3, 0.3, 0.3)) == D{2, 2, 2});
  CHECK(DomainGrid::choose(6, Vec3(0.6, 0.4, 0.09)) == D{3, 2, 1});
  CHECK(DomainGrid::choose(8, Vec3(0.8, 0.3, 0.2)) == D{4, 2, 1});  // 0.34 m^2 of cuts; 8 slabs 0.42
  CHECK(DomainGrid::choose(7, Vec3(0.3, 0.3, 0.3)) == D{7, 1, 1});  // a prime: slabs
}

TEST_CASE("domain grid: the recursive quantile cuts balance the counts and each point has one owner", "[dem][domain]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x;
  // A mat with a dense corner: a plain tensor grid of global cuts would not balance it.
  for (int i = 0; i < 3000; ++i) x.emplace_back(0.6 * u(rng), 0.4 * u(rng), 0.09 * u(rng));
  for (int i = 0; i < 1000; ++i) x.emplace_back(0.1 * u(rng), 0.1 * u(rng), 0.09 * u(rng));
  for (const std::array<int, 3> dims : {std::array<int, 3>{2, 2, 1}, {3, 2, 2}, {1, 1, 4}, {5, 1, 1}}) {
    const DomainGrid g(dims, x);
    std::vector<int> count(static_cast<std::size_t>(g.boxes()), 0);
    for (const Vec3& p : x) {
      const int q = g.owner(p);
      REQUIRE(q >= 0);
      REQUIRE(q < g.boxes());
      ++count[static_cast<std::size_t>(q)];
      int holders = 0;
      for (int r = 0; r < g.boxes(); ++r) holders += g.near(p, r, 0.0) ? 1 : 0;
      CHECK(holders == 1);
      CHECK(g.near(p, q, 0.0));
    }
    const auto [lo, hi] = std::minmax_element(count.begin(), count.end());
    INFO("boxes " << dims[0] << " x " << dims[1] << " x " << dims[2] << ": " << *lo << " to " << *hi << " points");
    CHECK(*hi - *lo <= 3);
  }
  // One box (a grid never cut): everything is rank 0's.
  const DomainGrid one;
  CHECK(one.owner(Vec3(5.0, -3.0, 1.0)) == 0);
  CHECK(one.near(Vec3(5.0, -3.0, 1.0), 0, 0.0));
  // A point just outside a box is near it within a width, not without.
  const DomainGrid g({2, 1, 1}, x);
  const Vec3 left(0.0, 0.2, 0.05);
  REQUIRE(g.owner(left) == 0);
  Vec3 probe = left;
  while (g.owner(probe) == 0) probe.x() += 1e-4;  // the first point of box 1
  CHECK(g.near(probe, 0, 2e-4));
  CHECK_FALSE(g.near(probe, 0, 0.0));
  CHECK(g.near(probe - Vec3(2e-4, 0, 0), 1, 3e-4));
}

TEST_CASE("domain grid: weighted cuts balance the work, and unit weights are the count quantiles", "[dem][domain]") {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x;
  std::vector<double> w;
  // A mat whose left third is bonded (six times the work of a loose particle), as a roller bed under
  // the drum: the count quantiles give the left box most of the work.
  for (int i = 0; i < 4000; ++i) {
    x.emplace_back(0.6 * u(rng), 0.4 * u(rng), 0.09 * u(rng));
    w.push_back(x.back().x() < 0.2 ? 6.0 : 1.0);
  }
  for (const std::array<int, 3> dims : {std::array<int, 3>{2, 1, 1}, {2, 2, 1}, {3, 2, 2}}) {
    DomainGrid g(dims, x);
    const std::vector<double> unit(x.size(), 1.0);
    g.recut(x, unit);
    const DomainGrid by_count(dims, x);
    for (const Vec3& p : x) REQUIRE(g.owner(p) == by_count.owner(p));  // unit weights: the same cuts
    auto loads = [&](const DomainGrid& grid) {
      std::vector<double> load(static_cast<std::size_t>(grid.boxes()), 0.0);
      for (std::size_t i = 0; i < x.size(); ++i) load[static_cast<std::size_t>(grid.owner(x[i]))] += w[i];
      return load;
    };
    const auto counted = loads(by_count);
    g.recut(x, w);
    const auto weighted = loads(g);
    const double mean = std::accumulate(w.begin(), w.end(), 0.0) / g.boxes();
    INFO("boxes " << dims[0] << " x " << dims[1] << " x " << dims[2]);
    CHECK(*std::max_element(counted.begin(), counted.end()) > 1.3 * mean);
    CHECK(*std::max_element(weighted.begin(), weighted.end()) <= mean + 3 * 6.0);
    CHECK(*std::min_element(weighted.begin(), weighted.end()) >= mean - 3 * 6.0);
  }
}
