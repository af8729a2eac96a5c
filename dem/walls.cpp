// Wall motion.
#include "dem/walls.h"

#include <algorithm>

namespace pavetwin::dem {

void advance_wall(Wall& w, double dt_s) {
  if (w.servo) {
    const double push = -w.force.dot(w.axis);  // particles push the plane against its normal
    const double speed = std::clamp(w.servo_gain_m_per_Ns * (w.servo_target_N - push), -w.servo_max_speed_m_s,
                                    w.servo_max_speed_m_s);
    // A positive error (too little force) moves the plane towards the particles, i.e. along +axis.
    w.velocity = speed * w.axis;
  }
  w.point += w.velocity * dt_s;
  const double angle = w.omega.norm() * dt_s;
  if (angle > 0.0) {
    const Eigen::AngleAxisd rot(angle, w.omega.normalized());
    w.axis = (rot * w.axis).normalized();
  }
}

}  // namespace pavetwin::dem
