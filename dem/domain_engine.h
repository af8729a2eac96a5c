// The engine of one MPI rank (dem/engine.h over dem/domain.h): run_scene on every rank of `comm`
// runs the scene decomposed into boxes (dem/domain_grid.h); rank 0 writes the outputs. Sums over the ranks are taken in
// rank order on every rank, so every rank takes the same decisions from the same numbers.
// Refused (InputError, on every rank alike): what the Domain refuses (more ranks than particles).
#pragma once

#include <memory>

#include <mpi.h>

#include "dem/engine.h"

namespace pavetwin::dem {

std::unique_ptr<Engine> make_domain_engine(MPI_Comm comm, const Scene& scene);

}  // namespace pavetwin::dem
