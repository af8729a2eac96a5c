// The specimen, the segmentation and the void profiles (OpenCV for filters and contours).
#include "imaging/void_profile.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cctype>
#include <numbers>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "common/errors.h"
#include "imaging/envelope.h"

namespace pavetwin::imaging {
namespace {

cv::Mat to_mat(const Slice& s) {
  cv::Mat m(s.height, s.width, CV_16U);
  for (int y = 0; y < s.height; ++y) std::copy_n(s.pixels.data() + static_cast<std::size_t>(y) * s.width, s.width, m.ptr<std::uint16_t>(y));
  return m;
}

// Denoising of a slice: median 3x3 on 16 bits, bilateral on float, non-local means on 8-bit data.
Slice denoise(Slice s, Denoise d, int bits) {
  if (d == Denoise::none) return s;
  cv::Mat m = to_mat(s), out;
  if (d == Denoise::median) {
    cv::medianBlur(m, out, 3);
  } else if (d == Denoise::bilateral) {
    cv::Mat f;
    m.convertTo(f, CV_32F);
    cv::Mat g;
    cv::bilateralFilter(f, g, 5, bits == 8 ? 20.0 : 20.0 * 257.0, 2.0);
    g.convertTo(out, CV_16U);
  } else {
    if (bits != 8) throw InputError("non-local means denoising is for 8-bit stacks here; use median or bilateral for 16-bit");
    cv::Mat m8, o8;
    m.convertTo(m8, CV_8U);
    cv::fastNlMeansDenoising(m8, o8, 10.0f, 5, 15);
    o8.convertTo(out, CV_16U);
  }
  Slice r = s;
  for (int y = 0; y < s.height; ++y) std::copy_n(out.ptr<std::uint16_t>(y), s.width, r.pixels.data() + static_cast<std::size_t>(y) * s.width);
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

std::uint32_t top_grey(int bits) { return bits == 8 ? 255u : 65535u; }

Slice slice_of(const Volume& v, int k) {
  Slice s;
  s.width = v.width;
  s.height = v.height;
  const auto* p = v.voxels.data() + static_cast<std::size_t>(k) * v.plane();
  s.pixels.assign(p, p + v.plane());
  return s;
}

// Whether pixel (x, y) lies in the specimen's cross-section: inside the core circle (inset; a core
// of radius 0 is the whole frame) and inside the 2D mask.
bool in_section(const VoidProfile& p, int x, int y, int width) {
  if (!p.user_mask.empty() && !p.user_mask[static_cast<std::size_t>(y) * width + x]) return false;
  if (!(p.core.r > 0)) return true;
  const double rin = p.core.r - p.inset_px, dx = x + 0.5 - p.core.cx, dy = y + 0.5 - p.core.cy;
  return dx * dx + dy * dy <= rin * rin;
}

bool outside(const VoidProfile& p, std::size_t voxel) { return !p.outside3d.empty() && p.outside3d[voxel]; }

// The phase of a (corrected) grey under the profile's thresholds: 0 void, 1 mortar (solid), 2 aggregate.
std::uint8_t phase_of_grey(const VoidProfile& p, double g) {
  return static_cast<std::uint8_t>(g < p.thresholds[0] ? 0 : (p.two_phase || g < p.thresholds[1] ? 1 : 2));
}

bool drift_mapped(const VoidProfile& p) { return !p.drift.slice_gain.empty() || !p.drift.ring_gain.empty(); }

// Without drift a grey's phase is the same everywhere: a table over every raw grey (empty with drift).
std::vector<std::uint8_t> phase_table(const VoidProfile& p, int bits) {
  std::vector<std::uint8_t> t(drift_mapped(p) ? 0 : top_grey(bits) + 1);
  for (std::size_t g = 0; g < t.size(); ++g) t[g] = phase_of_grey(p, static_cast<double>(g));
  return t;
}

// The cross-section's pixels with their ring, sector and drift ring.
struct Section {
  std::vector<std::uint32_t> px;
  std::vector<std::uint16_t> ring, sector, dring;
};

Section section_of(const VoidProfile& p, const Volume& v, const SegmentOptions& o) {
  Section s;
  const bool masked = p.core.r > 0;
  const double rin = masked ? p.core.r - p.inset_px : 0.0;
  const int rings = std::max(1, o.rings), sectors = std::max(1, o.sectors);
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) {
      if (!in_section(p, x, y, v.width)) continue;
      s.px.push_back(static_cast<std::uint32_t>(y * v.width + x));
      s.dring.push_back(static_cast<std::uint16_t>(p.drift_ring_of(x, y)));
      if (!masked) continue;
      const double dx = x + 0.5 - p.core.cx, dy = y + 0.5 - p.core.cy;
      s.ring.push_back(static_cast<std::uint16_t>(std::min(rings - 1, static_cast<int>(std::sqrt(dx * dx + dy * dy) / rin * rings))));
      double ang = std::atan2(-dy, dx);  // image y runs down
      if (ang < 0) ang += 2 * std::numbers::pi;
      s.sector.push_back(static_cast<std::uint16_t>(std::min(sectors - 1, static_cast<int>(ang / (2 * std::numbers::pi) * sectors))));
    }
  }
  return s;
}

// The count of every raw grey level over the specimen's voxels of slices [first, last].
std::vector<std::uint64_t> level_counts(const Volume& v, const Section& sec, const VoidProfile& p, int first, int last) {
  std::vector<std::uint64_t> total(top_grey(v.bits) + 1, 0);
#pragma omp parallel
  {
    std::vector<std::uint64_t> mine(total.size(), 0);
#pragma omp for schedule(static)
    for (int k = first; k <= last; ++k) {
      const std::size_t base = static_cast<std::size_t>(k) * v.plane();
      for (const std::uint32_t px : sec.px) {
        if (!outside(p, base + px)) ++mine[v.voxels[base + px]];
      }
    }
#pragma omp critical
    for (std::size_t g = 0; g < total.size(); ++g) total[g] += mine[g];
  }
  return total;
}

// Histograms per slice (and drift ring) of every slice, on the grid of the range.
PartHistograms part_histograms(const Volume& v, const Section& sec, const VoidProfile& p, const GreyRange& r, int rings) {
  PartHistograms h;
  h.slices = v.depth;
  h.rings = rings;
  h.grid = level_histogram({}, r);
  h.counts.assign(static_cast<std::size_t>(v.depth) * rings * h.bins(), 0);
  std::vector<std::uint32_t> bin_of(top_grey(v.bits) + 1);  // grey -> bin, clipped into the end bins
  for (std::size_t g = 0; g < bin_of.size(); ++g) bin_of[g] = static_cast<std::uint32_t>(h.grid.bin_of(static_cast<double>(g)));
#pragma omp parallel for schedule(static)
  for (int k = 0; k < v.depth; ++k) {
    const std::size_t base = static_cast<std::size_t>(k) * v.plane();
    std::uint32_t* slice = h.counts.data() + static_cast<std::size_t>(k) * rings * h.bins();
    const bool any_out = !p.outside3d.empty();
    for (std::size_t i = 0; i < sec.px.size(); ++i) {
      const std::size_t at = base + sec.px[i];
      if (any_out && p.outside3d[at]) continue;
      const std::size_t ring = rings > 1 ? sec.dring[i] : 0;
      ++slice[ring * h.bins() + bin_of[v.voxels[at]]];
    }
  }
  return h;
}

GreyHistogram pooled(const PartHistograms& parts, int first, int last) {
  GreyHistogram h = parts.grid;
  std::fill(h.counts.begin(), h.counts.end(), 0);
  for (int k = first; k <= last; ++k) {
    for (int r = 0; r < parts.rings; ++r) {
      const std::uint32_t* c = parts.part(k, r);
      for (std::size_t b = 0; b < h.counts.size(); ++b) h.counts[b] += c[b];
    }
  }
  return h;
}

struct Found {
  std::vector<double> thresholds, otsu, peaks;
  std::vector<std::string> rules;
};

Found thresholds_for(const GreyHistogram& h, const SegmentOptions& o) {
  Found f;
  switch (o.method) {
    case ThresholdMethod::otsu2:
    case ThresholdMethod::otsu3:
      f.otsu = otsu_thresholds(h, o.method == ThresholdMethod::otsu2 ? 2 : 3);
      f.thresholds = f.otsu;
      f.rules.assign(f.otsu.size(), "Otsu");
      break;
    case ThresholdMethod::manual:
      f.thresholds = o.thresholds;
      f.rules.assign(f.thresholds.size(), "manual");
      break;
    case ThresholdMethod::binary:
      f.thresholds = {0.5};
      f.rules = {"binary mask: zero | nonzero"};
      break;
  }
  for (const auto& pk : class_peaks(h, f.thresholds)) f.peaks.push_back(pk.grey);
  if (!f.otsu.empty() && o.midpoint) f.thresholds = midpoint_thresholds(h, class_peaks(h, f.otsu), f.otsu, &f.rules);
  if (o.void_shift_levels != 0) {
    const double moved = shift_by_levels(h, f.thresholds[0], o.void_shift_levels);
    if (f.thresholds.size() < 2 || moved < f.thresholds[1]) {
      f.rules[0] += fmt::format("; moved {:+d} grey level{} ({:.1f} -> {:.1f})", o.void_shift_levels, std::abs(o.void_shift_levels) == 1 ? "" : "s",
                                f.thresholds[0], moved);
      f.thresholds[0] = moved;
    }
  }
  return f;
}

std::string method_name(const SegmentOptions& o) {
  switch (o.method) {
    case ThresholdMethod::otsu2: return "Otsu, 2 classes (void | solid)";
    case ThresholdMethod::otsu3: return "multi-level Otsu, 3 classes (void | mortar | aggregate)";
    case ThresholdMethod::manual: return "manual thresholds";
    case ThresholdMethod::binary: return "binary mask (zero | nonzero = solid)";
  }
  return "";
}

// Thresholds (and drift) on slices [first, last] of the specimen, then every slice of the range
// classified and counted into `all` (per slice) and the ring and sector sums.
struct Counts {
  std::vector<SliceResult> all;
  std::vector<double> ring_void, ring_all, sec_void, sec_all;  // per slice x ring (sector)
};

Counts classify(const Volume& v, const Section& sec, VoidProfile& p, const SegmentOptions& o, int first, int last) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::vector<std::uint64_t> levels = level_counts(v, sec, p, first, last);
  p.range = robust_range(levels);
  std::uint64_t n = 0;
  for (auto c : levels) n += c;
  if (n == 0) throw InputError(fmt::format("{}: no voxels inside the specimen; check the core circle, inset, masks or sentinel", v.name));
  if (o.method == ThresholdMethod::otsu2 || o.method == ThresholdMethod::otsu3) {
    // An automatic threshold splits what is there: a specimen of fewer grey levels than classes has
    // no phases to separate, and any split would be invented.
    const long distinct = std::count_if(levels.begin(), levels.end(), [](std::uint64_t c) { return c > 0; });
    const long classes = o.method == ThresholdMethod::otsu2 ? 2 : 3;
    if (distinct < classes) {
      throw InputError(fmt::format("{}: the specimen holds {} grey level{} in every slice, too few for {} classes: there are no phases to "
                                   "separate (an empty or saturated scan, or a core or mask outside the specimen); give manual thresholds "
                                   "if the phase is known",
                                   v.name, distinct, distinct == 1 ? "" : "s", classes));
    }
  }
  if (o.method == ThresholdMethod::binary) p.range = GreyRange{0, top_grey(v.bits), 0, 0, 0, top_grey(v.bits), 0, 1.0};
  const bool drift = o.correct_vertical_drift || o.correct_radial_drift;
  const PartHistograms parts = part_histograms(v, sec, p, p.range, o.correct_radial_drift ? p.drift_rings : 1);
  // The drift's anchors are found under the method's own thresholds (an uncertainty variant's
  // shift moves only the final split).
  SegmentOptions unshifted = o;
  unshifted.void_shift_levels = 0;
  auto find = [&](const GreyHistogram& h) { return thresholds_for(h, unshifted).thresholds; };
  p.drift = drift ? estimate_drift(parts, o.correct_vertical_drift, o.correct_radial_drift, first, last, find) : DriftMaps{};
  const GreyHistogram h = drift ? corrected_histogram(parts, p.drift, first, last) : pooled(parts, first, last);
  const Found f = thresholds_for(h, o);
  p.thresholds = f.thresholds;
  p.otsu_thresholds = f.otsu;
  p.threshold_rules = f.rules;
  p.phase_peaks = f.peaks;
  p.two_phase = p.thresholds.size() == 1;
  p.method = method_name(o) + ", whole-volume histogram over the specimen's grey range";
  if (!f.otsu.empty() && o.midpoint) p.method += "; thresholds moved to the phases' peak midpoints where the density dips between them";
  if (drift) {
    p.method += fmt::format("; {} drift corrected before the thresholds", o.correct_radial_drift && o.correct_vertical_drift ? "radial and vertical"
                                                                          : o.correct_radial_drift                           ? "radial"
                                                                                                                             : "vertical");
  }
  p.threshold_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  // Per slice and drift ring, the thresholds in raw greys (the maps are increasing: v' < T <=> v < T_raw).
  const int dr = p.drift_rings;
  Counts c;
  const int rings = std::max(1, o.rings), sectors = std::max(1, o.sectors);
  const bool masked = p.core.r > 0;
  c.all.resize(static_cast<std::size_t>(v.depth));
  c.ring_void.assign(static_cast<std::size_t>(v.depth) * rings, 0.0);
  c.ring_all = c.ring_void;
  c.sec_void.assign(static_cast<std::size_t>(v.depth) * sectors, 0.0);
  c.sec_all = c.sec_void;
  // Without drift a lookup table; with drift, thresholds in raw greys per slice and drift ring.
  const bool mapped = drift_mapped(p);
  const std::vector<std::uint8_t> phase_of = phase_table(p, v.bits);
  const bool any_out = !p.outside3d.empty();
#pragma omp parallel for schedule(dynamic)
  for (int k = first; k <= last; ++k) {
    std::vector<std::array<double, 2>> traw(mapped ? static_cast<std::size_t>(dr) : 0);
    for (int r = 0; r < static_cast<int>(traw.size()); ++r) {
      for (std::size_t t = 0; t < 2; ++t) {
        double T = p.thresholds[std::min(t, p.thresholds.size() - 1)];
        if (!p.drift.slice_gain.empty()) T = (T - p.drift.slice_offset[static_cast<std::size_t>(k)]) / p.drift.slice_gain[static_cast<std::size_t>(k)];
        if (!p.drift.ring_gain.empty()) T = (T - p.drift.ring_offset[static_cast<std::size_t>(r)]) / p.drift.ring_gain[static_cast<std::size_t>(r)];
        traw[static_cast<std::size_t>(r)][t] = T;
      }
    }
    const std::size_t base = static_cast<std::size_t>(k) * v.plane(), ks = static_cast<std::size_t>(k);
    const std::uint16_t* vox = v.voxels.data() + base;
    const std::uint8_t* out3d = any_out ? p.outside3d.data() + base : nullptr;
    long counts[3] = {0, 0, 0};
    std::vector<long> ring_void(masked ? rings : 0, 0), ring_all(ring_void), sec_void(masked ? sectors : 0, 0), sec_all(sec_void);
    const std::size_t n = sec.px.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t px = sec.px[i];
      if (any_out && out3d[px]) continue;
      const std::uint16_t g = vox[px];
      int phase;
      if (mapped) {
        const auto& t = traw[sec.dring[i]];
        phase = g < t[0] ? 0 : (p.two_phase || g < t[1] ? 1 : 2);
      } else {
        phase = phase_of[g];
      }
      ++counts[phase];
      if (masked) {
        ++ring_all[sec.ring[i]];
        ++sec_all[sec.sector[i]];
        if (phase == 0) {
          ++ring_void[sec.ring[i]];
          ++sec_void[sec.sector[i]];
        }
      }
    }
    for (int r = 0; masked && r < rings; ++r) {
      c.ring_void[ks * rings + r] = static_cast<double>(ring_void[r]);
      c.ring_all[ks * rings + r] = static_cast<double>(ring_all[r]);
    }
    for (int r = 0; masked && r < sectors; ++r) {
      c.sec_void[ks * sectors + r] = static_cast<double>(sec_void[r]);
      c.sec_all[ks * sectors + r] = static_cast<double>(sec_all[r]);
    }
    SliceResult& r = c.all[ks];
    r.index = k;
    r.core_pixels = counts[0] + counts[1] + counts[2];
    if (r.core_pixels > 0) {
      r.void_fraction = static_cast<double>(counts[0]) / static_cast<double>(r.core_pixels);
      r.mortar_fraction = static_cast<double>(counts[1]) / static_cast<double>(r.core_pixels);
      r.aggregate_fraction = static_cast<double>(counts[2]) / static_cast<double>(r.core_pixels);
    }
  }
  return c;
}

