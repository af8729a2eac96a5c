// Band sizes with exact counts and volumes (Table 5 or a mixture's).
#include "dem/sample_sizes.h"

#include <cmath>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::dem {
namespace {

double volume_of(const std::vector<double>& d) {
  double v = 0.0;
  for (double x : d) v += std::numbers::pi / 6.0 * x * x * x;
  return v;
}

}  // namespace

BandTable table5_bands(const paper::ParticleTable& table, Sample sample) {
  const bool lab = sample == Sample::lab;
  BandTable out{{}, lab ? table.lab_mortar_m3 : table.field_mortar_m3};
  for (const auto& b : table.bands) {
    out.bands.push_back({b.upper_m, b.lower_m, lab ? b.lab_volume_m3 : b.field_volume_m3,
                         lab ? b.lab_coated_volume_m3 : b.field_coated_volume_m3, lab ? b.lab_count : b.field_count});
  }
  return out;
}

SampleSizes sample_sizes(const BandTable& table, const SampleSpec& spec) {
  SampleSizes out;
  double coarse = 0.0;
  out.mortar_m3 = table.mortar_m3;
  auto is_fines = [&](const BandTarget& b) { return b.upper_m <= spec.fines_cutoff_m * (1.0 + 1e-9); };
  for (const auto& b : table.bands) (is_fines(b) ? out.mortar_m3 : coarse) += b.volume_m3;
  if (!(coarse > 0.0)) {
    throw InputError(fmt::format("fines cut-off {} mm leaves no particle band; lower it", spec.fines_cutoff_m * 1e3));
  }
  out.coat_derived = !spec.coat_factor.has_value();
  out.coat_factor = spec.coat_factor ? *spec.coat_factor : paper::implied_coat_factor(out.mortar_m3, coarse);
  if (!(out.coat_factor >= 1.0)) throw InputError(fmt::format("coat factor {} is below 1; the coat cannot be negative", out.coat_factor));
  if (!(spec.fraction > 0.0 && spec.fraction <= 1.0)) {
    throw InputError(fmt::format("sample fraction {} must be in (0, 1]", spec.fraction));
  }
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (const auto& b : table.bands) {
    if (is_fines(b)) continue;
    BandSample s;
    s.lower_m = b.lower_m;
    s.upper_m = b.upper_m;
    s.table_count = std::lround(static_cast<double>(b.count) * spec.fraction);
    const double kept = b.count > 0 ? static_cast<double>(s.table_count) / static_cast<double>(b.count) : 0.0;
    s.table_volume_m3 = kept * b.volume_m3;
    s.table_coated_volume_m3 = kept * b.coated_volume_m3;
    std::vector<double> u(static_cast<std::size_t>(s.table_count));
    for (auto& x : u) x = uniform(rng);
    auto draw = [&](double p) {
      std::vector<double> d(u.size());
      for (std::size_t i = 0; i < u.size(); ++i) d[i] = b.lower_m + (b.upper_m - b.lower_m) * std::pow(u[i], p);
      return d;
    };
    // The drawn volume falls as p grows; bracket p on a log scale and bisect.
    double lo = std::log(1e-3), hi = std::log(1e3);
    if (volume_of(draw(std::exp(lo))) < s.table_volume_m3 || volume_of(draw(std::exp(hi))) > s.table_volume_m3) {
      throw InputError(fmt::format("band {:.1f}-{:.1f} mm: {} spheres cannot hold {:.4g} cm^3 with diameters "
                                   "inside the band",
                                   b.upper_m * 1e3, b.lower_m * 1e3, s.table_count, s.table_volume_m3 * 1e6));
    }
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (volume_of(draw(std::exp(mid))) > s.table_volume_m3 ? lo : hi) = mid;
    }
    s.exponent = std::exp(0.5 * (lo + hi));
    s.diameters_m = draw(s.exponent);
    s.volume_m3 = volume_of(s.diameters_m);
    s.coated_volume_m3 = s.volume_m3 * std::pow(out.coat_factor, 3);
    out.bands.push_back(std::move(s));
  }
  return out;
}

std::vector<double> SampleSizes::coated_radii_m() const {
  std::vector<double> r;
  for (const auto& b : bands) {
    for (double d : b.diameters_m) r.push_back(0.5 * d * coat_factor);
  }
  return r;
}

std::vector<int> SampleSizes::band_of_radius() const {
  std::vector<int> idx;
  for (std::size_t k = 0; k < bands.size(); ++k) idx.insert(idx.end(), bands[k].diameters_m.size(), static_cast<int>(k));
  return idx;
}

double SampleSizes::coated_volume_m3() const {
  double v = 0.0;
  for (const auto& b : bands) v += b.coated_volume_m3;
  return v;
}

}  // namespace pavetwin::dem
