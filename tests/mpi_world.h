// This process's place in MPI_COMM_WORLD, for the MPI tests.
#pragma once

#include <string>

#include <mpi.h>

namespace pavetwin::test {

inline int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

inline int world_size() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

// World rank 0's bytes (a checkpoint it wrote) on every rank.
inline std::string from_rank0(std::string bytes) {
  unsigned long long size = bytes.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  bytes.resize(size);
  MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
  return bytes;
}

}  // namespace pavetwin::test
