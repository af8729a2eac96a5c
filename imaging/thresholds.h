// Grey-level histograms and the thresholds found on them, at the data's own grey resolution.
//
// - The specimen's grey range is robust: the 0.1 % and 99.9 % quantiles of its voxels, widened by
//   half their spread each way (no further than the occupied levels). Voxels beyond it (dead pixels, saturated or hot pixels, a metal
//   speck) are clipped to it and counted, so ten hot pixels a slice cannot become a class of their own.
// - Bins are one grey level wide over that range (a 12-bit scan in a 16-bit file keeps its 4096
//   levels); only a range of more than 8192 levels is binned coarser.
// - Otsu's two-class and the exhaustive three-class (multi-level) Otsu maximise the between-class
//   variance over the occupied bins only, so the empty bins between quantised grey levels (a scan
//   rescaled to 8 bits in steps of 6) change nothing, and a threshold always lies in the middle of
//   a gap between two occupied levels: the same classes as scikit-image's threshold_otsu and
//   threshold_multiotsu (void = value <= t there, value < t here).
// - The refinement (midpoint) moves a threshold half-way between the two classes' peak grey levels
//   where both peaks lie inside their classes (not on the level next to the threshold: a
//   neighbour's flank is no phase) and the density between them dips below 3/4 of the lower peak.
//   Under linear partial-volume mixing a boundary voxel then goes to the phase that fills more than
//   half of it, where Otsu's split moves towards the less populous class. The density is counted
//   per grey over the occupied levels (a level's count over the grey span it stands for), so a
//   quantisation gap is not read as a dip.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pavetwin::imaging {

// Counts per bin; bin b holds the greys [lo + b width, lo + (b + 1) width).
struct GreyHistogram {
  double lo = 0.0, width = 1.0;
  // Where a bin's values lie on average, in bin widths from its lower edge: 0.5 for continuous
  // greys, (w - 1) / 2w for integer greys (a bin of one grey holds exactly its lower edge).
  double centre_at = 0.5;
  // The grey resolution of the data counted (0: the spacing of the occupied bins). A histogram of
  // drift-corrected greys keeps the raw data's step: its mapped levels make a dense comb whose
  // spacing is no resolution, and the peak density is smoothed over at least this step.
  double grey_step = 0.0;
  std::vector<std::uint64_t> counts;
  double edge(std::size_t b) const { return lo + static_cast<double>(b) * width; }
  double centre(std::size_t b) const { return lo + (static_cast<double>(b) + centre_at) * width; }
  std::size_t bin_of(double grey) const;  // clamped to the range
  void add(double grey, std::uint64_t n = 1) { counts[bin_of(grey)] += n; }
  std::uint64_t total() const;
  std::size_t occupied() const;           // bins with a count
};
GreyHistogram make_histogram(double lo, double hi, double width);  // covers [lo, hi)

// The specimen's grey range found from the count of every raw grey level (index = grey).
struct GreyRange {
  std::uint32_t lo = 0, hi = 0;               // inclusive; values outside are clipped to it
  std::uint64_t clipped_low = 0, clipped_high = 0;
  std::uint32_t q_lo = 0, q_hi = 0;           // the 0.1 % and 99.9 % quantiles
  long levels = 0;                            // distinct grey levels inside the range
  double grey_step = 1.0;                     // median spacing of neighbouring occupied levels
};
GreyRange robust_range(const std::vector<std::uint64_t>& level_counts);

// The histogram of the raw levels inside `r`, clipped to it: one grey a bin up to 8192 levels.
GreyHistogram level_histogram(const std::vector<std::uint64_t>& level_counts, const GreyRange& r);
// The bin width level_histogram uses for a range (1 up to 8192 levels).
double level_bin_width(const GreyRange& r);

// Thresholds (increasing): class k holds greys t[k-1] <= v < t[k].
std::vector<double> otsu_thresholds(const GreyHistogram& h, int classes);  // classes: 2 or 3

struct ClassPeak {
  double grey = 0;      // the class's densest grey (smoothed density over its occupied levels)
  double density = 0;   // smoothed count per grey there
  long level = -1;      // index among the occupied bins; -1: the class is empty
};
std::vector<ClassPeak> class_peaks(const GreyHistogram& h, const std::vector<double>& thresholds);

// Each threshold moved to the middle of the gap nearest the midpoint of its two classes' peaks
// where the density dips between them; elsewhere Otsu's. `rules` gets what chose each one.
std::vector<double> midpoint_thresholds(const GreyHistogram& h, const std::vector<ClassPeak>& peaks,
                                        const std::vector<double>& otsu, std::vector<std::string>* rules = nullptr);

// The threshold `t` moved by `steps` occupied levels (negative: down), to the middle of that gap;
// a level is one grey step at least (grey_step), so a comb of corrected levels moves as far as raw data.
double shift_by_levels(const GreyHistogram& h, double t, int steps);

}  // namespace pavetwin::imaging
