// Rigid walls the particles touch: infinite planes, the inner wall of a cylinder (a mould) and the
// outer surface of a finite drum (a roller). Walls move with a prescribed velocity and rotation, or,
// for planes, under force control: a servo that moves the plane along its normal to hold a force
// (a pressure times an area). Forces and torques from the particles are recorded on every wall.
// Triangle-mesh (STL) walls are not supported yet (docs/dem.md).
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include "dem/vec.h"

namespace pavetwin::dem {

enum class WallShape { plane, cylinder, drum };

struct Wall {
  std::string name;
  WallShape shape = WallShape::plane;
  std::uint16_t material = 0;
  Vec3 point = Vec3::Zero();   // plane: a point on it; cylinder, drum: the centre on the axis [m]
  Vec3 axis = Vec3::UnitZ();   // plane: unit normal towards the particles; cylinder, drum: unit axis
  double radius_m = 0.0;       // cylinder, drum
  double half_length_m = std::numeric_limits<double>::infinity();  // extent along the axis from `point`

  Vec3 velocity = Vec3::Zero();  // translation of `point` [m/s]
  Vec3 omega = Vec3::Zero();     // rotation about `point` [rad/s]

  // Force control (planes): the plane moves along `axis` at v = gain (F_target - F) clamped to
  // max speed, where F is the particles' push on it along -axis.
  bool servo = false;
  double servo_target_N = 0.0;
  double servo_gain_m_per_Ns = 0.0;
  double servo_max_speed_m_s = 0.0;

  // Recorded each step: total force and torque (about `point`) that the particles exert on it.
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};

// Geometry of a sphere touching a wall.
struct WallTouch {
  double overlap_m = 0.0;
  Vec3 normal = Vec3::UnitZ();   // unit, from the sphere's centre towards the wall
  Vec3 point = Vec3::Zero();     // contact point on the wall [m]
};

// True (and `out` filled) when a sphere at `x` of radius `r` reaches the wall within `range`
// (range > 0 finds near contacts for neighbour lists; 0 finds touching ones).
inline bool touch_wall(const Wall& w, const Vec3& x, double r, double range, WallTouch& out) {
  switch (w.shape) {
    case WallShape::plane: {
      const double dist = (x - w.point).dot(w.axis);
      out.overlap_m = r - dist;
      out.normal = -w.axis;
      out.point = x - dist * w.axis;
      return out.overlap_m > -range;
    }
    case WallShape::cylinder:
    case WallShape::drum: {
      const Vec3 rel = x - w.point;
      const double axial = rel.dot(w.axis);
      if (std::abs(axial) > w.half_length_m) return false;
      const Vec3 radial = rel - axial * w.axis;
      const double rho = radial.norm();
      if (rho <= 0.0) return false;
      const Vec3 unit = radial / rho;
      if (w.shape == WallShape::cylinder) {
        out.overlap_m = r - (w.radius_m - rho);
        out.normal = unit;
      } else {
        out.overlap_m = r - (rho - w.radius_m);
        out.normal = -unit;
      }
      out.point = w.point + axial * w.axis + w.radius_m * unit;
      return out.overlap_m > -range;
    }
  }
  return false;
}

// Velocity of the wall's material at a point [m/s].
inline Vec3 wall_velocity_at(const Wall& w, const Vec3& p) { return w.velocity + w.omega.cross(p - w.point); }

// Moves a wall by one step: translation, rotation of its axis, and the servo's velocity update
// from the force recorded in the step before.
void advance_wall(Wall& w, double dt_s);

}  // namespace pavetwin::dem
