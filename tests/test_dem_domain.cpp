// The MPI domain decomposition (dem/domain.h), run by pavetwin_mpi_tests under mpirun on 1, 2 and 4
// ranks: one rank is the System without MPI byte for byte; on several ranks every particle is kept
// exactly once with its exact mass, momentum is conserved to rounding while particles cross between
// ranks with their contact histories, walls moved by their own force (a servo lid) stay the same on
// every rank, and a settling bed ends where one rank's ends, within what rounding-level differences
// grow to. Every check reads collective results, so a failure fails on every rank and none hangs.
#include <array>
#include <cmath>
#include <iomanip>
#include <random>

#include <catch2/catch.hpp>
#include <mpi.h>
#include <omp.h>

#include "common/errors.h"
#include "common/config.h"
#include "dem/domain.h"
#include "dem/scene.h"
#include "dem/time_step.h"
#include "dem_fixtures.h"
#include "mpi_world.h"

using namespace pavetwin;
using namespace pavetwin::dem;

namespace {

using test::world_size;

// Soft spheres (1.5-2.5 mm, E = 10 MPa) on a jittered grid of nx x ny x nz, 5.2 mm apart from
// `origin`, with random velocities up to `speed` [m/s] per component: a gas that collides for a few
// hundred steps of 10 us. The same on every rank (fixed seed).
Particles gas(int nx, int ny, int nz, double speed, const Vec3& origin = Vec3::Zero()) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Particles p;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        const Vec3 at = origin + 5.2e-3 * Vec3(i + 0.5, j + 0.5, k + 0.5) + 0.1e-3 * Vec3(u(rng), u(rng), u(rng));
        const double r = 2.0e-3 + 0.5e-3 * u(rng);
        p.add(at, r, 2500.0, 0, speed * Vec3(u(rng), u(rng), u(rng)));
      }
    }
  }
  return p;
}

Material soft() { return {"soft", 2500.0, 1e7, 0.25}; }

SystemOptions plain(double dt, bool gravity) {
  SystemOptions o = test::options(dt, gravity);
  o.track_energy = false;
  return o;
}

Vec3 momentum(const Particles& p) {
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) m += p.mass[i] * p.v[i];
  return m;
}

double mean_height(const Particles& p) {
  double z = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) z += p.x[i].z() / static_cast<double>(p.size());
  return z;
}

double momentum_scale(const Particles& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) s += p.mass[i] * p.v[i].norm();
  return s;
}

}  // namespace

TEST_CASE("domain: one rank is the System without MPI, byte for byte", "[mpi]") {
  const ContactModel model = test::model_with(test::frictional_rolling(), soft());
  const Particles bed = gas(6, 5, 5, 0.5);
  Domain one(MPI_COMM_SELF, model, bed, test::servo_lid_box(0.04), plain(1e-5, true));
  System plain_system(model, bed, test::servo_lid_box(0.04), plain(1e-5, true));
  one.system().run(1500);
  plain_system.run(1500);
  CHECK(one.system().save_state() == plain_system.save_state());
}

TEST_CASE("domain: ranks keep every particle and conserve momentum while particles cross", "[mpi]") {
  const ContactModel model = test::model_with(test::frictional_rolling(), soft());
  const Particles start = gas(16, 4, 4, 0.5);
  Domain domain(MPI_COMM_WORLD, model, start, {}, plain(1e-5, false));
  CHECK(domain.ranks() == world_size());
  // A bed long in x: slabs on 2 and 4 ranks.
  CHECK(domain.grid().dims() == std::array<int, 3>{world_size(), 1, 1});
  const Vec3 p0 = momentum(start);
  const double scale = momentum_scale(start);
  long long contacts = 0;
  for (int block = 0; block < 30; ++block) {
    domain.system().run(100);
    long long mine = static_cast<long long>(domain.system().contact_count()), all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    contacts += all;
  }
  const Particles end = domain.gather();
  REQUIRE(end.size() == start.size());
  double mass0 = 0.0, mass1 = 0.0;
  bool ids = true;
  for (std::size_t i = 0; i < end.size(); ++i) {
    ids = ids && end.id[i] == start.id[i];
    mass0 += start.mass[i];
    mass1 += end.mass[i];
  }
  CHECK(ids);
  CHECK(mass1 == mass0);
  CHECK(domain.particle_count() == start.size());
  // The gas collided (contacts counted across ranks) and particles changed ranks.
  CHECK(contacts > 100);
  if (domain.ranks() > 1) CHECK(domain.handed_over() > 0);
  const double drift = (momentum(end) - p0).norm() / scale;
  INFO("momentum change relative to sum m|v|: " << drift);
  CHECK(drift < 1e-12);
}

