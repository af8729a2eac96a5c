// Lab against simulation: two void profiles of equal slabs from bottom to top, aligned on normalised
// height (0 at the bottom, 1 at the top of each sample), resampled onto N equal bins by overlap-
// weighted averages, then compared: the mean of each, the bias (sim - lab), RMSE, the largest
// difference and the height where it is, and Pearson's correlation. Comparing a profile with itself
// gives zeros; adding a constant shift to one gives that shift as the bias.
#pragma once

#include <vector>

namespace pavetwin::compare {

// Values of equal slabs over [0, 1] resampled onto `bins` equal bins.
std::vector<double> resample(const std::vector<double>& slabs, int bins);

struct ProfileMetrics {
  int bins = 0;
  double mean_lab = 0, mean_sim = 0;
  double bias = 0;           // mean(sim - lab)
  double rmse = 0;
  double max_abs_diff = 0;
  double max_at_height = 0;  // normalised height of the bin centre with the largest |sim - lab|
  double correlation = 0;    // Pearson; 0 when either profile is constant
  std::vector<double> lab, sim;  // the resampled profiles
};

ProfileMetrics compare_profiles(const std::vector<double>& lab, const std::vector<double>& sim, int bins);

}  // namespace pavetwin::compare
