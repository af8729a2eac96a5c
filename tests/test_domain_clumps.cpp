// Clumps under the MPI domain decomposition (dem/domain.h), run by pavetwin_mpi_tests on 1, 2 and 4
// ranks: a gas of rigid rods and free spheres flying across the ranks' cuts keeps every body
// whole on one rank with all its member spheres, keeps the total mass exactly and the momentum to
// rounding, ends where one rank's gas ends, and its checkpoint resumes on another rank count; one
// rank is the System without MPI byte for byte.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>
#include <mpi.h>

#include "dem/domain.h"
#include "dem/mpi_collectives.h"
#include "dem/time_step.h"
#include "dem_fixtures.h"
#include "mpi_world.h"

using namespace pavetwin;
using namespace pavetwin::dem;

namespace {

struct ClumpGas {
  Particles particles;
  Clumps clumps;
  double dt_s = 0.0;
};

Material soft() { return {"soft", 2500.0, 1e7, 0.25}; }

ContactModel gas_model() { return test::model_with(test::frictional_rolling(), soft()); }

// A rod of five 1.5 mm spheres 3 mm apart along z (12 mm end to end, its end spheres 6 mm from its
// centre: they reach beyond the box of the rank that owns it by more than the ghost width of the
// spheres alone). Volume and inertia of the five balls (they do not overlap).
ClumpTemplate rod_template() {
  const double r = 1.5e-3, gap = 3e-3;
  ClumpTemplate t;
  t.name = "rod";
  t.source = "test";
  const double ball = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  double axial = 0.0, across = 0.0;
  for (int k = -2; k <= 2; ++k) {
    t.offsets_m.push_back(Vec3(0.0, 0.0, gap * k));
    t.radii_m.push_back(r);
    axial += 0.4 * ball * r * r;
    across += 0.4 * ball * r * r + ball * (gap * k) * (gap * k);
  }
  t.volume_m3 = 5.0 * ball;
  t.inertia_per_density_m5 = Vec3(across, across, axial);
  return t;
}

// Rods (turned at random) and free 1-1.5 mm spheres alternating on an nx x ny x nz grid 11 mm apart,
// with random velocities up to `speed` [m/s] per component on top of `drift`, and random spins up to
// 100 rad/s: no two start in touch, and the spinning rods strike their neighbours within a few
// thousand steps. The same on every rank (fixed seed).
ClumpGas clump_gas(int nx, int ny, int nz, double speed, const Vec3& drift = Vec3::Zero()) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const ClumpTemplate rod = rod_template();
  ClumpGas g;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        const Vec3 at = 11e-3 * Vec3(i + 0.5, j + 0.5, k + 0.5) + Vec3::Constant(3e-3);
        const Vec3 v = drift + speed * Vec3(u(rng), u(rng), u(rng));
        if ((i + j + k) % 2 == 0) {
          const Quat q = Quat(Eigen::AngleAxisd(3.0 * u(rng), Vec3(u(rng), u(rng), u(rng) + 2.0).normalized()));
          const std::size_t c = add_clump(g.particles, g.clumps, rod, at, q, 2500.0, 0, v);
          g.clumps.L[c] = g.clumps.inertia[c].cwiseProduct(Vec3(u(rng), u(rng), u(rng))) * 100.0;
        } else {
          g.particles.add(at, 1.25e-3 + 0.25e-3 * u(rng), 2500.0, 0, v);
        }
      }
    }
  }
  g.dt_s = std::min(1e-5, 0.2 * critical_time_step(g.particles, gas_model(), {}, g.clumps).dt_s);
  return g;
}

SystemOptions plain(double dt) {
  SystemOptions o = test::options(dt, false);
  o.track_energy = false;
  return o;
}

// The bodies of every rank of `comm`, sorted by id, on each.
Clumps gather_bodies(const Clumps& mine, MPI_Comm comm) {
  BinaryWriter w;
  for (std::size_t c = 0; c < mine.size(); ++c) put_body(w, mine, c);
  const std::string all = gather_bytes(comm, w.bytes(), true);
  Clumps unsorted, sorted;
  BinaryReader r(all, "the gathered bodies");
  while (!r.done()) get_body(r, unsorted);
  Particles none;
  sort_bodies(unsorted, sorted, none, "the test");
  return sorted;
}

