// The shared MPI collectives (dem/mpi_collectives.h).
#include "dem/mpi_collectives.h"

namespace pavetwin::dem {

int comm_rank(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

int comm_size(MPI_Comm comm) {
  int n = 1;
  MPI_Comm_size(comm, &n);
  return n;
}

int displacements(const std::vector<int>& count, std::vector<int>& displ) {
  displ.resize(count.size());
  int at = 0;
  for (std::size_t q = 0; q < count.size(); ++q) {
    displ[q] = at;
    at += count[q];
  }
  return at;
}

std::string gather_bytes(MPI_Comm comm, std::string_view mine, bool everywhere) {
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(comm_size(comm))), displ;
  if (everywhere) {
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  } else {
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  }
  const bool receives = everywhere || comm_rank(comm) == 0;
  std::string bytes(receives ? static_cast<std::size_t>(displacements(counts, displ)) : 0, '\0');
  if (everywhere) {
    MPI_Allgatherv(mine.data(), n, MPI_BYTE, bytes.data(), counts.data(), displ.data(), MPI_BYTE, comm);
  } else {
    MPI_Gatherv(mine.data(), n, MPI_BYTE, bytes.data(), counts.data(), displ.data(), MPI_BYTE, 0, comm);
  }
  return bytes;
}

}  // namespace pavetwin::dem
