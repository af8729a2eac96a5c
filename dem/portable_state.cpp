// The portable state's records and its reading and writing (dem/portable_state.h).
#include "dem/portable_state.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "common/errors.h"
#include "dem/state_io.h"

namespace pavetwin::dem {
namespace {

// Version 2 adds the energy terms summed over time after the walls; version 3 the clumps (a layout
// flag, the members' body ids and offsets, and the bodies after the pairs).
constexpr std::uint32_t kPortableStateVersion = 3;

}  // namespace

ParticleLayout ParticleLayout::of(const ContactModel& model, const Particles& p, const std::vector<Wall>& walls) {
  ParticleLayout l;
  l.core = !p.core_radius.empty();
  l.weight_mass = !p.weight_mass.empty();
  l.load = !p.load.empty();
  l.clumps = p.has_clumps();
  l.walls = walls.size();
  l.wall_shear = !walls.empty() && model.any_tangential();
  l.wall_bonds = !walls.empty() && System::bonds_to_walls(model, p.material, walls);
  return l;
}

void pack_particle(BinaryWriter& w, const Particles& p, std::size_t i, const ParticleLayout& layout, const Clumps* bodies) {
  w.put(p.x[i]);
  w.put(p.v[i]);
  w.put(p.omega[i]);
  w.put(p.force[i]);
  w.put(p.torque[i]);
  w.put(p.radius[i]);
  w.put(p.mass[i]);
  w.put(p.inv_mass[i]);
  w.put(p.inv_inertia[i]);
  w.put(p.material[i]);
  w.put(p.id[i]);
  if (layout.core) w.put(p.core_radius[i]);
  if (layout.weight_mass) w.put(p.weight_mass[i]);
  if (layout.load) w.put(p.load[i]);
  if (layout.clumps) {
    const std::int32_t c = p.clump[i];
    w.put<std::int64_t>(bodies != nullptr ? bodies->id_of(c) : -1);
    w.put(p.body_offset[i]);
  }
}

void unpack_particle(BinaryReader& r, Particles& p, const ParticleLayout& layout) {
  p.x.push_back(r.get<Vec3>());
  p.v.push_back(r.get<Vec3>());
  p.omega.push_back(r.get<Vec3>());
  p.force.push_back(r.get<Vec3>());
  p.torque.push_back(r.get<Vec3>());
  p.radius.push_back(r.get<double>());
  p.mass.push_back(r.get<double>());
  p.inv_mass.push_back(r.get<double>());
  p.inv_inertia.push_back(r.get<double>());
  p.material.push_back(r.get<std::uint16_t>());
  p.id.push_back(r.get<std::int64_t>());
  if (layout.core) p.core_radius.push_back(r.get<double>());
  if (layout.weight_mass) p.weight_mass.push_back(r.get<double>());
  if (layout.load) p.load.push_back(r.get<std::int32_t>());
  if (layout.clumps) {
    const auto body = r.get<std::int64_t>();
    if (body < -1 || body > std::numeric_limits<std::int32_t>::max()) throw InputError(fmt::format("a sphere of clump {}: not a clump id", body));
    p.clump.push_back(static_cast<std::int32_t>(body));
    p.body_offset.push_back(r.get<Vec3>());
  }
}

void put_body(BinaryWriter& w, const Clumps& c, std::size_t k) {
  w.put(c.x[k]);
  w.put(c.v[k]);
  for (const double q : {c.q[k].w(), c.q[k].x(), c.q[k].y(), c.q[k].z()}) w.put(q);
  w.put(c.L[k]);
  w.put(c.force[k]);
  w.put(c.torque[k]);
  w.put(c.mass[k]);
  w.put(c.inertia[k]);
  w.put(c.id[k]);
}

void get_body(BinaryReader& r, Clumps& c) {
  c.x.push_back(r.get<Vec3>());
  c.v.push_back(r.get<Vec3>());
  double q[4];
  for (double& v : q) v = r.get<double>();
  c.q.emplace_back(q[0], q[1], q[2], q[3]);
  c.L.push_back(r.get<Vec3>());
  c.force.push_back(r.get<Vec3>());
  c.torque.push_back(r.get<Vec3>());
  c.mass.push_back(r.get<double>());
  c.inertia.push_back(r.get<Vec3>());
  c.id.push_back(r.get<std::int64_t>());
}

void sort_bodies(const Clumps& bodies, Clumps& sorted, Particles& p, const char* what, std::vector<std::uint32_t>& order) {
  order.resize(bodies.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return bodies.id[a] < bodies.id[b]; });
  sorted.clear();
  for (const std::uint32_t c : order) sorted.append(bodies, c);
  for (auto& c : p.clump) {
    if (c >= 0) c = static_cast<std::int32_t>(sorted.index_of(c, what));
  }
}

