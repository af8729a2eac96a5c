// Domain decomposition over MPI: the cuts, the hand-over at rebuilds, the ghosts' refresh and the wall
// sums (dem/domain.h says how they fit together).
#include "dem/domain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "common/errors.h"
#include "dem/mpi_collectives.h"

namespace pavetwin::dem {

Domain::Domain(MPI_Comm comm, ContactModel model, const Particles& all, std::vector<Wall> walls, SystemOptions options,
               const Clumps& clumps, const std::array<int, 3>& boxes)
    : comm_(comm), rank_(comm_rank(comm)), ranks_(comm_size(comm)) {
  if (boxes != std::array<int, 3>{0, 0, 0} && (std::min({boxes[0], boxes[1], boxes[2]}) < 1 || boxes[0] * boxes[1] * boxes[2] != ranks_)) {
    throw InputError(fmt::format("a layout of {} x {} x {} boxes for {} ranks: the three counts must multiply to the rank count",
                                 boxes[0], boxes[1], boxes[2], ranks_));
  }
  layout_ = ParticleLayout::of(model, all, walls);
  if (ranks_ == 1) {
    options.halo = nullptr;
    system_ = std::make_unique<System>(std::move(model), all, std::move(walls), std::move(options), clumps);
    return;
  }
  const std::size_t n = all.size();
  if (n < static_cast<std::size_t>(ranks_)) {
    throw InputError(fmt::format("{} ranks for {} particles would leave a rank without a domain; run on at most {} ranks",
                                 ranks_, n, n));
  }
  // The skin every rank uses: System's default from the whole bed, not from a rank's part of it.
  if (options.skin_m <= 0.0) options.skin_m = System::default_skin_m(all);
  double rmax = 0.0;
  Vec3 lo = all.x[0], hi = all.x[0];
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, all.radius[i]);
    lo = lo.cwiseMin(all.x[i]);
    hi = hi.cwiseMax(all.x[i]);
  }
  // A clump's members are own particles of the rank of its centre, so they reach beyond its box by
  // up to the largest member offset: the ghosts around a box reach that much further.
  double reach = 0.0;
  for (std::size_t i = 0; i < n && all.has_clumps(); ++i) {
    if (all.clump[i] >= 0) reach = std::max(reach, all.body_offset[i].norm());
  }
  ghost_width_m_ = 2.0 * rmax + options.skin_m + (model.any_evcm() ? rmax : 0.0) + reach;
  morton_cell_m_ = 2.0 * rmax;
  grid_ = DomainGrid(boxes[0] > 0 ? boxes : DomainGrid::choose(ranks_, hi - lo), all.x);
  // This rank's own particles, in Morton order, and its clumps (those whose centre is in its box,
  // with every member); the System's construction asks for its ghosts (redistribute) before its
  // first forces.
  std::vector<std::int32_t> local(clumps.size(), -1);
  Clumps mine;
  for (std::size_t c = 0; c < clumps.size(); ++c) {
    if (grid_.owner(clumps.x[c]) != rank_) continue;
    local[c] = static_cast<std::int32_t>(mine.size());
    mine.append(clumps, c);
  }
  Particles own;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t c = all.has_clumps() ? all.clump[i] : -1;
    if (c >= 0 && static_cast<std::size_t>(c) >= clumps.size()) {
      throw InputError(fmt::format("particle {} names clump {}, which is not there", all.id[i], c));
    }
    if ((c >= 0 ? local[static_cast<std::size_t>(c)] >= 0 : grid_.owner(all.x[i]) == rank_)) {
      own_.append(all, i);
      if (c >= 0) own_.clump.back() = local[static_cast<std::size_t>(c)];
    }
  }
  NeighborList::morton_order(own_.x, morton_cell_m_, order_, code_);
  for (const std::uint32_t i : order_) own.append(own_, i);
  options.halo = this;
  options.ghosts_before = options.ghosts_after = 0;
  send_.resize(static_cast<std::size_t>(ranks_));
  ghost_slots_.resize(static_cast<std::size_t>(ranks_));
  system_ = std::make_unique<System>(std::move(model), std::move(own), std::move(walls), std::move(options), std::move(mine));
}

int Domain::owner_of(const System& s, std::size_t i) const {
  const Particles& p = s.particles();
  const std::int32_t c = p.has_clumps() ? p.clump[i] : -1;
  return grid_.owner(c >= 0 ? s.clumps().x[static_cast<std::size_t>(c)] : p.x[i]);
}