TEST_CASE("domain: a bed settling under a servo lid ends where one rank's does", "[mpi]") {
  const ContactModel model = test::model_with(test::frictional_rolling(), soft());
  const Particles bed = gas(7, 7, 4, 0.2, Vec3(0.0015, 0.0015, 0.0015));
  const double L = 0.04;
  Domain many(MPI_COMM_WORLD, model, bed, test::servo_lid_box(L), plain(1e-5, true));
  Domain one(MPI_COMM_SELF, model, bed, test::servo_lid_box(L), plain(1e-5, true));
  // A flat bed (31 x 31 x 16 mm): 4 ranks make a 2 x 2 grid, whose boxes meet along two cut lines.
  if (many.ranks() == 4) CHECK(many.grid().dims() == std::array<int, 3>{2, 2, 1});
  for (int block = 0; block < 20; ++block) {
    many.system().run(200);
    one.system().run(200);
  }
  // The lid is the same on every rank (its force summed in rank order).
  const double lid = many.system().walls()[5].point.z();
  double lo = 0.0, hi = 0.0;
  MPI_Allreduce(&lid, &lo, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&lid, &hi, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  CHECK(lo == hi);
  const Particles a = many.gather(), b = one.gather();
  REQUIRE(a.size() == b.size());
  const double mean_a = mean_height(a), mean_b = mean_height(b);
  const double lid_one = one.system().walls()[5].point.z();
  INFO(std::setprecision(10) << "lid " << lid << " m against one rank's " << lid_one << "; mean height " << mean_a << " against " << mean_b);
  // Rounding-level differences (the sums on a particle run in another order) grow in a settling
  // packing; the outcome stays within a hundredth of a radius.
  CHECK(std::abs(lid - lid_one) < 2e-5);
  CHECK(std::abs(mean_a - mean_b) < 2e-5);
  CHECK(lid < L - 0.005);  // the lid came down onto the bed
}

TEST_CASE("domain: more ranks than particles is refused with a message", "[mpi]") {
  if (world_size() == 1) return;
  const ContactModel model = test::model_with(test::frictional_rolling(), soft());
  Particles lone;
  lone.add(Vec3::Zero(), 1e-3, 2500.0, 0);
  CHECK_THROWS_AS(Domain(MPI_COMM_WORLD, model, lone, {}, plain(1e-5, false)), InputError);
}

namespace {

// Every rank's energy terms added up (the same on every rank).
EnergyBalance summed(const System& s) {
  EnergyBalance e = s.energy();
  for (double* t : e.terms()) {
    double all = 0.0;
    MPI_Allreduce(t, &all, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    *t = all;
  }
  return e;
}

}  // namespace

TEST_CASE("domain: the ranks' energy terms add up to one rank's, and a checkpoint keeps them", "[mpi]") {
  // The bed settling under the servo lid (friction, rolling resistance, damping, a moving wall).
  const ContactModel model = test::model_with(test::frictional_rolling(), soft());
  const Particles bed = gas(7, 7, 4, 0.2, Vec3(0.0015, 0.0015, 0.0015));
  const double L = 0.04;
  SystemOptions options = plain(1e-5, true);
  options.track_energy = true;
  Domain many(MPI_COMM_WORLD, model, bed, test::servo_lid_box(L), options);
  Domain one(MPI_COMM_SELF, model, bed, test::servo_lid_box(L), options);
  const double start = summed(many.system()).total();
  many.system().run(3000);
  one.system().run(3000);
  const EnergyBalance a = summed(many.system()), b = one.system().energy();
  INFO(std::setprecision(10) << "dissipated " << a.dissipated() << " J against one rank's " << b.dissipated() << "; wall work "
                             << a.wall_work << " against " << b.wall_work << "; total " << a.total() << " against " << b.total()
                             << " (start " << start << ")");
  // Each term counted once: a pair across ranks counted on both would add its share twice.
  REQUIRE(b.dissipated() > 0.0);
  CHECK(std::abs(a.dissipated() - b.dissipated()) < 1e-3 * b.dissipated());
  CHECK(std::abs(a.friction - b.friction) < 1e-3 * b.friction + 1e-15);
  CHECK(std::abs(a.wall_work - b.wall_work) < 1e-3 * std::abs(b.wall_work) + 1e-12);
  CHECK(std::abs(a.elastic() - b.elastic()) < 1e-2 * b.elastic() + 1e-12);
  CHECK(std::abs(a.total() - b.total()) < 1e-3 * b.dissipated());
  // A checkpoint carries the terms summed over time: one rank resumes with the ranks' totals.
  const std::string all = test::from_rank0(many.save_state());
  auto resumed = Domain::restore(MPI_COMM_SELF, model, all, test::servo_lid_box(L), options, "checkpoint");
  const EnergyBalance r = resumed->system().accumulated_energy();
  CHECK(std::abs(r.dissipated() - a.dissipated()) < 1e-12 * a.dissipated());
  CHECK(std::abs(r.wall_work - a.wall_work) < 1e-12 * std::abs(a.wall_work) + 1e-18);
}

namespace {

// A block of nx x ny x nz coated grains (EVCM at 150 C: 4 mm cores, coat factor 1.085) whose coats
// overlap their neighbours', so that every neighbour pair bonds at t = 0; the block drifts along x at
// `drift` [m/s] with random velocities up to 0.05 m/s on top, so it crosses the ranks' cuts with its bonds.
struct BondedBlock {
  ContactModel model{{}};
  Particles particles;
  double dt_s = 0.0;
};

BondedBlock bonded_block(int nx, int ny, int nz, double drift) {
  const std::string text = R"(name: bonded_block
materials:
  - {name: grain, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
temperature: 150 C
interactions:
  - {between: [grain, grain], normal: evcm, restitution: 0.3, friction: 0.7, bond_damping: 0.1}
particles:
  spheres:
    - {centre: [0 m, 0 m, 0 m], radius: 4.34 mm, material: grain, coat_factor: 1.085}
gravity: [0 m/s^2, 0 m/s^2, 0 m/s^2]
time: {step: 1e-6 s}
stages:
  - {name: run, duration: 1 ms}
output: {folder: out/bonded_block}
)";
  const Scene scene = read_scene(config::Document::parse(text, "bonded_block.yaml"));
  BondedBlock b;
  b.model = scene.model;
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double core = 4e-3, coat = 1.085 * core, spacing = 2.0 * coat * 0.98;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        const std::size_t s = b.particles.add(spacing * Vec3(i, j, k), coat, 2650.0, 0,
                                              Vec3(drift, 0.0, 0.0) + 0.05 * Vec3(u(rng), u(rng), u(rng)));
        b.particles.set_core(s, core);
      }
    }
  }
  b.dt_s = 0.2 * critical_time_step(b.particles, b.model, {}, {}).dt_s;
  return b;
}

