// Grey-level thresholds from a histogram of the whole volume (never per slice, so intensity drift
// is not hidden): Otsu's two-class threshold and the three-class multi-level Otsu (exhaustive over
// a binned histogram: 256 bins for 8-bit data, 1024 for 16-bit, so a 16-bit volume's threshold
// costs milliseconds, not the minutes of a 65 536-bin search).
#pragma once

#include <cstdint>
#include <vector>

namespace pavetwin::imaging {

struct Histogram {
  std::uint32_t lo = 0, hi = 0;        // grey range covered: bin b holds [lo + b w, lo + (b+1) w)
  std::vector<std::uint64_t> counts;
  double inv_width = 1.0;              // 1 / w
  double bin_width() const;
  double value_of(double bin) const { return lo + bin * bin_width(); }
  std::uint64_t total() const;
};

// A histogram of `bins` bins over [lo, hi] (inclusive).
Histogram make_histogram(std::uint32_t lo, std::uint32_t hi, int bins);
void add_to_histogram(Histogram& h, std::uint16_t value);

// Thresholds as grey values t: class k holds values v with t[k-1] <= v < t[k].
// Two classes (Otsu 1979, between-class variance maximised).
std::uint32_t otsu_threshold(const Histogram& h);
// Three classes: two thresholds (t0 < t1), exhaustive multi-level Otsu.
std::vector<std::uint32_t> multi_otsu_3(const Histogram& h);

// The peak of each class that `thresholds` (increasing) cut the histogram into: the mode of a 5-bin
// moving average within the class, with its height. These are the phases' pure grey levels when the
// histogram dips between them (a thin phase, such as a mortar coat a voxel thick, is all partial
// volume and shows no peak of its own).
struct ClassPeak {
  double grey = 0;
  double height = 0;  // smoothed count at the peak
  long bin = -1;
};
std::vector<ClassPeak> class_peaks(const Histogram& h, const std::vector<double>& thresholds);

// Thresholds half-way between adjacent class peaks. Under linear partial-volume mixing (a voxel's
// grey is the volume-weighted mean of its phases) a boundary voxel is counted on the side of the
// phase that fills more than half of it, so the phase's volume fraction is unbiased; Otsu's split
// moves towards the less populous class and biases it. A threshold moves only where the smoothed
// histogram between the two peaks dips below half the lower peak (two real phases); elsewhere it
// stays at `fallback` (Otsu's).
std::vector<double> midpoint_thresholds(const Histogram& h, const std::vector<ClassPeak>& peaks, const std::vector<double>& fallback);

}  // namespace pavetwin::imaging
