// The DEM system: particles, walls and the contact model, advanced in time by velocity Verlet.
//
// One step: half kick, drift, wall motion, neighbour-list check (rebuild, with Morton reordering
// every few rebuilds), forces, half kick. Each thread owns a range of particles and computes the
// pairs inside it, adding each pair's force into both particles' sums; pairs that cross into a later
// range go through per-pair slots in a pass of their own (system_forces.cpp). Every particle's sum
// keeps one order, so the result depends neither on the number of OpenMP threads nor on where the
// ranges start, and no atomics are needed; wall totals (and energy terms) are summed per fixed block
// of particle slots, the blocks in order, so they do not depend on it either. Contact history
// (tangential springs) lives in the pair table and follows pairs across rebuilds and reorderings; it
// exists only when a law needs it.
// Nothing is allocated in the time loop once the neighbour list has reached its size (the pair
// tables keep headroom, dem/headroom.h).
#pragma once

#include <array>

#include <algorithm>
#include <string>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "dem/clumps.h"
#include "dem/contact_model.h"
#include "dem/halo.h"
#include "dem/neighbor_list.h"
#include "dem/particles.h"
#include "dem/time_function.h"
#include "dem/walls.h"

namespace pavetwin::dem {

// An external force and torque on every particle that names it (Particles::load): constant, or
// scaled by the x component of a time function (a sine or a table of the factor).
struct ExternalLoad {
  Vec3 force_N = Vec3::Zero();
  Vec3 torque_Nm = Vec3::Zero();
  std::optional<TimeFunction> factor;
  double factor_at(double t_s) const { return factor ? factor->at(t_s).x() : 1.0; }
};

struct SystemOptions {
  double dt_s = 0.0;
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  // [m/s^2]
  double skin_m = 0.0;                   // Verlet skin; 0 picks 0.2 x the smallest radius
  int reorder_every_builds = 10;         // Morton reordering every N list builds; 0 never
  bool track_energy = false;             // energy balance terms (costs a little per contact)
  // The threads' first shares of the work (empty: equal) and whether they then follow the threads'
  // measured speeds. The result is the same for any split; tests fix extreme ones to show it.
  std::vector<double> thread_shares;
  bool balance_threads = true;
  // Two particle ids whose pair force System::pair_reading reports (empty: none).
  std::vector<std::int64_t> watched_pair;
  std::vector<ExternalLoad> loads;       // indexed by Particles::load
  // Domain decomposition (dem/halo.h): the ranks' exchanges, and how many of the particles given are
  // ghosts before and after this rank's own (which lie in between). Null: one process owns them all.
  // Clumps are decomposed too: each rank holds the bodies whose centres are in its box, with all
  // their member spheres among its own particles.
  Halo* halo = nullptr;
  std::size_t ghosts_before = 0, ghosts_after = 0;
  // Warn at set-up about spheres that start overlapping (off for a restart, whose overlaps are the
  // state it continues).
  bool warn_overlaps = true;
  // restore_state continues a checkpoint written at another time step (at dt_s from then on, with a
  // warning) instead of refusing it: `simulate --resume --new-time-step`, after a blow-up or to take
  // a later stage at a larger step. Velocity Verlet's state (positions, full-step velocities, the
  // forces at those positions) and the contact and bond histories hold for any step.
  bool accept_other_step = false;
  // `time.before_bonds` (dem/scene.h): until the EVCM bonds can form (bonds_start_s, the earliest
  // bond_start), each step is dt_before_bonds_s, set against the critical step without the bonds;
  // from then on dt_s. 0: dt_s throughout. time_step_at says which a step takes.
  double dt_before_bonds_s = 0.0;
  double bonds_start_s = 0.0;
};

// The step that a step starting at t_s takes: the step before the bonds while its force time
// t_s + step is still before bonds_start_s (no bond can form in it), else dt_s.
inline double time_step_at(const SystemOptions& o, double t_s) {
  return o.dt_before_bonds_s > 0.0 && t_s + o.dt_before_bonds_s < o.bonds_start_s ? o.dt_before_bonds_s : o.dt_s;
}

// Energy terms [J]. The kinetic and potential terms always; the others with track_energy. Then
// total() (kinetic + rotational + elastic + potential + dissipated - wall work) is conserved up to the
// integrator's error (docs/physics.md, "Energy balance").
struct EnergyBalance {
  double kinetic = 0.0;         // translational
  double rotational = 0.0;
  double potential = 0.0;       // gravity, relative to the origin
  double contact_elastic = 0.0; // held in the contact springs (normal and tangential) at the last force computation
  double bond_elastic = 0.0;    // held in the bonds (Burgers springs, elastic core contacts)
  // Cumulative since the start:
  double damping = 0.0;         // viscous dashpots of contacts and the bonds' damping (eq. 33-36)
  double friction = 0.0;        // Coulomb sliding
  double rolling = 0.0;         // rolling resistance
  double bond_viscosity = 0.0;  // the Burgers dashpots of the bonds
  double wall_work = 0.0;       // work of moving walls on the particles
  double external_work = 0.0;   // work of external loads and of prescribed particles on the others
  double dissipated() const { return damping + friction + rolling + bond_viscosity; }
  double elastic() const { return contact_elastic + bond_elastic; }
  double total() const { return kinetic + rotational + potential + elastic() + dissipated() - wall_work - external_work; }
  // Adds the terms a force computation produces (elastic, dissipated, wall work).
  EnergyBalance& operator+=(const EnergyBalance& o);
  // Every term, and those summed over time (the dissipated ones and the work), by address.
  std::array<double*, 11> terms() {
    return {&kinetic, &rotational, &potential, &contact_elastic, &bond_elastic, &damping,
            &friction, &rolling,   &bond_viscosity, &wall_work, &external_work};
  }
  std::array<double*, 6> accumulated() { return {&damping, &friction, &rolling, &bond_viscosity, &wall_work, &external_work}; }
};

class System {
 public:
  // `clumps` (optional) are the rigid bodies whose member spheres are in `particles`.
  System(ContactModel model, Particles particles, std::vector<Wall> walls, SystemOptions options, Clumps clumps = {});

