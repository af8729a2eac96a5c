// Functions of time that scenes give their inputs with: a sine or a table (linear between rows, held
// beyond its ends), of a vector. Wall paths (an offset from where the stage found the wall) and the
// factor of an external load (its x component) use them; evaluating one costs no allocation.
#pragma once

#include <filesystem>
#include <vector>

#include "common/units.h"
#include "dem/vec.h"

namespace pavetwin::dem {

struct TimeFunction {
  enum class Kind : std::uint8_t { sine, table };
  Kind kind = Kind::sine;
  // sine: amplitude sin(2 pi f t + phase)
  Vec3 amplitude = Vec3::Zero();
  double frequency_Hz = 0.0;
  double phase_rad = 0.0;
  // table: (t_s[k], values[k]), t_s increasing
  std::vector<double> t_s;
  std::vector<Vec3> values;
  Vec3 at(double t) const;
};

// A sine of the given amplitude, frequency [Hz] and phase [rad].
TimeFunction sine_function(const Vec3& amplitude, double frequency_Hz, double phase_rad);

// A table from a CSV with a column `time [unit]` and either `x, y, z [unit]` of dimension `dim` (a
// path) or one column `value_column` (a factor; in x). Errors name the file, the row and the column.
TimeFunction load_time_table(const std::filesystem::path& file, const units::Dimension& dim, const char* value_column = nullptr);

}  // namespace pavetwin::dem