void Domain::exchange(std::vector<std::string_view>& from) {
  const auto R = static_cast<std::size_t>(ranks_);
  send_count_.resize(R);
  recv_count_.resize(R);
  for (std::size_t q = 0; q < R; ++q) send_count_[q] = static_cast<int>(send_[q].bytes().size());
  MPI_Alltoall(send_count_.data(), 1, MPI_INT, recv_count_.data(), 1, MPI_INT, comm_);
  send_all_.resize(static_cast<std::size_t>(displacements(send_count_, send_displ_)));
  for (std::size_t q = 0; q < R; ++q) std::copy(send_[q].bytes().begin(), send_[q].bytes().end(), send_all_.begin() + send_displ_[q]);
  recv_.resize(static_cast<std::size_t>(displacements(recv_count_, recv_displ_)));
  MPI_Alltoallv(send_all_.data(), send_count_.data(), send_displ_.data(), MPI_BYTE, recv_.data(), recv_count_.data(),
                recv_displ_.data(), MPI_BYTE, comm_);
  traffic_.handover_bytes += static_cast<double>(send_all_.size());
  from.resize(R);
  for (std::size_t q = 0; q < R; ++q) from[q] = std::string_view(recv_).substr(static_cast<std::size_t>(recv_displ_[q]),
                                                                              static_cast<std::size_t>(recv_count_[q]));
}