// The profiles of slices [first, last] from the counts.
void profiles(VoidProfile& p, const Counts& c, const SegmentOptions& o, int first, int last) {
  p.first_kept = first;
  p.last_kept = last;
  p.slices.assign(c.all.begin() + first, c.all.begin() + last + 1);
  auto over_kept = [&](const std::vector<double>& num, const std::vector<double>& den, int parts, std::vector<double>& result) {
    result.clear();
    for (int i = 0; i < parts; ++i) {
      double a = 0.0, b = 0.0;
      for (int k = first; k <= last; ++k) {
        a += num[static_cast<std::size_t>(k) * parts + i];
        b += den[static_cast<std::size_t>(k) * parts + i];
      }
      result.push_back(b > 0 ? a / b : 0.0);
    }
  };
  if (p.core.r > 0) {
    over_kept(c.ring_void, c.ring_all, std::max(1, o.rings), p.ring_void);
    over_kept(c.sec_void, c.sec_all, std::max(1, o.sectors), p.sector_void);
  }
  const int n = static_cast<int>(p.slices.size());
  const int bins = std::clamp(o.bins, 1, n);
  p.binned_void.assign(static_cast<std::size_t>(bins), 0.0);
  std::vector<double> bin_pixels(static_cast<std::size_t>(bins), 0.0);
  double tv = 0, tp = 0;
  for (int i = 0; i < n; ++i) {
    const auto b = static_cast<std::size_t>(std::min(bins - 1, i * bins / n));
    const auto& r = p.slices[static_cast<std::size_t>(i)];
    p.binned_void[b] += r.void_fraction * r.core_pixels;
    bin_pixels[b] += r.core_pixels;
    tv += r.void_fraction * r.core_pixels;
    tp += r.core_pixels;
  }
  for (int b = 0; b < bins; ++b) p.binned_void[b] = bin_pixels[b] > 0 ? p.binned_void[b] / bin_pixels[b] : 0.0;
  p.total_void = tp > 0 ? tv / tp : 0.0;
}

