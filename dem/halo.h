// What a System asks of a domain decomposition (dem/domain.h, in the MPI build). Each rank's System
// holds the particles it owns and, around them, ghosts: copies of other ranks' particles within
// reach of its own. The System integrates only its own particles and computes every listed pair, so
// a pair that crosses ranks is computed on both, from identical copies, in the same orientation:
// each rank keeps its half of the pair's forces and history (Newton's third law holds exactly across
// ranks, and no forces are sent back). The Halo makes the ranks agree on rebuilds, refreshes the
// ghosts after each drift, hands particles over at each rebuild and adds up the walls' forces.
// A System without a Halo (SystemOptions::halo null) owns all its particles and calls none of this.
#pragma once

#include <vector>

namespace pavetwin::dem {

class System;
struct Wall;

class Halo {
 public:
  virtual ~Halo() = default;
  // The bitwise OR of every rank's `flags`, on every rank (the neighbour-list check, a blow-up found
  // on some rank: every rank then stops with it, none waits for the others).
  virtual unsigned any(unsigned flags) = 0;
  // The ghosts' positions, velocities and spins from their owners (after the drift of a step without a rebuild).
  virtual void refresh(System& s) = 0;
  // At a rebuild: particles that left this rank's domain go to their new owners with their histories,
  // the ghosts are chosen afresh, and the System takes the new set (System::adopt), building its list.
  virtual void redistribute(System& s) = 0;
  // Each wall's force and torque summed over the ranks, in rank order (every rank gets the same
  // bytes); returns the bitwise OR of the ranks' `flags` (a deep overlap found anywhere), which
  // travel with the sums.
  virtual unsigned sum_walls(std::vector<Wall>& walls, unsigned flags) = 0;
};

}  // namespace pavetwin::dem
