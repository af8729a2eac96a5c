// Throughput of the MPI domain decomposition on a bench scene (bench/run_domain_bench.sh): every rank
// reads the scene, the Domain splits its bed into boxes, and the ranks run STEPS steps after WARMUP
// steps. Rank 0 prints one line of key=value pairs: particle-steps per second, and per step the bytes
// the ghosts' refreshes and the rebuilds' hand-overs sent and the seconds spent in exchanges (per rank).
// With CHECKPOINT (a `pavetwin simulate` run's checkpoint.bin of the same scene), the bed starts from
// it: each rank restores it into a one-rank System and hands it to the decomposition through a domain
// checkpoint (the walls' motions, bonds and springs included), as a scene's later stages do.
// Usage: mpirun -np R pavetwin_domain_bench SCENE.yaml STEPS [WARMUP [CHECKPOINT]]   (OMP_NUM_THREADS threads a rank;
// PAVETWIN_BOXES=PXxPYxPZ sets the layout of boxes without CHECKPOINT)
#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include <mpi.h>
#include <omp.h>

#include "common/config.h"
#include "dem/checkpoint.h"
#include "dem/domain.h"
#include "dem/scene.h"

using namespace pavetwin;

namespace {

// PAVETWIN_BOXES=PXxPYxPZ (e.g. 4x1x1) sets the layout of boxes; unset, the Domain chooses it.
std::array<int, 3> boxes_from_env() {
  std::array<int, 3> b{0, 0, 0};
  if (const char* v = std::getenv("PAVETWIN_BOXES"); v != nullptr && std::sscanf(v, "%dx%dx%d", &b[0], &b[1], &b[2]) != 3) {
    throw std::runtime_error(std::string("PAVETWIN_BOXES=") + v + ": expected PXxPYxPZ, e.g. 4x1x1");
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (argc < 3) {
    if (rank == 0) std::fprintf(stderr, "usage: mpirun -np R %s SCENE.yaml STEPS [WARMUP [CHECKPOINT]]\n", argv[0]);
    MPI_Finalize();
    return 2;
  }
  try {
    const auto doc = config::Document::load(argv[1]);
    dem::Scene scene = dem::read_scene(doc);
    const long long steps = std::atoll(argv[2]);
    const long long warmup = argc > 3 ? std::atoll(argv[3]) : 200;
    std::unique_ptr<dem::Domain> from;
    if (argc > 4) {
      const dem::Checkpoint c = dem::read_checkpoint(argv[4]);
      from = dem::Domain::restore(MPI_COMM_WORLD, scene.model, scene.particles, scene.clumps, c.state, c.portable, scene.walls, scene.options, argv[4]);
    } else {
      from = std::make_unique<dem::Domain>(MPI_COMM_WORLD, scene.model, scene.particles, scene.walls, scene.options, scene.clumps, boxes_from_env());
    }
    dem::Domain& domain = *from;
    domain.system().run(warmup);
    const dem::Domain::Traffic before = domain.traffic();
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = MPI_Wtime();
    domain.system().run(steps);
    MPI_Barrier(MPI_COMM_WORLD);
    const double seconds = MPI_Wtime() - t0;
    const dem::Domain::Traffic after = domain.traffic();
    const auto n = static_cast<double>(domain.particle_count());
    if (rank == 0) {
      const double s = static_cast<double>(steps);
      const auto& b = domain.grid().dims();
      std::printf("ranks=%d boxes=%dx%dx%d threads=%d particles=%.0f steps=%lld seconds=%.3f particle_steps_per_s=%.4g "
                  "refresh_bytes_per_step=%.4g handover_bytes_per_step=%.4g exchange_s_per_step_per_rank=%.4g rebuilds=%lld\n",
                  ranks, b[0], b[1], b[2], omp_get_max_threads(), n, steps, seconds, n * s / seconds, (after.refresh_bytes - before.refresh_bytes) / s,
                  (after.handover_bytes - before.handover_bytes) / s, (after.exchange_s - before.exchange_s) / s / ranks,
                  after.redistributions - before.redistributions);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return 0;
}
