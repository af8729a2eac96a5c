// Log-linear interpolation of the Burgers table in temperature.
#include "dem/mortar_temperature.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::dem {

MortarTable::MortarTable(std::vector<paper::BurgersRow> rows, double poisson) : rows_(std::move(rows)), poisson_(poisson) {
  if (rows_.empty()) throw InputError("mortar table: no rows; give the Burgers constants at one temperature at least");
  std::sort(rows_.begin(), rows_.end(), [](const auto& a, const auto& b) { return a.temperature_K < b.temperature_K; });
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const auto& r = rows_[i];
    if (!(r.E1_Pa > 0 && r.eta1_Pa_s > 0 && r.E2_Pa > 0 && r.eta2_Pa_s > 0)) {
      throw InputError(fmt::format("mortar table: the row at {:.2f} C has a value that is not positive", r.temperature_K - 273.15));
    }
    if (i > 0 && r.temperature_K == rows_[i - 1].temperature_K) {
      throw InputError(fmt::format("mortar table: two rows at {:.2f} C", r.temperature_K - 273.15));
    }
  }
}

MortarAtTemperature MortarTable::at(double T, Extrapolation extrapolation) const {
  MortarAtTemperature out;
  out.burgers.poisson = poisson_;
  const bool outside = T < min_K() || T > max_K();
  if (outside && extrapolation == Extrapolation::none) {
    throw InputError(fmt::format("temperature {:.2f} C is outside the mortar table ({:.2f} to {:.2f} C); use a "
                                 "temperature inside it or name an extrapolation model (extrapolation: log_linear)",
                                 T - 273.15, min_K() - 273.15, max_K() - 273.15));
  }
  out.extrapolated = outside;
  if (rows_.size() == 1) {
    const auto& r = rows_.front();
    out.burgers = {r.E1_Pa, r.eta1_Pa_s, r.E2_Pa, r.eta2_Pa_s, poisson_};
    return out;
  }
  // The segment containing T, or the end segment for log-linear extrapolation.
  std::size_t i = 0;
  while (i + 2 < rows_.size() && T > rows_[i + 1].temperature_K) ++i;
  const auto& a = rows_[i];
  const auto& b = rows_[i + 1];
  const double w = (T - a.temperature_K) / (b.temperature_K - a.temperature_K);
  auto lerp = [w](double va, double vb) { return std::exp((1.0 - w) * std::log(va) + w * std::log(vb)); };
  out.burgers = {lerp(a.E1_Pa, b.E1_Pa), lerp(a.eta1_Pa_s, b.eta1_Pa_s), lerp(a.E2_Pa, b.E2_Pa),
                 lerp(a.eta2_Pa_s, b.eta2_Pa_s), poisson_};
  return out;
}

}  // namespace pavetwin::dem
