// 3D grain labels: exact distance transform, h-maxima markers, seeded watershed, grain statistics.
#include "imaging/grains.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::imaging {
namespace {

// 1-D squared distance transform of f (0 on background, `big` on foreground), Felzenszwalb &
// Huttenlocher 2012, "Distance transforms of sampled functions": the lower envelope of parabolas.
void dt_1d(const double* f, double* d, int n, int* v, double* z) {
  const double inf = std::numeric_limits<double>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  auto cross = [&](int q, int p) { return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p)); };
  for (int q = 1; q < n; ++q) {
    double s = cross(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = cross(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = double(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

constexpr int kNeighbours[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

}  // namespace

std::vector<float> squared_distance_3d(const std::vector<std::uint8_t>& mask, int nx, int ny, int nz) {
  // "No background yet" is a value above any squared distance in the volume.
  const double big = 4.0 * (double(nx) * nx + double(ny) * ny + double(nz) * nz) + 1.0;
  std::vector<double> d(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) d[i] = mask[i] ? big : 0.0;
  const int n = std::max({nx, ny, nz});
  std::vector<double> line(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n)), z(static_cast<std::size_t>(n) + 1);
  std::vector<int> v(static_cast<std::size_t>(n));
  auto idx = [&](int x, int y, int zz) { return (static_cast<std::size_t>(zz) * ny + y) * nx + x; };
  // Separable: along x, then y, then z. The frame's outside is not background: a grain cut by the
  // frame keeps its distance to the cut, which is what the markers should see.
  auto pass = [&](int len, auto&& at) {
    for (int i = 0; i < len; ++i) line[static_cast<std::size_t>(i)] = d[at(i)];
    dt_1d(line.data(), out.data(), len, v.data(), z.data());
    for (int i = 0; i < len; ++i) d[at(i)] = out[static_cast<std::size_t>(i)];
  };
  for (int zz = 0; zz < nz; ++zz)
    for (int y = 0; y < ny; ++y) pass(nx, [&](int i) { return idx(i, y, zz); });
  for (int zz = 0; zz < nz; ++zz)
    for (int x = 0; x < nx; ++x) pass(ny, [&](int i) { return idx(x, i, zz); });
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) pass(nz, [&](int i) { return idx(x, y, i); });
  std::vector<float> result(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) result[i] = static_cast<float>(std::min(d[i], big));
  return result;
}

std::int32_t connected_components(const std::vector<std::uint8_t>& mask, int nx, int ny, int nz, std::vector<std::int32_t>& labels) {
  const std::size_t n = mask.size();
  labels.assign(n, 0);
  auto idx = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * ny + y) * nx + x; };
  std::int32_t next = 0;
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < n; ++i) {
    if (!mask[i] || labels[i]) continue;
    labels[i] = ++next;
    todo.push_back(i);
    while (!todo.empty()) {
      const std::size_t p = todo.back();
      todo.pop_back();
      const int x = static_cast<int>(p % nx), y = static_cast<int>((p / nx) % ny), z = static_cast<int>(p / (static_cast<std::size_t>(nx) * ny));
      for (const auto& d : kNeighbours) {
        const int xx = x + d[0], yy = y + d[1], zz = z + d[2];
        if (xx < 0 || yy < 0 || zz < 0 || xx >= nx || yy >= ny || zz >= nz) continue;
        const std::size_t q = idx(xx, yy, zz);
        if (mask[q] && !labels[q]) {
          labels[q] = next;
          todo.push_back(q);
        }
      }
    }
  }
  return next;
}

VoidConnectivity void_connectivity(const SliceStack& stack, const VoidProfile& phases, const SegmentOptions& segment,
                                   std::uint64_t max_bytes) {
  const int nx = stack.width(), ny = stack.height(), nz = phases.last_kept - phases.first_kept + 1;
  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  if (n * 5 > max_bytes) {
    throw InputError(fmt::format("{}: void connectivity in 3D needs {:.2f} GiB, above the limit of {:.2f} GiB; crop the stack",
                                 stack.name(), n * 5 / 1073741824.0, max_bytes / 1073741824.0));
  }
  std::vector<std::uint8_t> mask(n, 0);
  for (int z = 0; z < nz; ++z) {
    const auto ph = phase_slice(stack, phases.first_kept + z, phases, segment);
    for (std::size_t i = 0; i < ph.size(); ++i) mask[static_cast<std::size_t>(z) * ph.size() + i] = ph[i] == 0;
  }
  std::vector<std::int32_t> labels;
  const std::int32_t count = connected_components(mask, nx, ny, nz, labels);
  std::vector<long> voxels(static_cast<std::size_t>(count) + 1, 0);
  std::vector<std::uint8_t> bottom(voxels.size(), 0), top(voxels.size(), 0);
  const std::size_t plane = static_cast<std::size_t>(nx) * ny;
  for (std::size_t i = 0; i < n; ++i) {
    const auto l = static_cast<std::size_t>(labels[i]);
    if (!l) continue;
    ++voxels[l];
    if (i < plane) bottom[l] = 1;
    if (i >= n - plane) top[l] = 1;
  }
  VoidConnectivity v;
  for (std::size_t l = 1; l < voxels.size(); ++l) {
    VoidCluster c;
    c.voxels = voxels[l];
    c.equivalent_diameter_px = std::cbrt(6.0 * static_cast<double>(c.voxels) / M_PI);
    c.percolates = bottom[l] && top[l];
    c.touches_end = bottom[l] || top[l];
    v.void_voxels += c.voxels;
    if (c.percolates) v.percolating_voxels += c.voxels;
    if (!c.touches_end) v.isolated_voxels += c.voxels;
    v.clusters.push_back(c);
  }
  std::sort(v.clusters.begin(), v.clusters.end(), [](const auto& a, const auto& b) { return a.voxels > b.voxels; });
  return v;
}

