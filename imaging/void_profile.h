// Air voids of a CT stack: the specimen (its cross-section and, in 3D, its envelope), a global
// segmentation into void, mortar and aggregate, and the profiles a comparison needs: per slice,
// binned into N slices (the paper uses 30), radial rings and sectors, and the total.
//
// The stack is read once, each slice once (in parallel), into memory (2 bytes a voxel; refused above
// `max_bytes` with the need stated); everything after works on that copy and on histograms.
//
// Specimen: the cross-section is `none` (the whole frame: a crop inside the material), `cylinder`
// (found: on sampled slices, the largest bright region that is not a ring after a closing that
// bridges voids; its enclosing circle, the median over slices, inset by a margin) or `circle` (given
// in pixels); in every mode an optional mask (an image: one cross-section for every slice, or a
// stack of the same size: a 3D mask; nonzero = specimen) and a sentinel grey (voxels of that value
// are outside: exports write 4095 there). Then the envelope (envelope.h): air connected to the
// outside is found in 3D and left out, and the end slices whose specimen covers less than
// `min_cover` of the fullest slice's (partial slices through a free surface) are left out and counted.
//
// Thresholds (thresholds.h): from the histogram of the specimen's voxels over their robust grey
// range at the data's own grey resolution (saturated and dead voxels clipped and counted); Otsu's or
// multi-level Otsu's split, optionally refined to the phases' peak midpoints; with drift correction
// (drift.h) found and applied on the corrected histograms. End slices whose solid falls below half
// the median are trimmed; the thresholds are then found again on the kept slices alone, so the
// reported profile and every variant of its uncertainty band are computed on the same voxels.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "imaging/big_buffer.h"
#include "imaging/drift.h"
#include "imaging/slice_stack.h"
#include "imaging/thresholds.h"

