// One rank's engine: the Domain's System, with the whole scene's measures gathered or summed.
#include "dem/domain_engine.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "common/errors.h"
#include "dem/domain.h"
#include "dem/insertion.h"
#include "dem/mpi_collectives.h"
#include "dem/scene.h"
#include "dem/vtk_output.h"

namespace pavetwin::dem {
namespace {

class DomainEngine final : public Engine {
 public:
  DomainEngine(MPI_Comm comm, const Scene& scene)
      : comm_(comm), scene_(scene), domain_(std::make_unique<Domain>(comm, scene.model, scene.particles, scene.walls, scene.options, scene.clumps)) {}

  System& system() override { return domain_->system(); }
  bool root() const override { return domain_->rank() == 0; }
  const Particles& bed() override {
    bed_ = domain_->gather();
    return bed_;
  }
  EnergyBalance energy() override {
    EnergyBalance e = system().energy();
    const auto terms = e.terms();
    std::vector<double> mine;
    for (const double* t : terms) mine.push_back(*t);
    const std::vector<double> sum = sum_over_ranks(mine);
    for (std::size_t k = 0; k < terms.size(); ++k) *terms[k] = sum[k];
    return e;
  }
  Counts counts() override {
    const System& s = system();
    const std::vector<double> sum = sum_over_ranks({static_cast<double>(s.contact_count()), static_cast<double>(s.wall_contact_count()),
                                                    static_cast<double>(s.bond_count())});
    return {static_cast<std::size_t>(sum[0]), static_cast<std::size_t>(sum[1]), static_cast<std::size_t>(sum[2])};
  }
  double kinetic_ratio() override {
    // dem/insertion.h's kinetic_ratio over the whole bed, from the ranks' sums.
    const System& s = system();
    const Particles& p = s.particles();
    double ke = 0.0, mass = 0.0, d = 0.0;
    for (std::size_t i = s.owned_begin(); i < s.owned_end(); ++i) {
      ke += 0.5 * p.mass[i] * p.v[i].squaredNorm();
      mass += p.mass[i];
      d += 2.0 * p.radius[i];
    }
    const std::vector<double> sum = sum_over_ranks({ke, mass, d, static_cast<double>(s.owned_end() - s.owned_begin())});
    return dem::kinetic_ratio(sum[0], sum[1], sum[2], sum[3], s.options().gravity.norm());
  }
  System::Memory memory() override {
    const System::Memory m = system().memory();
    const std::vector<double> sum =
        sum_over_ranks({static_cast<double>(m.particles), static_cast<double>(m.coats), static_cast<double>(m.clumps),
                        static_cast<double>(m.neighbour_list), static_cast<double>(m.pair_forces),
                        static_cast<double>(m.tangential_history), static_cast<double>(m.bonds)});
    System::Memory out;
    std::size_t* fields[] = {&out.particles, &out.coats, &out.clumps, &out.neighbour_list, &out.pair_forces, &out.tangential_history,
                             &out.bonds};
    for (std::size_t k = 0; k < sum.size(); ++k) *fields[k] = static_cast<std::size_t>(sum[k]);
    return out;
  }
  ParticleState particle(std::int64_t id) override {
    // The owner's copy (ghosts are copies of it too, but only one rank owns it): ten numbers (with
    // the radius) and a flag from every rank, the owner's taken.
    const System& s = system();
    const Particles& p = s.particles();
    std::vector<double> mine(11, 0.0);
    if (const auto i = own_slot(id)) {
      for (int k = 0; k < 3; ++k) {
        mine[static_cast<std::size_t>(k)] = p.x[*i][k];
        mine[static_cast<std::size_t>(3 + k)] = p.v[*i][k];
        mine[static_cast<std::size_t>(6 + k)] = p.omega[*i][k];
      }
      mine[9] = p.radius[*i];
      mine[10] = 1.0;
    }
    const std::vector<double> every = allgather(mine);
    for (std::size_t q = 0; q < every.size() / 11; ++q) {
      const double* at = every.data() + 11 * q;
      if (at[10] == 1.0) return {Vec3(at[0], at[1], at[2]), Vec3(at[3], at[4], at[5]), Vec3(at[6], at[7], at[8]), at[9]};
    }
    throw InputError(fmt::format("no particle with id {}", id));
  }
  System::PairReading pair_reading(std::int64_t a, std::int64_t b) override {
    // The owner of a reads the pair when it holds b too (as own or ghost: then it lists their pair,
    // if they are within the list's reach); the ranks agree on whose reading it is.
    const bool owner = own_slot(a).has_value();
    const System::PairReading r = owner ? system().pair_reading(a, b) : System::PairReading{.seen = false};
    const std::vector<double> every = allgather({owner && r.seen ? 1.0 : 0.0, r.normal_force_N, r.overlap_m, r.tangential_force_N,
                                                 r.bending_moment_Nm, r.torsion_moment_Nm});
    for (std::size_t q = 0; q < every.size() / 6; ++q) {
      const double* at = every.data() + 6 * q;
      if (at[0] == 1.0) return {at[1], at[2], at[3], at[4], at[5]};
    }
    // The owner of a lacks b: they are farther apart than a ghost width, with no force between them.
    const ParticleState pa = particle(a), pb = particle(b);
    return {.overlap_m = pa.radius_m + pb.radius_m - (pb.x - pa.x).norm()};
  }
  bool any(bool flag) override { return domain_->any(flag ? 1u : 0u) != 0; }
  void share(std::string& bytes) override {
    unsigned long long n = bytes.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm_);
    bytes.resize(n);
    // In pieces below INT_MAX bytes (MPI counts are ints).
    constexpr unsigned long long kPiece = 1ull << 30;
    for (unsigned long long at = 0; at < n; at += kPiece) {
      MPI_Bcast(bytes.data() + at, static_cast<int>(std::min(kPiece, n - at)), MPI_BYTE, 0, comm_);
    }
  }
  void snapshot(const std::filesystem::path& file, bool contacts) override {
    const Particles& p = bed();
    if (!contacts) {
      if (root()) write_particles_vtp(file, p);
      return;
    }
    // The contact lines: each rank's listed pairs whose first particle it owns (each pair once), as
    // stable ids, gathered on rank 0 and put into the bed's slots there (the bed is sorted by id).
    const System& s = system();
    const NeighborList& nl = s.neighbors();
    BinaryWriter mine;
    for (std::size_t k = 0; k < nl.pair_count(); ++k) {
      const std::uint32_t a = nl.first()[k], b = nl.second()[k];
      if (a < s.owned_begin() || a >= s.owned_end()) continue;
      mine.put(s.particles().id[a]);
      mine.put(s.particles().id[b]);
    }
    const std::string every = gather_bytes(comm_, mine.bytes(), false);
    if (!root()) return;
    auto slot = [&p](std::int64_t id) {
      return static_cast<std::uint32_t>(std::lower_bound(p.id.begin(), p.id.end(), id) - p.id.begin());
    };
    std::vector<std::array<std::uint32_t, 2>> pairs;
    pairs.reserve(every.size() / 16);
    BinaryReader r(every, "the gathered contact lines");
    while (!r.done()) {
      const auto a = r.get<std::int64_t>();
      pairs.push_back({slot(a), slot(r.get<std::int64_t>())});
    }
    write_particles_vtp(file, p, &pairs);
  }
  std::string save_state(bool& portable) override {
    portable = true;
    return domain_->save_state();
  }
  void restore_state(std::string_view state, bool portable, const std::string& name) override {
    domain_ = Domain::restore(comm_, scene_.model, scene_.particles, scene_.clumps, state, portable, scene_.walls, scene_.options, name);
  }