long long global_bonds(const Domain& d) {
  long long mine = static_cast<long long>(d.system().bond_count()), all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return all;
}

}  // namespace

TEST_CASE("domain: EVCM bonds cross ranks whole, with their Burgers states", "[mpi]") {
  const BondedBlock b = bonded_block(12, 3, 3, 0.3);
  Domain many(MPI_COMM_WORLD, b.model, b.particles, {}, plain(b.dt_s, false));
  Domain one(MPI_COMM_SELF, b.model, b.particles, {}, plain(b.dt_s, false));
  const long long bonds0 = global_bonds(many);
  CHECK(bonds0 == static_cast<long long>(one.system().bond_count()));
  CHECK(bonds0 > 200);  // every neighbour pair of the block: 11*3*3 + 12*2*3 * 2 = 243
  // The block moves about two core diameters along x, across the cuts.
  const long long steps = static_cast<long long>(std::ceil(0.016 / 0.3 / b.dt_s));
  many.system().run(steps);
  one.system().run(steps);
  const long long bonds1 = global_bonds(many);
  INFO("bonds " << bonds0 << " -> " << bonds1 << " on " << many.ranks() << " ranks, " << one.system().bond_count()
                << " on one; " << steps << " steps of " << b.dt_s << " s");
  CHECK(bonds1 == static_cast<long long>(one.system().bond_count()));
  if (many.ranks() > 1) CHECK(many.handed_over() > 50);
  const Particles a = many.gather(), c = one.gather();
  REQUIRE(a.size() == c.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a.x[i] - c.x[i]).norm());
  INFO("largest position difference to one rank: " << worst << " m");
  // The bonds' Burgers states travelled with them: the block's shape matches one rank's to rounding.
  CHECK(worst < 1e-9);
  const double drift = (momentum(a) - momentum(b.particles)).norm() / momentum_scale(b.particles);
  INFO("momentum change relative to sum m|v|: " << drift);
  CHECK(drift < 1e-12);
}

