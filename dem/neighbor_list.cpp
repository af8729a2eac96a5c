// Cell-grid construction of Verlet lists, and Morton ordering.
#include "dem/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <omp.h>

#include "common/errors.h"
#include "dem/binary_io.h"
#include "dem/headroom.h"

namespace pavetwin::dem {

std::size_t NeighborList::bytes() const {
  std::size_t b = held_bytes(first_) + held_bytes(second_) + held_bytes(row_begin_) + held_bytes(col_begin_) + held_bytes(col_pairs_) + held_bytes(pair_col_) +
                  held_bytes(x_at_build_) + held_bytes(cell_of_) + held_bytes(cell_start_) + held_bytes(cell_items_) + held_bytes(fill_) +
                  held_bytes(sorted_reach_);
  for (const auto& t : thread_pairs_) b += held_bytes(t);
  return b;
}

namespace {

struct Grid {
  Vec3 lo;
  double h;
  long nx, ny, nz;
  long index(long cx, long cy, long cz) const { return (cz * ny + cy) * nx + cx; }
  long coord(double v, double lo_v, long n) const {
    return std::clamp(static_cast<long>(std::floor((v - lo_v) / h)), 0L, n - 1);
  }
};

Grid make_grid(std::span<const Vec3> x, double h, std::size_t max_cells) {
  Vec3 lo = x[0], hi = x[0];
  for (const auto& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Grid g{lo, h, 1, 1, 1};
  // Counted in doubles before any cast: a blown-up run's far particles would overflow a long.
  const Vec3 span = hi - lo;
  if (!span.allFinite()) throw InputError("a particle position is not finite: the run blew up; reduce the time step");
  for (;;) {
    const Vec3 n = (span / g.h).array().floor() + 1.0;
    if (n.prod() <= static_cast<double>(max_cells)) {
      g.nx = static_cast<long>(n.x());
      g.ny = static_cast<long>(n.y());
      g.nz = static_cast<long>(n.z());
      return g;
    }
    g.h *= 1.5;  // sparse or runaway particles: coarser cells, bounded memory
  }
}

std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

void NeighborList::build(std::span<const Vec3> x, std::span<const double> reach, double skin_m,
                         std::span<const std::int32_t> clump,
                         std::span<const std::pair<std::uint32_t, std::uint32_t>> keep, std::pair<std::size_t, std::size_t> own) {
  const std::size_t n = x.size();
  skin_m_ = skin_m;
  ++builds_;
  x_at_build_.assign(x.begin(), x.end());
  first_.clear();
  second_.clear();
  row_begin_.assign(n + 1, 0);
  col_begin_.assign(n + 1, 0);
  col_pairs_.clear();
  if (n == 0) return;

  // Cell size from the small spheres (20th percentile of reach), so they search 27 cells.
  sorted_reach_.assign(reach.begin(), reach.end());
  auto& sorted = sorted_reach_;
  const std::size_t k20 = sorted.size() / 5;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(k20), sorted.end());
  cell_m_ = std::max(2.0 * sorted[k20] + skin_m, 1e-12);
  const Grid g = make_grid(x, cell_m_, std::max<std::size_t>(64, 4 * n));
  cell_m_ = g.h;
  const long ncells = g.nx * g.ny * g.nz;

  // Counting sort of the spheres into cells.
  cell_of_.resize(n);
  assign_grown(cell_start_, static_cast<std::size_t>(ncells) + 1, 0u);
  for (std::size_t i = 0; i < n; ++i) {
    const long c = g.index(g.coord(x[i].x(), g.lo.x(), g.nx), g.coord(x[i].y(), g.lo.y(), g.ny),
                           g.coord(x[i].z(), g.lo.z(), g.nz));
    cell_of_[i] = static_cast<std::uint32_t>(c);
    ++cell_start_[static_cast<std::size_t>(c) + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  cell_items_.resize(n);
  {
    assign_grown(fill_, cell_start_.begin(), cell_start_.end() - 1);
    auto& fill = fill_;
    for (std::size_t i = 0; i < n; ++i) cell_items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Each sphere i finds partners j with reach_j <= reach_i (ties: j > i) within its own stencil.
  const int threads = omp_get_max_threads();
  thread_pairs_.resize(static_cast<std::size_t>(threads));
  for (auto& t : thread_pairs_) t.clear();  // a serial region fills only the first
#pragma omp parallel num_threads(threads) if (n > 512)
  {
    auto& local = thread_pairs_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const double ri = reach[i];
      const bool ghost = i < own.first || i >= own.second;
      const long s = static_cast<long>(std::ceil((2.0 * ri + skin_m) / g.h));
      const long cx = g.coord(x[i].x(), g.lo.x(), g.nx), cy = g.coord(x[i].y(), g.lo.y(), g.ny),
                 cz = g.coord(x[i].z(), g.lo.z(), g.nz);
      for (long z = std::max(0L, cz - s); z <= std::min(g.nz - 1, cz + s); ++z) {
        for (long y = std::max(0L, cy - s); y <= std::min(g.ny - 1, cy + s); ++y) {
          for (long xx = std::max(0L, cx - s); xx <= std::min(g.nx - 1, cx + s); ++xx) {
            const long c = g.index(xx, y, z);
            for (std::uint32_t q = cell_start_[static_cast<std::size_t>(c)]; q < cell_start_[static_cast<std::size_t>(c) + 1]; ++q) {
              const std::uint32_t j = cell_items_[q];
              const double rj = reach[j];
              if (rj > ri || (rj == ri && j <= i)) continue;
              if (!clump.empty() && clump[i] >= 0 && clump[i] == clump[j]) continue;
              if (ghost && (j < own.first || j >= own.second)) continue;
              const double cut = ri + rj + skin_m;
              if ((x[j] - x[i]).squaredNorm() < cut * cut) {
                local.push_back(static_cast<std::uint32_t>(std::min<std::size_t>(i, j)));
                local.push_back(static_cast<std::uint32_t>(std::max<std::size_t>(i, j)));
              }
            }
          }
        }
      }
    }
  }

  // Pairs that must stay (bonds stretched beyond the skin); duplicates are removed below.
  for (const auto& [a, b] : keep) {
    thread_pairs_[0].push_back(a);
    thread_pairs_[0].push_back(b);
  }
  // Group by the first index (counting sort), then sort each row by the second: the order is
  // independent of the thread count.
  std::size_t total = 0;
  for (const auto& t : thread_pairs_) {
    for (std::size_t q = 0; q < t.size(); q += 2) ++row_begin_[t[q] + 1];
    total += t.size() / 2;
  }
  std::partial_sum(row_begin_.begin(), row_begin_.end(), row_begin_.begin());
  resize_grown(first_, total);
  resize_grown(second_, total);
  {
    assign_grown(fill_, row_begin_.begin(), row_begin_.end() - 1);
    auto& fill = fill_;
    for (const auto& t : thread_pairs_) {
      for (std::size_t q = 0; q < t.size(); q += 2) {
        const std::uint32_t k = fill[t[q]]++;
        first_[k] = t[q];
        second_[k] = t[q + 1];
      }
    }
  }
#pragma omp parallel for schedule(static) if (n > 512)
  for (std::size_t a = 0; a < n; ++a) {
    std::sort(second_.begin() + row_begin_[a], second_.begin() + row_begin_[a + 1]);
  }
  if (!keep.empty()) {
    // Drop the kept pairs the search found as well.
    std::size_t w = 0;
    std::uint32_t start = 0;
    for (std::size_t a = 0; a < n; ++a) {
      const std::uint32_t end = row_begin_[a + 1];
      for (std::uint32_t k = start; k < end; ++k) {
        if (k > start && second_[k] == second_[k - 1]) continue;
        first_[w] = first_[k];
        second_[w] = second_[k];
        ++w;
      }
      start = end;
      row_begin_[a + 1] = static_cast<std::uint32_t>(w);
    }
    first_.resize(w);
    second_.resize(w);
    total = w;
  }
  for (std::size_t k = 0; k < total; ++k) ++col_begin_[second_[k] + 1];
  std::partial_sum(col_begin_.begin(), col_begin_.end(), col_begin_.begin());
  resize_grown(col_pairs_, total);
  {
    assign_grown(fill_, col_begin_.begin(), col_begin_.end() - 1);
    auto& fill = fill_;
    for (std::size_t k = 0; k < total; ++k) col_pairs_[fill[second_[k]]++] = static_cast<std::uint32_t>(k);
  }
  index_columns();
}

void NeighborList::index_columns() {
  resize_grown(pair_col_, col_pairs_.size());
  for (std::size_t q = 0; q < col_pairs_.size(); ++q) pair_col_[col_pairs_[q]] = static_cast<std::uint32_t>(q);
}

void NeighborList::morton_order(std::span<const Vec3> x, double cell_m, std::vector<std::uint32_t>& order,
                                std::vector<std::uint64_t>& code) {
  const std::size_t n = x.size();
  order.resize(n);
  if (n == 0) return;
  Vec3 lo = x[0];
  for (const auto& p : x) lo = lo.cwiseMin(p);
  code.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c = ((x[i] - lo) / cell_m).cwiseMin(2097151.0);  // 21 bits per axis
    code[i] = spread_bits(static_cast<std::uint64_t>(c.x())) | spread_bits(static_cast<std::uint64_t>(c.y())) << 1 |
              spread_bits(static_cast<std::uint64_t>(c.z())) << 2;
  }
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return code[a] != code[b] ? code[a] < code[b] : a < b;
  });
}

void NeighborList::save(BinaryWriter& w) const {
  w.put(first_);
  w.put(second_);
  w.put(row_begin_);
  w.put(col_begin_);
  w.put(col_pairs_);
  w.put(x_at_build_);
  w.put(cell_m_);
  w.put(skin_m_);
  w.put(builds_);
}

void NeighborList::restore(BinaryReader& r) {
  r.get(first_);
  r.get(second_);
  r.get(row_begin_);
  r.get(col_begin_);
  r.get(col_pairs_);
  index_columns();
  r.get(x_at_build_);
  cell_m_ = r.get<double>();
  skin_m_ = r.get<double>();
  builds_ = r.get<long long>();
}

}  // namespace pavetwin::dem
