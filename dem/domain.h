// Spatial domain decomposition over MPI (the PAVETWIN_MPI build), as LIGGGHTS and LAMMPS do it: the
// bed is cut into one box per rank, slabs or a grid chosen from its extent (dem/domain_grid.h), at
// quantiles of the particles' estimated work (recut when a rank holds more than 5 % above the mean).
// Each rank's System integrates the particles in its box; around them it keeps ghosts, copies of the
// particles of other ranks within the ghost width (twice the largest radius plus the Verlet skin,
// plus a radius of bond stretch with the EVCM). Per step the ghosts' positions, velocities and spins
// travel from their owners (72 bytes a ghost); at each neighbour-list rebuild (agreed by all ranks)
// particles that left their box move to their new owner with their wall histories and their pairs'
// histories (tangential springs, Burgers bond states), and the ghosts are chosen afresh. A pair
// across ranks is computed on both from identical copies in the same orientation (ghosts from lower
// ranks sit before a rank's own particles, those from higher ranks after), so the ranks' halves of
// its force are exact opposites and its histories agree without being sent back. Walls are
// replicated: their forces are summed over the ranks in rank order, so a servo ram or a floating drum
// moves identically everywhere.
// One rank runs the System without a halo: bit for bit the build without MPI.
// Energy terms: a pair across ranks counts on the owner of its first particle, a wall's work on each
// rank for its own particles' share, so the ranks' terms add up to the scene's.
// Clumps: a body goes with the rank whose box holds its centre, all its member spheres among that
// rank's own particles (the ghost width grows by the largest member offset); at a rebuild bodies that
// changed box travel with their members, named by their stable ids. Other ranks see members as free
// ghost spheres: their forces from the pair's other side are not needed there, as with any ghost.
// A watched pair (output.pair) is read on the rank that owns its first particle.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <mpi.h>

#include "dem/binary_io.h"
#include "dem/domain_grid.h"
#include "dem/portable_state.h"
#include "dem/system.h"

namespace pavetwin::dem {

class Domain final : public Halo {
 public:
  // Every rank passes the whole bed (the same on each) with its clumps (which all.clump indexes);
  // each builds its System from its box. `boxes` px, py, pz (their product the rank count) overrides
  // the layout chosen from the bed's extent (benchmarks compare layouts with it). InputError for more
  // ranks than particles, a layout of another rank count, or what the decomposition does not split.
  Domain(MPI_Comm comm, ContactModel model, const Particles& all, std::vector<Wall> walls, SystemOptions options,
         const Clumps& clumps = {}, const std::array<int, 3>& boxes = {0, 0, 0});
  Domain(const Domain&) = delete;
  Domain& operator=(const Domain&) = delete;

  System& system() { return *system_; }
  const System& system() const { return *system_; }
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  const DomainGrid& grid() const { return grid_; }
  double ghost_width_m() const { return ghost_width_m_; }
  // Every rank's own particles, sorted by stable id, on every rank (collective).
  Particles gather() const;
  // A checkpoint that any rank count reads (collective; the bytes on rank 0, empty on the others):
  // dem/portable_state.h, continued to rounding, not bit for bit.
  std::string save_state() const;
  // A domain from such bytes (every rank passes the same) with the scene's model, walls (their state
  // replaced by the checkpoint's) and options; InputError naming `name` for bytes of another scene.
  static std::unique_ptr<Domain> restore(MPI_Comm comm, ContactModel model, std::string_view bytes, std::vector<Wall> walls,
                                         SystemOptions options, const std::string& name);
  // The same from a checkpoint's state of either form (dem/checkpoint.h): one process's
  // System::save_state of the scene's bed `bed` (with its clumps) is read into that System and made
  // portable first.
  static std::unique_ptr<Domain> restore(MPI_Comm comm, const ContactModel& model, const Particles& bed, const Clumps& clumps,
                                         std::string_view state, bool portable, std::vector<Wall> walls, SystemOptions options,
                                         const std::string& name);
  // Own particles over all ranks (collective).
  std::size_t particle_count() const;
  // Particles handed from one rank to another so far, over all ranks (collective).
  long long handed_over() const;
  // What the exchanges cost so far, summed over the ranks (collective): bytes sent by the ghosts'
  // refreshes and by the rebuilds' hand-overs (ghosts and migrants), their counts, and the seconds the
  // ranks spent in those exchanges and the wall sums (waiting for the slowest rank included).
  struct Traffic {
    double refresh_bytes = 0.0, handover_bytes = 0.0, exchange_s = 0.0;
    long long refreshes = 0, redistributions = 0;
  };
  Traffic traffic() const;

  // Halo (called by the System).
  unsigned any(unsigned flags) override;
  void refresh(System& s) override;
  void redistribute(System& s) override;
  unsigned sum_walls(std::vector<Wall>& walls, unsigned flags) override;

 private:
  void recut(const System& s);
  // The rank whose box holds own particle i: its clump's centre for a member, its own otherwise.
  int owner_of(const System& s, std::size_t i) const;
  void pack(BinaryWriter& w, const Particles& p, std::size_t i) const { pack_particle(w, p, i, layout_); }
  void unpack(BinaryReader& r, Particles& p) const { unpack_particle(r, p, layout_); }
  // Sends each rank its writer's bytes; returns what each rank sent here, in rank order (recv_ holds them).
  void exchange(std::vector<std::string_view>& from);

  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  double ghost_width_m_ = 0.0;
  DomainGrid grid_;  // one box per rank
  ParticleLayout layout_;  // what a particle record holds
  double morton_cell_m_ = 0.0;
  long long handed_over_ = 0;  // by this rank
  Traffic traffic_;            // this rank's
  std::unique_ptr<System> system_;
  // Exchange buffers, kept between rebuilds.
  std::vector<BinaryWriter> send_;
  std::string send_all_, recv_;
  std::vector<int> send_count_, send_displ_, recv_count_, recv_displ_;
  // The rebuild's scratch: histories, migrants by id, the new own set and its wall rows.
  std::vector<System::PairHistory> histories_;
  std::vector<std::pair<std::int64_t, int>> migrant_to_;
  std::vector<std::vector<std::uint32_t>> pairs_to_;  // per rank: the histories going with its migrants
  std::vector<BinaryWriter> framed_;                   // per rank: migrants and histories in one message
  std::vector<std::string_view> from_;                 // per rank: what it sent here
  std::vector<double> work_;                           // per rank: the estimated work (the recut's check)
  std::vector<int> counts_;                            // per rank: own particles
  std::vector<int> recut_doubles_, recut_displ_;        // the recut's gathers: doubles per rank, offsets
  std::vector<Vec3> recut_x_;                           // and every rank's centres
  std::vector<double> recut_own_work_, recut_work_;     // this rank's particles' work, and every rank's
  Particles own_, next_;
  Clumps own_clumps_, next_clumps_;         // the bodies staying or arriving, and those by id
  std::vector<BinaryWriter> bodies_to_;     // per rank: the bodies leaving for it
  std::vector<Vec3> own_shear_, next_shear_;
  std::vector<BondState> own_bonds_, next_bonds_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint64_t> code_;
  // The ghosts' refresh: own slots each rank gets (in order), and the counts of doubles each way.
  std::vector<std::vector<std::uint32_t>> ghost_slots_;
  std::vector<double> refresh_send_, refresh_recv_;
  std::vector<double> wall_mine_, wall_every_;  // the wall sums' buffers
  std::vector<int> refresh_send_count_, refresh_send_displ_, refresh_recv_count_, refresh_recv_displ_;
};

}  // namespace pavetwin::dem
