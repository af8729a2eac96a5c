// `pavetwin segment` (CT stack -> phases and air-void profiles) and `pavetwin phantom` (a synthetic CT
// stack of a random coated-sphere packing with its exact voids). Thin over imaging/.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "apps/stages.h"
#include "common/atomic_file.h"
#include "common/csv_table.h"
#include "common/errors.h"
#include "common/paper_tables.h"
#include "common/units.h"
#include "dem/insertion.h"
#include "imaging/grains.h"
#include "imaging/phantom.h"
#include "imaging/phantom_packing.h"
#include "reconstruct/shapes.h"
#include "imaging/slice_stack.h"
#include "imaging/uncertainty.h"
#include "imaging/void_profile.h"

namespace pavetwin::app {
namespace {

imaging::SliceStack open_stack(const SegmentArgs& a) {
  imaging::StackOptions so;
  so.glob = a.glob;
  so.first = a.first;
  so.last = a.last;
  if (!a.raw_size.empty()) {
    if (a.raw_size.size() != 3) throw InputError("--raw-size needs WIDTH HEIGHT DEPTH");
    so.raw_width = a.raw_size[0];
    so.raw_height = a.raw_size[1];
    so.raw_depth = a.raw_size[2];
  }
  so.raw_bits = a.raw_bits;
  if (!a.voxel.empty()) so.voxel_m = units::parse_quantity(a.voxel, units::dims::length);
  return imaging::SliceStack::open(a.stack, so);
}

imaging::SegmentOptions segment_options(const SegmentArgs& a) {
  imaging::SegmentOptions o;
  o.core = a.core == "none" ? imaging::CoreMode::none : a.core == "circle" ? imaging::CoreMode::circle : imaging::CoreMode::cylinder;
  if (o.core == imaging::CoreMode::circle) {
    if (a.circle.size() != 3) throw InputError("--core circle needs --core-circle CX CY R (pixels)");
    o.circle_cx = a.circle[0];
    o.circle_cy = a.circle[1];
    o.circle_r = a.circle[2];
  }
  o.inset_px = a.inset;
  o.mask_file = a.mask;
  o.sentinel = a.sentinel;
  o.trim_ends = !a.no_trim;
  o.method = a.binary ? imaging::ThresholdMethod::binary
             : a.method == "otsu2" ? imaging::ThresholdMethod::otsu2
             : a.method == "manual" ? imaging::ThresholdMethod::manual
                                    : imaging::ThresholdMethod::otsu3;
  o.thresholds = a.thresholds;
  o.midpoint = !a.otsu_only;
  o.denoise = a.denoise == "median" ? imaging::Denoise::median
              : a.denoise == "bilateral" ? imaging::Denoise::bilateral
              : a.denoise == "nlmeans" ? imaging::Denoise::nlmeans
                                       : imaging::Denoise::none;
  o.correct_vertical_drift = a.drift == "vertical" || a.drift == "both";
  o.correct_radial_drift = a.drift == "radial" || a.drift == "both";
  o.envelope = a.envelope == "off" ? imaging::EnvelopeMode::off : a.envelope == "on" ? imaging::EnvelopeMode::on : imaging::EnvelopeMode::automatic;
  o.envelope_radius_px = a.envelope_radius;
  o.min_cover = a.min_cover;
  o.max_bytes = static_cast<std::uint64_t>(a.max_memory_gib * 1073741824.0);
  o.bins = a.bins;
  o.rings = a.rings;
  o.sectors = a.sectors;
  return o;
}

}  // namespace

void write_segmentation(const SegmentArgs& a, const imaging::SliceStack& stack, const imaging::SegmentOptions& o, const imaging::VoidProfile& p) {
  const std::filesystem::path out = a.out;
  const auto voxel = stack.voxel_m();
  std::string csv = voxel ? "slice,z_mid [mm],void [%],mortar [%],aggregate [%],core_pixels\n" : "slice,void [%],mortar [%],aggregate [%],core_pixels\n";
  for (const auto& s : p.slices) {
    const std::string z = voxel ? fmt::format("{:.4f},", (s.index - p.first_kept + 0.5) * *voxel * 1e3) : std::string();
    csv += fmt::format("{},{}{:.4f},{:.4f},{:.4f},{}\n", s.index, z, 100 * s.void_fraction, p.two_phase ? 0.0 : 100 * s.mortar_fraction,
                       100 * (p.two_phase ? s.mortar_fraction : s.aggregate_fraction), s.core_pixels);
  }
  write_file_atomically(out / "profile.csv", csv);
  std::string binned = "bin,height_from,height_to,void [%]\n";
  for (std::size_t b = 0; b < p.binned_void.size(); ++b) {
    binned += fmt::format("{},{:.5f},{:.5f},{:.4f}\n", b + 1, double(b) / p.binned_void.size(), double(b + 1) / p.binned_void.size(),
                          100 * p.binned_void[b]);
  }
  write_file_atomically(out / "binned_profile.csv", binned);
  std::string radial = "ring,r_from,r_to,void [%]\n";
  for (std::size_t i = 0; i < p.ring_void.size(); ++i) {
    radial += fmt::format("{},{:.4f},{:.4f},{:.4f}\n", i + 1, double(i) / p.ring_void.size(), double(i + 1) / p.ring_void.size(),
                          100 * p.ring_void[i]);
  }
  write_file_atomically(out / "radial_profile.csv", radial);
  const auto& d = p.drift;
  if (!d.slice_gain.empty() || !d.ring_gain.empty()) {
    // The anchors (class medians) as measured and as fitted, and the map applied, per slice and ring.
    std::string drift = "where,index,void_anchor_grey,solid_anchor_grey,void_fit_grey,solid_fit_grey,gain,offset_grey\n";
    for (std::size_t k = 0; k < d.slice_gain.size(); ++k) {
      drift += fmt::format("slice,{},{:.3f},{:.3f},{:.3f},{:.3f},{:.5f},{:.3f}\n", k, d.slice_void[k], d.slice_solid[k], d.slice_void_fit[k],
                           d.slice_solid_fit[k], d.slice_gain[k], d.slice_offset[k]);
    }
    for (std::size_t k = 0; k < d.ring_gain.size(); ++k) {
      drift += fmt::format("ring,{},{:.3f},{:.3f},{:.3f},{:.3f},{:.5f},{:.3f}\n", k, d.ring_void[k], d.ring_solid[k], d.ring_void_fit[k],
                           d.ring_solid_fit[k], d.ring_gain[k], d.ring_offset[k]);
    }
    write_file_atomically(out / "drift.csv", drift);
  }
  for (const auto& w : p.warnings) spdlog::warn("{}", w);
  nlohmann::json j;
  j["stack"] = stack.name();
  j["slices"] = stack.depth();
  j["slices_kept"] = {p.first_kept, p.last_kept};
  j["slices_left_out"] = {{"low_cover", p.slices_low_cover}, {"trimmed", p.slices_trimmed}};
  j["size_px"] = {stack.width(), stack.height()};
  j["bits"] = stack.bits();
  j["voxel_m"] = voxel ? nlohmann::json(*voxel) : nlohmann::json(nullptr);
  j["core"] = {{"mode", a.core}, {"cx_px", p.core.cx}, {"cy_px", p.core.cy}, {"r_px", p.core.r}, {"inset_px", o.inset_px}};
  j["method"] = p.method;
  j["thresholds"] = p.thresholds;
  j["threshold_rules"] = p.threshold_rules;
  if (const auto r = stack.rescale()) {
    std::vector<double> physical;
    for (const double t : p.thresholds) physical.push_back(r->slope * t + r->intercept);
    j["rescale"] = {{"slope", r->slope}, {"intercept", r->intercept}, {"unit", r->unit}};
    j["thresholds_" + r->unit] = physical;
  }
  j["otsu_thresholds"] = p.otsu_thresholds;
  j["phase_peaks"] = p.phase_peaks;
  j["grey_range"] = {{"lo", p.range.lo}, {"hi", p.range.hi}, {"quantile_0.1%", p.range.q_lo}, {"quantile_99.9%", p.range.q_hi},
                     {"levels", p.range.levels}, {"grey_step", p.range.grey_step}, {"clipped_low", p.range.clipped_low},
                     {"clipped_high", p.range.clipped_high}};
  j["envelope"] = {{"mode", a.envelope}, {"radius_px", o.envelope_radius_px}, {"outer_air_voxels", p.outer_air_voxels},
                   {"face_void", {{"bottom", p.face_void[0]}, {"top", p.face_void[1]}, {"lateral", p.face_void[2]}}},
                   {"open_faces", {{"bottom", p.open_faces[0]}, {"top", p.open_faces[1]}, {"lateral", p.open_faces[2]}}}};
  j["warnings"] = p.warnings;
  j["denoise"] = a.denoise;
  j["drift_correction"] = a.drift;
  auto span = [](const std::vector<double>& v) {
    std::vector<double> f;
    for (double x : v) if (std::isfinite(x)) f.push_back(x);
    return f.empty() ? nlohmann::json(nullptr) : nlohmann::json({*std::min_element(f.begin(), f.end()), *std::max_element(f.begin(), f.end())});
  };
  if (!d.slice_gain.empty()) {
    j["drift_found"]["slice_solid_anchor_range"] = span(d.slice_solid_fit);
    j["drift_found"]["slice_void_anchor_range"] = span(d.slice_void_fit);
    j["drift_found"]["slice_gain_range"] = span(d.slice_gain);
  }
  if (!d.ring_gain.empty()) {
    j["drift_found"]["ring_solid_anchor_range"] = span(d.ring_solid_fit);
    j["drift_found"]["ring_gain_range"] = span(d.ring_gain);
  }
  if (!d.slice_gain.empty() || !d.ring_gain.empty()) j["drift_found"]["rounds"] = d.rounds;
  j["total_void"] = p.total_void;
  j["threshold_search_s"] = p.threshold_s;
  j["memory_bytes"] = p.memory_bytes;
  j["binned_void"] = p.binned_void;
  j["ring_void"] = p.ring_void;
  j["sector_void"] = p.sector_void;
  if (a.uncertainty) {
    const imaging::ProfileBand band = imaging::uncertainty_band(stack, o, p);
    std::string bc = "bin,height_from,height_to,void [%],void_min [%],void_max [%]\n";
    for (std::size_t b = 0; b < p.binned_void.size(); ++b) {
      bc += fmt::format("{},{:.5f},{:.5f},{:.4f},{:.4f},{:.4f}\n", b + 1, double(b) / p.binned_void.size(),
                        double(b + 1) / p.binned_void.size(), 100 * p.binned_void[b], 100 * band.lo[b], 100 * band.hi[b]);
    }
    write_file_atomically(out / "band.csv", bc);
    // Each variant: its choices and mean (variants.csv), and its binned profile (variant_profiles.csv).
    std::string vc = "variant,method,inset_px,denoise,void_threshold_shift_levels,thresholds,mean_void [%]\n";
    std::string vp = "bin,height_mid";
    bool all_inside = true;
    for (const auto& v : band.variants) {
      vc += fmt::format("{},{},{:g},{},{},{:.2f},{:.4f}\n", v.name, v.method, v.inset_px, v.denoise, v.shift_levels, fmt::join(v.thresholds, " "),
                        100 * v.mean_void);
      vp += "," + v.name + " [%]";
      all_inside = all_inside && band.contains(v.binned);
    }
    vp += "\n";
    for (std::size_t bin = 0; bin < p.binned_void.size(); ++bin) {
      vp += fmt::format("{},{:.5f}", bin + 1, (bin + 0.5) / p.binned_void.size());
      for (const auto& v : band.variants) vp += fmt::format(",{:.4f}", bin < v.binned.size() ? 100 * v.binned[bin] : 0.0);
      vp += "\n";
    }
    write_file_atomically(out / "variants.csv", vc);
    write_file_atomically(out / "variant_profiles.csv", vp);
    j["uncertainty"] = {{"variants", band.variants.size()}, {"duplicates_left_out", band.duplicates}, {"mean_void_min", band.mean_lo},
                        {"mean_void_max", band.mean_hi}, {"band_holds_every_variant", all_inside},
                        {"choices", "2- and 3-class Otsu; the void threshold as found and one occupied grey level down and up; inset as "
                                    "given and 5 px deeper (masked cores); denoising off and median; all on the reported profile's voxels "
                                    "(its specimen, outer air and kept slices)"}};
    fmt::print("uncertainty over {} variants ({} duplicates left out): mean air void {:.2f} to {:.2f} %\n", band.variants.size(), band.duplicates,
               100 * band.mean_lo, 100 * band.mean_hi);
  }
  write_file_atomically(out / "summary.json", j.dump(2) + "\n");
  std::vector<int> overlays = a.overlays;
  if (overlays.empty()) overlays = {p.first_kept, (p.first_kept + p.last_kept) / 2, p.last_kept};
  for (int k : overlays) imaging::write_overlay_png(stack, k, p, o, out / fmt::format("overlay_{:04}.png", k));
  fmt::print("{}: {} slices ({} kept), {}; thresholds {}; mean air void {:.2f} %\n", stack.name(), stack.depth(),
             p.last_kept - p.first_kept + 1, p.method, fmt::join(p.thresholds, ", "), 100 * p.total_void);
  spdlog::info("wrote {}", out.string());
}

int run_segment(const SegmentArgs& a) {
  const auto stack = open_stack(a);
  const imaging::SegmentOptions o = segment_options(a);
  write_segmentation(a, stack, o, imaging::segment_stack(stack, o));
  return 0;
}

int run_grains(const SegmentArgs& a) {
  const auto stack = open_stack(a);
  const imaging::SegmentOptions o = segment_options(a);
  // The stack read once: segmented and labelled from memory.
  const imaging::Volume volume = imaging::load_volume(stack, o.denoise, o.max_bytes);
  const imaging::VoidProfile p = imaging::segment_volume(volume, o);
  const auto phases = imaging::phase_volume(volume, p);
  for (const auto& w : p.warnings) spdlog::warn("{}", w);
  imaging::GrainOptions go;
  go.max_bytes = static_cast<std::uint64_t>(a.max_memory_gib * 1073741824.0);
  go.h_voxels = a.seed_depth;
  go.split = !a.components;
  if (!(go.h_voxels > 0)) throw InputError("--seed-depth: the h-maxima depth must be positive (voxels of distance)");
  const auto t_label = std::chrono::steady_clock::now();
  const imaging::GrainLabels g = imaging::label_grains(phases.data(), p, stack.width(), stack.height(), stack.name(), go);
  const double label_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_label).count();
  spdlog::info("labelled grains of {} x {} x {} voxels in {:.2f} GiB", g.nx, g.ny, g.nz, g.bytes_needed / 1073741824.0);
  // Lengths in mm where the voxel size is known; voxel counts and pixels otherwise (no size is invented).
  const auto voxel = stack.voxel_m();
  const std::filesystem::path out = a.out;
  const std::string labelling = go.split ? fmt::format("watershed on the 3D distance transform, h-maxima markers (seed depth h = {:g} voxels), 6-connected", go.h_voxels)
                                         : "3D connected components (6-connected), no watershed split";
  std::string csv = fmt::format("# grains: {}; phases: {}\n", labelling, p.method);
  if (voxel) {
    csv += "grain,voxels,volume [mm^3],equivalent_diameter [mm],x [mm],y [mm],z [mm],long_axis [mm],intermediate_axis [mm],short_axis [mm],"
           "sieve_size [mm],cut_by_edge\n";
  } else {
    csv += "grain,voxels,equivalent_diameter_px,x_px,y_px,z_px,long_axis_px,intermediate_axis_px,short_axis_px,sieve_size_px,cut_by_edge\n";
  }
  const double mm = voxel ? *voxel * 1e3 : 1.0;
  for (const auto& gr : g.grains) {
    if (voxel) csv += fmt::format("{},{},{:.4f},", gr.label, gr.voxels, gr.voxels * mm * mm * mm);
    else csv += fmt::format("{},{},", gr.label, gr.voxels);
    csv += fmt::format("{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{}\n", gr.equivalent_diameter_px * mm, gr.centroid_px[0] * mm,
                       gr.centroid_px[1] * mm, (gr.centroid_px[2] + g.first_slice) * mm, gr.axis_lengths_px[0] * mm, gr.axis_lengths_px[1] * mm,
                       gr.axis_lengths_px[2] * mm, gr.sieve_px * mm, gr.touches_edge ? 1 : 0);
  }
  write_file_atomically(out / "grains.csv", csv);
  if (voxel) {
    // Gradation by volume (one density) of the grains not cut by an edge, per Table 3 coarse band.
    const double h = *voxel;
    const auto tables = paper::load_tables(paper::data_dir() / "paper");
    std::string grad = "upper [mm],lower [mm],ct_share_of_coarse [%],table3_share_of_coarse [%],ct_grains\n";
    double coarse_table = 0.0, coarse_ct = 0.0;
    for (const auto& r : tables.aggregate_gradation) {
      if (r.fraction == "coarse") coarse_table += r.retained;
    }
    for (const auto& gr : g.grains) {
      if (!gr.touches_edge && gr.sieve_px * h >= 2e-3) coarse_ct += gr.voxels;
    }
    for (const auto& r : tables.aggregate_gradation) {
      if (r.fraction != "coarse") continue;
      double v = 0.0;
      long count = 0;
      for (const auto& gr : g.grains) {
        const double sieve = gr.sieve_px * h;
        if (gr.touches_edge || sieve < *r.lower_m || sieve >= *r.upper_m) continue;
        v += gr.voxels;
        ++count;
      }
      grad += fmt::format("{:.1f},{:.1f},{:.3f},{:.3f},{}\n", *r.upper_m * 1e3, *r.lower_m * 1e3, coarse_ct > 0 ? 100 * v / coarse_ct : 0.0,
                          100 * r.retained / coarse_table, count);
    }
    write_file_atomically(out / "gradation.csv", grad);
  } else {
    spdlog::warn("{}: the voxel size is not known: grains.csv holds voxel counts and pixels, and no gradation is written (give --voxel for mm)",
                 stack.name());
  }
  // The voids in 3D: percolating against isolated, and the size of each cluster.
  const auto t_voids = std::chrono::steady_clock::now();
  const imaging::VoidConnectivity vc =
      imaging::void_connectivity(phases.data(), stack.width(), stack.height(), p.last_kept - p.first_kept + 1, stack.name(), go.max_bytes);
  const double voids_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_voids).count();
  std::string voids = voxel ? "cluster,voxels,volume [mm^3],equivalent_diameter [mm],percolates,touches_end\n"
                            : "cluster,voxels,equivalent_diameter_px,percolates,touches_end\n";
  for (std::size_t i = 0; i < vc.clusters.size(); ++i) {
    const auto& c = vc.clusters[i];
    if (voxel) voids += fmt::format("{},{},{:.4f},", i + 1, c.voxels, c.voxels * mm * mm * mm);
    else voids += fmt::format("{},{},", i + 1, c.voxels);
    voids += fmt::format("{:.4f},{},{}\n", c.equivalent_diameter_px * mm, c.percolates ? 1 : 0, c.touches_end ? 1 : 0);
  }
  write_file_atomically(out / "void_clusters.csv", voids);
  imaging::write_labels_vti(g, voxel.value_or(1.0), out / "labels.vti");
  nlohmann::json j;
  j["stack"] = stack.name();
  j["voxel_m"] = voxel ? nlohmann::json(*voxel) : nlohmann::json(nullptr);
  j["grains"] = g.grains.size();
  j["grains_cut_by_edge"] = std::count_if(g.grains.begin(), g.grains.end(), [](const auto& gr) { return gr.touches_edge; });
  j["memory_bytes"] = g.bytes_needed;
  j["method"] = p.method + "; grains: " + labelling;
  j["labelling"] = {{"watershed", go.split}, {"seed_depth_voxels", go.h_voxels}, {"min_voxels", go.min_voxels}};
  j["sieve_size"] = "intermediate principal axis of the equivalent ellipsoid";
  j["seconds"] = {{"labelling", label_s}, {"void_connectivity", voids_s}};
  j["void_clusters"] = vc.clusters.size();
  j["void_percolating_fraction"] = vc.void_voxels > 0 ? double(vc.percolating_voxels) / vc.void_voxels : 0.0;
  j["void_isolated_fraction"] = vc.void_voxels > 0 ? double(vc.isolated_voxels) / vc.void_voxels : 0.0;
  write_file_atomically(out / "grains.json", j.dump(2) + "\n");
  fmt::print("{}: {} grains ({} cut by an edge); grains.csv, {}labels.vti in {}\n", stack.name(), g.grains.size(),
             j["grains_cut_by_edge"].get<long>(), voxel ? "gradation.csv, " : "", out.string());
  return 0;
}

