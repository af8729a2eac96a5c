// 3D grain labels: exact distance transform, h-maxima markers, seeded watershed, grain statistics.
#include "imaging/grains.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "common/errors.h"
#include "imaging/big_buffer.h"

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

// A bucket queue over distances quantised to 1/16 voxel, highest first, first in first out within
// a bucket: O(1) a push and a pop where a binary heap pays O(log n). An item pushed above the
// level being drained joins that level (a heap would pop it next as well).
class BucketQueue {
 public:
  explicit BucketQueue(float top) : buckets_(static_cast<std::size_t>(std::max(0.0f, top) * kPerVoxel) + 2) {}
  static constexpr float kPerVoxel = 16.0f;
  std::size_t level(float v) const { return std::min(buckets_.size() - 1, static_cast<std::size_t>(std::max(0.0f, v) * kPerVoxel)); }
  void push(float v, std::uint32_t i) { buckets_[std::min(level(v), current_)].push_back(i); }
  // The next item, or false when every bucket is drained.
  bool pop(std::uint32_t& i) {
    while (true) {
      auto& b = buckets_[current_];
      if (head_ < b.size()) {
        i = b[head_++];
        return true;
      }
      std::vector<std::uint32_t>().swap(b);
      head_ = 0;
      if (current_ == 0) return false;
      --current_;
    }
  }

 private:
  std::vector<std::vector<std::uint32_t>> buckets_;
  std::size_t current_ = buckets_.size() - 1, head_ = 0;
};

}  // namespace

BigVector<float> squared_distance_3d(std::span<const std::uint8_t> mask, int nx, int ny, int nz) {
  // "No background yet" is a value above any squared distance in the volume.
  const double big = 4.0 * (double(nx) * nx + double(ny) * ny + double(nz) * nz) + 1.0;
  // Squared distances are integers: exact in a float up to 2^24 (volumes up to 2400 voxels across).
  BigVector<float> d(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) d[i] = mask[i] ? static_cast<float>(big) : 0.0f;
  const int n = std::max({nx, ny, nz});
  std::vector<double> line(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n)), z(static_cast<std::size_t>(n) + 1);
  std::vector<int> v(static_cast<std::size_t>(n));
  auto idx = [&](int x, int y, int zz) { return (static_cast<std::size_t>(zz) * ny + y) * nx + x; };
  // Separable: along x, then y, then z. The frame's outside is not background: a grain cut by the
  // frame keeps its distance to the cut, which is what the markers should see.
  auto pass = [&](int len, auto&& at) {
    for (int i = 0; i < len; ++i) line[static_cast<std::size_t>(i)] = d[at(i)];
    dt_1d(line.data(), out.data(), len, v.data(), z.data());
    for (int i = 0; i < len; ++i) d[at(i)] = static_cast<float>(out[static_cast<std::size_t>(i)]);
  };
  for (int zz = 0; zz < nz; ++zz)
    for (int y = 0; y < ny; ++y) pass(nx, [&](int i) { return idx(i, y, zz); });
  for (int zz = 0; zz < nz; ++zz)
    for (int x = 0; x < nx; ++x) pass(ny, [&](int i) { return idx(x, i, zz); });
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) pass(nz, [&](int i) { return idx(x, y, i); });
  return d;
}

std::int32_t connected_components(std::span<const std::uint8_t> mask, int nx, int ny, int nz, std::span<std::int32_t> labels) {
  // Two passes with union-find (the classical raster algorithm): provisional labels from the three
  // neighbours already seen (x-1, y-1, z-1), unions where they meet; then every label replaced by
  // its root, numbered in the order each component's first voxel is met (as a flood fill would).
  const std::size_t n = mask.size(), row = static_cast<std::size_t>(nx), plane = row * ny;
  std::vector<std::int32_t> parent{0};
  auto find = [&](std::int32_t a) {
    while (parent[static_cast<std::size_t>(a)] != a) {
      parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
      a = parent[static_cast<std::size_t>(a)];
    }
    return a;
  };
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      const std::size_t start = z * plane + y * row;
      for (int x = 0; x < nx; ++x) {
        const std::size_t i = start + static_cast<std::size_t>(x);
        if (!mask[i]) {
          labels[i] = 0;
          continue;
        }
        std::int32_t l = 0;
        auto meet = [&](std::size_t j) {
          if (!labels[j]) return;
          const std::int32_t r = find(labels[j]);
          if (!l) {
            l = r;
          } else if (r != l) {
            const std::int32_t lo = std::min(r, l), hi = std::max(r, l);
            parent[static_cast<std::size_t>(hi)] = lo;
            l = lo;
          }
        };
        if (x > 0) meet(i - 1);
        if (y > 0) meet(i - row);
        if (z > 0) meet(i - plane);
        if (!l) {
          l = static_cast<std::int32_t>(parent.size());
          parent.push_back(l);
        }
        labels[i] = l;
      }
    }
  }
  std::vector<std::int32_t> final(parent.size(), 0);
  std::int32_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!labels[i]) continue;
    const auto r = static_cast<std::size_t>(find(labels[i]));
    if (!final[r]) final[r] = ++next;
    labels[i] = final[r];
  }
  return next;
}

namespace {

// The phases of the kept slices read slice by slice from the stack.
std::vector<std::uint8_t> kept_phases(const SliceStack& stack, const VoidProfile& phases, const SegmentOptions& segment) {
  std::vector<std::uint8_t> out;
  for (int k = phases.first_kept; k <= phases.last_kept; ++k) {
    const auto ph = phase_slice(stack, k, phases, segment);
    out.insert(out.end(), ph.begin(), ph.end());
  }
  return out;
}

}  // namespace

