// Rigid walls the particles touch: infinite planes, the inner wall of a cylinder (a mould) and the
// outer surface of a finite drum (a roller, with flat ends and rims). Walls move with a prescribed velocity and rotation, or
// - for planes, under force control: a servo that moves the plane along its normal to hold a force
//   (a pressure times an area), the gyratory compactor's ram;
// - for cylinders, gyrating: the axis tilted from the vertical by a fixed angle, the tilt's direction
//   turning about the vertical without spin (the gyratory mould, PHYSICS.md §7);
// - for any wall, floating: free to move along one direction as a body of given mass under a load and
//   the particles' push (the roller drum under its weight).
// Forces and torques from the particles are recorded on every wall.
// Triangle-mesh (STL) walls are not supported yet (docs/dem.md).
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "dem/time_function.h"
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

  // Force control (planes): the plane moves along `axis` at v = gain (e + integral(e dt) / T_i)
  // clamped to max speed, where e = F_target - F and F is the particles' push on it along -axis.
  // T_i = 0 is a proportional servo (it lags by v / gain while the sample yields); with T_i the
  // error's mean goes to zero (the integral stops while the speed is clamped: no wind-up).
  bool servo = false;
  double servo_target_N = 0.0;
  double servo_gain_m_per_Ns = 0.0;
  double servo_max_speed_m_s = 0.0;
  double servo_integral_time_s = 0.0;
  double servo_integral_Ns = 0.0;

  // Gyration (cylinders): axis = cos(tilt) up + sin(tilt) (cos(phase) ref + sin(phase) up x ref),
  // phase advancing at `gyration_rate_rad_s`; the mould turns with omega = rate (up - axis), the
  // rotation that carries the axis round without spinning the mould about it.
  bool gyrating = false;
  Vec3 gyration_up = Vec3::UnitZ();
  Vec3 gyration_ref = Vec3::UnitX();   // unit, normal to up: the tilt's direction at phase 0
  double gyration_tilt_rad = 0.0;
  double gyration_rate_rad_s = 0.0;
  double gyration_phase_rad = 0.0;      // cumulative (2 pi per gyration)

  // Floating: the velocity along `float_axis` (unit) follows m dv/dt = F_particles . axis - load.
  bool floating = false;
  Vec3 float_axis = Vec3::UnitZ();
  double float_mass_kg = 0.0;
  double float_load_N = 0.0;            // pushes along -float_axis (a weight: m g)

  // Prescribed path: `point` follows the function's offset from where the path started (a sine or a
  // table), the velocity of each step the offset's change over it; path_time_s is the time along it.
  std::shared_ptr<const TimeFunction> path;
  double path_time_s = 0.0;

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
      const Vec3 radial = rel - axial * w.axis;
      const double rho2 = radial.squaredNorm();
      // Inside a mould, clear of its face (the common case): no square root.
      const double clear = w.radius_m - r - range;
      if (w.shape == WallShape::cylinder && clear > 0.0 && rho2 < clear * clear) return false;
      const double rho = std::sqrt(rho2);
      if (rho <= 0.0) return false;
      const Vec3 unit = radial / rho;
      const double beyond = std::abs(axial) - w.half_length_m;  // > 0: past an end of the wall
      if (beyond > 0.0) {
        // A mould is open at its ends; a drum is a solid of finite width: its flat end faces and
        // their rims push spheres beside it (the roller slice's edges).
        if (w.shape == WallShape::cylinder || beyond >= r + range) return false;
        const Vec3 end_centre = w.point + std::copysign(w.half_length_m, axial) * w.axis;
        if (rho <= w.radius_m) {
          out.overlap_m = r - beyond;
          out.normal = std::copysign(1.0, -axial) * w.axis;
          out.point = end_centre + radial;
        } else {
          const Vec3 rim = end_centre + w.radius_m * unit;
          const Vec3 to_rim = rim - x;
          const double d = to_rim.norm();
          if (d <= 0.0) return false;
          out.overlap_m = r - d;
          out.normal = to_rim / d;
          out.point = rim;
        }
        return out.overlap_m > -range;
      }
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

// Where a wall is and its size: all that touch_wall reads of it.
struct WallGeometry {
  Vec3 point, axis;
  double radius_m, half_length_m;
  bool operator==(const WallGeometry&) const = default;
};
inline WallGeometry geometry_of(const Wall& w) { return {w.point, w.axis, w.radius_m, w.half_length_m}; }

// How far touch_wall's distances can change between two placements of one rigid wall, for centres
// within `extent_m` of `from.point` [m]; infinite when the size changed. The distances: its overlaps
// up to the sphere's radius (beyond it a centre is inside a drum's solid) and a centre's axial
// distance past a wall's end. The move is a rigid one, y -> to.point + Q (y - from.point), with Q the
// least rotation taking from.axis to to.axis (a plane's normal, a cylinder's axis: each shape is
// symmetric about the rest). Distances are unchanged when centre and wall move together, and change
// by at most the centre's displacement otherwise (they are 1-Lipschitz). So a centre at x sees the
// moved wall as it saw the first one from Q^T (x - to.point) + from.point, which lies within
// |to.point - from.point| + |I - Q| |x - from.point| of x, where |I - Q| = 2 sin(angle / 2) =
// |to.axis - from.axis|.
inline double geometry_shift_bound_m(const WallGeometry& from, const WallGeometry& to, double extent_m) {
  if (from == to) return 0.0;
  if (from.radius_m != to.radius_m || from.half_length_m != to.half_length_m) return std::numeric_limits<double>::infinity();
  return (to.point - from.point).norm() + (to.axis - from.axis).norm() * extent_m;
}

// Velocity of the wall's material at a point [m/s].
inline Vec3 wall_velocity_at(const Wall& w, const Vec3& p) { return w.velocity + w.omega.cross(p - w.point); }

// Moves a wall by one step: translation, rotation of its axis, and the servo's velocity update
// from the force recorded in the step before.
void advance_wall(Wall& w, double dt_s);

}  // namespace pavetwin::dem
