// Profile comparison metrics.
#include "compare/profile_metrics.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace pavetwin::compare {

std::vector<double> resample(const std::vector<double>& slabs, int bins) {
  if (slabs.empty() || bins < 1) throw InputError("profile comparison: a profile is empty or no bins were asked for");
  const double n = static_cast<double>(slabs.size());
  std::vector<double> out(static_cast<std::size_t>(bins), 0.0);
  for (int b = 0; b < bins; ++b) {
    const double lo = static_cast<double>(b) / bins, hi = static_cast<double>(b + 1) / bins;
    double sum = 0.0, w = 0.0;
    const auto first = static_cast<std::size_t>(std::floor(lo * n));
    for (std::size_t k = first; k < slabs.size() && static_cast<double>(k) / n < hi; ++k) {
      const double overlap = std::min(hi, (k + 1) / n) - std::max(lo, k / n);
      if (overlap <= 0) continue;
      sum += overlap * slabs[k];
      w += overlap;
    }
    out[static_cast<std::size_t>(b)] = w > 0 ? sum / w : 0.0;
  }
  return out;
}

ProfileMetrics compare_profiles(const std::vector<double>& lab, const std::vector<double>& sim, int bins) {
  ProfileMetrics m;
  m.bins = bins;
  m.lab = resample(lab, bins);
  m.sim = resample(sim, bins);
  double sl = 0, ss = 0, sd2 = 0;
  for (int b = 0; b < bins; ++b) {
    const double a = m.lab[b], s = m.sim[b], d = s - a;
    sl += a;
    ss += s;
    sd2 += d * d;
    if (std::abs(d) > m.max_abs_diff) {
      m.max_abs_diff = std::abs(d);
      m.max_at_height = (b + 0.5) / bins;
    }
  }
  m.mean_lab = sl / bins;
  m.mean_sim = ss / bins;
  m.bias = m.mean_sim - m.mean_lab;
  m.rmse = std::sqrt(sd2 / bins);
  double cov = 0, va = 0, vs = 0;
  for (int b = 0; b < bins; ++b) {
    cov += (m.lab[b] - m.mean_lab) * (m.sim[b] - m.mean_sim);
    va += (m.lab[b] - m.mean_lab) * (m.lab[b] - m.mean_lab);
    vs += (m.sim[b] - m.mean_sim) * (m.sim[b] - m.mean_sim);
  }
  m.correlation = va > 0 && vs > 0 ? cov / std::sqrt(va * vs) : 0.0;
  return m;
}

}  // namespace pavetwin::compare