VoidConnectivity void_connectivity(const SliceStack& stack, const VoidProfile& phases, const SegmentOptions& segment,
                                   std::uint64_t max_bytes) {
  return void_connectivity(kept_phases(stack, phases, segment).data(), stack.width(), stack.height(), phases.last_kept - phases.first_kept + 1,
                           stack.name(), max_bytes);
}

VoidConnectivity void_connectivity(const std::uint8_t* phase, int nx, int ny, int nz, const std::string& name, std::uint64_t max_bytes) {
  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  if (n * 5 > max_bytes) {
    throw InputError(fmt::format("{}: void connectivity in 3D needs {:.2f} GiB, above the limit of {:.2f} GiB; crop the stack",
                                 name, n * 5 / 1073741824.0, max_bytes / 1073741824.0));
  }
  BigVector<std::uint8_t> mask(n);
  for (std::size_t i = 0; i < n; ++i) mask[i] = phase[i] == 0;
  BigVector<std::int32_t> labels(n);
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
  return label_grains(kept_phases(stack, phases, segment).data(), phases, stack.width(), stack.height(), stack.name(), o);
}

GrainLabels label_grains(const std::uint8_t* phase, const VoidProfile& phases, int nx, int ny, const std::string& name, const GrainOptions& o) {
  GrainLabels g;
  g.nx = nx;
  g.ny = ny;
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
                                   name, bytes / 1073741824.0, g.nx, g.ny, g.nz, o.max_bytes / 1073741824.0));
    }
  };
  refuse_above(n * 14);
  const std::uint8_t solid_phase = phases.two_phase ? 1 : 2;
  BigVector<std::uint8_t> mask(n), edge(n);  // every voxel written below
  auto idx = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * g.ny + y) * g.nx + x; };
  // One read per slice: the grain mask, and the voxels whose neighbour is outside the core or the
  // stack (grains there are cut).
  std::size_t grain_voxels = 0;
  for (int z = 0; z < g.nz; ++z) {
    const std::uint8_t* ph = phase + static_cast<std::size_t>(z) * g.nx * g.ny;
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
  g.labels.resize(n);
  std::int32_t next = 0;
  if (!o.split) {
    next = connected_components(mask, g.nx, g.ny, g.nz, g.labels);
  } else {
    std::fill(g.labels.begin(), g.labels.end(), 0);
    BigVector<float> f = squared_distance_3d(mask, g.nx, g.ny, g.nz);
    for (auto& v : f) v = std::sqrt(v);
    // h-maxima: reconstruction by dilation of f - h under f; the domes f - R that reach h mark grains.
    if (n >= (std::size_t{1} << 32)) throw InputError(fmt::format("{}: more than 2^32 voxels to label; crop the stack", name));
    const float top = *std::max_element(f.begin(), f.end());
    BigVector<float> r(n);
    std::fill(r.begin(), r.end(), 0.0f);
    BucketQueue pq(top);
    for (std::size_t i = 0; i < n; ++i) {
      if (!mask[i]) continue;
      r[i] = std::max(0.0f, f[i] - static_cast<float>(o.h_voxels));
      pq.push(r[i], static_cast<std::uint32_t>(i));
    }
    // A voxel off the frame's and the stack's faces (edge 0) has all six neighbours inside: offsets
    // suffice; the others check their bounds.
    const std::ptrdiff_t row = g.nx, plane = static_cast<std::ptrdiff_t>(g.nx) * g.ny;
    const std::ptrdiff_t offsets[6] = {1, -1, row, -row, plane, -plane};
    auto visit = [&](std::size_t p, auto&& fn) {
      if (!edge[p]) {
        for (const std::ptrdiff_t d : offsets) fn(static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + d));
        return;
      }
      const int x = static_cast<int>(p % g.nx), y = static_cast<int>((p / g.nx) % g.ny), z = static_cast<int>(p / (static_cast<std::size_t>(g.nx) * g.ny));
      for (const auto& d : kNeighbours) {
        const int xx = x + d[0], yy = y + d[1], zz = z + d[2];
        if (xx < 0 || yy < 0 || zz < 0 || xx >= g.nx || yy >= g.ny || zz >= g.nz) continue;
        fn(idx(xx, yy, zz));
      }
    };
    // The reconstruction is the same whatever the order of the updates (a fixed point); the queue
    // only keeps the work near linear.
    for (std::uint32_t p = 0; pq.pop(p);) {
      visit(p, [&](std::size_t q) {
        if (!mask[q]) return;
        const float cand = std::min(r[p], f[q]);
        if (cand > r[q]) {
          r[q] = cand;
          pq.push(cand, static_cast<std::uint32_t>(q));
        }
      });
    }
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
    BigVector<float>().swap(r);
    // Seeded watershed on -f: flood the highest distances first (to 1/16 voxel); ties in arrival order.
    BucketQueue flood(top);
    for (std::size_t i = 0; i < n; ++i) {
      if (g.labels[i]) flood.push(f[i], static_cast<std::uint32_t>(i));
    }
    for (std::uint32_t p = 0; flood.pop(p);) {
      visit(p, [&](std::size_t q) {
        if (mask[q] && !g.labels[q]) {
          g.labels[q] = g.labels[p];
          flood.push(f[q], static_cast<std::uint32_t>(q));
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
