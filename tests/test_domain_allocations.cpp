// The decomposed step loop allocates nothing once its buffers have grown: the ghosts' refresh, the
// wall sums and the rebuilds' hand-overs (migrants, histories, bodies, the new ghosts, a recut)
// reuse what the earlier steps sized. Counted by tests/allocation_counter.h in the MPI test binary (as
// tests/test_dem_threads.cpp counts the one-process loop); Open MPI's own C allocations are not counted.
#include <catch2/catch.hpp>
#include <mpi.h>

#include "allocation_counter.h"
#include "dem/domain.h"
#include "dem_fixtures.h"
#include "mpi_world.h"

using namespace pavetwin;
using namespace pavetwin::dem;

TEST_CASE("domain: the decomposed step loop allocates nothing once its buffers have grown", "[mpi]") {
  // A packing under a servo lid (friction, rolling resistance, gravity), with a small skin so the
  // list is rebuilt (and particles handed over) often; its lid keeps pressing it.
  const Particles p = test::lid_packing();
  SystemOptions o = test::options(2e-6, true);
  o.skin_m = 2e-4;
  Domain d(MPI_COMM_WORLD, test::model_with(test::frictional_rolling()), p, test::servo_lid_box(0.09), o);
  d.system().run(16000);  // the lid has come down and the packing has settled
  const long long rebuilds = d.traffic().redistributions;
  const long long before = test::allocations.load();
  d.system().run(4000);
  const long long during = test::allocations.load() - before;
  long long most = 0;
  MPI_Allreduce(&during, &most, 1, MPI_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
  const long long rebuilt = d.traffic().redistributions - rebuilds;
  INFO(rebuilt << " rebuilds in the 4000 steps counted; at most " << most << " allocations on a rank");
  if (d.ranks() > 1) CHECK(rebuilt > 5);
  CHECK(most == 0);
}
