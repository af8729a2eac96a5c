// Sines and tables of time.
#include "dem/time_function.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "common/csv_table.h"
#include "common/errors.h"

namespace pavetwin::dem {

Vec3 TimeFunction::at(double t) const {
  if (kind == Kind::sine) return amplitude * std::sin(2.0 * std::numbers::pi * frequency_Hz * t + phase_rad);
  if (t <= t_s.front()) return values.front();
  if (t >= t_s.back()) return values.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(t_s.begin(), t_s.end(), t) - t_s.begin());
  const double w = (t - t_s[k - 1]) / (t_s[k] - t_s[k - 1]);
  return (1.0 - w) * values[k - 1] + w * values[k];
}

TimeFunction sine_function(const Vec3& amplitude, double frequency_Hz, double phase_rad) {
  TimeFunction f;
  f.amplitude = amplitude;
  f.frequency_Hz = frequency_Hz;
  f.phase_rad = phase_rad;
  return f;
}

TimeFunction load_time_table(const std::filesystem::path& file, const units::Dimension& dim, const char* value_column) {
  const CsvTable t = CsvTable::load(file);
  TimeFunction f;
  f.kind = TimeFunction::Kind::table;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const double time = t.number(i, "time", units::dims::time);
    if (!std::isfinite(time)) throw InputError(fmt::format("{}: column 'time' is not finite", t.where(i)));
    if (!f.t_s.empty() && !(time > f.t_s.back())) {
      throw InputError(fmt::format("{}: column 'time' must increase row by row ({} s after {} s)", t.where(i), time, f.t_s.back()));
    }
    Vec3 v = Vec3::Zero();
    if (value_column != nullptr) {
      v.x() = t.number(i, value_column, dim);
    } else {
      v = Vec3(t.number(i, "x", dim), t.number(i, "y", dim), t.number(i, "z", dim));
    }
    if (!v.allFinite()) throw InputError(fmt::format("{}: a value is not finite", t.where(i)));
    f.t_s.push_back(time);
    f.values.push_back(v);
  }
  if (f.t_s.empty()) throw InputError(fmt::format("{}: no rows; give at least one row of time and value", t.name()));
  return f;
}

}  // namespace pavetwin::dem