void validate(const SegmentOptions& o) {
  if (o.method == ThresholdMethod::manual &&
      (o.thresholds.empty() || o.thresholds.size() > 2 || (o.thresholds.size() == 2 && o.thresholds[0] >= o.thresholds[1]))) {
    throw InputError("manual thresholds: give one (void | solid) or two increasing values (void | mortar | aggregate)");
  }
  if (!(o.envelope_radius_px >= 1.0)) {
    throw InputError(fmt::format("--envelope-radius {}: the rolling ball's radius must be at least 1 pixel (default 8)", o.envelope_radius_px));
  }
  if (!(o.min_cover >= 0.0 && o.min_cover <= 1.0)) {
    throw InputError(fmt::format("--min-cover {}: a share of the fullest slice's specimen between 0 and 1 (default 0.99)", o.min_cover));
  }
}

CoreCircle find_core(const Volume& v, const SegmentOptions& o) {
  if (o.core == CoreMode::none) return {};
  if (o.core == CoreMode::circle) {
    if (!(o.circle_r > 0)) throw InputError("core circle: the radius must be positive (pixels)");
    return {o.circle_cx, o.circle_cy, o.circle_r};
  }
  // The solid/background split from sampled slices over their robust grey range (hot pixels clipped).
  const int every = std::max(1, o.sample_every);
  std::vector<std::uint64_t> levels(top_grey(v.bits) + 1, 0);
  for (int k = 0; k < v.depth; k += every) {
    const auto* p = v.voxels.data() + static_cast<std::size_t>(k) * v.plane();
    for (std::size_t i = 0; i < v.plane(); ++i) ++levels[p[i]];
  }
  const GreyRange r = robust_range(levels);
  const GreyHistogram h = level_histogram(levels, r);
  if (h.occupied() < 2) {
    throw InputError(fmt::format("{}: the sampled slices hold one grey level (besides {} clipped outliers); there is no specimen to find: give "
                                 "--core none or --core-circle",
                                 v.name, r.clipped_low + r.clipped_high));
  }
  const double t = otsu_thresholds(h, 2)[0];
  std::vector<double> cx, cy, rr;
  for (int k = 0; k < v.depth; k += every) {
    if (const auto c = detect_core_in_slice(denoise(slice_of(v, k), Denoise::median, v.bits), t)) {
      cx.push_back(c->cx);
      cy.push_back(c->cy);
      rr.push_back(c->r);
    }
  }
  if (rr.empty()) {
    throw InputError(fmt::format("{}: no specimen cross-section found in the sampled slices (split at grey {:.1f} between the background and "
                                 "the specimen); give --core none (a crop inside the material) or --core circle --core-circle CX CY R (pixels)",
                                 v.name, t));
  }
  return {median(cx), median(cy), median(rr)};
}