  void step();
  void run(long long steps);

  double time_s() const { return time_s_; }
  // The time step of the step in progress, or of the last one; before the first, the first's.
  double step_s() const { return step_s_; }
  long long step_count() const { return step_; }
  const Particles& particles() const { return particles_; }
  Particles& particles() { return particles_; }
  const Clumps& clumps() const { return clumps_; }
  const std::vector<Wall>& walls() const { return walls_; }
  std::vector<Wall>& walls() { return walls_; }
  const ContactModel& model() const { return model_; }
  const SystemOptions& options() const { return options_; }
  const NeighborList& neighbors() const { return neighbors_; }
  // Bytes held per role. Physics a scene does not declare holds none: no tangential springs without
  // friction, no bond states without the EVCM, no clump arrays without clumps, no core radii without coats.
  struct Memory {
    std::size_t particles = 0, coats = 0, clumps = 0, neighbour_list = 0, pair_forces = 0, tangential_history = 0, bonds = 0;
    std::size_t total() const { return particles + coats + clumps + neighbour_list + pair_forces + tangential_history + bonds; }
  };
  Memory memory() const;
  // Where this process's steps spent their wall-clock time, by phase, since the last reset: the
  // threaded phases (kicks and drifts, the neighbour search, the pair passes) and those that run on
  // one thread (the rest of a rebuild, the wall and clump sums), for the bench tables. Under a domain
  // decomposition these are this rank's, and `halo_s` holds its exchanges with the others (their
  // waits included). Timing never changes a result.
  struct StepTimes {
    double integrate_s = 0.0;         // kicks, drifts and the list check, clumps and walls included (threads)
    double rebuild_s = 0.0;           // list rebuilds (the hand-over's under a halo) and the threads' re-splits
    double neighbour_search_s = 0.0;  // of which the cell search that lists the pairs (threads)
    double pair_forces_s = 0.0;       // the deferred and owner pair passes (threads)
    double pair_busy_s = 0.0;         // the threads' summed time inside those passes, and
    double pair_capacity_s = 0.0;     // their time times the threads that ran them: the rest is waiting
    double reductions_s = 0.0;        // wall totals, energy terms and clump sums (one thread)
    double halo_s = 0.0;              // ghost refreshes and the ranks' agreements
  };
  const StepTimes& step_times() const { return times_; }
  void reset_step_times() { times_ = StepTimes{}; }
  EnergyBalance energy() const;
  // Pairs whose spheres touched in the last force computation, and sphere-wall contacts.
  std::size_t contact_count() const;
  std::size_t wall_contact_count() const;
  // The whole dynamic state (particles, walls, contact history, neighbour list, clocks) as bytes,
  // and back: restoring into a System built from the same scene continues bit for bit.
  std::string save_state() const;
  // Throws InputError when the bytes do not fit this system (another scene or build).
  void restore_state(std::string_view bytes, const std::string& name);
  // A change of the mortar's temperature: its Burgers constants and the bond strengths at T.
  void set_mortar(const BurgersMaterial& mortar, double temperature_K) { model_.update_mortar(mortar, temperature_K); }
  // EVCM bonds intact at the last force computation (between particles and to walls; with a halo,
  // those this rank counts, dem/halo.h).
  std::size_t bond_count() const;
  // The force and moments between the pair (a, b) by stable id, for probes such as the plate test:
  // zero forces when the pair is not in the list. The pair must be SystemOptions::watched_pair
  // (InputError otherwise).
  struct PairReading {
    double normal_force_N = 0.0;      // > 0 compressive
    double overlap_m = 0.0;           // of the coats (< 0: apart)
    double tangential_force_N = 0.0;  // magnitude
    double bending_moment_Nm = 0.0;   // magnitude of the couple's tangential part (bond bending, rolling resistance)
    double torsion_moment_Nm = 0.0;   // the couple about the normal, on a
    bool seen = true;                 // false: under a domain decomposition this rank lacks a or b
  };
  PairReading pair_reading(std::int64_t a, std::int64_t b) const;
  std::pair<double, double> pair_force_and_overlap(std::int64_t a, std::int64_t b) const {
    const PairReading r = pair_reading(a, b);
    return {r.normal_force_N, r.overlap_m};
  }
  // The Verlet skin when none is given: 0.2 x the smallest radius (1 mm without particles).
  static double default_skin_m(const Particles& p);
  // Whether particles of these materials keep EVCM bonds with these walls (a bond state per
  // particle and wall then exists).
  static bool bonds_to_walls(const ContactModel& model, std::span<const std::uint16_t> materials, const std::vector<Wall>& walls);
  // Slot of the particle with stable id `id` (linear search; InputError when absent), and the same
  // without the error.
  std::size_t slot_of(std::int64_t id) const;
  std::optional<std::size_t> find_slot(std::int64_t id) const;