void Domain::recut(const System& s) {
  // Load balance by the estimated work of the steps (System::own_work: the particles and their pairs'
  // cost with the current list, a deterministic function of the state): new cuts when a rank holds
  // more than 5 % above the mean. Cut by particle count, the field roller's 2 ranks were 16 % apart
  // (perf: one rank's time waiting in MPI; docs/mpi.md).
  const Particles& p = s.particles();
  const int own = static_cast<int>(s.owned_end() - s.owned_begin());
  s.own_work(recut_own_work_);
  const double mine = std::accumulate(recut_own_work_.begin(), recut_own_work_.end(), 0.0);
  work_.resize(static_cast<std::size_t>(ranks_));
  MPI_Allgather(&mine, 1, MPI_DOUBLE, work_.data(), 1, MPI_DOUBLE, comm_);
  const double total = std::accumulate(work_.begin(), work_.end(), 0.0);
  if (*std::max_element(work_.begin(), work_.end()) <= 1.05 * total / ranks_) return;
  // Every rank's centres (three doubles each, packed in a Vec3) and their work, in rank order.
  std::vector<int>& counts = counts_;
  counts.resize(static_cast<std::size_t>(ranks_));
  MPI_Allgather(&own, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
  recut_work_.resize(static_cast<std::size_t>(displacements(counts, recut_displ_)));
  MPI_Allgatherv(recut_own_work_.data(), own, MPI_DOUBLE, recut_work_.data(), counts.data(), recut_displ_.data(), MPI_DOUBLE, comm_);
  std::vector<int>& doubles = recut_doubles_;
  doubles.resize(counts.size());
  for (std::size_t q = 0; q < counts.size(); ++q) doubles[q] = 3 * counts[q];
  recut_x_.resize(static_cast<std::size_t>(displacements(doubles, recut_displ_)) / 3);
  MPI_Allgatherv(p.x.data() + s.owned_begin(), 3 * own, MPI_DOUBLE, recut_x_.data(), doubles.data(), recut_displ_.data(), MPI_DOUBLE,
                 comm_);
  grid_.recut(recut_x_, recut_work_);
}

void Domain::redistribute(System& s) {
  const auto R = static_cast<std::size_t>(ranks_);
  const double t0 = MPI_Wtime();
  ++traffic_.redistributions;
  recut(s);
  const Particles& p = s.particles();
  // 1. Particles that left this box go to their new owners with their wall rows and the histories of
  //    their pairs (this rank holds every pair of its own particles); clump members go with their body.
  s.export_history(histories_);
  for (auto& w : send_) w.clear();
  own_.clear();
  own_shear_.clear();
  own_bonds_.clear();
  migrant_to_.clear();
  auto keep_walls = [&](std::size_t i) {
    const auto sh = s.wall_shear_of(i);
    own_shear_.insert(own_shear_.end(), sh.begin(), sh.end());
    const auto bo = s.wall_bonds_of(i);
    own_bonds_.insert(own_bonds_.end(), bo.begin(), bo.end());
  };
  // Bodies go with the rank of their centre; the ones that stay keep their ids for now.
  const Clumps& clumps = s.clumps();
  own_clumps_.clear();
  for (auto& w : bodies_to_) w.clear();
  bodies_to_.resize(R);
  for (std::size_t c = 0; c < clumps.size(); ++c) {
    const int q = grid_.owner(clumps.x[c]);
    if (q == rank_) {
      own_clumps_.append(clumps, c);
    } else {
      put_body(bodies_to_[static_cast<std::size_t>(q)], clumps, c);
    }
  }
  for (std::size_t i = s.owned_begin(); i < s.owned_end(); ++i) {
    const int q = owner_of(s, i);
    if (q == rank_) {
      own_.append(p, i);
      if (p.has_clumps() && p.clump[i] >= 0) own_.clump.back() = static_cast<std::int32_t>(clumps.id[static_cast<std::size_t>(p.clump[i])]);
      keep_walls(i);
      continue;
    }
    put_particle_with_walls(send_[static_cast<std::size_t>(q)], s, i, layout_);
    migrant_to_.emplace_back(p.id[i], q);
    ++handed_over_;
  }
  std::sort(migrant_to_.begin(), migrant_to_.end());
  auto destination = [this](std::int64_t id) {
    const auto it = std::lower_bound(migrant_to_.begin(), migrant_to_.end(), std::pair<std::int64_t, int>{id, -1});
    return it != migrant_to_.end() && it->first == id ? it->second : -1;
  };
  // Each rank's part: its migrants, then their pairs' histories (a count first), then their bodies.
  pairs_to_.resize(R);
  for (auto& list : pairs_to_) list.clear();
  for (std::size_t h = 0; h < histories_.size(); ++h) {
    const int qa = destination(histories_[h].first), qb = destination(histories_[h].second);
    if (qa >= 0) pairs_to_[static_cast<std::size_t>(qa)].push_back(static_cast<std::uint32_t>(h));
    if (qb >= 0 && qb != qa) pairs_to_[static_cast<std::size_t>(qb)].push_back(static_cast<std::uint32_t>(h));
  }
  framed_.resize(R);
  for (std::size_t q = 0; q < R; ++q) {
    BinaryWriter& w = framed_[q];
    w.clear();
    w.put(send_[q].bytes());
    w.put<std::uint64_t>(pairs_to_[q].size());
    for (const std::uint32_t h : pairs_to_[q]) put_pair_history(w, histories_[h]);
    w.put(bodies_to_[q].bytes());
  }
  std::swap(send_, framed_);
  auto& from = from_;
  exchange(from);
  for (std::size_t q = 0; q < R; ++q) {
    if (from[q].empty()) continue;
    // (The readers' names are short enough not to allocate: a rebuild allocates nothing once its
    // buffers have grown.)
    BinaryReader r(from[q], "a hand-over");
    BinaryReader m(r.get_view(), "its migrants");
    while (!m.done()) get_particle_with_walls(m, own_, own_shear_, own_bonds_, layout_);
    const auto count = r.get<std::uint64_t>();
    for (std::uint64_t h = 0; h < count; ++h) histories_.push_back(get_pair_history(r));
    BinaryReader b(r.get_view(), "its bodies");
    while (!b.done()) get_body(b, own_clumps_);
  }
  // The bodies by id, their members pointed at them.
  sort_bodies(own_clumps_, next_clumps_, own_, "a domain hand-over", order_);
  // 2. The new own set in Morton order, then the ghosts each rank needs of it.
  NeighborList::morton_order(own_.x, morton_cell_m_, order_, code_);
  for (auto& w : send_) w.clear();
  for (auto& g : ghost_slots_) g.clear();
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const std::size_t i = order_[k];
    for (int q = 0; q < ranks_; ++q) {
      if (q == rank_ || !grid_.near(own_.x[i], q, ghost_width_m_)) continue;
      pack(send_[static_cast<std::size_t>(q)], own_, i);
      ghost_slots_[static_cast<std::size_t>(q)].push_back(static_cast<std::uint32_t>(k));
    }
  }
  exchange(from);
  next_.clear();
  for (int q = 0; q < rank_; ++q) {
    BinaryReader r(from[static_cast<std::size_t>(q)], "its ghosts");
    while (!r.done()) unpack(r, next_);
  }
  const std::size_t before = next_.size();
  next_shear_.assign(before * layout_.shear_rows(), Vec3::Zero());
  next_bonds_.assign(before * layout_.bond_rows(), BondState{});
  const std::size_t ns = layout_.shear_rows(), nb = layout_.bond_rows();
  for (const std::uint32_t i : order_) {
    next_.append(own_, i);
    next_shear_.insert(next_shear_.end(), own_shear_.begin() + i * ns, own_shear_.begin() + (i + 1) * ns);
    next_bonds_.insert(next_bonds_.end(), own_bonds_.begin() + i * nb, own_bonds_.begin() + (i + 1) * nb);
  }
  const std::size_t own_end = next_.size();
  for (int q = rank_ + 1; q < ranks_; ++q) {
    BinaryReader r(from[static_cast<std::size_t>(q)], "its ghosts");
    while (!r.done()) unpack(r, next_);
  }
  const std::size_t after = next_.size() - own_end;
  next_shear_.resize(next_.size() * ns, Vec3::Zero());
  next_bonds_.resize(next_.size() * nb, BondState{});
  // The refresh's counts: 9 doubles a ghost each way; own slots shift by the ghosts before them.
  refresh_send_count_.assign(R, 0);
  refresh_recv_count_.assign(R, 0);
  for (std::size_t q = 0; q < R; ++q) {
    for (auto& k : ghost_slots_[q]) k += static_cast<std::uint32_t>(before);
    refresh_send_count_[q] = static_cast<int>(9 * ghost_slots_[q].size());
  }
  MPI_Alltoall(refresh_send_count_.data(), 1, MPI_INT, refresh_recv_count_.data(), 1, MPI_INT, comm_);
  refresh_send_.resize(static_cast<std::size_t>(displacements(refresh_send_count_, refresh_send_displ_)));
  refresh_recv_.resize(static_cast<std::size_t>(displacements(refresh_recv_count_, refresh_recv_displ_)));
  traffic_.exchange_s += MPI_Wtime() - t0;
  s.adopt(next_, before, after, histories_, next_shear_, next_bonds_, &next_clumps_);
}

