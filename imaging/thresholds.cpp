// Robust grey ranges, Otsu thresholds over occupied levels, and the peak-midpoint refinement.
#include "imaging/thresholds.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::imaging {

std::size_t GreyHistogram::bin_of(double grey) const {
  const double b = std::floor((grey - lo) / width);
  if (!(b > 0.0)) return 0;
  return std::min(counts.size() - 1, static_cast<std::size_t>(b));
}

std::uint64_t GreyHistogram::total() const {
  std::uint64_t n = 0;
  for (auto c : counts) n += c;
  return n;
}

std::size_t GreyHistogram::occupied() const {
  return static_cast<std::size_t>(std::count_if(counts.begin(), counts.end(), [](std::uint64_t c) { return c > 0; }));
}

GreyHistogram make_histogram(double lo, double hi, double width) {
  GreyHistogram h;
  h.lo = lo;
  h.width = width > 0 ? width : 1.0;
  h.counts.assign(static_cast<std::size_t>(std::max(1.0, std::ceil((hi - lo) / h.width))), 0);
  return h;
}

GreyRange robust_range(const std::vector<std::uint64_t>& level_counts) {
  GreyRange r;
  std::uint64_t n = 0;
  for (auto c : level_counts) n += c;
  if (n == 0) return r;
  auto quantile = [&](double q) {
    const auto need = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n)));
    std::uint64_t cum = 0;
    for (std::size_t g = 0; g < level_counts.size(); ++g) {
      cum += level_counts[g];
      if (cum >= std::max<std::uint64_t>(1, need)) return static_cast<std::uint32_t>(g);
    }
    return static_cast<std::uint32_t>(level_counts.size() - 1);
  };
  r.q_lo = quantile(0.001);
  r.q_hi = quantile(0.999);
  const double spread = static_cast<double>(r.q_hi - r.q_lo);
  // Widened by half the spread, but no wider than the occupied levels.
  std::size_t g_min = 0, g_max = level_counts.size() - 1;
  while (!level_counts[g_min]) ++g_min;
  while (!level_counts[g_max]) --g_max;
  r.lo = static_cast<std::uint32_t>(std::max(static_cast<double>(g_min), std::floor(r.q_lo - 0.5 * spread)));
  r.hi = static_cast<std::uint32_t>(std::min(static_cast<double>(g_max), std::ceil(r.q_hi + 0.5 * spread)));
  std::vector<std::uint32_t> occupied;
  for (std::size_t g = 0; g < level_counts.size(); ++g) {
    if (!level_counts[g]) continue;
    if (g < r.lo) {
      r.clipped_low += level_counts[g];
    } else if (g > r.hi) {
      r.clipped_high += level_counts[g];
    } else {
      occupied.push_back(static_cast<std::uint32_t>(g));
    }
  }
  r.levels = static_cast<long>(occupied.size());
  std::vector<double> gaps;
  for (std::size_t i = 1; i < occupied.size(); ++i) {
    if (occupied[i - 1] >= r.q_lo && occupied[i] <= r.q_hi) gaps.push_back(occupied[i] - occupied[i - 1]);
  }
  if (!gaps.empty()) {
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
    r.grey_step = gaps[gaps.size() / 2];
  }
  return r;
}

double level_bin_width(const GreyRange& r) { return std::max(1.0, std::ceil((r.hi - r.lo + 1.0) / 8192.0)); }

GreyHistogram level_histogram(const std::vector<std::uint64_t>& level_counts, const GreyRange& r) {
  GreyHistogram h = make_histogram(r.lo, r.hi + 1.0, level_bin_width(r));
  h.centre_at = (h.width - 1.0) / (2.0 * h.width);
  h.grey_step = r.grey_step;
  for (std::size_t g = 0; g < level_counts.size(); ++g) {
    if (level_counts[g]) h.add(static_cast<double>(g), level_counts[g]);  // clipped: into the end bins
  }
  return h;
}