GrainLabels label_grains(const SliceStack& stack, const VoidProfile& phases, const SegmentOptions& segment, const GrainOptions& o) {
  GrainLabels g;
  g.nx = stack.width();
  g.ny = stack.height();
  g.nz = phases.last_kept - phases.first_kept + 1;
  g.first_slice = phases.first_kept;
  const std::size_t n = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
  // What label_grains holds: mask and edge flags (1 + 1 bytes), labels, distances and their
  // reconstruction (4 + 4 + 4), and in one queue at a time about 24 bytes per grain voxel (the
  // reconstruction's queue is freed before the flood's is filled).
  auto refuse_above = [&](std::uint64_t bytes) {
    g.bytes_needed = bytes;
    if (bytes > o.max_bytes) {
      throw InputError(fmt::format("{}: labelling grains in 3D needs {:.2f} GiB for {} x {} x {} voxels, above the limit of {:.2f} GiB; "
                                   "crop the stack (--first/--last) or raise --max-memory",
                                   stack.name(), bytes / 1073741824.0, g.nx, g.ny, g.nz, o.max_bytes / 1073741824.0));
    }
  };
  refuse_above(n * 14);
  const std::uint8_t solid_phase = phases.two_phase ? 1 : 2;
  std::vector<std::uint8_t> mask(n, 0), edge(n, 0);
  auto idx = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * g.ny + y) * g.nx + x; };
  // One read per slice: the grain mask, and the voxels whose neighbour is outside the core or the
  // stack (grains there are cut).
  std::size_t grain_voxels = 0;
  for (int z = 0; z < g.nz; ++z) {
    const auto ph = phase_slice(stack, phases.first_kept + z, phases, segment);
    for (int y = 0; y < g.ny; ++y) {
      for (int x = 0; x < g.nx; ++x) {
        const std::size_t px = static_cast<std::size_t>(y) * g.nx + x;
        mask[idx(x, y, z)] = ph[px] == solid_phase;
        grain_voxels += ph[px] == solid_phase;
        bool e = z == 0 || z == g.nz - 1 || x == 0 || y == 0 || x == g.nx - 1 || y == g.ny - 1;
        for (int k = 0; k < 4 && !e; ++k) {
          const int xx = x + kNeighbours[k][0], yy = y + kNeighbours[k][1];
          e = ph[static_cast<std::size_t>(yy) * g.nx + xx] == kOutsideCore;
        }
        edge[idx(x, y, z)] = e;
      }
    }
  }
  if (o.split) refuse_above(n * 14 + grain_voxels * 24);
  g.labels.assign(n, 0);
  std::int32_t next = 0;
  if (!o.split) {
    next = connected_components(mask, g.nx, g.ny, g.nz, g.labels);
  } else {
    std::vector<float> f = squared_distance_3d(mask, g.nx, g.ny, g.nz);
    for (auto& v : f) v = std::sqrt(v);
    // h-maxima: reconstruction by dilation of f - h under f; the domes f - R that reach h mark grains.
    std::vector<float> r(n, 0.0f);
    using Item = std::pair<float, std::size_t>;
    std::priority_queue<Item> pq;
    for (std::size_t i = 0; i < n; ++i) {
      if (!mask[i]) continue;
      r[i] = std::max(0.0f, f[i] - static_cast<float>(o.h_voxels));
      pq.push({r[i], i});
    }
    auto visit = [&](std::size_t p, auto&& fn) {
      const int x = static_cast<int>(p % g.nx), y = static_cast<int>((p / g.nx) % g.ny), z = static_cast<int>(p / (static_cast<std::size_t>(g.nx) * g.ny));
      for (const auto& d : kNeighbours) {
        const int xx = x + d[0], yy = y + d[1], zz = z + d[2];
        if (xx < 0 || yy < 0 || zz < 0 || xx >= g.nx || yy >= g.ny || zz >= g.nz) continue;
        fn(idx(xx, yy, zz));
      }
    };
    while (!pq.empty()) {
      const auto [val, p] = pq.top();
      pq.pop();
      if (val < r[p]) continue;
      visit(p, [&](std::size_t q) {
        if (!mask[q]) return;
        const float cand = std::min(r[p], f[q]);
        if (cand > r[q]) {
          r[q] = cand;
          pq.push({cand, q});
        }
      });
    }
    std::priority_queue<Item>().swap(pq);  // its storage is not needed by the flood below
    // Markers: connected domes of height h.
    const float tol = 1e-3f;
    std::vector<std::size_t> work;
    for (std::size_t i = 0; i < n; ++i) {
      if (!mask[i] || g.labels[i] || f[i] - r[i] < static_cast<float>(o.h_voxels) - tol) continue;
      g.labels[i] = ++next;
      work.push_back(i);
      while (!work.empty()) {
        const std::size_t p = work.back();
        work.pop_back();
        visit(p, [&](std::size_t q) {
          if (mask[q] && !g.labels[q] && f[q] - r[q] >= static_cast<float>(o.h_voxels) - tol) {
            g.labels[q] = next;
            work.push_back(q);
          }
        });
      }
    }
    std::vector<float>().swap(r);
    // Seeded watershed on -f: flood the highest distances first; ties in arrival order.
    using Flood = std::tuple<float, std::int64_t, std::size_t>;
    std::priority_queue<Flood> flood;
    std::int64_t order = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (g.labels[i]) flood.push({f[i], -order++, i});
    }
    while (!flood.empty()) {
      const auto [fv, ord, p] = flood.top();
      flood.pop();
      visit(p, [&](std::size_t q) {
        if (mask[q] && !g.labels[q]) {
          g.labels[q] = g.labels[p];
          flood.push({f[q], -order++, q});
        }
      });
    }
  }
  // Statistics; grains below min_voxels are removed and the labels renumbered.
  struct Acc {
    long n = 0;
    double s[3] = {0, 0, 0}, ss[6] = {0, 0, 0, 0, 0, 0};
    bool edge = false;
  };
  std::vector<Acc> acc(static_cast<std::size_t>(next) + 1);
  for (int z = 0; z < g.nz; ++z) {
    for (int y = 0; y < g.ny; ++y) {
      for (int x = 0; x < g.nx; ++x) {
        const std::size_t i = idx(x, y, z);
        const auto l = g.labels[i];
        if (!l) continue;
        Acc& a = acc[static_cast<std::size_t>(l)];
        const double p[3] = {x + 0.5, y + 0.5, z + 0.5};
        ++a.n;
        for (int k = 0; k < 3; ++k) a.s[k] += p[k];
        a.ss[0] += p[0] * p[0];
        a.ss[1] += p[1] * p[1];
        a.ss[2] += p[2] * p[2];
        a.ss[3] += p[0] * p[1];
        a.ss[4] += p[0] * p[2];
        a.ss[5] += p[1] * p[2];
        a.edge = a.edge || edge[i];
      }
    }
  }
  std::vector<std::int32_t> renumber(acc.size(), 0);
  for (std::size_t l = 1; l < acc.size(); ++l) {
    const Acc& a = acc[l];
    if (a.n < o.min_voxels) continue;
    Grain gr;
    gr.label = static_cast<int>(g.grains.size()) + 1;
    renumber[l] = gr.label;
    gr.voxels = a.n;
    const double nn = static_cast<double>(a.n);
    for (int k = 0; k < 3; ++k) gr.centroid_px[static_cast<std::size_t>(k)] = a.s[k] / nn;
    const auto& c = gr.centroid_px;
    Eigen::Matrix3d cov;
    cov(0, 0) = a.ss[0] / nn - c[0] * c[0] + 1.0 / 12;  // + the voxel's own second moment
    cov(1, 1) = a.ss[1] / nn - c[1] * c[1] + 1.0 / 12;
    cov(2, 2) = a.ss[2] / nn - c[2] * c[2] + 1.0 / 12;
    cov(0, 1) = cov(1, 0) = a.ss[3] / nn - c[0] * c[1];
    cov(0, 2) = cov(2, 0) = a.ss[4] / nn - c[0] * c[2];
    cov(1, 2) = cov(2, 1) = a.ss[5] / nn - c[1] * c[2];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    for (int k = 0; k < 3; ++k) {
      const int e = 2 - k;  // eigenvalues ascend: largest first
      gr.axis_lengths_px[static_cast<std::size_t>(k)] = 2.0 * std::sqrt(5.0 * std::max(0.0, es.eigenvalues()(e)));
      for (int j = 0; j < 3; ++j) gr.axes[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] = es.eigenvectors()(j, e);
    }
    gr.equivalent_diameter_px = std::cbrt(6.0 * nn / M_PI);
    gr.sieve_px = gr.axis_lengths_px[1];
    gr.touches_edge = a.edge;
    g.grains.push_back(gr);
  }
  for (auto& l : g.labels) l = renumber[static_cast<std::size_t>(l)];
  return g;
}

}  // namespace pavetwin::imaging
