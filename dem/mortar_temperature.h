// The mortar's Burgers constants at a temperature, from a table of fits at a few temperatures
// (Table 2: 150, 125, 100 C), with log(value) interpolated linearly in T (PHYSICS.md §6). Outside
// the table it refuses, unless an extrapolation model is named; then the result says so, and the
// caller warns in every output.
#pragma once

#include <string>
#include <vector>

#include "common/paper_tables.h"
#include "dem/laws/bond.h"

namespace pavetwin::dem {

enum class Extrapolation { none, log_linear };

struct MortarAtTemperature {
  BurgersMaterial burgers;
  bool extrapolated = false;
};

class MortarTable {
 public:
  // Rows in any order, at distinct temperatures; throws InputError on fewer than one row, duplicate
  // temperatures or non-positive values.
  explicit MortarTable(std::vector<paper::BurgersRow> rows, double poisson = 0.35);
  // Throws InputError naming the temperature and the table's range when outside it and
  // `extrapolation` is none.
  MortarAtTemperature at(double temperature_K, Extrapolation extrapolation = Extrapolation::none) const;
  double min_K() const { return rows_.front().temperature_K; }
  double max_K() const { return rows_.back().temperature_K; }

 private:
  std::vector<paper::BurgersRow> rows_;  // sorted by temperature
  double poisson_;
};

}  // namespace pavetwin::dem
