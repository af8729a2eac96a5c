// A System's state in a form any process count reads (the MPI build's checkpoints, dem/domain.h):
// the clock, the walls' state, every particle with its wall rows and every pair history, keyed by
// stable id, with no neighbour list and no slot order. A run resumed from it builds its own list, so
// it continues the same physics to rounding, not bit for bit (System::save_state is the bit-for-bit
// one-process checkpoint). It holds the energy terms summed over time (of every rank together) and
// the clumps' bodies by id, their member spheres naming their body by its id.
// Also the particle and body records the decomposition hands between ranks (pack_particle /
// unpack_particle, put_body / get_body).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "dem/binary_io.h"
#include "dem/system.h"

namespace pavetwin::dem {

// Which optional particle properties and wall rows a particle record holds (the scene's, the same
// on every rank).
struct ParticleLayout {
  bool core = false, weight_mass = false, load = false, clumps = false;
  std::size_t walls = 0;
  bool wall_shear = false, wall_bonds = false;
  std::size_t shear_rows() const { return wall_shear ? walls : 0; }  // wall rows a particle carries
  std::size_t bond_rows() const { return wall_bonds ? walls : 0; }
  static ParticleLayout of(const ContactModel& model, const Particles& p, const std::vector<Wall>& walls);
};

// With clumps a record names a member's body by its stable id, from `bodies` (the clumps that
// p.clump indexes); without `bodies` every sphere goes as a free one (a ghost: its body stays with
// its owner). The reader puts the body's id in p.clump (the caller maps it to an index).
void pack_particle(BinaryWriter& w, const Particles& p, std::size_t i, const ParticleLayout& layout,
                   const Clumps* bodies = nullptr);
void unpack_particle(BinaryReader& r, Particles& p, const ParticleLayout& layout);
// A clump's body: centre, velocity, orientation, angular momentum, force, torque, mass, inertia, id.
void put_body(BinaryWriter& w, const Clumps& c, std::size_t k);
void get_body(BinaryReader& r, Clumps& c);
// Sorts bodies by id (into `sorted`) and points the members among `p` (whose p.clump hold body ids)
// at their indices there; InputError naming `what` for a member whose body is missing.
void sort_bodies(const Clumps& bodies, Clumps& sorted, Particles& p, const char* what, std::vector<std::uint32_t>& scratch);
inline void sort_bodies(const Clumps& bodies, Clumps& sorted, Particles& p, const char* what) {
  std::vector<std::uint32_t> scratch;
  sort_bodies(bodies, sorted, p, what, scratch);
}
// A System's particle i with its wall rows (tangential springs, bonds), as a rank hands it over and
// a portable state holds it; the reader appends the rows to `shear` and `bonds`.
void put_particle_with_walls(BinaryWriter& w, const System& s, std::size_t i, const ParticleLayout& layout);
void get_particle_with_walls(BinaryReader& r, Particles& p, std::vector<Vec3>& shear, std::vector<BondState>& bonds,
                             const ParticleLayout& layout);
// A pair's contact history (ids, tangential spring, bond state), field by field.
void put_pair_history(BinaryWriter& w, const System::PairHistory& h);
System::PairHistory get_pair_history(BinaryReader& r);
// The slots of `p` in the order of their stable ids.
std::vector<std::uint32_t> by_id(const Particles& p);

// The three parts one process contributes: its own particles with their wall rows, its pairs'
// histories and its clumps' bodies. A decomposed run concatenates every rank's parts (in any order)
// for portable_state().
struct StateParts {
  std::string particles, pairs, bodies;
};
StateParts own_state_parts(const System& s, const ParticleLayout& layout);
// `accumulated`: the energy terms summed over time of every rank (System::accumulated_energy, summed).
std::string portable_state(const System& s, const ParticleLayout& layout, const StateParts& parts, const EnergyBalance& accumulated);
// One process's whole System as a portable state.
std::string portable_state(const System& s);

struct PortableState {
  double time_s = 0.0;
  long long step = 0;
  std::vector<Wall> walls;             // the scene's walls with the saved state
  Particles particles;                 // sorted by id; members' p.clump index `clumps`
  Clumps clumps;                       // sorted by id
  std::vector<Vec3> wall_shear;        // shear_rows() per particle, in that order
  std::vector<BondState> wall_bonds;   // bond_rows() per particle
  std::vector<System::PairHistory> histories;
  EnergyBalance accumulated;           // zero in a state of version 1
};
// Reads such bytes for a scene with these walls and options; InputError naming `name` for bytes of
// another version or scene (or of another time step than time_step_at(options, its time), unless
// options.accept_other_step: check_checkpoint_step).
PortableState read_portable_state(std::string_view bytes, std::vector<Wall> walls, const SystemOptions& options,
                                  const std::string& name);
// Puts a portable state into a System built from its particles (and, decomposed, the ghosts around
// them): their saved forces, wall rows, pair histories, the walls' forces and the clock; with
// `carries_energy` (one process, or one rank of a decomposition) the energy terms summed over time.
void apply_portable_state(System& s, const PortableState& state, bool carries_energy);

}  // namespace pavetwin::dem