void Domain::refresh(System& s) {
  const double t0 = MPI_Wtime();
  ++traffic_.refreshes;
  traffic_.refresh_bytes += static_cast<double>(refresh_send_.size() * sizeof(double));
  Particles& p = s.particles();
  double* out = refresh_send_.data();
  for (const auto& slots : ghost_slots_) {
    for (const std::uint32_t i : slots) {
      for (const Vec3* v : {&p.x[i], &p.v[i], &p.omega[i]}) {
        std::copy(v->data(), v->data() + 3, out);
        out += 3;
      }
    }
  }
  MPI_Alltoallv(refresh_send_.data(), refresh_send_count_.data(), refresh_send_displ_.data(), MPI_DOUBLE, refresh_recv_.data(),
                refresh_recv_count_.data(), refresh_recv_displ_.data(), MPI_DOUBLE, comm_);
  // Ghosts arrive in rank order: those of lower ranks fill the slots before the own ones, the rest those after.
  const double* in = refresh_recv_.data();
  const std::size_t ghosts = refresh_recv_.size() / 9;
  for (std::size_t g = 0; g < ghosts; ++g) {
    const std::size_t i = g < s.owned_begin() ? g : s.owned_end() + (g - s.owned_begin());
    for (Vec3* v : {&p.x[i], &p.v[i], &p.omega[i]}) {
      std::copy(in, in + 3, v->data());
      in += 3;
    }
  }
  traffic_.exchange_s += MPI_Wtime() - t0;
}

unsigned Domain::any(unsigned flags) {
  const double t0 = MPI_Wtime();
  unsigned all = 0;
  MPI_Allreduce(&flags, &all, 1, MPI_UNSIGNED, MPI_BOR, comm_);
  traffic_.exchange_s += MPI_Wtime() - t0;
  return all;
}

