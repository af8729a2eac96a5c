// Which recorded trade-off curve a report's cost table reads (compare/recorded_curve.h).
#include "compare/recorded_curve.h"

#include <charconv>

namespace pavetwin::compare {

RecordedCurve recorded_curve(const std::filesystem::path& folder, const std::string& stem) {
  if (std::filesystem::exists(folder / (stem + "_unscaled.csv"))) return {folder / (stem + "_unscaled.csv"), true};
  RecordedCurve c{folder / (stem + ".csv"), false};
  const std::string prefix = stem + "_seeds";
  const std::string suffix = ".csv";
  int most_seeds = 0;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    const std::string n = e.path().filename().string();
    if (!n.starts_with(prefix) || !n.ends_with(suffix) || n.size() <= prefix.size() + suffix.size()) continue;
    const char* first = n.data() + prefix.size();
    const char* last = n.data() + n.size() - suffix.size();
    int seeds = 0;
    const auto [end, err] = std::from_chars(first, last, seeds);
    if (err != std::errc{} || end != last || seeds <= most_seeds) continue;
    most_seeds = seeds;
    c.file = e.path();
  }
  if (!std::filesystem::exists(c.file)) c.file.clear();
  return c;
}

}  // namespace pavetwin::compare
