// Core detection, global segmentation and void profiles (OpenCV for filters and contours).
#include "imaging/void_profile.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "common/errors.h"
#include "imaging/thresholds.h"

namespace pavetwin::imaging {
namespace {

cv::Mat to_mat(const Slice& s) {
  cv::Mat m(s.height, s.width, CV_16U);
  for (int y = 0; y < s.height; ++y) std::copy_n(s.pixels.data() + static_cast<std::size_t>(y) * s.width, s.width, m.ptr<std::uint16_t>(y));
  return m;
}

// Denoising on a slice (16-bit data goes through 8 bits for the filters that need it only when the
// data is 8-bit; otherwise median works on 16 bits and the others on float).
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

// Whether pixel (x, y) of a slice `width` wide lies in the specimen: inside the core circle (inset;
// a core of radius 0 is the whole frame) and inside the user's mask.
bool in_specimen(const VoidProfile& p, double inset_px, int x, int y, int width) {
  if (!p.user_mask.empty() && !p.user_mask[static_cast<std::size_t>(y) * width + x]) return false;
  if (!(p.core.r > 0)) return true;
  const double rin = p.core.r - inset_px, dx = x + 0.5 - p.core.cx, dy = y + 0.5 - p.core.cy;
  return dx * dx + dy * dy <= rin * rin;
}

// Phases of a slice already read (and denoised): see phase_slice().
std::vector<std::uint8_t> phases_of(const Slice& s, int k, const VoidProfile& p, const SegmentOptions& o) {
  std::vector<std::uint8_t> out(s.pixels.size(), kOutsideCore);
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      if (!in_specimen(p, o.inset_px, x, y, s.width)) continue;
      if (o.sentinel && s.at(x, y) == *o.sentinel) continue;
      const double v = corrected_grey(p, k, x, y, s.at(x, y));
      out[static_cast<std::size_t>(y) * s.width + x] = v < p.thresholds[0] ? 0 : (p.two_phase || v < p.thresholds[1] ? 1 : 2);
    }
  }
  return out;
}

std::uint16_t clamp_grey(double v, std::uint32_t top) {
  return static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, static_cast<long>(top)));
}

}  // namespace