void put_particle_with_walls(BinaryWriter& w, const System& s, std::size_t i, const ParticleLayout& layout) {
  pack_particle(w, s.particles(), i, layout, &s.clumps());
  for (const Vec3& v : s.wall_shear_of(i)) w.put(v);
  for (const BondState& b : s.wall_bonds_of(i)) put_bond(w, b);
}

void get_particle_with_walls(BinaryReader& r, Particles& p, std::vector<Vec3>& shear, std::vector<BondState>& bonds,
                             const ParticleLayout& layout) {
  unpack_particle(r, p, layout);
  for (std::size_t w = 0; w < layout.shear_rows(); ++w) shear.push_back(r.get<Vec3>());
  for (std::size_t w = 0; w < layout.bond_rows(); ++w) bonds.push_back(get_bond(r));
}

void put_pair_history(BinaryWriter& w, const System::PairHistory& h) {
  w.put(h.first);
  w.put(h.second);
  w.put(h.shear);
  put_bond(w, h.bond);
}

System::PairHistory get_pair_history(BinaryReader& r) {
  System::PairHistory h;
  h.first = r.get<std::int64_t>();
  h.second = r.get<std::int64_t>();
  h.shear = r.get<Vec3>();
  h.bond = get_bond(r);
  return h;
}

std::vector<std::uint32_t> by_id(const Particles& p) {
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
  return order;
}

StateParts own_state_parts(const System& s, const ParticleLayout& layout) {
  BinaryWriter parts, pairs, bodies;
  for (std::size_t i = s.owned_begin(); i < s.owned_end(); ++i) put_particle_with_walls(parts, s, i, layout);
  std::vector<System::PairHistory> histories;
  s.export_history(histories);
  for (const System::PairHistory& h : histories) put_pair_history(pairs, h);
  // Every body a System holds is its own (a clump goes with the rank of its centre).
  for (std::size_t c = 0; c < s.clumps().size(); ++c) put_body(bodies, s.clumps(), c);
  return {parts.bytes(), pairs.bytes(), bodies.bytes()};
}

std::string portable_state(const System& s, const ParticleLayout& layout, const StateParts& parts, const EnergyBalance& accumulated) {
  BinaryWriter w;
  w.put(kPortableStateVersion);
  w.put(time_step_at(s.options(), s.time_s()));  // the step the run takes next
  w.put(s.time_s());
  w.put(s.step_count());
  for (const bool f : {layout.core, layout.weight_mass, layout.load, layout.wall_shear, layout.wall_bonds, layout.clumps}) w.put(f);
  w.put<std::uint64_t>(s.walls().size());
  for (const Wall& wall : s.walls()) put_wall_state(w, wall);
  EnergyBalance e = accumulated;
  for (const double* v : e.accumulated()) w.put(*v);
  w.put(parts.particles);
  w.put(parts.pairs);
  w.put(parts.bodies);
  return w.bytes();
}

std::string portable_state(const System& s) {
  const ParticleLayout layout = ParticleLayout::of(s.model(), s.particles(), s.walls());
  return portable_state(s, layout, own_state_parts(s, layout), s.accumulated_energy());
}