// The masks: a 2D image (one cross-section) or a stack of the volume's size (3D), and the sentinel.
void read_masks(VoidProfile& p, const Volume& v, const SegmentOptions& o) {
  const std::size_t n = v.plane() * v.depth;
  auto mark_outside = [&](std::size_t i) {
    if (p.outside3d.empty()) p.outside3d.assign(n, 0);
    p.outside3d[i] = 1;
  };
  if (!o.mask_file.empty()) {
    const std::string name = o.mask_file.string();
    if (!std::filesystem::exists(o.mask_file)) throw InputError(fmt::format("{}: the mask does not exist", name));
    std::string ext = o.mask_file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
    const bool stack = std::filesystem::is_directory(o.mask_file) || ext == ".mhd" || ext == ".mha" ||
                       ((ext == ".tif" || ext == ".tiff") && cv::imcount(name) > 1);
    if (stack) {
      const SliceStack m = SliceStack::open(o.mask_file);
      if (m.width() != v.width || m.height() != v.height || m.depth() != v.depth) {
        throw InputError(fmt::format("{}: the mask stack is {}x{}x{}, the stack is {}x{}x{}; give a mask of the stack's size (the same slices)",
                                     name, m.width(), m.height(), m.depth(), v.width, v.height, v.depth));
      }
      for (int k = 0; k < v.depth; ++k) {
        const Slice s = m.read(k);
        for (std::size_t i = 0; i < s.pixels.size(); ++i) {
          if (!s.pixels[i]) mark_outside(static_cast<std::size_t>(k) * v.plane() + i);
        }
      }
    } else {
      const cv::Mat img = cv::imread(name, cv::IMREAD_GRAYSCALE);
      if (img.empty()) throw InputError(fmt::format("{}: the mask cannot be read as an image", name));
      if (img.cols != v.width || img.rows != v.height) {
        throw InputError(fmt::format("{}: the mask is {}x{}, the slices are {}x{}; give a mask of the slices' size", name, img.cols, img.rows,
                                     v.width, v.height));
      }
      p.user_mask.resize(v.plane());
      for (int y = 0; y < v.height; ++y) {
        for (int x = 0; x < v.width; ++x) p.user_mask[static_cast<std::size_t>(y) * v.width + x] = img.at<std::uint8_t>(y, x) != 0;
      }
    }
  }
  if (o.sentinel) {
    for (std::size_t i = 0; i < n; ++i) {
      if (v.voxels[i] == *o.sentinel) mark_outside(i);
    }
  }
}

