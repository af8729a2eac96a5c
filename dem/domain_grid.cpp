// The grid of a domain decomposition: its layout and its recursive (weighted) quantile cuts.
#include "dem/domain_grid.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>

namespace pavetwin::dem {
namespace {

// `parts` - 1 cuts into `cuts` at the weight quantiles of the points c (coordinate, weight; sorted
// here): cut q follows the leading points whose weights sum to at most q / parts of the total, midway
// between the last of them and the next (with unit weights, the particle-count quantiles). With fewer
// points than parts the missing cuts repeat the last one (empty boxes).
void quantile_cuts(std::vector<std::pair<double, double>>& c, int parts, std::vector<double>& cuts) {
  std::sort(c.begin(), c.end());
  cuts.clear();
  const std::size_t n = c.size();
  double total = 0.0;
  for (const auto& [coordinate, weight] : c) total += weight;
  std::size_t k = 0;
  double below = 0.0;  // the weight of the first k points
  for (int q = 1; q < parts; ++q) {
    const double target = total * static_cast<double>(q) / static_cast<double>(parts);
    while (k < n && below + c[k].second <= target) below += c[k++].second;
    if (n == 0) {
      cuts.push_back(0.0);
    } else if (k == 0) {
      cuts.push_back(c[0].first);
    } else {
      cuts.push_back(0.5 * (c[k - 1].first + c[std::min(k, n - 1)].first));
    }
  }
}

int index_in(const std::vector<double>& cuts, double c) {
  return static_cast<int>(std::upper_bound(cuts.begin(), cuts.end(), c) - cuts.begin());
}

// The interval [lo, hi) of part k between `cuts` (infinite at the ends).
std::pair<double, double> interval(const std::vector<double>& cuts, int k) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const auto u = static_cast<std::size_t>(k);
  return {k == 0 ? -inf : cuts[u - 1], u == cuts.size() ? inf : cuts[u]};
}

}  // namespace

std::array<int, 3> DomainGrid::choose(int ranks, const Vec3& extent_m) {
  // Among the factorisations px py pz = ranks, the least cut area; of equal ones, the most cuts
  // along x, then along y (a cube's 7 ranks make slabs along x).
  const Vec3 e = extent_m.cwiseMax(Vec3::Constant(1e-9));
  std::array<int, 3> best{ranks, 1, 1};
  double best_area = std::numeric_limits<double>::infinity();
  for (int px = ranks; px >= 1; --px) {
    if (ranks % px != 0) continue;
    for (int py = ranks / px; py >= 1; --py) {
      if ((ranks / px) % py != 0) continue;
      const int pz = ranks / px / py;
      const double area = (px - 1) * e.y() * e.z() + (py - 1) * e.x() * e.z() + (pz - 1) * e.x() * e.y();
      if (area < best_area * (1.0 - 1e-12)) {
        best = {px, py, pz};
        best_area = area;
      }
    }
  }
  return best;
}

DomainGrid::DomainGrid(const std::array<int, 3>& dims, const std::vector<Vec3>& x) : dims_(dims) { recut(x, {}); }

void DomainGrid::recut(const std::vector<Vec3>& x, const std::vector<double>& weight) {
  const int px = dims_[0], py = dims_[1], pz = dims_[2];
  auto w = [&weight](std::size_t i) { return weight.empty() ? 1.0 : weight[i]; };
  std::vector<std::pair<double, double>>& c = coordinates_;
  c.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) c[i] = {x[i].x(), w(i)};
  quantile_cuts(c, px, x_cuts_);
  // Each slab's particles, then each column's (the lists keep their capacity between cuts).
  slabs_.resize(static_cast<std::size_t>(px));
  for (auto& members : slabs_) members.clear();
  for (std::size_t i = 0; i < x.size(); ++i) slabs_[static_cast<std::size_t>(index_in(x_cuts_, x[i].x()))].push_back(static_cast<std::uint32_t>(i));
  y_cuts_.resize(static_cast<std::size_t>(px));
  z_cuts_.resize(static_cast<std::size_t>(px * py));
  columns_.resize(static_cast<std::size_t>(py));
  for (int ix = 0; ix < px; ++ix) {
    const auto& members = slabs_[static_cast<std::size_t>(ix)];
    c.clear();
    for (const auto i : members) c.emplace_back(x[i].y(), w(i));
    auto& y_cuts = y_cuts_[static_cast<std::size_t>(ix)];
    quantile_cuts(c, py, y_cuts);
    for (auto& column : columns_) column.clear();
    for (const auto i : members) columns_[static_cast<std::size_t>(index_in(y_cuts, x[i].y()))].emplace_back(x[i].z(), w(i));
    for (int iy = 0; iy < py; ++iy) quantile_cuts(columns_[static_cast<std::size_t>(iy)], pz, z_cuts_[static_cast<std::size_t>(ix * py + iy)]);
  }
}

int DomainGrid::owner(const Vec3& x) const {
  const int ix = index_in(x_cuts_, x.x());
  const int iy = index_in(y_cuts_[static_cast<std::size_t>(ix)], x.y());
  const int iz = index_in(z_cuts_[static_cast<std::size_t>(ix * dims_[1] + iy)], x.z());
  return (ix * dims_[1] + iy) * dims_[2] + iz;
}

bool DomainGrid::near(const Vec3& x, int q, double width) const {
  const int iz = q % dims_[2], iy = (q / dims_[2]) % dims_[1], ix = q / (dims_[2] * dims_[1]);
  const auto [x0, x1] = interval(x_cuts_, ix);
  const auto [y0, y1] = interval(y_cuts_[static_cast<std::size_t>(ix)], iy);
  const auto [z0, z1] = interval(z_cuts_[static_cast<std::size_t>(ix * dims_[1] + iy)], iz);
  return x.x() >= x0 - width && x.x() < x1 + width && x.y() >= y0 - width && x.y() < y1 + width && x.z() >= z0 - width &&
         x.z() < z1 + width;
}

}  // namespace pavetwin::dem
