// The profile's band over the reasonable choices.
#include "imaging/uncertainty.h"

#include <algorithm>

#include <fmt/format.h>

namespace pavetwin::imaging {

bool ProfileBand::contains(const std::vector<double>& binned) const {
  for (std::size_t i = 0; i < binned.size() && i < lo.size(); ++i) {
    if (binned[i] < lo[i] || binned[i] > hi[i]) return false;
  }
  return binned.size() == lo.size();
}

ProfileBand uncertainty_band(const SliceStack& stack, const SegmentOptions& base, const VoidProfile& ref) {
  ProfileBand b;
  b.lo = ref.binned_void;
  b.hi = ref.binned_void;
  b.mean_lo = b.mean_hi = ref.total_void;
  // What decides a variant's classes: denoising, inset, thresholds (and the method's class count).
  std::vector<std::string> seen;
  auto add = [&](const VoidProfile& p, const SegmentOptions& o, const std::string& method) {
    const std::string denoise = o.denoise == Denoise::median ? "median" : o.denoise == Denoise::none ? "none" : "other";
    const std::string key = fmt::format("{}|{:g}|{:.6f}", denoise, o.inset_px, fmt::join(p.thresholds, ","));
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      ++b.duplicates;
      return;
    }
    seen.push_back(key);
    ProfileVariant v;
    v.method = method;
    v.denoise = denoise;
    v.inset_px = o.inset_px;
    v.shift_levels = o.void_shift_levels;
    v.name = fmt::format("{}_inset{:g}_{}{}", method, v.inset_px, denoise, v.shift_levels == 0 ? std::string() : fmt::format("_shift{:+d}", v.shift_levels));
    v.thresholds = p.thresholds;
    v.mean_void = p.total_void;
    v.binned = p.binned_void;
    for (std::size_t i = 0; i < b.lo.size() && i < p.binned_void.size(); ++i) {
      b.lo[i] = std::min(b.lo[i], p.binned_void[i]);
      b.hi[i] = std::max(b.hi[i], p.binned_void[i]);
    }
    b.mean_lo = std::min(b.mean_lo, p.total_void);
    b.mean_hi = std::max(b.mean_hi, p.total_void);
    b.variants.push_back(std::move(v));
  };
  const std::string ref_method = base.method == ThresholdMethod::otsu2 ? "otsu2" : base.method == ThresholdMethod::otsu3 ? "otsu3" : "manual";
  add(ref, base, ref_method);
  const bool masked = ref.core.r > 0;
  std::vector<Denoise> denoise{base.denoise};
  if (base.denoise == Denoise::none) denoise.push_back(Denoise::median);
  if (base.denoise == Denoise::median) denoise.push_back(Denoise::none);
  for (const Denoise dn : denoise) {
    const Volume volume = load_volume(stack, dn, base.max_bytes);
    for (const auto method : {ThresholdMethod::otsu3, ThresholdMethod::otsu2}) {
      for (const double inset : {base.inset_px, base.inset_px + 5.0}) {
        if (!masked && inset != base.inset_px) continue;
        for (const int shift : {0, -1, 1}) {
          SegmentOptions o = base;
          o.method = method;
          o.inset_px = inset;
          o.denoise = dn;
          o.void_shift_levels = shift;
          add(resegment(volume, o, ref), o, method == ThresholdMethod::otsu2 ? "otsu2" : "otsu3");
        }
      }
    }
  }
  return b;
}

}  // namespace pavetwin::imaging
