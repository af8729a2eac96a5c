// Otsu thresholds on binned histograms.
#include "imaging/thresholds.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::imaging {

double Histogram::bin_width() const { return static_cast<double>(hi - lo + 1) / static_cast<double>(counts.size()); }

std::uint64_t Histogram::total() const {
  std::uint64_t n = 0;
  for (auto c : counts) n += c;
  return n;
}

Histogram make_histogram(std::uint32_t lo, std::uint32_t hi, int bins) {
  Histogram h;
  h.lo = lo;
  h.hi = std::max(hi, lo);
  h.counts.assign(static_cast<std::size_t>(std::clamp<long>(bins, 1, static_cast<long>(h.hi - h.lo + 1))), 0);
  h.inv_width = 1.0 / h.bin_width();
  return h;
}

void add_to_histogram(Histogram& h, std::uint16_t v) {
  if (v < h.lo || v > h.hi) return;
  const auto b = static_cast<std::size_t>((v - h.lo) * h.inv_width);
  ++h.counts[std::min(b, h.counts.size() - 1)];
}

namespace {

struct Prefix {
  std::vector<double> w, m;  // cumulative counts and first moments (by bin centre)
  double class_var(std::size_t a, std::size_t b) const {  // between-class term of bins [a, b)
    const double n = w[b] - w[a];
    if (n <= 0.0) return 0.0;
    const double mu = m[b] - m[a];
    return mu * mu / n;
  }
};

Prefix prefix(const Histogram& h) {
  Prefix p;
  p.w.assign(h.counts.size() + 1, 0.0);
  p.m.assign(h.counts.size() + 1, 0.0);
  for (std::size_t b = 0; b < h.counts.size(); ++b) {
    p.w[b + 1] = p.w[b] + static_cast<double>(h.counts[b]);
    p.m[b + 1] = p.m[b] + static_cast<double>(h.counts[b]) * (static_cast<double>(b) + 0.5);
  }
  return p;
}

std::uint32_t grey_at_bin(const Histogram& h, std::size_t b) {
  return static_cast<std::uint32_t>(std::lround(h.value_of(static_cast<double>(b))));
}

}  // namespace

std::uint32_t otsu_threshold(const Histogram& h) {
  if (h.total() == 0) throw InputError("Otsu threshold: the histogram is empty (no voxels inside the mask)");
  const Prefix p = prefix(h);
  const std::size_t n = h.counts.size();
  double best = -1.0;
  std::size_t at = 1;
  for (std::size_t t = 1; t < n; ++t) {
    const double v = p.class_var(0, t) + p.class_var(t, n);
    if (v > best) {
      best = v;
      at = t;
    }
  }
  return grey_at_bin(h, at);
}

std::vector<std::uint32_t> multi_otsu_3(const Histogram& h) {
  if (h.total() == 0) throw InputError("multi-level Otsu: the histogram is empty (no voxels inside the mask)");
  const Prefix p = prefix(h);
  const std::size_t n = h.counts.size();
  if (n < 3) throw InputError("multi-level Otsu: fewer than 3 grey levels; the stack cannot hold three phases");
  double best = -1.0;
  std::size_t a0 = 1, a1 = 2;
  for (std::size_t t0 = 1; t0 + 1 < n; ++t0) {
    const double first = p.class_var(0, t0);
    for (std::size_t t1 = t0 + 1; t1 < n; ++t1) {
      const double v = first + p.class_var(t0, t1) + p.class_var(t1, n);
      if (v > best) {
        best = v;
        a0 = t0;
        a1 = t1;
      }
    }
  }
  return {grey_at_bin(h, a0), grey_at_bin(h, a1)};
}

namespace {

std::vector<double> smoothed(const Histogram& h) {
  const std::size_t n = h.counts.size();
  std::vector<double> smooth(n, 0.0);
  for (std::size_t b = 0; b < n; ++b) {
    for (std::size_t k = b >= 2 ? b - 2 : 0; k <= std::min(n - 1, b + 2); ++k) smooth[b] += static_cast<double>(h.counts[k]);
  }
  return smooth;
}

}  // namespace

std::vector<ClassPeak> class_peaks(const Histogram& h, const std::vector<double>& thresholds) {
  const std::vector<double> smooth = smoothed(h);
  std::vector<double> edges{static_cast<double>(h.lo)};
  edges.insert(edges.end(), thresholds.begin(), thresholds.end());
  edges.push_back(static_cast<double>(h.hi) + 1.0);
  std::vector<ClassPeak> peaks;
  for (std::size_t c = 0; c + 1 < edges.size(); ++c) {
    ClassPeak p;
    p.grey = 0.5 * (edges[c] + edges[c + 1]);
    for (std::size_t b = 0; b < smooth.size(); ++b) {
      const double centre = h.value_of(static_cast<double>(b) + 0.5);
      if (centre < edges[c] || centre >= edges[c + 1] || smooth[b] <= p.height) continue;
      p.height = smooth[b];
      p.bin = static_cast<long>(b);
      p.grey = centre;
    }
    peaks.push_back(p);
  }
  return peaks;
}

std::vector<double> midpoint_thresholds(const Histogram& h, const std::vector<ClassPeak>& peaks, const std::vector<double>& fallback) {
  const std::vector<double> smooth = smoothed(h);
  std::vector<double> t;
  for (std::size_t c = 0; c + 1 < peaks.size(); ++c) {
    const ClassPeak &a = peaks[c], &b = peaks[c + 1];
    bool dip = false;
    if (a.bin >= 0 && b.bin > a.bin + 1) {
      const double valley = *std::min_element(smooth.begin() + a.bin + 1, smooth.begin() + b.bin);
      dip = valley < 0.5 * std::min(a.height, b.height);
    }
    t.push_back(dip ? 0.5 * (a.grey + b.grey) : fallback[c]);
  }
  return t;
}

}  // namespace pavetwin::imaging