  // Domain decomposition (dem/halo.h): this rank's own particles are the slots [owned_begin(), owned_end()).
  std::size_t owned_begin() const { return own_begin_; }
  std::size_t owned_end() const { return own_end_; }
  // The estimated work of each own particle [owned_begin(), owned_end()) with the current list, for the
  // domain's load balance: its integration and wall checks, and its pairs' cost (a touching or bonded
  // pair kRankHeldWork distance checks), a pair between two own particles halved between them. A
  // rank's sum is the work of its steps.
  void own_work(std::vector<double>& out) const;
  // A pair's contact history by the particles' stable ids, oriented first -> second.
  struct PairHistory {
    std::int64_t first = 0, second = 0;
    Vec3 shear = Vec3::Zero();
    BondState bond;
  };
  // The histories of the pairs in touch or bonded (or broken) with at least one own particle.
  void export_history(std::vector<PairHistory>& out) const;
  // A particle's histories with the walls (tangential springs and bonds), when the scene keeps them.
  std::span<const Vec3> wall_shear_of(std::size_t i) const;
  std::span<const BondState> wall_bonds_of(std::size_t i) const;
  // A domain's hand-over at a rebuild: `p` (swapped in) becomes the particle set, its first and last
  // ghosts the ghosts, and the neighbour list is built; the histories of pairs with both particles
  // present and one owned go to their pairs (the others are dropped). `wall_shear` and `wall_bonds`
  // hold each new slot's wall rows (empty when the scene keeps none; a rank that started without
  // particles takes the rows it is given). `clumps` (swapped in when given) are the bodies whose
  // members are among the own particles, which index them in p.clump. InputError when a bonded pair
  // with an own particle lost its partner (a bond stretched beyond the ghost layer).
  void adopt(Particles& p, std::size_t ghosts_before, std::size_t ghosts_after, std::vector<PairHistory>& histories,
             std::vector<Vec3>& wall_shear, std::vector<BondState>& wall_bonds, Clumps* clumps = nullptr);
  // The energy terms summed over time (dissipation, wall and external work; the elastic ones are the
  // last force computation's), and setting them on a restart from a domain checkpoint.
  EnergyBalance accumulated_energy() const { return energy_; }
  void resume_energy(EnergyBalance e) {
    const auto from = e.accumulated();
    const auto to = energy_.accumulated();
    for (std::size_t k = 0; k < to.size(); ++k) *to[k] = *from[k];
  }
  // Sets the clock of a restart from a domain checkpoint (after adopt).
  void resume_at(double t_s, long long step) {
    time_s_ = force_time_s_ = t_s;
    step_ = step;
    step_s_ = time_step_at(options_, t_s);
  }

