// Small DEM systems for the tests: two materials (glass-like spheres, steel walls) and helpers.
#pragma once

#include <vector>

#include "dem/contact_model.h"
#include "dem/system.h"

namespace pavetwin::test {

inline dem::Material sphere_material() { return {"glass", 2500.0, 70e9, 0.25}; }
inline dem::Material wall_material() { return {"steel", 7800.0, 200e9, 0.3}; }

// Contact model with material 0 = spheres, 1 = walls, the same spec for both pairs.
inline dem::ContactModel model_with(const dem::InteractionSpec& spec, const dem::Material& spheres = sphere_material()) {
  dem::ContactModel m({spheres, wall_material()});
  m.set(0, 0, dem::make_pair_law(spec, m.materials()[0], m.materials()[0], "test"));
  m.set(0, 1, dem::make_pair_law(spec, m.materials()[0], m.materials()[1], "test"));
  return m;
}

inline dem::InteractionSpec elastic_frictionless() {
  dem::InteractionSpec s;
  s.restitution = 1.0;
  s.tangential = "none";
  return s;
}

// Walls of material 1 bounding [0, L]^3, normals inwards; without the lid when `open_top`.
inline std::vector<dem::Wall> box_walls(double L, bool open_top = false) {
  std::vector<dem::Wall> walls;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      if (open_top && axis == 2 && side == 1) continue;
      dem::Wall w;
      w.material = 1;
      w.axis = dem::Vec3::Zero();
      w.axis[axis] = side == 0 ? 1.0 : -1.0;
      w.point = dem::Vec3::Zero();
      w.point[axis] = side == 0 ? 0.0 : L;
      walls.push_back(w);
    }
  }
  return walls;
}

// Restitution 0.3, friction 0.7 and constant-torque rolling resistance 0.01 (the bench beds' law).
inline dem::InteractionSpec frictional_rolling() {
  dem::InteractionSpec s;
  s.restitution = 0.3;
  s.friction = 0.7;
  s.rolling = "constant_torque";
  s.rolling_friction = 0.01;
  return s;
}

// 800 spheres of 4-4.4 mm on a 9 mm grid filling most of servo_lid_box(0.09) (the allocation tests'
// bed: the lid comes down onto it and keeps pressing it).
inline dem::Particles lid_packing() {
  dem::Particles p;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      for (int k = 0; k < 8; ++k) {
        p.add(dem::Vec3(0.0045 + 0.009 * i, 0.0045 + 0.009 * j, 0.0045 + 0.009 * k), 0.004 + 0.0002 * ((i + j + k) % 3), 2500, 0);
      }
    }
  }
  return p;
}

// box_walls(L) with its lid (walls[5]) under force control: it comes down until the packing pushes
// back with 50 N (a wall that moves under its own total, as the gyratory's ram and the roller's drum).
inline std::vector<dem::Wall> servo_lid_box(double L) {
  std::vector<dem::Wall> walls = box_walls(L);
  dem::Wall& lid = walls[5];
  lid.servo = true;
  lid.servo_target_N = 50.0;
  lid.servo_gain_m_per_Ns = 0.02;
  lid.servo_max_speed_m_s = 1.0;
  return walls;
}

inline dem::SystemOptions options(double dt, bool gravity = false) {
  dem::SystemOptions o;
  o.dt_s = dt;
  o.gravity = gravity ? dem::Vec3(0, 0, -9.81) : dem::Vec3::Zero();
  o.track_energy = true;
  return o;
}

}  // namespace pavetwin::test
