// Loose samples: random non-overlapping insertion of spheres into a box or an upright cylinder,
// then settling under gravity until the kinetic energy falls below a threshold.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/system.h"

namespace pavetwin::dem {

struct InsertionRegion {
  enum class Shape { box, cylinder } shape = Shape::box;
  Vec3 lo = Vec3::Zero();   // box corners; cylinder: lo.z() and hi.z() bound the height
  Vec3 hi = Vec3::Zero();
  Vec3 centre = Vec3::Zero();  // cylinder axis (vertical) through centre
  double radius_m = 0.0;
};

// Places spheres of the given radii (largest first) at random non-overlapping positions inside the
// region, each at least its radius from the region's boundary, using a hash grid. Returns centres in
// the order of `radii`. Throws InputError when a sphere finds no place in `attempts` tries (the
// region is too small for a loose packing: make it taller).
std::vector<Vec3> insert_random(const InsertionRegion& region, const std::vector<double>& radii, std::uint64_t seed,
                                int attempts = 2000);

struct SettleOptions {
  double max_time_s = 5.0;
  double min_time_s = 0.0;  // never settled before this (a pour starts at rest)
  // Stop when the mean kinetic energy per particle is below this fraction of m g d of the mean
  // particle (a dimensionless "at rest" measure).
  double kinetic_ratio = 1e-6;
  long long check_every = 200;
};

struct SettleResult {
  double time_s = 0.0;
  double kinetic_ratio = 0.0;
  bool settled = false;
};

// Mean kinetic energy per particle over m g d of the mean particle: the dimensionless "at rest"
// measure of settling (0 for an empty system).
double kinetic_ratio(const System& s);
// The same from its sums over the particles (a decomposed run adds them over the ranks): kinetic
// energy [J], mass [kg], diameters [m], the count, and |g| [m/s^2].
double kinetic_ratio(double kinetic_J, double mass_kg, double diameters_m, double count, double gravity_m_s2);

// Runs the system until settled (or max time, or a cancellation request).
SettleResult settle(System& s, const SettleOptions& options);

}  // namespace pavetwin::dem