// Outer air (envelope.h) at a preliminary two-class split, into p.outside3d.
void remove_outer_air(VoidProfile& p, const Volume& v, const Section& sec, const SegmentOptions& o) {
  if (o.envelope == EnvelopeMode::off || o.method == ThresholdMethod::binary) return;
  const std::size_t n = v.plane() * v.depth;
  const std::vector<std::uint64_t> levels = level_counts(v, sec, p, 0, v.depth - 1);
  const GreyHistogram h = level_histogram(levels, robust_range(levels));
  if (h.occupied() < 2) return;
  // Air is the darkest class: the lower split of three classes (two would put mortar with the
  // air), refined as the segmentation's own; or the manual void threshold.
  SegmentOptions pre = o;
  if (o.method != ThresholdMethod::manual) pre.method = h.occupied() >= 3 ? ThresholdMethod::otsu3 : ThresholdMethod::otsu2;
  pre.void_shift_levels = 0;
  const double t = thresholds_for(h, pre).thresholds[0];
  std::vector<std::uint8_t> phase(n, 255);
  for (int k = 0; k < v.depth; ++k) {
    const std::size_t base = static_cast<std::size_t>(k) * v.plane();
    for (const std::uint32_t px : sec.px) {
      if (!outside(p, base + px)) phase[base + px] = v.voxels[base + px] < t ? 0 : 1;
    }
  }
  EnvelopeOptions eo;
  eo.radius_px = o.envelope_radius_px;
  eo.force_open = o.envelope == EnvelopeMode::on;
  eo.max_bytes = o.max_bytes > v.voxels.size() * 3 ? o.max_bytes - v.voxels.size() * 3 : 0;  // less the volume and the phases
  eo.name = v.name;
  const Envelope e = outer_air(phase, v.width, v.height, v.depth, eo);
  p.face_void = e.face_void;
  p.open_faces = e.open;
  p.outer_air_voxels = e.outside_voxels;
  if (e.outside.empty()) return;
  if (p.outside3d.empty()) p.outside3d.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) p.outside3d[i] |= e.outside[i];
}

