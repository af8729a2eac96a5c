// Which recorded trade-off curve (bench/results/STEM*.csv, written by bench/tradeoff/) a report's
// cost table reads for a speed-up knob.
#pragma once

#include <filesystem>
#include <string>

namespace pavetwin::compare {

struct RecordedCurve {
  std::filesystem::path file;  // empty: none recorded
  bool unscaled = false;       // measured against unscaled physics
};

// The curve of `stem` in `folder`: STEM_unscaled.csv when there is one (bench/tradeoff/run_unscaled.sh);
// else STEM_seedsN.csv with the largest N (its errors are between means over N packings, with their
// spread); else STEM.csv; else none. A name with anything but digits after "_seeds" is not a curve.
RecordedCurve recorded_curve(const std::filesystem::path& folder, const std::string& stem);

}  // namespace pavetwin::compare
