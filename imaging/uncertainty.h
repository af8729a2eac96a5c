// How sure a void profile is: the binned profile recomputed over the reasonable choices on the very
// voxels of the reported one (the same specimen: core, masks, outer air, kept slices), as a band per
// bin. The choices: 2- and 3-class Otsu; the void threshold as found and moved one occupied grey
// level down and up (at least one grey step: a smaller move changes no voxel); the inset as given
// and 5 px deeper (masked cores); denoising off and median 3x3. A variant whose thresholds and
// choices classify exactly like an earlier one is not counted twice. The band is the minimum and
// maximum over the reported profile and every variant, so it holds each of them in every bin by
// construction (`contains` checks it).
#pragma once

#include <string>
#include <vector>

#include "imaging/slice_stack.h"
#include "imaging/void_profile.h"

namespace pavetwin::imaging {

struct ProfileVariant {
  std::string name;        // e.g. otsu3_inset2_median_shift-1
  std::string method, denoise;
  double inset_px = 0;
  int shift_levels = 0;    // the void threshold moved by this many occupied grey levels
  std::vector<double> thresholds;
  double mean_void = 0;
  std::vector<double> binned;
};

struct ProfileBand {
  std::vector<double> lo, hi;
  double mean_lo = 1.0, mean_hi = 0.0;
  std::vector<ProfileVariant> variants;  // the reported profile first
  int duplicates = 0;                    // variants left out: they classified like an earlier one
  bool contains(const std::vector<double>& binned) const;
};

ProfileBand uncertainty_band(const SliceStack& stack, const SegmentOptions& options, const VoidProfile& reported);

}  // namespace pavetwin::imaging
