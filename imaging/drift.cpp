// Drift anchors (class medians per slice and ring), their robust fits, and the linear maps.
#include "imaging/drift.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace pavetwin::imaging {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Grey values with counts, sorted by value.
using Pieces = std::vector<std::pair<double, double>>;

// The median of the pieces with lo <= value < hi, each spread over the span half-way to its
// neighbours in the class (grouped-data interpolation), and the class's count.
std::pair<double, double> class_median(const Pieces& p, double lo, double hi) {
  std::vector<std::pair<double, double>> c;
  for (const auto& v : p) {
    if (v.first >= lo && v.first < hi && v.second > 0) c.push_back(v);
  }
  double n = 0.0;
  for (const auto& v : c) n += v.second;
  if (c.empty()) return {kNaN, 0.0};
  if (c.size() == 1) return {c[0].first, n};
  double cum = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double a = i == 0 ? c[0].first - 0.5 * (c[1].first - c[0].first) : 0.5 * (c[i - 1].first + c[i].first);
    const double b = i + 1 == c.size() ? c[i].first + 0.5 * (c[i].first - c[i - 1].first) : 0.5 * (c[i].first + c[i + 1].first);
    if (cum + c[i].second >= 0.5 * n) return {a + (b - a) * (0.5 * n - cum) / c[i].second, n};
    cum += c[i].second;
  }
  return {c.back().first, n};
}

double weighted_median(const std::vector<double>& v, const std::vector<double>& w) {
  std::vector<std::pair<double, double>> p;
  double total = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i]) && w[i] > 0) {
      p.push_back({v[i], w[i]});
      total += w[i];
    }
  }
  if (p.empty()) return kNaN;
  std::sort(p.begin(), p.end());
  double cum = 0.0;
  for (const auto& [x, wi] : p) {
    cum += wi;
    if (cum >= 0.5 * total) return x;
  }
  return p.back().first;
}

// Linear maps taking the fitted anchors onto their median; identity where they are not usable.
void maps_onto_median(const std::vector<double>& fit_void, const std::vector<double>& fit_solid, const std::vector<double>& weight,
                      std::vector<double>& gain, std::vector<double>& offset) {
  const double ref_void = weighted_median(fit_void, weight), ref_solid = weighted_median(fit_solid, weight);
  for (std::size_t i = 0; i < gain.size(); ++i) {
    gain[i] = 1.0;
    offset[i] = 0.0;
    const double span = fit_solid[i] - fit_void[i];
    if (!std::isfinite(span) || !std::isfinite(ref_solid - ref_void) || span <= 0.0 || ref_solid <= ref_void) continue;
    gain[i] = (ref_solid - ref_void) / span;
    offset[i] = ref_void - gain[i] * fit_void[i];
  }
}

}  // namespace

double DriftMaps::map(int slice, int ring, double grey) const {
  if (!ring_gain.empty()) grey = ring_gain[static_cast<std::size_t>(ring)] * grey + ring_offset[static_cast<std::size_t>(ring)];
  if (!slice_gain.empty()) grey = slice_gain[static_cast<std::size_t>(slice)] * grey + slice_offset[static_cast<std::size_t>(slice)];
  return grey;
}