int run_phantom(const PhantomArgs& a) {
  if (a.size.size() != 3) throw InputError("--size needs WIDTH HEIGHT DEPTH (voxels)");
  imaging::PhantomOptions o;
  o.voxel_m = units::parse_quantity(a.voxel, units::dims::length);
  o.width = a.size[0];
  o.height = a.size[1];
  o.depth = a.size[2];
  o.core_radius_m = 0.45 * std::min(o.width, o.height) * o.voxel_m;
  o.noise_grey = a.noise;
  o.blur_px = a.blur;
  o.beam_hardening = a.beam;
  o.bits = a.bits;
  o.subsamples = a.subsamples;
  o.ring_gap_m = a.ring_gap_mm * 1e-3;
  o.vertical_drift = a.drift;
  o.full_scale = a.full_scale;
  o.grey_step = a.grey_step;
  o.hot_pixels = a.hot_pixels;
  o.surface_m = a.surface_mm * 1e-3;
  o.surface_amplitude_m = a.surface_amplitude_mm * 1e-3;
  o.seed = a.seed;
  // A random packing in the specimen (dem's insertion of the cores' bounding spheres without overlap;
  // the coats may overlap, as mortar bridges do). Irregular grains alternate rounded and crushed
  // shapes, each of its own seed, scaled to the drawn volume-equivalent diameter.
  std::mt19937_64 rng(a.seed);
  std::uniform_real_distribution<double> u(a.dmin_mm, a.dmax_mm);
  const bool irregular = a.grains == "irregular";
  std::vector<double> radii, equivalent;
  std::vector<std::string> names;
  // Each irregular grain's radius along a direction as a fraction of its largest (in (0, 1]).
  std::vector<std::function<double(double, double, double)>> unit_shapes;
  for (int i = 0; i < a.count; ++i) {
    const double r_eq = 0.5e-3 * u(rng);
    equivalent.push_back(2.0 * r_eq);
    if (!irregular) {
      radii.push_back(r_eq);
      continue;
    }
    const unsigned seed = static_cast<unsigned>(a.seed * 100003ULL + static_cast<unsigned long long>(i));
    const reconstruct::Shape shape = i % 2 ? reconstruct::crushed_shape(1.0, seed) : reconstruct::rounded_shape(1.0, seed);
    const reconstruct::RadialExtent e = reconstruct::radial_extent(shape);
    names.push_back(shape.name);
    unit_shapes.push_back([radial = shape.radial, rmax = e.max_radius](double x, double y, double z) { return radial({x, y, z}) / rmax; });
    // The bounding radius of a grain of the drawn volume.
    radii.push_back(r_eq * e.max_radius / std::cbrt(3.0 * e.volume / (4.0 * std::numbers::pi)));
  }
  std::vector<std::array<double, 3>> centres;
  if (irregular) {
    std::vector<imaging::StarGrain> grains;
    for (std::size_t i = 0; i < radii.size(); ++i) grains.push_back({radii[i], unit_shapes[i]});
    centres = imaging::pack_star_grains(grains, {0.5 * o.width * o.voxel_m, 0.5 * o.height * o.voxel_m, o.core_radius_m, 0.0, o.depth * o.voxel_m},
                                        a.seed);
  } else {
    dem::InsertionRegion region;
    region.shape = dem::InsertionRegion::Shape::cylinder;
    region.centre = dem::Vec3(0.5 * o.width * o.voxel_m, 0.5 * o.height * o.voxel_m, 0.0);
    region.radius_m = o.core_radius_m;
    region.lo = dem::Vec3(0, 0, 0);
    region.hi = dem::Vec3(0, 0, o.depth * o.voxel_m);
    for (const auto& c : dem::insert_random(region, radii, a.seed)) centres.push_back({c.x(), c.y(), c.z()});
  }
  std::vector<imaging::PhantomSphere> spheres;
  std::string csv = "x [mm],y [mm],z [mm],radius [mm],core_radius [mm]\n";
  std::string truth = "grain,x [mm],y [mm],z [mm],shape,equivalent_diameter [mm],bounding_core_radius [mm],coat_factor\n";
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const auto& c = centres[i];
    spheres.push_back({c[0], c[1], c[2], radii[i] * a.coat, radii[i], irregular ? unit_shapes[i] : nullptr});
    csv += fmt::format("{:.5f},{:.5f},{:.5f},{:.5f},{:.5f}\n", c[0] * 1e3, c[1] * 1e3, c[2] * 1e3, radii[i] * a.coat * 1e3, radii[i] * 1e3);
    truth += fmt::format("{},{:.5f},{:.5f},{:.5f},\"{}\",{:.5f},{:.5f},{}\n", i, c[0] * 1e3, c[1] * 1e3, c[2] * 1e3,
                         irregular ? names[i] : "sphere", equivalent[i] * 1e3, radii[i] * 1e3, a.coat);
  }
  const imaging::PhantomTruth t = imaging::write_phantom(spheres, o, a.out);
  if (!irregular) write_file_atomically(std::filesystem::path(a.out) / "spheres.csv", csv);
  write_file_atomically(std::filesystem::path(a.out) / "grains_truth.csv", truth);
  fmt::print("{}: {} slices of {}x{} px at {} mm, {} {}; true air void {:.2f} % (truth.csv, grains_truth.csv)\n", a.out, o.depth,
             o.width, o.height, o.voxel_m * 1e3, spheres.size(), irregular ? "irregular grains (rounded and crushed)" : "spheres",
             100 * t.total_void);
  return 0;
}

