// The dynamic state of EVCM bonds and of walls, field by field through the binary writer and reader
// (checkpoints, and a domain's hand-over and checkpoints across ranks): no padding bytes travel.
#pragma once

#include <cmath>

#include "dem/binary_io.h"
#include "dem/laws/evcm.h"
#include "dem/walls.h"

namespace pavetwin::dem {

// Whether a checkpoint's time step is the scene's: the same scene gives the same step up to the
// last bits, which a build for another CPU (-march=native: fused multiply-adds) computes differently.
// The run goes on with this build's step; a real change of the scene moves it far more than 1e-12.
inline bool same_time_step(double checkpoint_dt_s, double scene_dt_s) {
  return std::abs(checkpoint_dt_s - scene_dt_s) <= 1e-12 * std::abs(scene_dt_s);
}

// Refuses a checkpoint written at another time step than the scene's (InputError naming `name` and
// the fix), unless `accept` (SystemOptions::accept_other_step): then it warns that the run goes on at
// the scene's step.
void check_checkpoint_step(double checkpoint_dt_s, double scene_dt_s, bool accept, const std::string& name);

inline void put_bond(BinaryWriter& w, const BondState& b) {
  w.put(b.bonded);
  w.put(b.broken);
  for (const double v : {b.length_m, b.Fn, b.ukn, b.Mt, b.ukt, b.core_twist}) w.put(v);
  for (const Vec3& v : {b.normal, b.Fs, b.uks, b.Mb, b.ukb, b.core_shear, b.core_bend}) w.put(v);
}

inline BondState get_bond(BinaryReader& r) {
  BondState b;
  b.bonded = r.get<std::uint8_t>();
  b.broken = r.get<std::uint8_t>();
  for (double* v : {&b.length_m, &b.Fn, &b.ukn, &b.Mt, &b.ukt, &b.core_twist}) *v = r.get<double>();
  for (Vec3* v : {&b.normal, &b.Fs, &b.uks, &b.Mb, &b.ukb, &b.core_shear, &b.core_bend}) *v = r.get<Vec3>();
  return b;
}

// What moves or is integrated of a wall (its shape, material, name and path function come from the scene).
inline void put_wall_state(BinaryWriter& w, const Wall& wall) {
  w.put(wall.point);
  w.put(wall.axis);
  w.put(wall.velocity);
  w.put(wall.omega);
  w.put(wall.servo);
  w.put(wall.servo_target_N);
  w.put(wall.servo_gain_m_per_Ns);
  w.put(wall.servo_max_speed_m_s);
  w.put(wall.servo_integral_time_s);
  w.put(wall.servo_integral_Ns);
  w.put(wall.force);
  w.put(wall.torque);
  w.put(wall.gyrating);
  w.put(wall.gyration_up);
  w.put(wall.gyration_ref);
  for (const double v : {wall.gyration_tilt_rad, wall.gyration_rate_rad_s, wall.gyration_phase_rad}) w.put(v);
  w.put(wall.floating);
  w.put(wall.float_axis);
  w.put(wall.float_mass_kg);
  w.put(wall.float_load_N);
  w.put(wall.path_time_s);
}

inline void get_wall_state(BinaryReader& r, Wall& wall) {
  wall.point = r.get<Vec3>();
  wall.axis = r.get<Vec3>();
  wall.velocity = r.get<Vec3>();
  wall.omega = r.get<Vec3>();
  wall.servo = r.get<bool>();
  wall.servo_target_N = r.get<double>();
  wall.servo_gain_m_per_Ns = r.get<double>();
  wall.servo_max_speed_m_s = r.get<double>();
  wall.servo_integral_time_s = r.get<double>();
  wall.servo_integral_Ns = r.get<double>();
  wall.force = r.get<Vec3>();
  wall.torque = r.get<Vec3>();
  wall.gyrating = r.get<bool>();
  wall.gyration_up = r.get<Vec3>();
  wall.gyration_ref = r.get<Vec3>();
  for (double* v : {&wall.gyration_tilt_rad, &wall.gyration_rate_rad_s, &wall.gyration_phase_rad}) *v = r.get<double>();
  wall.floating = r.get<bool>();
  wall.float_axis = r.get<Vec3>();
  wall.float_mass_kg = r.get<double>();
  wall.float_load_N = r.get<double>();
  wall.path_time_s = r.get<double>();
}

}  // namespace pavetwin::dem