// The end slices whose specimen covers less than `min_cover` of the section: [first, last] kept.
std::pair<int, int> covered_range(VoidProfile& p, const Volume& v, const Section& sec, const SegmentOptions& o) {
  int first = 0, last = v.depth - 1;
  if (p.outside3d.empty()) return {first, last};
  std::vector<double> cover(static_cast<std::size_t>(v.depth));
  for (int k = 0; k < v.depth; ++k) {
    const std::size_t base = static_cast<std::size_t>(k) * v.plane();
    long in = 0;
    for (const std::uint32_t px : sec.px) in += !p.outside3d[base + px];
    cover[static_cast<std::size_t>(k)] = static_cast<double>(in);
  }
  // Relative to the fullest slice: the specimen's own cross-section.
  const double full = *std::max_element(cover.begin(), cover.end());
  while (first <= last && !(cover[static_cast<std::size_t>(first)] >= o.min_cover * full && full > 0)) ++first;
  while (last >= first && !(cover[static_cast<std::size_t>(last)] >= o.min_cover * full && full > 0)) --last;
  if (first > last) {
    throw InputError(fmt::format("{}: no voxel of the specimen is left (outer air, the masks or the sentinel take every one); check the "
                                 "core, the masks or give --envelope off",
                                 v.name));
  }
  p.slices_low_cover = first + (v.depth - 1 - last);
  return {first, last};
}

void add_warnings(VoidProfile& p, const Volume& v) {
  const auto& r = p.range;
  const std::uint64_t clipped = r.clipped_low + r.clipped_high;
  if (clipped > 0) {
    p.warnings.push_back(fmt::format("{}: {} voxel{} outside the specimen's grey range {}..{} ({} below, {} above: dead or saturated pixels) "
                                     "clipped to it",
                                     v.name, clipped, clipped == 1 ? "" : "s", r.lo, r.hi, r.clipped_low, r.clipped_high));
  }
}

}  // namespace

int VoidProfile::drift_ring_of(int x, int y) const {
  const double d = std::hypot(x + 0.5 - drift_cx, y + 0.5 - drift_cy);
  return std::min(drift_rings - 1, static_cast<int>(d / drift_rmax * drift_rings));
}

double corrected_grey(const VoidProfile& p, int k, int x, int y, double v) {
  if (!p.drift.ring_gain.empty()) {
    const auto r = static_cast<std::size_t>(p.drift_ring_of(x, y));
    v = p.drift.ring_gain[r] * v + p.drift.ring_offset[r];
  }
  if (k >= 0 && !p.drift.slice_gain.empty()) {
    v = p.drift.slice_gain[static_cast<std::size_t>(k)] * v + p.drift.slice_offset[static_cast<std::size_t>(k)];
  }
  return v;
}