std::vector<double> robust_polynomial_fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w,
                                          int degree) {
  std::vector<std::size_t> use;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(y[i]) && w[i] > 0) use.push_back(i);
  }
  std::vector<double> out(x.size(), kNaN);
  if (use.empty()) return out;
  degree = std::clamp(degree, 0, static_cast<int>(use.size()) - 1);
  const double x0 = *std::min_element(x.begin(), x.end()), x1 = *std::max_element(x.begin(), x.end());
  const double mid = 0.5 * (x0 + x1), half = std::max(0.5 * (x1 - x0), 1e-12);
  auto basis = [&](double xi) {
    Eigen::RowVectorXd row(degree + 1);
    const double t = (xi - mid) / half;
    double p = 1.0;
    for (int d = 0; d <= degree; ++d, p *= t) row(d) = p;
    return row;
  };
  const auto n = static_cast<Eigen::Index>(use.size());
  Eigen::MatrixXd A(n, degree + 1);
  Eigen::VectorXd b(n), base_w(n), robust = Eigen::VectorXd::Ones(n), coef;
  for (Eigen::Index i = 0; i < n; ++i) {
    A.row(i) = basis(x[use[static_cast<std::size_t>(i)]]);
    b(i) = y[use[static_cast<std::size_t>(i)]];
    base_w(i) = w[use[static_cast<std::size_t>(i)]];
  }
  for (int iter = 0; iter < 8; ++iter) {
    const Eigen::VectorXd sw = (base_w.array() * robust.array()).sqrt();
    coef = (sw.asDiagonal() * A).colPivHouseholderQr().solve(sw.asDiagonal() * b);
    const Eigen::VectorXd r = b - A * coef;
    std::vector<double> absr(r.data(), r.data() + r.size());
    for (auto& v : absr) v = std::abs(v);
    std::nth_element(absr.begin(), absr.begin() + static_cast<long>(absr.size() / 2), absr.end());
    const double scale = 1.4826 * absr[absr.size() / 2];
    if (!(scale > 0.0)) break;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double u = r(i) / (4.685 * scale);
      robust(i) = std::abs(u) < 1.0 ? (1.0 - u * u) * (1.0 - u * u) : 0.0;
    }
  }
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = basis(x[i]).dot(coef);
  return out;
}