// Momentum of the free spheres (members count in their bodies) and of the bodies.
Vec3 momentum(const Particles& p, const Clumps& c) {
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.clump[i] < 0) m += p.mass[i] * p.v[i];
  }
  for (std::size_t k = 0; k < c.size(); ++k) m += c.mass[k] * c.v[k];
  return m;
}

double momentum_scale(const Particles& p, const Clumps& c) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.clump[i] < 0) s += p.mass[i] * p.v[i].norm();
  }
  for (std::size_t k = 0; k < c.size(); ++k) s += c.mass[k] * c.v[k].norm();
  return s;
}

double total_mass(const Particles& p, const Clumps& c) {
  double m = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.clump[i] < 0) m += p.mass[i];
  }
  for (std::size_t k = 0; k < c.size(); ++k) m += c.mass[k];
  return m;
}

// Whether every own member sphere of this rank belongs to one of its bodies and every body has its
// five spheres here (on every rank, as a collective minimum).
bool bodies_whole(const Domain& d) {
  const System& s = d.system();
  const Particles& p = s.particles();
  std::vector<int> members(s.clumps().size(), 0);
  int ok = 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.has_clumps() || p.clump[i] < 0) continue;
    const bool own = i >= s.owned_begin() && i < s.owned_end();
    if (!own || static_cast<std::size_t>(p.clump[i]) >= members.size()) {
      ok = 0;
      continue;
    }
    ++members[static_cast<std::size_t>(p.clump[i])];
  }
  for (const int m : members) ok = ok && m == 5;
  int all = 0;
  MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return all == 1;
}

// The largest distance between the centres of the same body (by id) in a and b: a System renumbers
// its bodies when it reorders its spheres, a gathered set is in id order.
double largest_distance(const Clumps& a, const Clumps& b) {
  Clumps sa, sb;
  Particles none;
  std::vector<std::uint32_t> order;
  sort_bodies(a, sa, none, "the test", order);
  sort_bodies(b, sb, none, "the test", order);
  double worst = 0.0;
  for (std::size_t k = 0; k < sa.size(); ++k) {
    REQUIRE(sa.id[k] == sb.id[k]);
    worst = std::max(worst, (sa.x[k] - sb.x[k]).norm());
  }
  return worst;
}

}  // namespace

TEST_CASE("domain clumps: one rank is the System without MPI, byte for byte", "[mpi]") {
  const ClumpGas g = clump_gas(6, 5, 5, 0.5);
  Domain one(MPI_COMM_SELF, gas_model(), g.particles, test::box_walls(0.1), plain(g.dt_s), g.clumps);
  System plain_system(gas_model(), g.particles, test::box_walls(0.1), plain(g.dt_s), g.clumps);
  one.system().run(1000);
  plain_system.run(1000);
  CHECK(one.system().save_state() == plain_system.save_state());
}

TEST_CASE("domain clumps: bodies cross ranks whole, with exact mass and momentum to rounding", "[mpi]") {
  // Drifting along x at 1 m/s: a fifth of the bed's length over the run, across the cuts.
  const ClumpGas g = clump_gas(16, 4, 4, 1.0, Vec3(1.0, 0.0, 0.0));
  Domain many(MPI_COMM_WORLD, gas_model(), g.particles, {}, plain(g.dt_s), g.clumps);
  Domain one(MPI_COMM_SELF, gas_model(), g.particles, {}, plain(g.dt_s), g.clumps);
  REQUIRE(g.clumps.size() == 128);
  CHECK(bodies_whole(many));
  const Vec3 p0 = momentum(g.particles, g.clumps);
  const double scale = momentum_scale(g.particles, g.clumps);
  const long long steps = 4000;
  bool whole = true;
  long long contacts = 0, contacts_one = 0;
  for (int block = 0; block < 10; ++block) {
    many.system().run(steps / 10);
    one.system().run(steps / 10);
    whole = whole && bodies_whole(many);
    long long mine = static_cast<long long>(many.system().contact_count()), all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    contacts += all;
    contacts_one += static_cast<long long>(one.system().contact_count());
  }
  CHECK(whole);
  // The gas collided (pairs counted once across ranks, as on one rank).
  INFO(contacts << " contacts counted at the ten checks, " << contacts_one << " on one rank");
  CHECK(contacts > 20);
  CHECK(contacts == contacts_one);
  const Particles end = many.gather();
  const Clumps bodies = gather_bodies(many.system().clumps(), MPI_COMM_WORLD);
  REQUIRE(end.size() == g.particles.size());
  REQUIRE(bodies.size() == g.clumps.size());
  bool ids = true, members = true;
  for (std::size_t i = 0; i < end.size(); ++i) {
    ids = ids && end.id[i] == g.particles.id[i];
    members = members && end.clump[i] == g.particles.clump[i];
  }
  for (std::size_t k = 0; k < bodies.size(); ++k) ids = ids && bodies.id[k] == g.clumps.id[k];
  CHECK(ids);
  CHECK(members);  // each sphere still names its body
  CHECK(total_mass(end, bodies) == total_mass(g.particles, g.clumps));
  INFO(many.handed_over() << " spheres handed over; time step " << g.dt_s << " s");
  if (many.ranks() > 1) CHECK(many.handed_over() > 50);
  const double drift = (momentum(end, bodies) - p0).norm() / scale;
  INFO("momentum change relative to sum m|v|: " << drift);
  CHECK(drift < 1e-12);
  // The bodies moved and turned (about 10 mm) and collided; they end where one rank's end, to what
  // rounding differences (forces added in another order) grow to over the collisions.
  const double worst = largest_distance(bodies, one.system().clumps());
  double moved = 0.0;
  for (std::size_t k = 0; k < bodies.size(); ++k) moved = std::max(moved, (bodies.x[k] - g.clumps.x[k]).norm());
  INFO("largest body centre difference to one rank: " << worst << " m; largest displacement " << moved << " m");
  CHECK(moved > 5e-3);
  CHECK(worst < 1e-9);
}

