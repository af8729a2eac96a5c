// Air voids of a CT stack: the specimen's cross-section (core mask), a global segmentation into void,
// mortar and aggregate, and the profiles a comparison needs: per slice, binned into N slices (the
// paper uses 30), radial rings and sectors, and the total. Two passes over the stack, one slice in
// memory at a time: (1) core detection on sampled slices and the histogram inside the core, (2)
// classification and counting.
//
// Core modes: `none` (the whole frame is specimen: a crop inside the material), `cylinder` (found
// from the data: in sampled slices the largest bright region that is not a ring, after a morphological
// closing that bridges voids; its enclosing circle, the median over slices, inset by a margin), or
// `circle` (given centre and radius in pixels); with, in every mode, an optional mask image (nonzero =
// specimen) and a sentinel grey (voxels of that value are outside: exports often write 4095 there).
// End slices whose solid inside the core falls below
// half of the median are trimmed (empty or partial caps).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "imaging/slice_stack.h"

namespace pavetwin::imaging {

enum class CoreMode { none, cylinder, circle };
enum class ThresholdMethod { otsu2, otsu3, manual };
enum class Denoise { none, median, bilateral, nlmeans };

struct SegmentOptions {
  CoreMode core = CoreMode::cylinder;
  double circle_cx = 0, circle_cy = 0, circle_r = 0;  // [px], for CoreMode::circle
  double inset_px = 2.0;                               // margin inside the core's edge
  std::filesystem::path mask_file;                     // optional image, nonzero = specimen (ANDed with the core)
  std::optional<double> sentinel;                      // a grey that marks voxels outside the specimen (e.g. 4095)
  bool trim_ends = true;
  ThresholdMethod method = ThresholdMethod::otsu3;
  std::vector<double> thresholds;                      // manual: 1 (void|solid) or 2 (void|mortar|aggregate)
  // Otsu's thresholds define the classes; then each threshold moves half-way between the adjacent
  // classes' peak grey levels where the histogram dips between them (thresholds.h: unbiased under partial volume).
  // Off: Otsu's values.
  bool midpoint = true;
  Denoise denoise = Denoise::none;
  // Intensity drift (issue 10): per slice (vertical) and per ring (radial: beam hardening), the
  // void and the densest phase's peak grey levels are found inside the first pass's classes,
  // smoothed, and each slice (ring) mapped linearly onto the volume's peaks before the thresholds
  // are found again and applied.
  bool correct_vertical_drift = false;
  bool correct_radial_drift = false;
  int drift_window = 7;                                // slices (rings) of the moving median
  int bins = 30;                                       // binned profile
  int rings = 5;                                       // radial rings of equal width
  int sectors = 4;                                     // angular sectors from +x, counter-clockwise
  int sample_every = 5;                                // core detection on every n-th slice
};

struct CoreCircle {
  double cx = 0, cy = 0, r = 0;  // [px]; r = 0: the whole frame (CoreMode::none)
};

struct SliceResult {
  int index = 0;                 // in the stack
  long core_pixels = 0;
  double void_fraction = 0, mortar_fraction = 0, aggregate_fraction = 0;
};

struct VoidProfile {
  CoreCircle core;
  std::vector<double> thresholds;     // grey values used: 1 or 2
  std::vector<double> otsu_thresholds;  // Otsu's, before the midpoint step (empty for manual)
  std::vector<double> phase_peaks;    // grey level of each class's peak
  std::string method;                 // what produced them
  int first_kept = 0, last_kept = 0;  // after trimming
  std::vector<SliceResult> slices;    // kept slices, bottom (slice 0) up
  std::vector<double> binned_void;    // `bins` values over the kept slices
  std::vector<double> ring_void;      // per ring, inner to outer (cylinder/circle cores)
  std::vector<double> sector_void;
  double total_void = 0;              // voxel-weighted over the kept slices
  bool two_phase = false;             // void | solid only
  // Drift found (grey levels of the void and the densest phase) per slice and per ring, when corrected.
  std::vector<double> slice_void_peak, slice_solid_peak, ring_void_peak, ring_solid_peak;
  // The linear maps applied, grey' = gain * grey + offset, per slice and per ring (empty: none).
  std::vector<double> slice_gain, slice_offset, ring_gain, ring_offset;
  double drift_cx = 0, drift_cy = 0, drift_rmax = 1;  // rings: equal widths out to drift_rmax [px]
  std::vector<std::uint8_t> user_mask;  // the mask file's pixels (nonzero = specimen); empty: none
  double threshold_s = 0;               // wall time of the threshold search on the histogram
};

// A voxel's grey after the drift maps of `p` (radial by its ring, then vertical by its slice k;
// k < 0: the radial map only).
double corrected_grey(const VoidProfile& p, int k, int x, int y, double v);

VoidProfile segment_stack(const SliceStack& stack, const SegmentOptions& options);

// Phases of slice k of the stack as `segment_stack` classified them: 0 void, 1 mortar (solid in a
// two-phase segmentation), 2 aggregate, 255 outside the core. Row-major, width x height.
std::vector<std::uint8_t> phase_slice(const SliceStack& stack, int k, const VoidProfile& profile, const SegmentOptions& options);
inline constexpr std::uint8_t kOutsideCore = 255;

// The core of one slice (cylinder mode's per-slice step), for tests and overlays.
std::optional<CoreCircle> detect_core_in_slice(const Slice& s, double solid_threshold);

// A PNG of slice k: phases in colour (void black, mortar orange, aggregate grey), the core circle.
void write_overlay_png(const SliceStack& stack, int k, const VoidProfile& profile, const SegmentOptions& options,
                       const std::filesystem::path& file);

}  // namespace pavetwin::imaging
