// Random sequential addition of star-shaped grains (see the header).
#include "imaging/phantom_packing.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::imaging {
namespace {

using Vec = std::array<double, 3>;

// A Fibonacci lattice of unit directions.
std::vector<Vec> directions(int n) {
  std::vector<Vec> out;
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n, s = std::sqrt(1.0 - z * z), phi = k * std::numbers::pi * (3.0 - std::sqrt(5.0));
    out.push_back({s * std::cos(phi), s * std::sin(phi), z});
  }
  return out;
}

struct Placed {
  Vec c;
  std::size_t grain;
};

}  // namespace

std::vector<std::array<double, 3>> pack_star_grains(const std::vector<StarGrain>& grains, const PackingCylinder& cyl, std::uint64_t seed,
                                                     int tries) {
  const std::vector<Vec> dirs = directions(400);
  // Each grain's surface points (relative to its centre) and inscribed radius.
  std::vector<std::vector<Vec>> surface(grains.size());
  std::vector<double> inscribed(grains.size());
  for (std::size_t g = 0; g < grains.size(); ++g) {
    double least = 1.0;
    for (const Vec& u : dirs) {
      const double r = grains[g].bounding_m * grains[g].shape(u[0], u[1], u[2]);
      least = std::min(least, r / grains[g].bounding_m);
      surface[g].push_back({r * u[0], r * u[1], r * u[2]});
    }
    inscribed[g] = least * grains[g].bounding_m;
  }
  auto inside = [&](std::size_t g, const Vec& centre, const Vec& p) {
    const double dx = p[0] - centre[0], dy = p[1] - centre[1], dz = p[2] - centre[2];
    const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
    return l == 0.0 || l < grains[g].bounding_m * grains[g].shape(dx / l, dy / l, dz / l);
  };
  auto overlap = [&](std::size_t a, const Vec& ca, const Placed& b) {
    const double dx = ca[0] - b.c[0], dy = ca[1] - b.c[1], dz = ca[2] - b.c[2];
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (d >= grains[a].bounding_m + grains[b.grain].bounding_m) return false;
    if (d < inscribed[a] + inscribed[b.grain]) return true;
    for (const Vec& s : surface[a])
      if (inside(b.grain, b.c, {ca[0] + s[0], ca[1] + s[1], ca[2] + s[2]})) return true;
    for (const Vec& s : surface[b.grain])
      if (inside(a, ca, {b.c[0] + s[0], b.c[1] + s[1], b.c[2] + s[2]})) return true;
    return false;
  };
  std::vector<std::size_t> order(grains.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return grains[a].bounding_m > grains[b].bounding_m; });
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Placed> placed;
  std::vector<std::array<double, 3>> out(grains.size());
  for (const std::size_t g : order) {
    const double R = grains[g].bounding_m;
    const double reach = cyl.radius_m - R;
    if (!(reach > 0) || !(cyl.top_m - cyl.bottom_m > 2 * R)) {
      throw InputError(fmt::format("phantom: grain {} ({:.2f} mm across its bounding sphere) does not fit in the specimen; use smaller "
                                   "grains or a larger stack",
                                   g, 2e3 * R));
    }
    bool done = false;
    for (int t = 0; t < tries && !done; ++t) {
      const double rr = reach * std::sqrt(u(rng)), phi = 2.0 * std::numbers::pi * u(rng);
      const Vec c{cyl.x_m + rr * std::cos(phi), cyl.y_m + rr * std::sin(phi), cyl.bottom_m + R + (cyl.top_m - cyl.bottom_m - 2 * R) * u(rng)};
      if (std::none_of(placed.begin(), placed.end(), [&](const Placed& p) { return overlap(g, c, p); })) {
        placed.push_back({c, g});
        out[g] = c;
        done = true;
      }
    }
    if (!done) {
      throw InputError(fmt::format("phantom: placed {} of {} grains; grain {} ({:.2f} mm bounding radius) found no free place in {} tries: "
                                   "ask for fewer or smaller grains",
                                   placed.size(), grains.size(), g, 1e3 * R, tries));
    }
  }
  return out;
}

}  // namespace pavetwin::imaging