TEST_CASE("domain clumps: a checkpoint written on two ranks resumes on one and on all", "[mpi]") {
  const int rank = test::world_rank();
  MPI_Comm writers;
  MPI_Comm_split(MPI_COMM_WORLD, rank / 2, rank, &writers);
  const ClumpGas g = clump_gas(8, 4, 4, 1.0);
  {
    Domain first(writers, gas_model(), g.particles, test::box_walls(0.14), plain(g.dt_s), g.clumps);
    first.system().run(1000);
    // World rank 0 wrote it (rank 0 of the first pair); every rank gets the same bytes.
    const std::string bytes = test::from_rank0(first.save_state());
    first.system().run(1000);
    // The reference: the writers' bodies (each pair of ranks ran the same job).
    const Clumps reference = gather_bodies(first.system().clumps(), writers);
    REQUIRE(reference.size() == g.clumps.size());

    auto one = Domain::restore(MPI_COMM_SELF, gas_model(), bytes, test::box_walls(0.14), plain(g.dt_s), "checkpoint");
    auto every = Domain::restore(MPI_COMM_WORLD, gas_model(), bytes, test::box_walls(0.14), plain(g.dt_s), "checkpoint");
    CHECK(one->system().clumps().size() == g.clumps.size());
    CHECK(bodies_whole(*every));
    one->system().run(1000);
    every->system().run(1000);
    const double on_one = largest_distance(one->system().clumps(), reference);
    const double on_all = largest_distance(gather_bodies(every->system().clumps(), MPI_COMM_WORLD), reference);
    INFO("resumed on one rank: largest body difference " << on_one << " m; on " << every->ranks() << ": " << on_all << " m");
    // Rounding-level differences only: a resumed run builds its own neighbour list.
    CHECK(on_one < 1e-7);
    CHECK(on_all < 1e-7);
  }
  MPI_Comm_free(&writers);
}

TEST_CASE("domain clumps: a one-process checkpoint resumes decomposed", "[mpi]") {
  const ClumpGas g = clump_gas(8, 4, 4, 1.0);
  System plain_system(gas_model(), g.particles, test::box_walls(0.14), plain(g.dt_s), g.clumps);
  plain_system.run(1000);
  const std::string state = plain_system.save_state();
  auto every = Domain::restore(MPI_COMM_WORLD, gas_model(), g.particles, g.clumps, state, false, test::box_walls(0.14), plain(g.dt_s),
                               "checkpoint");
  CHECK(every->system().step_count() == 1000);
  CHECK(bodies_whole(*every));
  plain_system.run(1000);
  every->system().run(1000);
  const double worst = largest_distance(gather_bodies(every->system().clumps(), MPI_COMM_WORLD), plain_system.clumps());
  INFO("largest body difference to the uninterrupted process: " << worst << " m");
  CHECK(worst < 1e-7);
}