PortableState read_portable_state(std::string_view bytes, std::vector<Wall> walls, const SystemOptions& options,
                                  const std::string& name) {
  BinaryReader r(bytes, name);
  const auto version = r.get<std::uint32_t>();
  if (version < 1 || version > kPortableStateVersion) {
    throw InputError(fmt::format("{}: a portable checkpoint of another version; delete it to start over", name));
  }
  const double dt = r.get<double>();
  PortableState st;
  st.time_s = r.get<double>();
  st.step = r.get<long long>();
  ParticleLayout layout;
  for (bool* f : {&layout.core, &layout.weight_mass, &layout.load, &layout.wall_shear, &layout.wall_bonds}) *f = r.get<bool>();
  if (version >= 3) layout.clumps = r.get<bool>();
  layout.walls = walls.size();
  if (r.get<std::uint64_t>() != walls.size()) {
    throw InputError(fmt::format("{}: checkpoint of another scene (its walls); delete it or use the scene it was written for", name));
  }
  check_checkpoint_step(dt, time_step_at(options, st.time_s), options.accept_other_step, name);
  for (Wall& wall : walls) get_wall_state(r, wall);
  st.walls = std::move(walls);
  if (version >= 2) {
    for (double* v : st.accumulated.accumulated()) *v = r.get<double>();
  }
  Particles unsorted;
  std::vector<Vec3> shear;
  std::vector<BondState> bonds;
  {
    BinaryReader pr(r.get_view(), name);
    while (!pr.done()) get_particle_with_walls(pr, unsorted, shear, bonds, layout);
  }
  const std::size_t ns = layout.shear_rows(), nb = layout.bond_rows();
  for (const auto i : by_id(unsorted)) {
    st.particles.append(unsorted, i);
    st.wall_shear.insert(st.wall_shear.end(), shear.begin() + i * ns, shear.begin() + (i + 1) * ns);
    st.wall_bonds.insert(st.wall_bonds.end(), bonds.begin() + i * nb, bonds.begin() + (i + 1) * nb);
  }
  {
    BinaryReader hr(r.get_view(), name);
    while (!hr.done()) st.histories.push_back(get_pair_history(hr));
  }
  if (version >= 3) {
    BinaryReader br(r.get_view(), name);
    Clumps unsorted_bodies;
    while (!br.done()) get_body(br, unsorted_bodies);
    sort_bodies(unsorted_bodies, st.clumps, st.particles, name.c_str());
  }
  if (!r.done()) throw InputError(fmt::format("{}: a portable checkpoint with trailing bytes; delete it to start over", name));
  return st;
}

void apply_portable_state(System& s, const PortableState& st, bool carries_energy) {
  // The System was built from the saved bed, its forces computed afresh; the saved forces, wall rows,
  // histories and clock replace them, so the next step continues the saved one.
  const Particles& saved = st.particles;
  const std::size_t ns = saved.size() > 0 ? st.wall_shear.size() / saved.size() : 0;
  const std::size_t nb = saved.size() > 0 ? st.wall_bonds.size() / saved.size() : 0;
  Particles next;
  std::vector<Vec3> shear;
  std::vector<BondState> bonds;
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    const auto at = std::lower_bound(saved.id.begin(), saved.id.end(), s.particles().id[i]);
    const auto k = static_cast<std::size_t>(at - saved.id.begin());
    next.append(saved, k);
    shear.insert(shear.end(), st.wall_shear.begin() + k * ns, st.wall_shear.begin() + (k + 1) * ns);
    bonds.insert(bonds.end(), st.wall_bonds.begin() + k * nb, st.wall_bonds.begin() + (k + 1) * nb);
  }
  // Members keep the System's own membership (its clump indices); its bodies take the saved state.
  if (next.has_clumps()) next.clump = s.particles().clump;
  Clumps bodies;
  for (std::size_t c = 0; c < s.clumps().size(); ++c) bodies.append(st.clumps, st.clumps.index_of(s.clumps().id[c], "a portable checkpoint"));
  std::vector<System::PairHistory> histories = st.histories;
  const std::size_t n = next.size();
  s.adopt(next, s.owned_begin(), n - s.owned_end(), histories, shear, bonds, &bodies);
  s.resume_at(st.time_s, st.step);
  if (carries_energy) s.resume_energy(st.accumulated);
  for (std::size_t w = 0; w < s.walls().size(); ++w) {
    s.walls()[w].force = st.walls[w].force;
    s.walls()[w].torque = st.walls[w].torque;
  }
}

}  // namespace pavetwin::dem