double corrected_grey(const VoidProfile& p, int k, int x, int y, double v) {
  if (!p.ring_gain.empty()) {
    const auto n = static_cast<int>(p.ring_gain.size());
    const double d = std::hypot(x + 0.5 - p.drift_cx, y + 0.5 - p.drift_cy);
    const auto ring = static_cast<std::size_t>(std::min(n - 1, static_cast<int>(d / p.drift_rmax * n)));
    v = p.ring_gain[ring] * v + p.ring_offset[ring];
  }
  if (k >= 0 && !p.slice_gain.empty()) v = p.slice_gain[static_cast<std::size_t>(k)] * v + p.slice_offset[static_cast<std::size_t>(k)];
  return v;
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

VoidProfile segment_stack(const SliceStack& stack, const SegmentOptions& o) {
  if (stack.depth() == 0) throw InputError(fmt::format("{}: the stack is empty", stack.name()));
  VoidProfile out;
  const int w = stack.width(), h = stack.height();
  const std::uint32_t top = stack.bits() == 8 ? 255u : 65535u;
  // Pass 1a: the core.
  if (o.core == CoreMode::circle) {
    if (!(o.circle_r > 0)) throw InputError("core circle: the radius must be positive (pixels)");
    out.core = {o.circle_cx, o.circle_cy, o.circle_r};
  } else if (o.core == CoreMode::cylinder) {
    // The solid/background split from a histogram of sampled slices.
    Histogram hs = make_histogram(0, top, stack.bits() == 8 ? 256 : 1024);
    for (int k = 0; k < stack.depth(); k += std::max(1, o.sample_every)) {
      for (auto v : stack.read(k).pixels) add_to_histogram(hs, v);
    }
    const double t = otsu_threshold(hs);
    std::vector<double> cx, cy, r;
    for (int k = 0; k < stack.depth(); k += std::max(1, o.sample_every)) {
      if (const auto c = detect_core_in_slice(denoise(stack.read(k), Denoise::median, stack.bits()), t)) {
        cx.push_back(c->cx);
        cy.push_back(c->cy);
        r.push_back(c->r);
      }
    }
    if (r.empty()) {
      throw InputError(fmt::format("{}: no specimen cross-section found in the sampled slices; give --core none (a crop inside "
                                   "the material) or --core-circle CX CY R (pixels)",
                                   stack.name()));
    }
    out.core = {median(cx), median(cy), median(r)};
  }
  const bool masked = o.core != CoreMode::none;
  const double rin = masked ? out.core.r - o.inset_px : 0.0;
  if (masked && rin <= 1.0) throw InputError(fmt::format("{}: the core radius after the inset is below one pixel", stack.name()));
  if (!o.mask_file.empty()) {
    const cv::Mat m = cv::imread(o.mask_file.string(), cv::IMREAD_GRAYSCALE);
    if (m.empty()) throw InputError(fmt::format("{}: the mask cannot be read as an image", o.mask_file.string()));
    if (m.cols != w || m.rows != h) {
      throw InputError(fmt::format("{}: the mask is {}x{}, the slices are {}x{}; give a mask of the slices' size", o.mask_file.string(),
                                   m.cols, m.rows, w, h));
    }
    out.user_mask.resize(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) out.user_mask[static_cast<std::size_t>(y) * w + x] = m.at<std::uint8_t>(y, x) != 0;
    }
  }
  auto inside = [&](int x, int y) { return in_specimen(out, o.inset_px, x, y, w); };
  const bool has_sentinel = o.sentinel.has_value();
  const double sentinel = o.sentinel.value_or(-1.0);
  // The core's pixels, with their ring and sector, found once.
  const int rings = masked ? std::max(1, o.rings) : 0;
  const int sectors = masked ? std::max(1, o.sectors) : 0;
  std::vector<std::uint32_t> core_pixels;
  std::vector<std::uint16_t> ring_of_px, sector_of_px;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!inside(x, y)) continue;
      core_pixels.push_back(static_cast<std::uint32_t>(y * w + x));
      if (!masked) continue;
      const double dx = x + 0.5 - out.core.cx, dy = y + 0.5 - out.core.cy;
      ring_of_px.push_back(static_cast<std::uint16_t>(std::min(rings - 1, static_cast<int>(std::sqrt(dx * dx + dy * dy) / rin * rings))));
      double ang = std::atan2(-dy, dx);  // image y runs down
      if (ang < 0) ang += 2 * std::numbers::pi;
      sector_of_px.push_back(static_cast<std::uint16_t>(std::min(sectors - 1, static_cast<int>(ang / (2 * std::numbers::pi) * sectors))));
    }
  }
  // Drift maps live in `out`; grey() applies them (identity without them).
  out.drift_cx = masked ? out.core.cx : 0.5 * w;
  out.drift_cy = masked ? out.core.cy : 0.5 * h;
  out.drift_rmax = masked ? rin : 0.5 * std::hypot(w, h);
  const int grey_bins = stack.bits() == 8 ? 256 : 1024;
  const int drift_rings = 10;
  auto ring_of = [&](int x, int y) {
    const double d = std::hypot(x + 0.5 - out.drift_cx, y + 0.5 - out.drift_cy);
    return std::min(drift_rings - 1, static_cast<int>(d / out.drift_rmax * drift_rings));
  };
  // Pass 1b: the histogram of the whole volume inside the core (and per ring for radial drift).
  Histogram hist = make_histogram(0, top, grey_bins);
  std::vector<Histogram> ring_hist(o.correct_radial_drift ? drift_rings : 0, make_histogram(0, top, grey_bins));
  for (int k = 0; k < stack.depth(); ++k) {
    const Slice s = denoise(stack.read(k), o.denoise, stack.bits());
    for (const std::uint32_t px : core_pixels) {
      if (has_sentinel && s.pixels[px] == sentinel) continue;
      add_to_histogram(hist, s.pixels[px]);
      if (o.correct_radial_drift) {
        add_to_histogram(ring_hist[static_cast<std::size_t>(ring_of(static_cast<int>(px % w), static_cast<int>(px / w)))], s.pixels[px]);
      }
    }
  }
  if (hist.total() == 0) throw InputError(fmt::format("{}: no voxels inside the core; check the core circle or inset", stack.name()));
  if (o.method != ThresholdMethod::manual) {
    // An automatic threshold splits what is there: a specimen of fewer grey levels than classes has
    // no phases to separate, and any split would be invented.
    const auto levels = std::count_if(hist.counts.begin(), hist.counts.end(), [](std::uint64_t c) { return c > 0; });
    const long classes = o.method == ThresholdMethod::otsu2 ? 2 : 3;
    if (levels < classes) {
      throw InputError(fmt::format("{}: the specimen holds {} grey level{} in every slice, too few for {} classes: there are no phases to "
                                   "separate (an empty or saturated scan, or a core or mask outside the specimen); give manual thresholds "
                                   "if the phase is known",
                                   stack.name(), levels, levels == 1 ? "" : "s", classes));
    }
  }
  auto find_thresholds = [&](const Histogram& hg) {
    switch (o.method) {
      case ThresholdMethod::otsu2:
        out.thresholds = {static_cast<double>(otsu_threshold(hg))};
        out.method = "Otsu, 2 classes (void | solid), whole-volume histogram";
        break;
      case ThresholdMethod::otsu3: {
        const auto t = multi_otsu_3(hg);
        out.thresholds = {static_cast<double>(t[0]), static_cast<double>(t[1])};
        out.method = "multi-level Otsu, 3 classes (void | mortar | aggregate), whole-volume histogram";
        break;
      }
      case ThresholdMethod::manual:
        if (o.thresholds.empty() || o.thresholds.size() > 2 || (o.thresholds.size() == 2 && o.thresholds[0] >= o.thresholds[1])) {
          throw InputError("manual thresholds: give one (void | solid) or two increasing values (void | mortar | aggregate)");
        }
        out.thresholds = o.thresholds;
        out.method = "manual thresholds";
        break;
    }
    const auto peaks = class_peaks(hg, out.thresholds);
    out.phase_peaks.clear();
    for (const auto& p : peaks) out.phase_peaks.push_back(p.grey);
    if (o.method != ThresholdMethod::manual) {
      out.otsu_thresholds = out.thresholds;
      if (o.midpoint) {
        out.thresholds = midpoint_thresholds(hg, peaks, out.thresholds);
        out.method += "; each threshold moved half-way between its phases' peak grey levels where the histogram dips between them";
      }
    }
  };
  const auto t_search = std::chrono::steady_clock::now();
  find_thresholds(hist);
  out.threshold_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_search).count();
  if (o.correct_radial_drift || o.correct_vertical_drift) {
    // The void and densest phase's peaks of a sub-histogram, in the classes found so far.
    // A peak at its class's edge is the flank of a neighbour, not a phase: NaN (no estimate there).
    const std::vector<double> classes = out.thresholds;
    auto peaks_of = [&](const Histogram& hg) {
      const auto p = class_peaks(hg, classes);
      const double margin = 2.0 * hg.bin_width();
      const bool void_ok = p.front().bin >= 0 && p.front().grey < classes.front() - margin;
      const bool solid_ok = p.back().bin >= 0 && p.back().grey > classes.back() + margin;
      return std::pair<double, double>{void_ok ? p.front().grey : NAN, solid_ok ? p.back().grey : NAN};
    };
    const auto [ref_void, ref_solid] = peaks_of(hist);
    // Moving medians (NaN: no voxels of the class there) and the linear maps onto the references.
    auto smooth = [&](const std::vector<double>& v) {
      std::vector<double> outv(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) {
        std::vector<double> win;
        const std::size_t half = static_cast<std::size_t>(std::max(0, o.drift_window / 2));
        for (std::size_t j = i >= half ? i - half : 0; j <= std::min(v.size() - 1, i + half); ++j) {
          if (std::isfinite(v[j])) win.push_back(v[j]);
        }
        outv[i] = win.empty() ? NAN : median(win);
      }
      return outv;
    };
    auto maps = [&](const std::vector<double>& pv, const std::vector<double>& ps, std::vector<double>& gain, std::vector<double>& off) {
      gain.assign(pv.size(), 1.0);
      off.assign(pv.size(), 0.0);
      for (std::size_t i = 0; i < pv.size(); ++i) {
        if (!std::isfinite(pv[i]) || !std::isfinite(ps[i]) || !std::isfinite(ref_void) || !std::isfinite(ref_solid) ||
            ps[i] - pv[i] <= 0.0) {
          continue;  // no phase peaks to align: left as it is
        }
        gain[i] = (ref_solid - ref_void) / (ps[i] - pv[i]);
        off[i] = ref_void - gain[i] * pv[i];
      }
    };
    // Peaks of each sub-histogram (ring or slice), kept in `vp`, `sp`, and the maps that align them.
    auto align = [&](const std::vector<Histogram>& parts, std::vector<double>& vp, std::vector<double>& sp, std::vector<double>& gain,
                     std::vector<double>& offset) {
      vp.clear();
      sp.clear();
      for (const auto& part : parts) {
        const auto [a, b] = peaks_of(part);
        vp.push_back(a);
        sp.push_back(b);
      }
      maps(smooth(vp), smooth(sp), gain, offset);
    };
    if (o.correct_radial_drift) align(ring_hist, out.ring_void_peak, out.ring_solid_peak, out.ring_gain, out.ring_offset);
    // Adds slice k's greys inside the core to `hg`, through the maps (k_map < 0: radial only).
    auto add_slice = [&](Histogram& hg, int k, int k_map) {
      const Slice s = denoise(stack.read(k), o.denoise, stack.bits());
      for (const std::uint32_t px : core_pixels) {
        if (has_sentinel && s.pixels[px] == sentinel) continue;
        const int x = static_cast<int>(px % w), y = static_cast<int>(px / w);
        add_to_histogram(hg, clamp_grey(corrected_grey(out, k_map, x, y, s.pixels[px]), top));
      }
    };
    if (o.correct_vertical_drift) {
      std::vector<Histogram> slice_hist(static_cast<std::size_t>(stack.depth()), make_histogram(0, top, grey_bins));
      for (int k = 0; k < stack.depth(); ++k) add_slice(slice_hist[static_cast<std::size_t>(k)], k, -1);
      align(slice_hist, out.slice_void_peak, out.slice_solid_peak, out.slice_gain, out.slice_offset);
    }
    // The thresholds again, on the corrected volume.
    Histogram corrected = make_histogram(0, top, grey_bins);
    for (int k = 0; k < stack.depth(); ++k) add_slice(corrected, k, k);
    find_thresholds(corrected);
    out.method += fmt::format("; {} drift corrected before the thresholds",
                              o.correct_radial_drift && o.correct_vertical_drift ? "radial and vertical"
                              : o.correct_radial_drift                           ? "radial"
                                                                                 : "vertical");
  }
  out.two_phase = out.thresholds.size() == 1;
  // Pass 2: classify and count, per slice and, per slice, per ring and sector (summed over the
  // kept slices after trimming).
  const bool drift = !out.ring_gain.empty() || !out.slice_gain.empty();
  const std::size_t ns = static_cast<std::size_t>(stack.depth());
  std::vector<double> ring_void(ns * rings, 0.0), ring_all(ns * rings, 0.0), sec_void(ns * sectors, 0.0), sec_all(ns * sectors, 0.0);
  std::vector<SliceResult> all;
  for (int k = 0; k < stack.depth(); ++k) {
    const Slice s = denoise(stack.read(k), o.denoise, stack.bits());
    SliceResult r;
    r.index = k;
    long n_void = 0, n_mortar = 0, n_agg = 0;
    const std::size_t ks = static_cast<std::size_t>(k);
    for (std::size_t i = 0; i < core_pixels.size(); ++i) {
      const std::uint32_t px = core_pixels[i];
      if (has_sentinel && s.pixels[px] == sentinel) continue;
      double v = s.pixels[px];
      if (drift) v = corrected_grey(out, k, static_cast<int>(px % w), static_cast<int>(px / w), v);
      const int phase = v < out.thresholds[0] ? 0 : (out.two_phase || v < out.thresholds[1] ? 1 : 2);
      (phase == 0 ? n_void : phase == 1 ? n_mortar : n_agg) += 1;
      if (masked) {
        const std::size_t ri = ks * rings + ring_of_px[i], si = ks * sectors + sector_of_px[i];
        ring_all[ri] += 1;
        sec_all[si] += 1;
        if (phase == 0) {
          ring_void[ri] += 1;
          sec_void[si] += 1;
        }
      }
    }
    r.core_pixels = n_void + n_mortar + n_agg;
    if (r.core_pixels > 0) {
      r.void_fraction = static_cast<double>(n_void) / static_cast<double>(r.core_pixels);
      r.mortar_fraction = static_cast<double>(n_mortar) / static_cast<double>(r.core_pixels);
      r.aggregate_fraction = static_cast<double>(n_agg) / static_cast<double>(r.core_pixels);
    }
    all.push_back(r);
  }
  // Trim empty or partial end slices (their solid below half of the median).
  int first = 0, last = stack.depth() - 1;
  if (o.trim_ends) {
    std::vector<double> solid;
    for (const auto& r : all) solid.push_back(1.0 - r.void_fraction);
    const double med = median(solid);
    while (first < last && 1.0 - all[static_cast<std::size_t>(first)].void_fraction < 0.5 * med) ++first;
    while (last > first && 1.0 - all[static_cast<std::size_t>(last)].void_fraction < 0.5 * med) --last;
  }
  out.first_kept = first;
  out.last_kept = last;
  out.slices.assign(all.begin() + first, all.begin() + last + 1);
  // Rings and sectors over the kept slices.
  auto over_kept = [&](const std::vector<double>& num, const std::vector<double>& den, int parts, std::vector<double>& result) {
    for (int i = 0; i < parts; ++i) {
      double a = 0.0, b = 0.0;
      for (int k = first; k <= last; ++k) {
        a += num[static_cast<std::size_t>(k) * parts + i];
        b += den[static_cast<std::size_t>(k) * parts + i];
      }
      result.push_back(b > 0 ? a / b : 0.0);
    }
  };
  if (masked) {
    over_kept(ring_void, ring_all, rings, out.ring_void);
    over_kept(sec_void, sec_all, sectors, out.sector_void);
  }
  // Binned profile and total, voxel-weighted.
  const int n = static_cast<int>(out.slices.size());
  const int bins = std::clamp(o.bins, 1, n);
  out.binned_void.assign(static_cast<std::size_t>(bins), 0.0);
  std::vector<double> bin_pixels(static_cast<std::size_t>(bins), 0.0);
  double tv = 0, tp = 0;
  for (int i = 0; i < n; ++i) {
    const auto b = static_cast<std::size_t>(std::min(bins - 1, i * bins / n));
    const auto& r = out.slices[static_cast<std::size_t>(i)];
    out.binned_void[b] += r.void_fraction * r.core_pixels;
    bin_pixels[b] += r.core_pixels;
    tv += r.void_fraction * r.core_pixels;
    tp += r.core_pixels;
  }
  for (int b = 0; b < bins; ++b) out.binned_void[b] = bin_pixels[b] > 0 ? out.binned_void[b] / bin_pixels[b] : 0.0;
  out.total_void = tp > 0 ? tv / tp : 0.0;
  return out;
}