Volume load_volume(const SliceStack& stack, Denoise d, std::uint64_t max_bytes) {
  if (stack.depth() == 0) throw InputError(fmt::format("{}: the stack is empty", stack.name()));
  Volume v;
  v.width = stack.width();
  v.height = stack.height();
  v.depth = stack.depth();
  v.bits = stack.bits();
  v.denoise = d;
  v.name = stack.name();
  const std::uint64_t bytes = v.plane() * v.depth * sizeof(std::uint16_t);
  if (bytes > max_bytes) {
    throw InputError(fmt::format("{}: the stack needs {:.2f} GiB in memory ({} x {} x {} voxels), above the limit of {:.2f} GiB; crop it "
                                 "(--first/--last) or raise --max-memory",
                                 v.name, bytes / 1073741824.0, v.width, v.height, v.depth, max_bytes / 1073741824.0));
  }
  v.voxels.resize(v.plane() * v.depth);
  std::string error;
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < v.depth; ++k) {
    try {
      std::uint16_t* out = v.voxels.data() + static_cast<std::size_t>(k) * v.plane();
      if (d == Denoise::none) {
        stack.read_into(k, out);
      } else {
        const Slice s = denoise(stack.read(k), d, v.bits);
        std::copy(s.pixels.begin(), s.pixels.end(), out);
      }
    } catch (const std::exception& e) {
#pragma omp critical
      if (error.empty()) error = e.what();
    }
  }
  if (!error.empty()) throw InputError(error);
  return v;
}

VoidProfile segment_volume(const Volume& v, const SegmentOptions& o) {
  validate(o);
  VoidProfile p;
  p.inset_px = o.inset_px;
  p.drift_rings = std::max(1, o.drift_rings);
  p.core = find_core(v, o);
  const bool masked = p.core.r > 0;
  if (masked && p.core.r - o.inset_px <= 1.0) throw InputError(fmt::format("{}: the core radius after the inset is below one pixel", v.name));
  p.drift_cx = masked ? p.core.cx : 0.5 * v.width;
  p.drift_cy = masked ? p.core.cy : 0.5 * v.height;
  p.drift_rmax = masked ? p.core.r - o.inset_px : 0.5 * std::hypot(v.width, v.height);
  read_masks(p, v, o);
  const Section sec = section_of(p, v, o);
  if (sec.px.empty()) throw InputError(fmt::format("{}: no pixel of the slices lies inside the core and the mask", v.name));
  remove_outer_air(p, v, sec, o);
  auto [first, last] = covered_range(p, v, sec, o);
  Counts c = classify(v, sec, p, o, first, last);
  if (o.trim_ends) {
    // Trim empty or partial end slices (their solid below half of the median), then find the
    // thresholds again on the kept slices alone.
    std::vector<double> solid;
    for (int k = first; k <= last; ++k) solid.push_back(1.0 - c.all[static_cast<std::size_t>(k)].void_fraction);
    const double med = median(solid);
    int f = first, l = last;
    while (f < l && 1.0 - c.all[static_cast<std::size_t>(f)].void_fraction < 0.5 * med) ++f;
    while (l > f && 1.0 - c.all[static_cast<std::size_t>(l)].void_fraction < 0.5 * med) --l;
    p.slices_trimmed = (f - first) + (last - l);
    if (f != first || l != last) {
      first = f;
      last = l;
      c = classify(v, sec, p, o, first, last);
    }
  }
  profiles(p, c, o, first, last);
  add_warnings(p, v);
  p.memory_bytes = v.voxels.size() * sizeof(std::uint16_t) + p.outside3d.size();
  return p;
}

VoidProfile segment_stack(const SliceStack& stack, const SegmentOptions& o) {
  validate(o);
  return segment_volume(load_volume(stack, o.denoise, o.max_bytes), o);
}

VoidProfile resegment(const Volume& v, const SegmentOptions& o, const VoidProfile& ref) {
  validate(o);
  VoidProfile p;
  p.core = ref.core;
  p.inset_px = o.inset_px;
  if (p.core.r > 0 && p.core.r - o.inset_px <= 1.0) throw InputError(fmt::format("{}: the core radius after the inset is below one pixel", v.name));
  p.drift_rings = ref.drift_rings;
  p.drift_cx = ref.drift_cx;
  p.drift_cy = ref.drift_cy;
  p.drift_rmax = ref.drift_rmax;
  p.user_mask = ref.user_mask;
  p.outside3d = ref.outside3d;
  p.outer_air_voxels = ref.outer_air_voxels;
  p.face_void = ref.face_void;
  p.open_faces = ref.open_faces;
  p.slices_low_cover = ref.slices_low_cover;
  p.slices_trimmed = ref.slices_trimmed;
  const Section sec = section_of(p, v, o);
  if (sec.px.empty()) throw InputError(fmt::format("{}: no pixel of the slices lies inside the core and the mask", v.name));
  const Counts c = classify(v, sec, p, o, ref.first_kept, ref.last_kept);
  profiles(p, c, o, ref.first_kept, ref.last_kept);
  add_warnings(p, v);
  return p;
}

