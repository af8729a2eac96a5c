// Wall motion.
#include "dem/walls.h"

#include <algorithm>

namespace pavetwin::dem {

void advance_wall(Wall& w, double dt_s) {
  if (w.servo) {
    const double push = -w.force.dot(w.axis);  // particles push the plane against its normal
    const double error = w.servo_target_N - push;
    const double integral = w.servo_integral_time_s > 0.0 ? w.servo_integral_Ns + error * dt_s : 0.0;
    const double wanted =
        w.servo_gain_m_per_Ns * (error + (w.servo_integral_time_s > 0.0 ? integral / w.servo_integral_time_s : 0.0));
    const double speed = std::clamp(wanted, -w.servo_max_speed_m_s, w.servo_max_speed_m_s);
    if (speed == wanted) w.servo_integral_Ns = integral;
    // A positive error (too little force) moves the plane towards the particles, i.e. along +axis.
    w.velocity = speed * w.axis;
  }
  if (w.floating) {
    // Semi-implicit Euler on the free direction, with the particles' force of the last step.
    const double accel = (w.force.dot(w.float_axis) - w.float_load_N) / w.float_mass_kg;
    w.velocity += (accel * dt_s) * w.float_axis;
  }
  if (w.path) {
    w.velocity = (w.path->at(w.path_time_s + dt_s) - w.path->at(w.path_time_s)) / dt_s;
    w.path_time_s += dt_s;
  }
  w.point += w.velocity * dt_s;
  if (w.gyrating) {
    w.gyration_phase_rad += w.gyration_rate_rad_s * dt_s;
    const Vec3 side = w.gyration_up.cross(w.gyration_ref);
    const Vec3 tilt_dir = std::cos(w.gyration_phase_rad) * w.gyration_ref + std::sin(w.gyration_phase_rad) * side;
    w.axis = std::cos(w.gyration_tilt_rad) * w.gyration_up + std::sin(w.gyration_tilt_rad) * tilt_dir;
    w.omega = w.gyration_rate_rad_s * (w.gyration_up - w.axis);
    return;
  }
  const double angle = w.omega.norm() * dt_s;
  if (angle > 0.0) {
    const Eigen::AngleAxisd rot(angle, w.omega.normalized());
    w.axis = (rot * w.axis).normalized();
  }
}

}  // namespace pavetwin::dem