namespace {

// The density between two phase peaks must fall below this share of the lower peak for the
// threshold to move to their midpoint.
constexpr double kDip = 0.75;

// The occupied bins of a histogram: their bin index, grey (centre) and count, with prefix sums.
struct Levels {
  std::vector<std::size_t> bin;
  std::vector<double> grey, count;
  std::vector<double> w, m;  // prefix counts and first moments
  double class_var(std::size_t a, std::size_t b) const {  // the between-class term of levels [a, b)
    const double n = w[b] - w[a];
    if (n <= 0.0) return 0.0;
    const double mu = m[b] - m[a];
    return mu * mu / n;
  }
  std::size_t size() const { return bin.size(); }
};

Levels levels_of(const GreyHistogram& h) {
  Levels l;
  for (std::size_t b = 0; b < h.counts.size(); ++b) {
    if (!h.counts[b]) continue;
    l.bin.push_back(b);
    l.grey.push_back(h.centre(b));
    l.count.push_back(static_cast<double>(h.counts[b]));
  }
  l.w.assign(l.size() + 1, 0.0);
  l.m.assign(l.size() + 1, 0.0);
  // Moments about the first level keep the sums well conditioned on 16-bit data.
  const double g0 = l.grey.empty() ? 0.0 : l.grey.front();
  for (std::size_t i = 0; i < l.size(); ++i) {
    l.w[i + 1] = l.w[i] + l.count[i];
    l.m[i + 1] = l.m[i] + l.count[i] * (l.grey[i] - g0);
  }
  return l;
}

// The middle of the gap between occupied levels i and i + 1.
double gap_middle(const GreyHistogram& h, const Levels& l, std::size_t i) {
  return 0.5 * (h.edge(l.bin[i] + 1) + h.edge(l.bin[i + 1]));
}

// The occupied level index whose gap above holds `t` (levels[i].grey < t < levels[i+1].grey), clamped.
std::size_t gap_below(const Levels& l, double t) {
  const auto it = std::lower_bound(l.grey.begin(), l.grey.end(), t);
  const auto above = static_cast<std::size_t>(it - l.grey.begin());
  return std::clamp<std::size_t>(above == 0 ? 0 : above - 1, 0, l.size() >= 2 ? l.size() - 2 : 0);
}

// Smoothed density per grey at each occupied level: the counts of the levels within a window over
// the grey span they stand for (each level's span reaches half-way to its neighbours), so a
// quantisation gap is no dip and a comb of drift-corrected levels reads like the raw data. The
// window is +-max(1 grey step, range / 256, the steps that hold 10 000 voxels on average / 2)
// (`narrow`: half of that, at least half a step: for locating a peak inside the wide one).
std::vector<double> smoothed_density(const GreyHistogram& h, const Levels& l, bool narrow = false) {
  const std::size_t n = l.size();
  std::vector<double> span(n, h.width), s(n, 0.0);
  if (n == 0) return s;
  if (n == 1) return {l.count[0] / h.width};
  std::vector<double> steps;
  for (std::size_t i = 0; i < n; ++i) {
    const double lo = i == 0 ? l.grey[0] - 0.5 * (l.grey[1] - l.grey[0]) : 0.5 * (l.grey[i - 1] + l.grey[i]);
    const double hi = i + 1 == n ? l.grey[i] + 0.5 * (l.grey[i] - l.grey[i - 1]) : 0.5 * (l.grey[i] + l.grey[i + 1]);
    span[i] = std::max(hi - lo, h.width);
    if (i > 0) steps.push_back(l.grey[i] - l.grey[i - 1]);
  }
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  const double step = std::max(steps[steps.size() / 2], h.grey_step);
  // Counting noise of about 1 %: the count per grey step of the range (a comb is not finer data).
  const double range = std::max(l.grey.back() - l.grey.front(), step);
  const double noise = 0.5 * std::ceil(1e4 / (l.w[n] / (range / step))) * step;
  const double wide = std::max({step, range / 256.0, noise});
  const double half = narrow ? std::max(0.5 * step, 0.5 * wide) : wide;
  std::size_t a = 0, b = 0;
  double count = 0.0, width = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    while (b < n && l.grey[b] <= l.grey[i] + half) count += l.count[b], width += span[b], ++b;
    while (l.grey[a] < l.grey[i] - half) count -= l.count[a], width -= span[a], ++a;
    s[i] = count / width;
  }
  return s;
}

}  // namespace

std::vector<double> otsu_thresholds(const GreyHistogram& h, int classes) {
  const Levels l = levels_of(h);
  if (l.size() == 0) throw InputError("Otsu threshold: the histogram is empty (no voxels inside the specimen)");
  if (classes < 2 || classes > 3) throw InputError("Otsu threshold: 2 or 3 classes");
  if (l.size() < static_cast<std::size_t>(classes)) {
    throw InputError(fmt::format("Otsu threshold: {} grey level{}, too few for {} classes", l.size(), l.size() == 1 ? "" : "s", classes));
  }
  const std::size_t n = l.size();
  double best = -1.0;
  if (classes == 2) {
    std::size_t at = 1;
    for (std::size_t t = 1; t < n; ++t) {
      const double v = l.class_var(0, t) + l.class_var(t, n);
      if (v > best) {
        best = v;
        at = t;
      }
    }
    return {gap_middle(h, l, at - 1)};
  }
  std::size_t a0 = 1, a1 = 2;
  for (std::size_t t0 = 1; t0 + 1 < n; ++t0) {
    const double first = l.class_var(0, t0);
    for (std::size_t t1 = t0 + 1; t1 < n; ++t1) {
      const double v = first + l.class_var(t0, t1) + l.class_var(t1, n);
      if (v > best) {
        best = v;
        a0 = t0;
        a1 = t1;
      }
    }
  }
  return {gap_middle(h, l, a0 - 1), gap_middle(h, l, a1 - 1)};
}

