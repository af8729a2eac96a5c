// Analytic grain shapes for controls, tests and benches: the sphere, ellipsoid, cube, octahedron,
// torus, capsule and two-sphere dumbbell with their exact volumes, and two families of irregular grains drawn from a
// seed: smooth star-shaped "rounded" pebbles and convex "crushed" polyhedra (random planes tangent
// to a 1 : 0.8 : 0.6 ellipsoid, like crushed aggregate). Each is voxelised at a chosen number of
// voxels across its largest dimension (a voxel is inside when its centre is), with a margin.
#pragma once

#include <functional>
#include <string>

#include "reconstruct/voxel_grain.h"

namespace pavetwin::reconstruct {

struct Shape {
  std::string name;
  std::function<bool(const Vec3d&)> inside;  // point in shape units, centred near the origin
  Vec3d half_extent{};                       // a box about the origin that holds the shape
  double exact_volume = 0;                   // 0 when there is no closed form
  // For a shape star-shaped about the origin (the rounded and crushed grains): its radius along a
  // unit direction, in shape units; empty otherwise. (A phantom scan draws grains by it.)
  std::function<double(const Vec3d&)> radial;
};

Shape sphere_shape(double radius);
Shape ellipsoid_shape(double a, double b, double c);
Shape cube_shape(double edge);
Shape octahedron_shape(double half_diagonal);                     // |x| + |y| + |z| <= a
Shape torus_shape(double ring_radius, double tube_radius);        // about z
Shape capsule_shape(double radius, double half_length);          // cylinder of 2 half_length with hemispherical caps, along z
Shape dumbbell_shape(double radius, double half_distance);        // two spheres whose centres are 2 half_distance apart, along z
Shape rounded_shape(double radius, unsigned seed);                // smooth star-shaped pebble, mean radius `radius`
Shape crushed_shape(double radius, unsigned seed, int faces = 14);

// A star-shaped shape's largest radius and volume (4 pi / 3) <rho^3>, over a Fibonacci lattice of
// `directions` unit directions (its `radial` must be set).
struct RadialExtent {
  double max_radius;
  double volume;
};
RadialExtent radial_extent(const Shape& s, int directions = 4000);

// Voxelises `s` so that its largest extent spans about `voxels_across` voxels, with `margin` empty
// voxels on every side; the voxel edge is in shape units (times `unit_m` metres per shape unit).
VoxelGrain voxelize(const Shape& s, int voxels_across, int margin = 3, double unit_m = 1.0);

}  // namespace pavetwin::reconstruct