GreyHistogram corrected_histogram(const PartHistograms& parts, const DriftMaps& maps, int first, int last) {
  const GreyHistogram& g = parts.grid;
  double lo = kInf, hi = -kInf;
  for (int k = first; k <= last; ++k) {
    for (int r = 0; r < parts.rings; ++r) {
      for (const double e : {g.edge(0), g.edge(parts.bins())}) {
        const double v = maps.map(k, r, e);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  GreyHistogram h = make_histogram(std::floor(lo), std::ceil(hi) + g.width, g.width);
  h.grey_step = g.grey_step;
  for (int k = first; k <= last; ++k) {
    for (int r = 0; r < parts.rings; ++r) {
      const std::uint32_t* c = parts.part(k, r);
      for (std::size_t b = 0; b < parts.bins(); ++b) {
        if (c[b]) h.add(maps.map(k, r, g.centre(b)), c[b]);
      }
    }
  }
  return h;
}

DriftMaps estimate_drift(const PartHistograms& parts, bool vertical, bool radial, int first, int last,
                         const std::function<std::vector<double>(const GreyHistogram&)>& thresholds_of) {
  DriftMaps m;
  const GreyHistogram& g = parts.grid;
  const std::size_t nb = parts.bins();
  const auto slices = static_cast<std::size_t>(parts.slices), rings = static_cast<std::size_t>(parts.rings);
  if (radial && rings > 1) {
    m.ring_gain.assign(rings, 1.0);
    m.ring_offset.assign(rings, 0.0);
  }
  if (vertical) {
    m.slice_gain.assign(slices, 1.0);
    m.slice_offset.assign(slices, 0.0);
  }
  if (m.ring_gain.empty() && m.slice_gain.empty()) return m;
  // A class median counts where the class holds at least 0.2 % of the part and 20 voxels.
  auto usable = [](double n_class, double n_part) { return n_class >= 20.0 && n_class >= 0.002 * n_part; };
  for (m.rounds = 1; m.rounds <= 6; ++m.rounds) {
    const std::vector<double> t = thresholds_of(corrected_histogram(parts, m, first, last));
    const double t_void = t.front(), t_solid = t.back();
    const std::vector<double> old_gain = m.slice_gain, old_ring = m.ring_gain;
    if (!m.ring_gain.empty()) {
      m.ring_void.assign(rings, kNaN);
      m.ring_solid.assign(rings, kNaN);
      std::vector<double> x(rings), w(rings, 0.0);
      for (std::size_t r = 0; r < rings; ++r) {
        Pieces p;
        double n = 0.0;
        for (std::size_t b = 0; b < nb; ++b) {
          double c = 0.0;
          for (int k = first; k <= last; ++k) c += parts.part(k, static_cast<int>(r))[b];
          if (c > 0) p.push_back({g.centre(b), c});
          n += c;
        }
        const double gr = m.ring_gain[r], orr = m.ring_offset[r];
        const auto [mv, nv] = class_median(p, -kInf, (t_void - orr) / gr);
        const auto [ms, ns] = class_median(p, (t_solid - orr) / gr, kInf);
        if (usable(nv, n)) m.ring_void[r] = mv;
        if (usable(ns, n)) m.ring_solid[r] = ms;
        const double s = (static_cast<double>(r) + 0.5) / static_cast<double>(rings);
        x[r] = s * s;
        w[r] = n;
      }
      m.ring_void_fit = robust_polynomial_fit(x, m.ring_void, w, 2);
      m.ring_solid_fit = robust_polynomial_fit(x, m.ring_solid, w, 2);
      maps_onto_median(m.ring_void_fit, m.ring_solid_fit, w, m.ring_gain, m.ring_offset);
    }
    if (!m.slice_gain.empty()) {
      m.slice_void.assign(slices, kNaN);
      m.slice_solid.assign(slices, kNaN);
      std::vector<double> x(slices), w(slices, 0.0);
      int valid = 0;
      for (int k = first; k <= last; ++k) {
        Pieces p;
        double n = 0.0;
        for (int r = 0; r < parts.rings; ++r) {
          const std::uint32_t* c = parts.part(k, r);
          for (std::size_t b = 0; b < nb; ++b) {
            if (!c[b]) continue;
            const double v = m.ring_gain.empty() ? g.centre(b) : m.ring_gain[static_cast<std::size_t>(r)] * g.centre(b) + m.ring_offset[static_cast<std::size_t>(r)];
            p.push_back({v, static_cast<double>(c[b])});
            n += c[b];
          }
        }
        std::sort(p.begin(), p.end());
        const auto ks = static_cast<std::size_t>(k);
        const double gk = m.slice_gain[ks], ok = m.slice_offset[ks];
        const auto [mv, nv] = class_median(p, -kInf, (t_void - ok) / gk);
        const auto [ms, ns] = class_median(p, (t_solid - ok) / gk, kInf);
        if (usable(nv, n)) m.slice_void[ks] = mv;
        if (usable(ns, n)) m.slice_solid[ks] = ms;
        w[ks] = n;
        valid += std::isfinite(m.slice_void[ks]) && std::isfinite(m.slice_solid[ks]);
      }
      for (std::size_t k = 0; k < slices; ++k) x[k] = static_cast<double>(k);
      const int degree = std::min(3, valid / 5);
      m.slice_void_fit = robust_polynomial_fit(x, m.slice_void, w, degree);
      m.slice_solid_fit = robust_polynomial_fit(x, m.slice_solid, w, degree);
      maps_onto_median(m.slice_void_fit, m.slice_solid_fit, w, m.slice_gain, m.slice_offset);
      for (std::size_t k = 0; k < slices; ++k) {
        if (static_cast<int>(k) < first || static_cast<int>(k) > last) {
          m.slice_gain[k] = 1.0;
          m.slice_offset[k] = 0.0;
        }
      }
    }
    double change = 0.0;
    for (std::size_t i = 0; i < old_gain.size(); ++i) change = std::max(change, std::abs(old_gain[i] - m.slice_gain[i]));
    for (std::size_t i = 0; i < old_ring.size(); ++i) change = std::max(change, std::abs(old_ring[i] - m.ring_gain[i]));
    if (m.rounds > 1 && change < 1e-4) break;
  }
  m.rounds = std::min(m.rounds, 6);
  return m;
}

}  // namespace pavetwin::imaging
