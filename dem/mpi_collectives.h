// The few MPI collectives the domain decomposition's parts share (the PAVETWIN_MPI build): a
// communicator's rank and size, the displacements of per-rank counts, and every rank's bytes
// concatenated in rank order.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <mpi.h>

namespace pavetwin::dem {

int comm_rank(MPI_Comm comm);
int comm_size(MPI_Comm comm);
// Exclusive prefix sums of `count` into `displ`; returns the total.
int displacements(const std::vector<int>& count, std::vector<int>& displ);
// Every rank's bytes, concatenated in rank order, on every rank (`everywhere`) or on rank 0 only
// (empty on the others). Collective.
std::string gather_bytes(MPI_Comm comm, std::string_view mine, bool everywhere);

}  // namespace pavetwin::dem