 private:
  void rebuild();
  // The rebuild after the particles (and the kept histories old_*, in the new slots) are in place:
  // the list, the pair tables and the histories handed to the new pairs (`sorted`: old_* are in
  // list order already).
  void build_with_history(bool sorted);
  // Kept history q seen from the other side (its pair's particles swapped).
  void flip_history(std::size_t q);
  bool owns(std::size_t i) const { return i >= own_begin_ && i < own_end_; }
  void estimate_work();
  void partition_work();
  // Moves the threads' shares of the work towards their measured speeds (every kBalanceSteps steps).
  void balance_threads();
  static constexpr long long kBalanceSteps = 200;
  // Throws InputError naming the particles of an overlap deeper than a radius (a blown-up run).
  // Coated spheres count their cores: a small sphere may sink into a large grain's mortar film (as
  // deep as the coats reach) without its aggregate touching; cores overlapping by more than the
  // smaller core radius is a blow-up.
  void report_deep_overlap() const;
  // What a blow-up's message tells the user to do.
  std::string blow_up_fix() const;
  std::string deep_overlap() const;  // the message of the first overlap beyond a core radius ("": none)
  bool cores_too_deep(std::size_t a, std::size_t b, double dist) const {
    const double ca = particles_.core(a), cb = particles_.core(b);
    return ca + cb - dist > std::min(ca, cb);
  }
  // Warns (once, at set-up) when spheres start overlapping by more than 5 % of a radius.
  void warn_initial_overlaps() const;
  // One side of an EVCM pair: a mortar core, a mortar coat (core < radius), the core's radius. A wall
  // is bare and of no reach.
  struct EvcmSide {
    bool mortar = false, coated = false;
    double core_m = 0.0;
  };
  EvcmSide evcm_side(std::size_t i) const;
  // The EVCM path of a pair (or a particle and a wall): forms bonds, advances bonded ones; false when
  // the pair is an unbonded contact (then Hertz-Mindlin on the coats applies).
  bool evcm_step(const EvcmParams& e, const ContactState& c, const EvcmSide& a, const EvcmSide& b, double distance,
                 BondState& bond, double& viscous_J, ContactForce& out) const;
  // Clumps: member slots per clump (after any reordering), member motion from the bodies, and the
  // reduction of member forces into body forces and torques. A step sets each body's pose (pose_body)
  // and each thread then places the members among its own particles (place_member), so that no two
  // threads write one cache line; update_members does both for all (set-up, hand-over).
  void index_members();
  // After a Morton reorder: the bodies renumbered in the order of their first member's slot, so that
  // a thread's range of particles holds a range of bodies and the bodies' loop (split by index)
  // mostly writes what the same thread's particles then read.
  void order_bodies();
  // Puts the bodies in the order of `ids` (a permutation of their stable ids; InputError naming
  // `what` otherwise), remapping the members' clump indices unless they are already in that order
  // (a checkpoint's).
  void reorder_bodies(std::span<const std::int64_t> ids, const std::string& what, bool remap_members = true);
  void update_members();
  void pose_body(std::size_t clump) {
    body_rot_[clump] = clumps_.q[clump].toRotationMatrix();
    body_spin_[clump] = clumps_.omega(clump, body_rot_[clump]);
  }
  void place_member(std::size_t i) {
    Particles& p = particles_;
    const auto c = static_cast<std::size_t>(p.clump[i]);
    const Vec3 arm = body_rot_[c] * p.body_offset[i];
    p.x[i] = clumps_.x[c] + arm;
    p.v[i] = clumps_.v[c] + body_spin_[c].cross(arm);
    p.omega[i] = body_spin_[c];
  }
  void reduce_to_clumps();
  // The forces at the current positions (with the energy terms when options_.track_energy).
  void compute_forces();
  template <bool kEnergy>
  void forces();
  // The first particle of a pair as the pair pass reads it (once per row).
  struct PairSide {
    std::size_t a;
    Vec3 x, v, omega;
    double r, inv_mass, inv_inertia;
    std::uint16_t material;
  };
  PairSide pair_side(std::size_t a) const;
  // One pair's result: the force on `first` (the opposite on `second`) and the torques on both.
  struct PairOut {
    Vec3 force, torque_first, torque_second;
    bool too_deep = false;  // some overlap of the pass so far exceeds a radius
  };
  template <bool kEnergy>
  bool pair_force(std::uint32_t k, const PairSide& s, PairOut& out, EnergyBalance& e);
  // Asks the cache for what pair k's kernel reads of its second particle (the pair passes call it a
  // few pairs ahead: on a bed larger than the cache the partners' loads stall the kernel otherwise).
  void prefetch_partner(std::uint32_t k) const;
  // The deferred pairs of slice r (into their slots), and the owner pass of thread range r (its own
  // pairs, the sums, the walls); true when an overlap exceeds a radius.
  template <bool kEnergy>
  bool deferred_range(std::size_t r);
  template <bool kEnergy>
  bool owner_range(std::size_t r);
  // After the list or the ranges change: which pairs are deferred, where each row and column splits,
  // the watched pair's index.
  void split_pairs();
  // The estimated cost of pair k in distance checks: 6 touching or bonded, 1 apart (for the splits).
  double pair_work(std::uint32_t k) const;
  // Whether pair k is bonded or its spheres touch (the pairs that run a contact law).
  bool pair_held(std::uint32_t k) const;
  // A particle's own estimated cost beside its pairs: its integration and its wall checks.
  double particle_work() const { return 1.0 + 0.5 * static_cast<double>(walls_.size()); }
  // A held pair's cost in distance checks between ranks: measured on the field roller (2 ranks, bonded
  // mat), where 6 (the threads' pair_work) left the ranks 9 % apart, 3 left them 8 % apart the other
  // way and 4.5 3 %.
  static constexpr double kRankHeldWork = 4.5;
  // Fresh (zero) pair slots for the list as built or restored, the thread ranges and the split.
  void reset_pair_slots();