namespace pavetwin::imaging {

enum class CoreMode { none, cylinder, circle };
// binary: the stack is a mask already (zero | nonzero = solid), e.g. a pre-segmented aggregate mask.
enum class ThresholdMethod { otsu2, otsu3, manual, binary };
enum class Denoise { none, median, bilateral, nlmeans };
// automatic: outer air is removed where a face of the volume is open to air; on: every face is
// taken as open; off: none is.
enum class EnvelopeMode { off, automatic, on };

struct SegmentOptions {
  CoreMode core = CoreMode::cylinder;
  double circle_cx = 0, circle_cy = 0, circle_r = 0;  // [px], for CoreMode::circle
  double inset_px = 2.0;                               // margin inside the core's edge
  std::filesystem::path mask_file;                     // image or stack, nonzero = specimen (ANDed with the core)
  std::optional<double> sentinel;                      // a grey that marks voxels outside the specimen (e.g. 4095)
  bool trim_ends = true;
  ThresholdMethod method = ThresholdMethod::otsu3;
  std::vector<double> thresholds;                      // manual: 1 (void|solid) or 2 (void|mortar|aggregate)
  // Otsu's thresholds define the classes; each moves to the middle of its classes' peak greys where
  // the density dips between them (thresholds.h). Off: Otsu's values.
  bool midpoint = true;
  int void_shift_levels = 0;                           // the void threshold moved by this many occupied grey levels
  Denoise denoise = Denoise::none;
  bool correct_vertical_drift = false;
  bool correct_radial_drift = false;
  int drift_rings = 10;                                // rings of equal width for the radial drift
  EnvelopeMode envelope = EnvelopeMode::automatic;
  double envelope_radius_px = 8.0;                     // the rolling ball's radius
  double min_cover = 0.99;                              // end slices with less specimen than this share of the fullest slice's: left out
  int bins = 30;                                       // binned profile
  int rings = 5;                                       // radial rings of equal width
  int sectors = 4;                                     // angular sectors from +x, counter-clockwise
  int sample_every = 5;                                // core detection on every n-th slice
  std::uint64_t max_bytes = 8ull << 30;                // memory the segmentation may hold
};

struct CoreCircle {
  double cx = 0, cy = 0, r = 0;  // [px]; r = 0: the whole frame (CoreMode::none)
};

struct SliceResult {
  int index = 0;                 // in the stack
  long core_pixels = 0;          // specimen voxels counted in the slice
  double void_fraction = 0, mortar_fraction = 0, aggregate_fraction = 0;
};

struct VoidProfile {
  CoreCircle core;
  double inset_px = 0;
  std::vector<double> thresholds;       // grey values used: 1 or 2 (in corrected greys when drift is corrected)
  std::vector<double> otsu_thresholds;  // Otsu's, before the refinement (empty for manual)
  std::vector<std::string> threshold_rules;  // what chose each threshold
  std::vector<double> phase_peaks;      // grey level of each class's peak
  std::string method;                   // what produced them
  GreyRange range;                      // the specimen's grey range, clipped voxels, levels, grey step
  int first_kept = 0, last_kept = 0;    // after trimming
  int slices_low_cover = 0;             // end slices left out: the specimen covers too little of the section
  int slices_trimmed = 0;               // end slices left out: their solid is below half the median
  std::vector<SliceResult> slices;      // kept slices, bottom (slice 0) up
  std::vector<double> binned_void;      // `bins` values over the kept slices
  std::vector<double> ring_void;        // per ring, inner to outer (cylinder/circle cores)
  std::vector<double> sector_void;
  double total_void = 0;                // voxel-weighted over the kept slices
  bool two_phase = false;               // void | solid only
  DriftMaps drift;                      // empty maps: no drift corrected
  int drift_rings = 10;
  double drift_cx = 0, drift_cy = 0, drift_rmax = 1;  // rings of equal width out to drift_rmax [px]
  std::vector<std::uint8_t> user_mask;  // the 2D mask's pixels (nonzero = specimen); empty: none
  std::vector<std::uint8_t> outside3d;  // per voxel of the stack: 1 = not specimen (outer air, 3D mask); empty: none
  long outer_air_voxels = 0;
  std::array<double, 3> face_void{};    // void share of the bottom, top and lateral faces (envelope test)
  std::array<bool, 3> open_faces{};
  std::vector<std::string> warnings;    // said to the user (clipped voxels, ...)
  double threshold_s = 0;               // wall time of the threshold search (and drift)
  std::uint64_t memory_bytes = 0;       // the volume and masks held
  int drift_ring_of(int x, int y) const;
};

// A voxel's grey after the drift maps of `p` (slice k < 0: the radial map only).
double corrected_grey(const VoidProfile& p, int k, int x, int y, double v);

// The stack in memory, denoised: each slice read once (in parallel).
struct Volume {
  int width = 0, height = 0, depth = 0, bits = 8;
  Denoise denoise = Denoise::none;
  std::string name;
  BigVector<std::uint16_t> voxels;  // x fastest, then y, then the slice
  std::size_t plane() const { return static_cast<std::size_t>(width) * height; }
};
Volume load_volume(const SliceStack& stack, Denoise denoise, std::uint64_t max_bytes);

VoidProfile segment_stack(const SliceStack& stack, const SegmentOptions& options);
VoidProfile segment_volume(const Volume& volume, const SegmentOptions& options);

// The same specimen as `reference` (core, masks, outer air and kept slices), segmented again with
// other choices (method, thresholds, shift, inset, drift; the volume's denoising): the uncertainty's
// variants, on the very voxels of the reference.
VoidProfile resegment(const Volume& volume, const SegmentOptions& options, const VoidProfile& reference);

// Phases of slice k of the stack as `segment_stack` classified them: 0 void, 1 mortar (solid in a
// two-phase segmentation), 2 aggregate, 255 outside the specimen. Row-major, width x height.
std::vector<std::uint8_t> phase_slice(const SliceStack& stack, int k, const VoidProfile& profile, const SegmentOptions& options);
inline constexpr std::uint8_t kOutsideCore = 255;

// Phases of the kept slices [first_kept, last_kept] of a volume, as phase_slice() gives them,
// computed in parallel from memory: nx * ny * (kept slices), x fastest.
BigVector<std::uint8_t> phase_volume(const Volume& volume, const VoidProfile& profile);

// The core of one slice (cylinder mode's per-slice step), for tests and overlays.
std::optional<CoreCircle> detect_core_in_slice(const Slice& s, double solid_threshold);

// A PNG of slice k: phases in colour (void red, mortar orange, aggregate grey), the core circle.
void write_overlay_png(const SliceStack& stack, int k, const VoidProfile& profile, const SegmentOptions& options,
                       const std::filesystem::path& file);

}  // namespace pavetwin::imaging
