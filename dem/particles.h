// Spheres in structure-of-arrays form: one array per property, indexed by the particle's current
// slot. Slots change when the engine reorders particles along a space-filling curve; `id` is the
// stable name of a particle (input order). All quantities SI.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/vec.h"

namespace pavetwin::dem {

struct Particles {
  std::vector<Vec3> x;            // centre [m]
  std::vector<Vec3> v;            // velocity [m/s]
  std::vector<Vec3> omega;        // angular velocity [rad/s]
  std::vector<Vec3> force;        // total force of the current step [N]
  std::vector<Vec3> torque;       // total torque of the current step [N m]
  std::vector<double> radius;     // contact radius [m]
  std::vector<double> mass;       // inertial mass [kg]
  std::vector<double> inv_mass;   // [1/kg]
  std::vector<double> inv_inertia;  // 1 / (2/5 m r^2) [1/(kg m^2)]
  std::vector<std::uint16_t> material;
  std::vector<std::int64_t> id;
  // Core radius of coated particles (EVCM: the aggregate inside the mortar coat of radius
  // `radius` = lambda x core); empty when no particle is coated.
  std::vector<double> core_radius;
  // Clump membership; both empty when the scene has no clumps (free spheres cost nothing extra).
  std::vector<std::int32_t> clump;   // index of the clump, -1 for a free sphere
  std::vector<Vec3> body_offset;     // centre in the clump's body frame [m]
  // Gravitational mass [kg] where a speed-up made the inertia differ from it (fines_mass_scale);
  // empty otherwise (the weight is then mass x g).
  std::vector<double> weight_mass;
  // Index of the external load acting on the particle (-1: none); empty when the scene has no loads.
  std::vector<std::int32_t> load;

  std::size_t size() const { return x.size(); }
  // Appends a solid sphere of the given density [kg/m^3]; returns its slot.
  std::size_t add(const Vec3& centre, double radius_m, double density_kg_m3, std::uint16_t material_index,
                  const Vec3& velocity = Vec3::Zero());
  bool has_clumps() const { return !clump.empty(); }
  double core(std::size_t i) const { return core_radius.empty() ? radius[i] : core_radius[i]; }
  double gravity_mass(std::size_t i) const { return weight_mass.empty() ? mass[i] : weight_mass[i]; }
  // Sets the core radius of particle i (creating the array on first use).
  void set_core(std::size_t i, double core_m);
  // Prescribes particle i's motion: it keeps its velocity and angular velocity whatever the forces
  // (inverse mass and inertia 0; at rest it is a fixed sphere). Its mass stays for the outputs.
  void prescribe(std::size_t i) {
    inv_mass[i] = 0.0;
    inv_inertia[i] = 0.0;
  }
  bool prescribed(std::size_t i) const { return inv_mass[i] == 0.0; }
  // Puts particle i under external load k (creating the array on first use).
  void set_load(std::size_t i, std::int32_t k);
  // Appends particle i of `src` with the optional properties `src` has (a domain's hand-over
  // between ranks: every particle appended must come with the same ones).
  void append(const Particles& src, std::size_t i);
  // Empties every array, keeping its capacity.
  void clear();
  // Reorders every array: new slot s holds what old slot order[s] held. The scratch buffers are
  // kept, so repeated reordering does not allocate.
  void permute(const std::vector<std::uint32_t>& order);

 private:
  std::vector<Vec3> scratch_vec_;
  std::vector<double> scratch_double_;
  std::vector<std::uint16_t> scratch_u16_;
  std::vector<std::int64_t> scratch_i64_;
  std::vector<std::int32_t> scratch_i32_;
};

}  // namespace pavetwin::dem
