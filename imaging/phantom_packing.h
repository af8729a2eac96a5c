// Random sequential addition of star-shaped grains for phantom scans: each grain (largest first) is
// tried at uniform random centres inside a cylinder, fully inside it by its bounding radius, and kept
// where its shape overlaps no grain placed before. Bounding spheres may overlap (irregular grains
// nest); the shapes may not: two grains whose bounding spheres meet are tested on 400 points of each
// one's surface against the other's radial function (a point inside the other is an overlap), after a
// quick accept (bounding spheres apart) and a quick reject (inscribed spheres overlapping).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace pavetwin::imaging {

struct StarGrain {
  double bounding_m;  // the largest radius
  // The radius along a unit direction as a fraction of bounding_m, in (0, 1].
  std::function<double(double, double, double)> shape;
};

struct PackingCylinder {
  double x_m, y_m, radius_m, bottom_m, top_m;
};

// Centres [m] in the grains' order. Throws InputError naming the grain that found no place in
// `tries` attempts, with the fix.
std::vector<std::array<double, 3>> pack_star_grains(const std::vector<StarGrain>& grains, const PackingCylinder& cylinder,
                                                     std::uint64_t seed, int tries = 5000);

}  // namespace pavetwin::imaging