namespace {

void add_stack_options(CLI::App* sub, SegmentArgs& a) {
  sub->add_option("stack", a.stack, "folder of slices, DICOM series (folder or file), multi-page TIFF, .mhd/.mha or .raw")->required();
  sub->add_option("--out", a.out, "output folder");
  sub->add_option("--voxel", a.voxel, "voxel size with its unit, e.g. \"0.1 mm\" (default: the stack's metadata)");
  sub->add_option("--glob", a.glob, "file-name pattern in a folder, e.g. \"*.tif\"");
  sub->add_option("--first", a.first, "first slice (after sorting)");
  sub->add_option("--last", a.last, "last slice (inclusive; -1: the end)");
  sub->add_option("--raw-size", a.raw_size, "raw files: WIDTH HEIGHT DEPTH")->expected(3);
  sub->add_option("--raw-bits", a.raw_bits, "raw files: 8 or 16");
  sub->add_option("--core", a.core, "specimen cross-section: cylinder (found), circle (given), none (the whole frame)")
      ->check(CLI::IsMember({"cylinder", "circle", "none"}));
  sub->add_option("--core-circle", a.circle, "CX CY R in pixels, with --core circle")->expected(3);
  sub->add_option("--inset", a.inset, "margin inside the core's edge [px]");
  sub->add_option("--mask", a.mask, "mask image of the slices' size, nonzero = specimen (with any --core)");
  sub->add_option("--sentinel", a.sentinel, "grey value that marks voxels outside the specimen (e.g. 4095)");
  sub->add_flag("--no-trim", a.no_trim, "keep empty or partial end slices");
  sub->add_option("--method", a.method, "otsu3 (void|mortar|aggregate), otsu2 (void|solid) or manual")
      ->check(CLI::IsMember({"otsu3", "otsu2", "manual"}));
  sub->add_option("--thresholds", a.thresholds, "manual grey thresholds (1 or 2)");
  sub->add_option("--denoise", a.denoise, "none, median, bilateral, nlmeans")->check(CLI::IsMember({"none", "median", "bilateral", "nlmeans"}));
  sub->add_option("--bins", a.bins, "slices of the binned profile (the paper: 30)");
  sub->add_option("--rings", a.rings, "radial rings");
  sub->add_option("--sectors", a.sectors, "angular sectors");
  sub->add_option("--drift", a.drift, "correct intensity drift before the thresholds: none, vertical, radial, both")
      ->check(CLI::IsMember({"none", "vertical", "radial", "both"}));
  sub->add_flag("--otsu-only", a.otsu_only, "use Otsu's thresholds as found (no move to the phases' peak midpoints)");
  sub->add_flag("--binary", a.binary, "the stack is a binary mask already: zero | nonzero = solid (aggregate)");
  sub->add_option("--envelope", a.envelope, "leave out air connected to the outside (a free surface, air around a core): auto (where a face "
                                            "of the volume is open to air), on (every face), off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  sub->add_option("--envelope-radius", a.envelope_radius, "the rolling ball's radius that separates outer air from pores [px]");
  sub->add_option("--min-cover", a.min_cover, "end slices whose specimen covers less than this share of the fullest slice's are left out (outer air, 3D masks)");
  sub->add_option("--max-memory", a.max_memory_gib, "refuse to hold more than this many GiB (the stack in memory, 3D masks and labels)");
}

}  // namespace

void add_imaging_commands(CLI::App& app, Outcome& outcome) {
  auto s = std::make_shared<SegmentArgs>();
  CLI::App* seg = app.add_subcommand("segment", "CT slice stack -> void/mortar/aggregate phases and air-void profiles");
  add_stack_options(seg, *s);
  seg->add_option("--overlay", s->overlays, "slices to draw as PNG overlays (default: first, middle, last kept)");
  seg->add_flag("--uncertainty", s->uncertainty, "also the band of the binned profile over the reasonable choices (band.csv)");
  seg->callback([s, &outcome] { outcome.exit_code = run_segment(*s); });

  auto gs = std::make_shared<SegmentArgs>();
  gs->out = "out/grains";
  gs->method = "otsu3";
  CLI::App* gr = app.add_subcommand("grains", "label the aggregate grains of a CT stack in 3D: sizes, axes, gradation, labels.vti");
  add_stack_options(gr, *gs);
  gr->add_option("--seed-depth", gs->seed_depth, "h-maxima depth of the watershed's markers [voxels of distance]: deeper merges more");
  gr->add_flag("--components", gs->components, "label plain 3D connected components (no watershed split): fast, touching grains merge");
  gr->callback([gs, &outcome] { outcome.exit_code = run_grains(*gs); });

  auto p = std::make_shared<PhantomArgs>();
  CLI::App* ph = app.add_subcommand("phantom", "write a synthetic CT stack of coated grains (spheres or irregular) with its exact voids");
  ph->add_option("--out", p->out, "output folder (slices, truth.csv, spheres.csv)");
  ph->add_option("--size", p->size, "WIDTH HEIGHT DEPTH in voxels")->expected(3);
  ph->add_option("--voxel", p->voxel, "voxel size with its unit");
  ph->add_option("--count", p->count, "grains");
  ph->add_option("--grains", p->grains, "spheres, or irregular (rounded and crushed grains, their shapes in grains_truth.csv)")
      ->check(CLI::IsMember({"spheres", "irregular"}))
      ->capture_default_str();
  ph->add_option("--min-diameter", p->dmin_mm, "aggregate core diameter range [mm]");
  ph->add_option("--max-diameter", p->dmax_mm, "[mm]");
  ph->add_option("--coat", p->coat, "mortar coat factor (coat radius / core radius)");
  ph->add_option("--noise", p->noise, "Gaussian noise sigma [grey levels of 8 bit]");
  ph->add_option("--blur", p->blur, "in-plane Gaussian blur sigma [px]");
  ph->add_option("--beam-hardening", p->beam, "cupping b: intensity x (1 + b (r/R)^2)");
  ph->add_option("--ring-gap", p->ring_gap_mm, "a container ring this far outside the specimen [mm] (0: none)");
  ph->add_option("--bits", p->bits, "8 or 16")->check(CLI::IsMember({8, 16}));
  ph->add_option("--full-scale", p->full_scale, "the file grey of the model's 255 (e.g. 4095: a 12-bit scan in 16-bit files; 0: the type's top)");
  ph->add_option("--grey-step", p->grey_step, "store greys in steps of this many levels (a scan rescaled to 8 bits: 6)");
  ph->add_option("--hot-pixels", p->hot_pixels, "saturated pixels per slice");
  ph->add_option("--drift", p->drift, "vertical drift d: intensity x (1 + d (z/H - 1/2))");
  ph->add_option("--surface", p->surface_mm, "a free surface at this height [mm], air above (0: none)");
  ph->add_option("--surface-amplitude", p->surface_amplitude_mm, "the free surface's waviness [mm]");
  ph->add_option("--subsamples", p->subsamples, "partial-volume sub-samples per voxel edge");
  ph->add_option("--seed", p->seed, "random seed");
  ph->callback([p, &outcome] { outcome.exit_code = run_phantom(*p); });
}

}  // namespace pavetwin::app
