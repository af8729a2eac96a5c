// Sphere storage: adding and reordering.
#include "dem/particles.h"

#include <numbers>

namespace pavetwin::dem {

std::size_t Particles::add(const Vec3& centre, double radius_m, double density_kg_m3, std::uint16_t material_index,
                           const Vec3& velocity) {
  const double m = density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
  x.push_back(centre);
  v.push_back(velocity);
  omega.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(radius_m);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * radius_m * radius_m));
  material.push_back(material_index);
  id.push_back(static_cast<std::int64_t>(id.size()));
  if (!core_radius.empty()) core_radius.push_back(radius_m);
  if (!load.empty()) load.push_back(-1);
  if (has_clumps()) {
    clump.push_back(-1);
    body_offset.push_back(Vec3::Zero());
  }
  return x.size() - 1;
}

void Particles::append(const Particles& src, std::size_t i) {
  x.push_back(src.x[i]);
  v.push_back(src.v[i]);
  omega.push_back(src.omega[i]);
  force.push_back(src.force[i]);
  torque.push_back(src.torque[i]);
  radius.push_back(src.radius[i]);
  mass.push_back(src.mass[i]);
  inv_mass.push_back(src.inv_mass[i]);
  inv_inertia.push_back(src.inv_inertia[i]);
  material.push_back(src.material[i]);
  id.push_back(src.id[i]);
  if (!src.core_radius.empty()) core_radius.push_back(src.core_radius[i]);
  if (!src.weight_mass.empty()) weight_mass.push_back(src.weight_mass[i]);
  if (!src.load.empty()) load.push_back(src.load[i]);
  if (src.has_clumps()) {
    clump.push_back(src.clump[i]);
    body_offset.push_back(src.body_offset[i]);
  }
}

void Particles::clear() {
  for (auto* a : {&x, &v, &omega, &force, &torque, &body_offset}) a->clear();
  for (auto* a : {&radius, &mass, &inv_mass, &inv_inertia, &core_radius, &weight_mass}) a->clear();
  material.clear();
  id.clear();
  clump.clear();
  load.clear();
}

void Particles::set_core(std::size_t i, double core_m) {
  if (core_radius.empty()) core_radius = radius;
  core_radius[i] = core_m;
}

namespace {
template <class T>
void apply(std::vector<T>& a, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  if (a.empty()) return;
  scratch.resize(a.size());
  for (std::size_t s = 0; s < order.size(); ++s) scratch[s] = a[order[s]];
  a.swap(scratch);
}
}  // namespace

void Particles::set_load(std::size_t i, std::int32_t k) {
  if (load.empty()) load.assign(size(), -1);
  load[i] = k;
}

void Particles::permute(const std::vector<std::uint32_t>& order) {
  auto& sv = scratch_vec_;
  auto& sd = scratch_double_;
  apply(x, order, sv);
  apply(v, order, sv);
  apply(omega, order, sv);
  apply(force, order, sv);
  apply(torque, order, sv);
  apply(radius, order, sd);
  apply(mass, order, sd);
  apply(inv_mass, order, sd);
  apply(inv_inertia, order, sd);
  apply(core_radius, order, sd);
  apply(weight_mass, order, sd);
  auto& s16 = scratch_u16_;
  apply(material, order, s16);
  auto& s64 = scratch_i64_;
  apply(id, order, s64);
  auto& s32 = scratch_i32_;
  apply(clump, order, s32);
  apply(load, order, s32);
  apply(body_offset, order, sv);
}

}  // namespace pavetwin::dem
