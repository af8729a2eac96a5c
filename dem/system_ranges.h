// How the DEM system's passes split over threads (private to dem/system*.cpp): particle slots are
// cut into per-thread ranges part[r] .. part[r+1] that start on block boundaries, and sums that must
// not depend on the thread count (wall totals, energy terms) are kept per block and added in block order.
#pragma once

#include <cstddef>
#include <vector>

#include <omp.h>

namespace pavetwin::dem {

// Below this many particles a pass runs on one thread: starting threads would cost more than it saves.
inline constexpr std::size_t kParallelMin = 512;
// From this many particles the pair passes prefetch each pair's partner (System::prefetch_partner): their
// hot arrays (position, velocity, spin, radius, force and torque sums: 128 bytes a particle) then
// exceed a core's 1-2 MB of cache. Below it prefetching only costs instructions (bench/README.md).
inline constexpr std::size_t kPrefetchMin = 16384;
// Wall totals and energy terms are summed per block of this many particle slots, the blocks in order.
inline constexpr std::size_t kBlock = 64;

// Runs body(r) for every range r of `part`, one OpenMP thread per range, and returns the bitwise OR
// of the flags the bodies return. One range runs without OpenMP: a parallel region of one thread
// still makes libgomp allocate a team, which costs more than a two-sphere step.
template <class Body>
unsigned over_ranges(const std::vector<std::size_t>& part, Body&& body) {
  const int ranges = static_cast<int>(part.size()) - 1;
  unsigned flags = 0;
  if (ranges > 1) {
#pragma omp parallel num_threads(ranges) reduction(| : flags)
    for (auto r = static_cast<std::size_t>(omp_get_thread_num()); r + 1 < part.size();
         r += static_cast<std::size_t>(omp_get_num_threads())) {
      flags |= body(r);
    }
  } else if (ranges == 1) {
    flags = body(0);
  }
  return flags;
}

// Runs body(c) for every item c in [0, n) (clumps), split statically over the OpenMP threads above
// kParallelMin items; each item writes only its own state, so the result does not depend on the
// thread count.
template <class Body>
void over_items(std::size_t n, Body&& body) {
  if (n > kParallelMin) {
#pragma omp parallel for schedule(static)
    for (std::size_t c = 0; c < n; ++c) body(c);
  } else {
    for (std::size_t c = 0; c < n; ++c) body(c);
  }
}

}  // namespace pavetwin::dem