 private:
  // The slot of particle `id` when this rank owns it.
  std::optional<std::size_t> own_slot(std::int64_t id) {
    const System& s = system();
    const auto i = s.find_slot(id);
    return i && *i >= s.owned_begin() && *i < s.owned_end() ? i : std::nullopt;
  }
  // Every rank's values, rank after rank, on every rank.
  std::vector<double> allgather(const std::vector<double>& mine) const {
    std::vector<double> every(mine.size() * static_cast<std::size_t>(domain_->ranks()));
    MPI_Allgather(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, every.data(), static_cast<int>(mine.size()), MPI_DOUBLE,
                  comm_);
    return every;
  }
  // Element-wise sums over the ranks, added in rank order: the same bytes on every rank.
  std::vector<double> sum_over_ranks(const std::vector<double>& mine) const {
    const std::vector<double> every = allgather(mine);
    std::vector<double> sum(mine.size(), 0.0);
    for (std::size_t q = 0; q < every.size() / mine.size(); ++q) {
      for (std::size_t k = 0; k < mine.size(); ++k) sum[k] += every[q * mine.size() + k];
    }
    return sum;
  }

  MPI_Comm comm_;
  const Scene& scene_;
  std::unique_ptr<Domain> domain_;
  Particles bed_;
};

}  // namespace

std::unique_ptr<Engine> make_domain_engine(MPI_Comm comm, const Scene& scene) { return std::make_unique<DomainEngine>(comm, scene); }

}  // namespace pavetwin::dem
