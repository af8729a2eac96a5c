// Intensity drift of a CT volume, found from the data: along the height (a source or detector that
// drifts during the scan) and over the radius (beam hardening, cupping). The volume is described by
// histograms per slice and ring (of equal width); each part's anchors are the grey medians of the
// void class and of the densest class (the classes of the thresholds found on the corrected volume),
// interpolated within the grey levels so that quantised data (a scan stored in steps of 6 greys)
// gives smooth anchors, not steps. The anchors are fitted smoothly (a robust polynomial: over the
// height, degree up to 3; over the radius, in (r/R)^2, degree up to 2; Tukey's biweight against the
// slices whose composition departs), and each part is mapped linearly so that its fitted anchors
// fall on the anchors' median over the parts. The thresholds are found again on the corrected
// histograms and the anchors again under them, until the maps settle (a few rounds): the class
// medians are robust to overlapping phases and to a porosity that changes along the height, where
// peaks are not (a class's edge flank reads as a peak).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "imaging/thresholds.h"

namespace pavetwin::imaging {

// Counts per (slice, ring, bin), bins on the grid of `grid` (lo, width, size).
struct PartHistograms {
  int slices = 0, rings = 1;
  GreyHistogram grid;                 // the bin layout (its counts unused)
  std::vector<std::uint32_t> counts;  // (slice * rings + ring) * bins + bin
  std::size_t bins() const { return grid.counts.size(); }
  const std::uint32_t* part(int slice, int ring) const {
    return counts.data() + (static_cast<std::size_t>(slice) * rings + ring) * bins();
  }
};

struct DriftMaps {
  // grey' = slice_gain[k] * (ring_gain[r] * grey + ring_offset[r]) + slice_offset[k]; empty: identity.
  std::vector<double> slice_gain, slice_offset, ring_gain, ring_offset;
  // Anchors as measured (NaN: too few voxels of the class) and as fitted, per slice and per ring.
  std::vector<double> slice_void, slice_solid, slice_void_fit, slice_solid_fit;
  std::vector<double> ring_void, ring_solid, ring_void_fit, ring_solid_fit;
  int rounds = 0;
  double map(int slice, int ring, double grey) const;
};

// Finds the maps. `thresholds_of` returns the thresholds for a corrected histogram (the caller's
// method); slices in [first, last] only (the others get the identity).
DriftMaps estimate_drift(const PartHistograms& parts, bool vertical, bool radial, int first, int last,
                         const std::function<std::vector<double>(const GreyHistogram&)>& thresholds_of);

// The histogram of the parts' greys (slices [first, last]) through the maps, on `grid`'s layout
// widened to hold the mapped range.
GreyHistogram corrected_histogram(const PartHistograms& parts, const DriftMaps& maps, int first, int last);

// A robust smooth fit of y(x) with weights w (NaN y: left out): polynomial of `degree`, Tukey's
// biweight. Returns the fit at every x (NaN everywhere when no point is usable).
std::vector<double> robust_polynomial_fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w,
                                          int degree);

}  // namespace pavetwin::imaging