TEST_CASE("domain: a checkpoint written on two ranks resumes on one rank and on all of them", "[mpi]") {
  // Ranks 0-1 (and 2-3) each run the same job on two ranks (one rank when the world has one).
  const int rank = test::world_rank();
  MPI_Comm writers;
  MPI_Comm_split(MPI_COMM_WORLD, rank / 2, rank, &writers);
  const ContactModel model = test::model_with(test::frictional_rolling(), soft());
  const Particles bed = gas(7, 7, 4, 0.2, Vec3(0.0015, 0.0015, 0.0015));
  const double L = 0.04;
  {
    Domain first(writers, model, bed, test::servo_lid_box(L), plain(1e-5, true));
    first.system().run(1500);
    const double saved_at = first.system().time_s();
    // World rank 0 wrote it (rank 0 of the first pair); every rank gets the same bytes.
    const std::string bytes = test::from_rank0(first.save_state());
    first.system().run(1500);
    const Particles reference = first.gather();
    const double lid = first.system().walls()[5].point.z();
    auto one = Domain::restore(MPI_COMM_SELF, model, bytes, test::servo_lid_box(L), plain(1e-5, true), "checkpoint");
    auto all = Domain::restore(MPI_COMM_WORLD, model, bytes, test::servo_lid_box(L), plain(1e-5, true), "checkpoint");
    CHECK(one->system().step_count() == 1500);
    CHECK(all->system().time_s() == saved_at);
    one->system().run(1500);
    all->system().run(1500);
    for (Domain* resumed : {one.get(), all.get()}) {
      const Particles p = resumed->gather();
      REQUIRE(p.size() == reference.size());
      double worst = 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, (p.x[i] - reference.x[i]).norm());
      const double lid_resumed = resumed->system().walls()[5].point.z();
      INFO("resumed on " << resumed->ranks() << " rank(s): largest position difference " << worst << " m, lid "
                         << std::setprecision(12) << lid_resumed << " against " << lid);
      // Rounding-level differences only: the resumed run builds its own neighbour list.
      CHECK(worst < 1e-7);
      CHECK(std::abs(lid_resumed - lid) < 1e-7);
      CHECK(lid_resumed < L - 0.005);
    }
  }
  MPI_Comm_free(&writers);
  CHECK_THROWS_AS(Domain::restore(MPI_COMM_SELF, model, "nonsense", test::servo_lid_box(L), plain(1e-5, true), "bad.bin"),
                  InputError);
}