unsigned Domain::sum_walls(std::vector<Wall>& walls, unsigned flags) {
  const double t0 = MPI_Wtime();
  // Per rank: six doubles a wall, then the flags (a small integer, exact as a double).
  std::vector<double>& mine = wall_mine_;
  std::vector<double>& every = wall_every_;
  mine.resize(6 * walls.size() + 1);
  every.resize(mine.size() * static_cast<std::size_t>(ranks_));
  for (std::size_t w = 0; w < walls.size(); ++w) {
    std::copy(walls[w].force.data(), walls[w].force.data() + 3, mine.begin() + 6 * w);
    std::copy(walls[w].torque.data(), walls[w].torque.data() + 3, mine.begin() + 6 * w + 3);
  }
  mine.back() = static_cast<double>(flags);
  MPI_Allgather(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, every.data(), static_cast<int>(mine.size()), MPI_DOUBLE, comm_);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (std::size_t q = 0; q < static_cast<std::size_t>(ranks_); ++q) {
      const double* at = every.data() + q * mine.size() + 6 * w;
      f += Vec3(at[0], at[1], at[2]);
      t += Vec3(at[3], at[4], at[5]);
    }
    walls[w].force = f;
    walls[w].torque = t;
  }
  unsigned all = 0;
  for (std::size_t q = 0; q < static_cast<std::size_t>(ranks_); ++q) all |= static_cast<unsigned>(every[(q + 1) * mine.size() - 1]);
  traffic_.exchange_s += MPI_Wtime() - t0;
  return all;
}


Particles Domain::gather() const {
  const System& s = *system_;
  BinaryWriter w;
  for (std::size_t i = s.owned_begin(); i < s.owned_end(); ++i) pack_particle(w, s.particles(), i, layout_, &s.clumps());
  const std::string bytes = gather_bytes(comm_, w.bytes(), true);
  Particles unsorted, all;
  BinaryReader r(bytes, "the gathered particles");
  while (!r.done()) unpack(r, unsorted);
  for (const auto i : by_id(unsorted)) all.append(unsorted, i);
  return all;
}

// What a checkpoint holds beyond the bed: the clock, the walls, the wall rows by particle and the
// pair histories.
std::string Domain::save_state() const {
  const System& s = *system_;
  const StateParts mine_parts = own_state_parts(s, layout_);
  const StateParts all{gather_bytes(comm_, mine_parts.particles, false), gather_bytes(comm_, mine_parts.pairs, false),
                       gather_bytes(comm_, mine_parts.bodies, false)};
  // The energy terms summed over time, every rank's added in rank order.
  EnergyBalance mine = s.accumulated_energy(), sum;
  std::vector<double> terms, every;
  for (const double* t : mine.accumulated()) terms.push_back(*t);
  const auto n = terms.size();
  every.resize(n * static_cast<std::size_t>(ranks_));
  MPI_Gather(terms.data(), static_cast<int>(n), MPI_DOUBLE, every.data(), static_cast<int>(n), MPI_DOUBLE, 0, comm_);
  if (rank_ != 0) return {};
  const auto into = sum.accumulated();
  for (std::size_t q = 0; q < static_cast<std::size_t>(ranks_); ++q) {
    for (std::size_t k = 0; k < n; ++k) *into[k] += every[q * n + k];
  }
  return portable_state(s, layout_, all, sum);
}

std::unique_ptr<Domain> Domain::restore(MPI_Comm comm, ContactModel model, std::string_view bytes, std::vector<Wall> walls,
                                        SystemOptions options, const std::string& name) {
  const PortableState state = read_portable_state(bytes, std::move(walls), options, name);
  options.warn_overlaps = false;
  auto domain = std::make_unique<Domain>(comm, std::move(model), state.particles, state.walls, std::move(options), state.clumps);
  apply_portable_state(domain->system(), state, domain->rank() == 0);
  return domain;
}

std::unique_ptr<Domain> Domain::restore(MPI_Comm comm, const ContactModel& model, const Particles& bed, const Clumps& clumps,
                                        std::string_view state, bool portable, std::vector<Wall> walls, SystemOptions options,
                                        const std::string& name) {
  if (portable) return restore(comm, model, state, std::move(walls), std::move(options), name);
  SystemOptions one_options = options;
  one_options.halo = nullptr;
  System one(model, bed, walls, one_options, clumps);
  one.restore_state(state, name);
  return restore(comm, model, portable_state(one), std::move(walls), std::move(options), name);
}

long long Domain::handed_over() const {
  long long all = 0;
  MPI_Allreduce(&handed_over_, &all, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  return all;
}

Domain::Traffic Domain::traffic() const {
  double mine[3] = {traffic_.refresh_bytes, traffic_.handover_bytes, traffic_.exchange_s}, all[3] = {};
  MPI_Allreduce(mine, all, 3, MPI_DOUBLE, MPI_SUM, comm_);
  return {all[0], all[1], all[2], traffic_.refreshes, traffic_.redistributions};
}

std::size_t Domain::particle_count() const {
  const System& s = *system_;
  unsigned long long mine = s.owned_end() - s.owned_begin(), all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm_);
  return static_cast<std::size_t>(all);
}

}  // namespace pavetwin::dem