std::optional<CoreCircle> detect_core_in_slice(const Slice& s, double solid_threshold) {
  cv::Mat bin(s.height, s.width, CV_8U);
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) bin.at<std::uint8_t>(y, x) = s.at(x, y) >= solid_threshold ? 255 : 0;
  }
  // Bridge the voids so the specimen is one region.
  const int k = std::max(3, std::min(s.width, s.height) / 20) | 1;
  cv::morphologyEx(bin, bin, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> tree;
  cv::findContours(bin, contours, tree, cv::RETR_TREE, cv::CHAIN_APPROX_SIMPLE);
  double best = 0.0;
  int at = -1;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    const double area = std::abs(cv::contourArea(contours[i]));
    // A ring (a container wall) has a hole nearly its own size: skip it.
    bool ring = false;
    for (int c = tree[i][2]; c >= 0; c = tree[static_cast<std::size_t>(c)][0]) {
      if (std::abs(cv::contourArea(contours[static_cast<std::size_t>(c)])) > 0.5 * area) ring = true;
    }
    if (!ring && area > best) {
      best = area;
      at = static_cast<int>(i);
    }
  }
  if (at < 0 || best < 0.01 * s.width * s.height) return std::nullopt;
  cv::Point2f c;
  float r = 0;
  cv::minEnclosingCircle(contours[static_cast<std::size_t>(at)], c, r);
  return CoreCircle{c.x, c.y, r};
}

namespace {

// Phases of a slice already read (and denoised): see phase_slice().
std::vector<std::uint8_t> phases_of(const Slice& s, int k, const VoidProfile& p) {
  std::vector<std::uint8_t> out(s.pixels.size(), kOutsideCore);
  const std::size_t base = static_cast<std::size_t>(k) * s.pixels.size();
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const std::size_t px = static_cast<std::size_t>(y) * s.width + x;
      if (!in_section(p, x, y, s.width) || outside(p, base + px)) continue;
      const double v = corrected_grey(p, k, x, y, s.pixels[px]);
      out[px] = phase_of_grey(p, v);
    }
  }
  return out;
}

}  // namespace

BigVector<std::uint8_t> phase_volume(const Volume& v, const VoidProfile& p) {
  const int nz = p.last_kept - p.first_kept + 1;
  BigVector<std::uint8_t> out(v.plane() * static_cast<std::size_t>(nz));
  const bool mapped = drift_mapped(p);
  const std::vector<std::uint8_t> phase_of = phase_table(p, v.bits);
  std::vector<std::uint8_t> section(v.plane());
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) section[static_cast<std::size_t>(y) * v.width + x] = in_section(p, x, y, v.width);
  }
#pragma omp parallel for schedule(static)
  for (int z = 0; z < nz; ++z) {
    const int k = p.first_kept + z;
    const std::size_t base = static_cast<std::size_t>(k) * v.plane();
    std::uint8_t* o = out.data() + static_cast<std::size_t>(z) * v.plane();
    for (std::size_t i = 0; i < v.plane(); ++i) {
      if (!section[i] || outside(p, base + i)) {
        o[i] = kOutsideCore;
      } else if (!mapped) {
        o[i] = phase_of[v.voxels[base + i]];
      } else {
        const double g = corrected_grey(p, k, static_cast<int>(i % v.width), static_cast<int>(i / v.width), v.voxels[base + i]);
        o[i] = phase_of_grey(p, g);
      }
    }
  }
  return out;
}

std::vector<std::uint8_t> phase_slice(const SliceStack& stack, int k, const VoidProfile& p, const SegmentOptions& o) {
  return phases_of(denoise(stack.read(k), o.denoise, stack.bits()), k, p);
}

void write_overlay_png(const SliceStack& stack, int k, const VoidProfile& p, const SegmentOptions& o, const std::filesystem::path& file) {
  const Slice s = stack.read(k);
  const auto phase = phases_of(denoise(s, o.denoise, stack.bits()), k, p);
  cv::Mat img(s.height, s.width, CV_8UC3);
  // The grey shown: the specimen's range stretched to 0-255.
  const double lo = p.range.hi > p.range.lo ? p.range.lo : 0.0, span = p.range.hi > p.range.lo ? p.range.hi - p.range.lo : top_grey(stack.bits());
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const auto g = static_cast<std::uint8_t>(std::clamp((s.at(x, y) - lo) / span * 255.0, 0.0, 255.0));
      const std::uint8_t ph = phase[static_cast<std::size_t>(y) * s.width + x];
      cv::Vec3b c(g, g, g);                                     // aggregate and outside: the scan's grey
      if (ph == 0) c = cv::Vec3b(40, 40, 220);                  // void: red (BGR)
      if (ph == 1 && !p.two_phase) c = cv::Vec3b(0, 140, 255);  // mortar: orange
      if (ph == kOutsideCore && !p.outside3d.empty() && in_section(p, x, y, s.width)) c = cv::Vec3b(g / 2, g / 2, 120);  // outer air or masked out
      img.at<cv::Vec3b>(y, x) = c;
    }
  }
  if (p.core.r > 0) {
    cv::circle(img, cv::Point(static_cast<int>(p.core.cx), static_cast<int>(p.core.cy)), static_cast<int>(p.core.r - p.inset_px),
               cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
  }
  std::filesystem::create_directories(file.parent_path());
  if (!cv::imwrite(file.string(), img)) throw InputError(fmt::format("{}: cannot be written", file.string()));
}

}  // namespace pavetwin::imaging