TEST_CASE("domain: hybrid ranks and threads: the threads of a rank do not change its bytes", "[mpi]") {
  // 1280 spheres: above the one-thread size on each of 2 ranks. Within a rank any split over threads
  // gives the same bytes (tests/test_dem_threads.cpp), so the whole decomposed run does too.
  const ContactModel model = test::model_with(test::frictional_rolling(), soft());
  const Particles bed = gas(20, 8, 8, 0.3);
  auto run_with = [&](int threads) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    Domain d(MPI_COMM_WORLD, model, bed, test::servo_lid_box(0.11), plain(1e-5, true));
    d.system().run(800);
    omp_set_num_threads(before);
    return d.gather();
  };
  const Particles one = run_with(1), two = run_with(2);
  REQUIRE(one.size() == two.size());
  bool same = true;
  for (std::size_t i = 0; i < one.size(); ++i) same = same && one.x[i] == two.x[i] && one.v[i] == two.v[i];
  CHECK(same);
}

TEST_CASE("domain: an overlap beyond a radius on one rank stops every rank", "[mpi]") {
  const ContactModel model = test::model_with(test::frictional_rolling(), soft());
  Particles bed = gas(16, 4, 4, 0.1);
  // A sphere almost on top of the first one (the lowest x: the first rank's slab).
  bed.add(bed.x[0] + Vec3(0.2e-3, 0.0, 0.0), 2e-3, 2500.0, 0);
  CHECK_THROWS_AS(Domain(MPI_COMM_WORLD, model, bed, {}, plain(1e-5, false)), InputError);
}

TEST_CASE("domain: a rank whose slab starts empty takes particles later, with their wall histories", "[mpi]") {
  // Two columns of 48 spheres at x = 10 and 190 mm (a bed long in x: slabs on 4 ranks): the count
  // quantiles fall on equal coordinates and two slabs start empty. The columns fly apart at 0.5 m/s
  // into the frictional walls of a box; particles reach a rank that started empty, which must then
  // hold their wall springs.
  const ContactModel model = test::model_with(test::frictional_rolling(), soft());
  Particles bed;
  for (int column = 0; column < 2; ++column) {
    for (int k = 0; k < 48; ++k) {
      const double x = column == 0 ? 0.01 : 0.19;
      bed.add(Vec3(x, 0.005 + 0.0052 * (k % 6), 0.005 + 0.0052 * (k / 6)), 2e-3, 2500.0, 0,
              Vec3(column == 0 ? -0.5 : 0.5, 0.1 * (k % 3 - 1), 0.0));
    }
  }
  Domain many(MPI_COMM_WORLD, model, bed, test::box_walls(0.2), plain(1e-5, true));
  Domain one(MPI_COMM_SELF, model, bed, test::box_walls(0.2), plain(1e-5, true));
  if (many.ranks() == 4) CHECK(many.grid().dims() == std::array<int, 3>{4, 1, 1});
  auto own_count = [](const System& s) { return static_cast<int>(s.owned_end() - s.owned_begin()); };
  const bool started_empty = own_count(many.system()) == 0;
  int most = 0;
  for (int block = 0; block < 30; ++block) {
    many.system().run(100);
    one.system().run(100);
    most = std::max(most, own_count(many.system()));
  }
  // Some rank that started empty later held particles (on 4 ranks).
  int filled = started_empty && most > 0 ? 1 : 0, any_filled = 0;
  MPI_Allreduce(&filled, &any_filled, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (many.ranks() == 4) CHECK(any_filled == 1);
  const Particles a = many.gather(), b = one.gather();
  REQUIRE(a.size() == b.size());
  const double mean_a = mean_height(a), mean_b = mean_height(b);
  INFO("mean height " << mean_a << " m against one rank's " << mean_b);
  CHECK(std::abs(mean_a - mean_b) < 2e-5);
  // Every rank holds its own particles' wall springs, the one that started empty included.
  const System& s = many.system();
  int rows_ok = 1, all_ok = 0;
  for (std::size_t i = s.owned_begin(); i < s.owned_end(); ++i) rows_ok = rows_ok && s.wall_shear_of(i).size() == 6;
  MPI_Allreduce(&rows_ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  CHECK(all_ok == 1);
}