  ContactModel model_;
  Particles particles_;
  Clumps clumps_;
  std::vector<std::uint32_t> member_begin_, member_slots_;
  std::vector<Mat3> body_rot_;   // per clump: body to world rotation of the step's pose
  std::vector<Vec3> body_spin_;  // per clump: world angular velocity [rad/s] of the step's pose
  Clumps body_scratch_;             // order_bodies' scratch
  std::vector<std::int64_t> body_ids_;
  std::vector<std::int32_t> body_index_;
  std::vector<Wall> walls_;
  SystemOptions options_;
  Halo* halo_ = nullptr;                 // options_.halo
  std::vector<Vec3> own_wall_force_, own_wall_torque_;  // with a halo and energy terms: this rank's share of each wall's force
  std::size_t own_begin_ = 0, own_end_ = 0;  // this rank's own particles (all without a halo)
  std::vector<std::pair<std::int64_t, std::uint32_t>> id_slot_;  // adopt's scratch: slots by stable id
  NeighborList neighbors_;
  double time_s_ = 0.0;
  double force_time_s_ = 0.0;  // the time of the positions of the force computation in progress
  double step_s_ = 0.0;        // step_s()
  long long step_ = 0;

  bool history_ = false;                // some law keeps tangential springs
  bool evcm_ = false;                   // some law is the EVCM: bond states per pair
  std::vector<BondState> bonds_;        // per pair, when evcm_ (bonded_ flags them)
  std::vector<BondState> wall_bonds_;   // per particle x wall, when a particle-wall law is the EVCM
  std::vector<BondState> wall_bond_scratch_;  // reordering scratch
  std::vector<BondState> old_bonds_;    // rebuild scratch
  std::vector<std::pair<std::uint32_t, std::uint32_t>> keep_pairs_;  // bonded pairs the list must keep
  // Slots of the deferred (and the watched) pairs: the force [N] and torque [N m] on `second`, in the
  // column order of the list (neighbors_.col_slot()), and the torque on `first` (by pair; its force is
  // the opposite). A pair is deferred when its second particle lies in a later thread range than its
  // first, or always when the energy terms are tracked (their sums then keep the block order).
  std::vector<Vec3> col_force_;
  std::vector<Vec3> col_torque_;
  std::vector<Vec3> first_torque_;
  std::vector<std::uint32_t> deferred_;     // the deferred pairs, in list order
  std::vector<std::size_t> defer_part_;     // their slices over the threads
  std::vector<std::uint32_t> row_split_;    // per particle: its row's pairs from here on are deferred
  std::vector<std::uint32_t> col_split_;    // per particle: its column's pairs before here are deferred
  std::uint32_t watched_pair_ = ~0u;        // index of SystemOptions::watched_pair in the list
  bool prefetch_ = false;                   // the pair passes prefetch partners (a bed beyond the cache)
  std::vector<Vec3> acc_force_, acc_torque_;  // per particle: its sums in progress
  std::vector<Vec3> shear_;             // per pair, when history_
  std::vector<Vec3> wall_shear_;        // per particle x wall, when history_
  // Per pair at the last force computation: apart (its force slots hold zeros, and are not written
  // again until it touches: most listed pairs are apart), overlapping, or apart but held by a bond.
  // An enum, not a char type, so that its stores do not alias every other array for the optimiser
  // (char may alias anything). bonded_ uses no and yes.
  enum class Touch : std::uint8_t { no, yes, bond };
  std::vector<Touch> touching_;
  std::vector<Touch> bonded_;           // per pair, when evcm_: bonds_[k].bonded, read by every pair's check
  // Rebuild scratch.
  std::vector<std::uint32_t> order_, inverse_, member_fill_;
  std::vector<std::uint64_t> morton_code_;
  std::vector<std::uint32_t> old_first_, old_second_;
  std::vector<Vec3> old_shear_;
  std::vector<std::uint32_t> old_sorted_;
  std::vector<Vec3> wall_scratch_;
  // Wall sums per block of particle slots (system.cpp's kBlock), summed in block order.
  std::vector<Vec3> block_wall_force_, block_wall_torque_;
  // Which walls each sphere may reach (bit w of near_walls_[i]): found from the spheres' positions at
  // the list's build (the reference positions; a sphere moves at most half the skin from its own
  // before a rebuild) and the walls' geometry then (walls_as_found_), within the skin. The owner pass
  // skips the walls a sphere cannot reach. A wall that moves is found again before it could have
  // moved by half the skin (geometry_shift_bound_m, for centres in the ball of found_centre_ and
  // found_extent_m_). None are skipped with more than 32 walls or with wall bonds (they hold beyond
  // the skin): near_walls_ is then empty.
  void find_near_walls();
  bool walls_moved_from_found() const;
  std::vector<std::uint32_t> near_walls_;
  std::vector<WallGeometry> walls_as_found_;
  Vec3 found_centre_ = Vec3::Zero();  // a ball holding every centre until the next build [m]
  double found_extent_m_ = 0.0;
  bool near_walls_stale_ = true;
  std::vector<std::size_t> part_;  // particle ranges of the threads, rebuilt with the list
  std::vector<double> work_;       // estimated work per particle, for part_
  std::vector<double> thread_share_;    // each thread's share of the estimated work
  std::vector<double> range_work_;      // the estimated work of each range
  std::vector<double> range_time_s_;    // each thread's time in the owner pass since the split
  // The same for the deferred pass, whose slices are balanced on their own (its end is a wait too).
  std::vector<double> defer_share_, defer_work_, defer_time_s_;
  long long steps_timed_ = 0;
  StepTimes times_;
  // Energy bookkeeping: the elastic terms of the last force computation and the cumulative ones; per
  // block of particle slots, summed in block order.
  EnergyBalance energy_;
  std::vector<EnergyBalance> block_energy_;
  std::vector<std::size_t> range_wall_contacts_;  // per thread range, at the last force computation
  // The loads' force and torque at the start and the end of the step in progress.
  std::vector<Vec3> load_force_then_, load_torque_then_, load_force_now_, load_torque_now_;
  void evaluate_loads(double t_s, std::vector<Vec3>& force, std::vector<Vec3>& torque) const;
};

}  // namespace pavetwin::dem