std::vector<ClassPeak> class_peaks(const GreyHistogram& h, const std::vector<double>& thresholds) {
  const Levels l = levels_of(h);
  const std::vector<double> s = smoothed_density(h, l), fine = smoothed_density(h, l, true);
  std::vector<ClassPeak> peaks(thresholds.size() + 1);
  auto class_of = [&](std::size_t i) {
    return static_cast<std::size_t>(std::upper_bound(thresholds.begin(), thresholds.end(), l.grey[i]) - thresholds.begin());
  };
  for (std::size_t i = 0; i < l.size(); ++i) {
    const auto c = class_of(i);
    if (s[i] > peaks[c].density) peaks[c] = {l.grey[i], s[i], static_cast<long>(i)};
  }
  // The peak's grey from the narrower smoothing, near the wide peak and in its class: a wide window
  // pulls the mode of a skewed peak (the partial-volume flank) towards its heavy side.
  for (std::size_t c = 0; c < peaks.size(); ++c) {
    if (peaks[c].level < 0) continue;
    const double around = peaks[c].grey;
    double best = -1.0;
    for (std::size_t i = 0; i < l.size(); ++i) {
      if (class_of(i) != c || std::abs(l.grey[i] - around) > 2.0 * h.grey_step + 2.0 * h.width || fine[i] <= best) continue;
      best = fine[i];
      peaks[c].grey = l.grey[i];
    }
  }
  return peaks;
}

std::vector<double> midpoint_thresholds(const GreyHistogram& h, const std::vector<ClassPeak>& peaks, const std::vector<double>& otsu,
                                        std::vector<std::string>* rules) {
  const Levels l = levels_of(h);
  const std::vector<double> s = smoothed_density(h, l);
  std::vector<double> t = otsu;
  if (rules) rules->assign(otsu.size(), "Otsu");
  for (std::size_t c = 0; c + 1 < peaks.size() && c < otsu.size(); ++c) {
    const ClassPeak &a = peaks[c], &b = peaks[c + 1];
    if (a.level < 0 || b.level <= a.level + 1) continue;
    // Both peaks are phases, not a neighbour's flank: each lies inside its class, at least one
    // occupied level away from the threshold between them.
    const auto edge = static_cast<long>(gap_below(l, otsu[c]));  // the last level below the threshold
    if (a.level >= edge || b.level <= edge + 1) continue;
    const double valley = *std::min_element(s.begin() + a.level + 1, s.begin() + b.level);
    const double lower = std::min(a.density, b.density);
    if (!(valley < kDip * lower)) continue;
    const double moved = gap_middle(h, l, gap_below(l, 0.5 * (a.grey + b.grey)));
    const bool ordered = (c == 0 || moved > t[c - 1]) && (c + 1 >= t.size() || moved < otsu[c + 1]);
    if (!ordered) continue;
    t[c] = moved;
    if (rules) {
      (*rules)[c] = fmt::format("midpoint of the peaks at {:.1f} and {:.1f} (the density dips to {:.0f} % of the lower peak; Otsu: {:.1f})",
                                a.grey, b.grey, 100.0 * valley / lower, otsu[c]);
    }
  }
  return t;
}

double shift_by_levels(const GreyHistogram& h, double t, int steps) {
  const Levels l = levels_of(h);
  if (l.size() < 2 || steps == 0) return t;
  // One level is one grey step at least: on a comb of drift-corrected levels, as many gaps as that takes.
  const double step = std::max(h.grey_step, h.width);
  const long from = static_cast<long>(gap_below(l, t)), dir = steps > 0 ? 1 : -1, last = static_cast<long>(l.size()) - 2;
  long j = from;
  for (int moved = 0; moved < std::abs(steps); ++moved) {
    const double start = gap_middle(h, l, static_cast<std::size_t>(j));
    do {
      j += dir;
    } while (j > 0 && j < last && std::abs(gap_middle(h, l, static_cast<std::size_t>(j)) - start) < 0.999 * step);
    j = std::clamp<long>(j, 0, last);
  }
  return gap_middle(h, l, static_cast<std::size_t>(j));
}

}  // namespace pavetwin::imaging