std::vector<std::uint8_t> phase_slice(const SliceStack& stack, int k, const VoidProfile& p, const SegmentOptions& o) {
  return phases_of(denoise(stack.read(k), o.denoise, stack.bits()), k, p, o);
}

void write_overlay_png(const SliceStack& stack, int k, const VoidProfile& p, const SegmentOptions& o,
                       const std::filesystem::path& file) {
  const Slice s = stack.read(k);
  const auto phase = phases_of(denoise(s, o.denoise, stack.bits()), k, p, o);
  cv::Mat img(s.height, s.width, CV_8UC3);
  const double scale = stack.bits() == 8 ? 1.0 : 1.0 / 257.0;
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const auto g = static_cast<std::uint8_t>(std::clamp(s.at(x, y) * scale, 0.0, 255.0));
      const std::uint8_t ph = phase[static_cast<std::size_t>(y) * s.width + x];
      cv::Vec3b c(g, g, g);                                // aggregate and outside: the scan's grey
      if (ph == 0) c = cv::Vec3b(40, 40, 220);              // void: red (BGR)
      if (ph == 1 && !p.two_phase) c = cv::Vec3b(0, 140, 255);  // mortar: orange
      img.at<cv::Vec3b>(y, x) = c;
    }
  }
  if (p.core.r > 0) {
    cv::circle(img, cv::Point(static_cast<int>(p.core.cx), static_cast<int>(p.core.cy)), static_cast<int>(p.core.r - o.inset_px),
               cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
  }
  std::filesystem::create_directories(file.parent_path());
  if (!cv::imwrite(file.string(), img)) throw InputError(fmt::format("{}: cannot be written", file.string()));
}

}  // namespace pavetwin::imaging
