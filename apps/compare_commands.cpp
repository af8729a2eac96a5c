// `pavetwin compare` (a lab void profile against a simulated packing, exact and by virtual scan) and
// `pavetwin report` (one self-contained HTML file of a lab-versus-simulation run). Thin over compare/.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "apps/stages.h"
#include "common/atomic_file.h"
#include "common/csv_table.h"
#include "common/errors.h"
#include "common/paper_tables.h"
#include "common/units.h"
#include "compare/html_report.h"
#include "compare/packing_profile.h"
#include "compare/profile_metrics.h"
#include "compare/recorded_curve.h"
#include "compare/roller_report.h"

namespace pavetwin::app {
namespace {

namespace dims = units::dims;

nlohmann::json read_json(const std::filesystem::path& file) {
  try {
    return nlohmann::json::parse(read_file(file));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON ({})", file.string(), e.what()));
  }
}

std::vector<double> column(const CsvTable& t, const std::string& name, const units::Dimension& dim = dims::none) {
  std::vector<double> v;
  for (std::size_t i = 0; i < t.rows(); ++i) v.push_back(t.number(i, name, dim));
  return v;
}

// The PNG pictures of a folder (a segmentation's overlays), in name order.
std::vector<std::filesystem::path> pngs_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> pngs;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".png") pngs.push_back(e.path());
  std::sort(pngs.begin(), pngs.end());
  return pngs;
}

// Fractions as percentages, for the charts.
std::vector<double> percent(std::vector<double> v) {
  for (auto& x : v) x *= 100.0;
  return v;
}

nlohmann::json metrics_json(const compare::ProfileMetrics& m) {
  return {{"bins", m.bins},           {"mean_lab", m.mean_lab},         {"mean_sim", m.mean_sim},
          {"bias", m.bias},           {"rmse", m.rmse},                 {"max_abs_diff", m.max_abs_diff},
          {"max_at_height", m.max_at_height}, {"correlation", m.correlation}};
}

std::string pct(double v) { return fmt::format("{:.2f} %", 100 * v); }

// The segmentation's core in words (summary.json's "core": a circle or cylinder in pixels, or none).
std::string describe_core(const nlohmann::json& core) {
  const std::string mode = core.value("mode", "none");
  if (mode == "none" || !core.contains("r_px")) return "none: the whole frame is the specimen";
  std::string s = fmt::format("{}: centre ({:.1f}, {:.1f}) px, radius {:.1f} px", mode, core["cx_px"].get<double>(), core["cy_px"].get<double>(),
                              core["r_px"].get<double>());
  if (core.value("inset_px", 0.0) > 0) s += fmt::format(", inset {:.1f} px", core["inset_px"].get<double>());
  return s;
}

}  // namespace

int run_compare(const CompareArgs& a) {
  const std::filesystem::path lab = a.lab, sim = a.sim, out = a.out;
  const CsvTable profile = CsvTable::load(lab / "profile.csv");
  const std::vector<double> lab_void = column(profile, "void");  // the unit [%] reads as a fraction
  const nlohmann::json s = read_json(sim / "summary.json");
  if (!s.contains("sample_cylinder_m")) {
    throw InputError(fmt::format("{}: has no sample cylinder; compare needs the output of a gyratory scene", (sim / "summary.json").string()));
  }
  const auto& c = s["sample_cylinder_m"];
  const compare::Cylinder cyl{c["x"], c["y"], c["radius"], c["bottom"], c["top"]};
  const CsvTable packing = CsvTable::load(sim / "particles_final.csv");
  std::vector<compare::Sphere> spheres;
  for (std::size_t i = 0; i < packing.rows(); ++i) {
    spheres.push_back({packing.number(i, "x", dims::length), packing.number(i, "y", dims::length), packing.number(i, "z", dims::length),
                       packing.number(i, "radius", dims::length), packing.number(i, "core_radius", dims::length)});
  }
  const auto exact = compare::exact_void_profile(spheres, cyl, a.bins);
  compare::VirtualScanOptions vo;
  vo.voxel_m = units::parse_quantity(a.voxel, dims::length);
  const auto scan_dir = out / "virtual_scan";
  const compare::VirtualScan scan = compare::virtual_scan(spheres, cyl, vo, scan_dir.string());
  const auto m_exact = compare::compare_profiles(lab_void, exact, a.bins);
  const auto m_virtual = compare::compare_profiles(lab_void, scan.void_fraction, a.bins);
  const auto m_agree = compare::compare_profiles(exact, scan.void_fraction, a.bins);
  std::string csv = "bin,height_mid,lab_void [%],sim_exact_void [%],sim_virtual_scan_void [%]\n";
  for (int b = 0; b < a.bins; ++b) {
    csv += fmt::format("{},{:.5f},{:.4f},{:.4f},{:.4f}\n", b + 1, (b + 0.5) / a.bins, 100 * m_exact.lab[b], 100 * m_exact.sim[b],
                       100 * m_virtual.sim[b]);
  }
  write_file_atomically(out / "profiles.csv", csv);
  // Radial: the lab's rings against the exact rings of the packing (as many, of equal width).
  const CsvTable lr = std::filesystem::exists(lab / "radial_profile.csv") ? CsvTable::load(lab / "radial_profile.csv") : CsvTable{};
  if (std::filesystem::exists(lab / "radial_profile.csv") && lr.rows() == 0) {
    spdlog::warn("{}: no rings (the scan's specimen has no radial profile, e.g. it is not a cylindrical core); the radial "
                 "comparison is left out",
                 (lab / "radial_profile.csv").string());
  }
  if (lr.rows() > 0) {
    const auto exact_rings = compare::exact_radial_profile(spheres, cyl, static_cast<int>(lr.rows()));
    std::string rc = "ring,r_mid,lab_void [%],sim_exact_void [%]\n";
    for (std::size_t i = 0; i < lr.rows(); ++i) {
      rc += fmt::format("{},{:.4f},{:.4f},{:.4f}\n", i + 1, (i + 0.5) / lr.rows(), 100 * lr.number(i, "void", dims::none),
                        100 * exact_rings[i]);
    }
    write_file_atomically(out / "radial.csv", rc);
  }
  nlohmann::json j;
  j["lab"] = lab.string();
  j["sim"] = sim.string();
  j["lab_vs_exact"] = metrics_json(m_exact);
  j["lab_vs_virtual_scan"] = metrics_json(m_virtual);
  j["exact_vs_virtual_scan"] = metrics_json(m_agree);
  j["virtual_scan_voxel_m"] = vo.voxel_m;
  j["sample_cylinder_m"] = c;
  write_file_atomically(out / "metrics.json", j.dump(2) + "\n");
  // The virtual scan's segmentation written as the lab's is (profiles, rings, sectors, overlays),
  // from the profile the scan computed: segmented once, with its own settings.
  SegmentArgs seg;
  seg.stack = scan_dir.string();
  seg.out = (out / "virtual_segment").string();
  seg.core = "circle";
  seg.voxel = a.voxel;
  write_segmentation(seg, imaging::SliceStack::open(scan_dir, {.glob = "slice_*.tif", .voxel_m = vo.voxel_m}), scan.options, scan.profile);
  fmt::print("lab {} against simulation {}: mean air void {} (lab) / {} (exact) / {} (virtual scan); bias {}, RMSE {}, "
             "correlation {:.2f}\n",
             lab.string(), sim.string(), pct(m_exact.mean_lab), pct(m_exact.mean_sim), pct(m_virtual.mean_sim), pct(m_exact.bias),
             pct(m_exact.rmse), m_exact.correlation);
  return 0;
}

// The digital sample: where its sizes came from (Table 5 or a mix), whether its bodies are spheres or
// the scan's grains (and which templates each band drew), and the scan's gradation beside the
// sample's (grains/gradation.csv, shares of the coarse volume per band).
void add_sample_section(compare::HtmlReport& r, const nlohmann::json& sample, const std::string& grains) {
  r.heading("The digital sample");
  const bool templates = sample["shapes"] == "templates";
  r.paragraph(fmt::format("Sizes from {}{}, coat factor {:.4f}{}. Bodies: {}.", sample["source"].get<std::string>(),
                          sample["mix_file"].get<std::string>().empty() ? "" : " (" + sample["mix_file"].get<std::string>() + ")",
                          sample["coat_factor"].get<double>(),
                          sample["fines_cutoff_m"].get<double>() > 0
                              ? fmt::format("; bands up to {:g} mm cut into the mortar (a speed-up)", sample["fines_cutoff_m"].get<double>() * 1e3)
                              : "",
                          templates ? fmt::format("clumps of the grains in {} (picked {}), each scaled to its drawn size and randomly "
                                                  "oriented",
                                                  sample["template_file"].get<std::string>(), sample["template_pick"].get<std::string>())
                                    : "coated spheres"));
  std::map<std::pair<long, long>, std::pair<double, long>> ct;  // band in um -> CT share, grains
  if (!grains.empty() && std::filesystem::exists(std::filesystem::path(grains) / "gradation.csv")) {
    const CsvTable g = CsvTable::load(std::filesystem::path(grains) / "gradation.csv");
    for (std::size_t i = 0; i < g.rows(); ++i) {
      ct[{std::lround(g.number(i, "upper", dims::length) * 1e6), std::lround(g.number(i, "lower", dims::length) * 1e6)}] = {
          g.number(i, "ct_share_of_coarse", dims::none), static_cast<long>(g.number(i, "ct_grains", dims::none))};
    }
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& b : sample["bands"]) {
    const double up = b["upper_mm"].get<double>(), lo = b["lower_mm"].get<double>();
    const auto it = ct.find({std::lround(up * 1e3), std::lround(lo * 1e3)});
    std::vector<std::string> row{fmt::format("{:g}-{:g}", up, lo), fmt::format("{}", b["count"].get<long>()),
                                 pct(b["share_of_particle_volume"].get<double>()),
                                 it == ct.end() ? "-" : fmt::format("{} ({} grains)", pct(it->second.first), it->second.second)};
    if (templates) {
      const bool any = sample["template_pick"] == "any";
      row.push_back(fmt::format("{} {}", b["templates"].get<long>(),
                                any                                  ? "(every template, any size)"
                                : b["templates_in_band"].get<bool>() ? "of this size"
                                                                     : "nearest in size (none scanned in the band)"));
    }
    rows.push_back(row);
  }
  std::vector<std::string> head{"band [mm]", "bodies", "share of the sample's aggregate", "share in the scan (CT grains)"};
  if (templates) head.push_back("templates drawn from");
  r.table(head, rows);
  if (!ct.empty()) {
    r.paragraph("The scan's share is of the volume of its labelled grains of 2 mm and up, banded by volume-equivalent diameter (the "
                "sample's share is over its own bands, which leave out any cut into the mortar); a small scan misses the largest sizes, "
                "and touching grains that labelling did not split count as one larger grain.");
  }
}

// The scan's grains as sphere clusters: the library's quality, and what the sphere budget costs on
// the bench's irregular grains (bench/results/reconstruct.csv).
void add_reconstruction_section(compare::HtmlReport& r, const std::filesystem::path& folder) {
  const CsvTable lib = CsvTable::load(folder / "library.csv");
  const nlohmann::json info = read_json(folder / "library.json");
  r.heading("Grains as sphere clusters");
  double dice = 0, worst = 1, vol = 0, dev = 0, spheres = 0, seconds = 0;
  for (std::size_t i = 0; i < lib.rows(); ++i) {
    const double d = lib.number(i, "dice", dims::none);
    dice += d;
    worst = std::min(worst, d);
    vol += std::abs(lib.number(i, "volume_ratio", dims::none) - 1.0);
    dev += lib.number(i, "mean_surface_deviation_per_diameter", dims::none);
    spheres += lib.number(i, "spheres", dims::none);
    seconds += lib.number(i, "fit_time", dims::time);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, lib.rows()));
  r.paragraph(fmt::format("{} grains of the scan reconstructed ({} method, at most {} spheres each; left out: {} below the size floor, {} cut "
                          "by the image's edge, {} over the grain cap). Templates in {} (library.json, one JSON file per grain).",
                          lib.rows(), info["method"].get<std::string>(), info["max_spheres"].get<int>(), info["left_out"]["below_min_voxels"].get<long>(),
                          info["left_out"]["cut_by_edge"].get<long>(), info["left_out"]["over_max_grains"].get<long>(), folder.string()));
  r.table({"spheres per grain (mean)", "Dice (mean)", "Dice (worst)", "volume error (mean)", "surface deviation (mean, of the diameter)", "fit time (total)"},
          {{fmt::format("{:.1f}", spheres / n), fmt::format("{:.3f}", dice / n), fmt::format("{:.3f}", worst), fmt::format("{:.2f} %", 100 * vol / n),
            fmt::format("{:.2f} %", 100 * dev / n), fmt::format("{:.1f} s", seconds)}});
  const auto bench = paper::data_dir() / ".." / "bench" / "results" / "reconstruct.csv";
  if (!std::filesystem::exists(bench)) return;
  const CsvTable b = CsvTable::load(bench);
  compare::Chart c{"1 - Dice against the sphere budget (bench: six irregular grains)", "sphere budget N",
                   "1 - Dice [%]", {}};
  c.log_x = true;
  const std::vector<std::pair<std::string, std::string>> methods{{"greedy", "#1f77b4"}, {"medial", "#2ca02c"}, {"euclidean", "#d62728"}};
  for (const auto& [m, colour] : methods) {
    std::map<double, std::pair<double, int>> by_n;
    for (std::size_t i = 0; i < b.rows(); ++i) {
      if (b.text(i, "method") != m || b.text(i, "shape").find(':') == std::string::npos) continue;
      auto& acc = by_n[b.number(i, "budget", dims::none)];
      acc.first += 1.0 - b.number(i, "dice", dims::none);
      acc.second += 1;
    }
    std::vector<double> x, y;
    for (const auto& [budget, acc] : by_n) {
      x.push_back(budget);
      y.push_back(100.0 * acc.first / acc.second);
    }
    if (!x.empty()) c.series.push_back({m == "euclidean" ? "euclidean (plain baseline)" : m, x, y, colour, m == "euclidean"});
  }
  if (!c.series.empty()) r.chart(c);
}

// A report of the lab scan alone (no simulation yet): the profile for each reasonable method and its
// band, the drift found, the thresholds and core, and the overlays. Issue 10: how sure a profile is.
int run_scan_report(const ReportArgs& a) {
  const std::filesystem::path lab = a.lab;
  const nlohmann::json labsum = read_json(lab / "summary.json");
  compare::HtmlReport r(a.title == ReportArgs{}.title ? "pavetwin: how sure the scan's air-void profile is" : a.title);
  r.paragraph(fmt::format("Scan: {} ({} slices, {} kept; {} x {} px, {} bit{}). Segmentation: {}. Generated by pavetwin.", labsum["stack"].get<std::string>(),
                          labsum["slices"].get<long>(), labsum["slices_kept"][1].get<long>() - labsum["slices_kept"][0].get<long>() + 1,
                          labsum["size_px"][0].get<long>(), labsum["size_px"][1].get<long>(), labsum["bits"].get<long>(),
                          labsum["voxel_m"].is_null() ? "; voxel size unknown" : fmt::format("; voxel {:.4g} mm", labsum["voxel_m"].get<double>() * 1e3),
                          labsum["method"].get<std::string>()));
  r.heading("Air-void profile for each method");
  const CsvTable binned = CsvTable::load(lab / "binned_profile.csv");
  std::vector<double> h;
  for (std::size_t i = 0; i < binned.rows(); ++i) h.push_back(0.5 * (binned.number(i, "height_from", dims::none) + binned.number(i, "height_to", dims::none)));
  compare::Chart pc{"Air void over the scan's height (normalised)", "height [-]", "air void [%]", {}, false, true};
  compare::Series chosen{"chosen: " + labsum["method"].get<std::string>().substr(0, 40), h, percent(column(binned, "void")), "#000000"};
  const bool has_band = std::filesystem::exists(lab / "band.csv");
  if (has_band) {
    const CsvTable bt = CsvTable::load(lab / "band.csv");
    chosen.band_lo = percent(column(bt, "void_min"));
    chosen.band_hi = percent(column(bt, "void_max"));
  }
  pc.series.push_back(chosen);
  if (std::filesystem::exists(lab / "variants.csv")) {
    const CsvTable vt = CsvTable::load(lab / "variants.csv");
    const CsvTable vp = CsvTable::load(lab / "variant_profiles.csv");
    // The methods themselves (no threshold shift) as lines; every variant in the table.
    const std::vector<std::string> colours{"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f"};
    std::vector<std::vector<std::string>> rows;
    std::size_t line = 0;
    for (std::size_t i = 0; i < vt.rows(); ++i) {
      const std::string name = vt.text(i, "variant");
      const double shift = vt.number(i, "void_threshold_shift_levels", dims::none);
      if (shift == 0.0 && line < colours.size()) {
        pc.series.push_back({name, column(vp, "height_mid"), percent(column(vp, name)), colours[line], line % 2 == 1});
        ++line;
      }
      rows.push_back({name, vt.text(i, "thresholds"), fmt::format("{:.2f} %", 100 * vt.number(i, "mean_void", dims::none))});
    }
    r.chart(pc);
    const auto& u = labsum["uncertainty"];
    const bool holds = u.value("band_holds_every_variant", false);
    r.paragraph(fmt::format("The band (shaded) spans {} variants ({} duplicates left out): mean air void {:.2f} to {:.2f} %; the chosen method "
                            "gives {:.2f} %. {}. {}",
                            u["variants"].get<int>(), u.value("duplicates_left_out", 0), 100 * u["mean_void_min"].get<double>(),
                            100 * u["mean_void_max"].get<double>(), 100 * labsum["total_void"].get<double>(), u["choices"].get<std::string>(),
                            holds ? "The band holds the profile of every variant it names in every bin (checked)"
                                  : "WARNING: some variant's profile leaves the band"));
    r.table({"variant (method, inset, denoising, void threshold shift)", "thresholds [grey]", "mean air void"}, rows);
  } else {
    r.chart(pc);
    r.paragraph("No uncertainty was computed: run `pavetwin segment --uncertainty` for the profile of each method and the band.");
  }
  r.heading("Intensity drift found");
  if (std::filesystem::exists(lab / "drift.csv")) {
    const CsvTable d = CsvTable::load(lab / "drift.csv");
    // The class medians as measured and as fitted, per slice and per ring (an anchor with too few
    // voxels of its class is written as nan: left out of the chart).
    for (const auto& [where, axis] : {std::pair<std::string, std::string>{"slice", "slice"}, {"ring", "ring (inner to outer)"}}) {
      std::vector<double> k, solid, vpk, solid_fit, void_fit;
      for (std::size_t i = 0; i < d.rows(); ++i) {
        if (d.text(i, "where") != where) continue;
        const double sp = std::strtod(d.text(i, "solid_anchor_grey").c_str(), nullptr), vq = std::strtod(d.text(i, "void_anchor_grey").c_str(), nullptr);
        const double sf = std::strtod(d.text(i, "solid_fit_grey").c_str(), nullptr), vf = std::strtod(d.text(i, "void_fit_grey").c_str(), nullptr);
        if (!std::isfinite(sp) || !std::isfinite(vq) || !std::isfinite(sf) || !std::isfinite(vf)) continue;
        k.push_back(d.number(i, "index", dims::none));
        solid.push_back(sp);
        vpk.push_back(vq);
        solid_fit.push_back(sf);
        void_fit.push_back(vf);
      }
      if (k.empty()) continue;
      r.chart(compare::Chart{fmt::format("Class medians per {} and their smooth fit (the drift the correction aligns)", where), axis, "grey level",
                             {{"densest class", k, solid, "#1f77b4"}, {"densest class, fitted", k, solid_fit, "#1f77b4", true},
                              {"void class", k, vpk, "#d62728"}, {"void class, fitted", k, void_fit, "#d62728", true}}});
    }
    std::vector<std::string> found;
    if (labsum.contains("drift_found")) {
      for (const auto& [key, range] : labsum["drift_found"].items()) {
        const std::string where = key.starts_with("slice") ? "over the slices" : "over the rings";
        if (!range.is_array()) continue;
        const std::string what = key.find("gain") != std::string::npos ? "the gain" : key.find("void") != std::string::npos ? "the void class's median" : "the densest class's median";
        found.push_back(fmt::format("{} runs from {:.3g} to {:.3g} {}", what, range[0].get<double>(), range[1].get<double>(), where));
      }
    }
    r.paragraph(fmt::format("Drift correction: {}. Found: {}.", labsum["drift_correction"].get<std::string>(),
                            found.empty() ? "nothing" : fmt::format("{}", fmt::join(found, "; "))));
  } else {
    r.paragraph(fmt::format("Drift correction: {} (none asked, or no phase peaks separate enough to follow; drift.csv is written when it runs).",
                            labsum["drift_correction"].get<std::string>()));
  }
  r.heading("Thresholds, core and overlays");
  std::vector<std::vector<std::string>> settings{{"thresholds", labsum["thresholds"].dump()},
                                                 {"Otsu's own thresholds", labsum["otsu_thresholds"].dump()},
                                                 {"phase peaks", labsum["phase_peaks"].dump()},
                                                 {"core", describe_core(labsum["core"])},
                                                 {"denoising", labsum["denoise"].get<std::string>()}};
  if (labsum.contains("threshold_rules")) {
    std::vector<std::string> rules;
    for (const auto& rule : labsum["threshold_rules"]) rules.push_back(rule.get<std::string>());
    settings.push_back({"what chose each threshold", fmt::format("{}", fmt::join(rules, "; "))});
  }
  if (labsum.contains("thresholds_HU")) settings.push_back({"thresholds [HU]", labsum["thresholds_HU"].dump()});
  if (labsum.contains("grey_range")) {
    const auto& g = labsum["grey_range"];
    settings.push_back({"the specimen's grey range", fmt::format("{} to {} ({} levels, step {}); clipped: {} below, {} above", g["lo"].get<long>(), g["hi"].get<long>(),
                                                               g["levels"].get<long>(), g["grey_step"].get<double>(), g["clipped_low"].get<long>(),
                                                               g["clipped_high"].get<long>())});
  }
  if (labsum.contains("envelope")) {
    const auto& e = labsum["envelope"];
    settings.push_back({"outer air (envelope " + e["mode"].get<std::string>() + ")",
                        fmt::format("{} voxels left out; faces open: bottom {}, top {}, lateral {}; slices left out: {} (low cover), {} (trimmed)",
                                    e["outer_air_voxels"].get<long>(), e["open_faces"]["bottom"].get<bool>(), e["open_faces"]["top"].get<bool>(),
                                    e["open_faces"]["lateral"].get<bool>(), labsum["slices_left_out"]["low_cover"].get<long>(),
                                    labsum["slices_left_out"]["trimmed"].get<long>())});
  }
  for (const auto& w : labsum.value("warnings", nlohmann::json::array())) settings.push_back({"warning", w.get<std::string>()});
  r.table({"setting", "value"}, settings);
  std::vector<std::pair<std::filesystem::path, std::string>> pics;
  for (const auto& png : pngs_in(lab)) pics.push_back({png, png.filename().string() + ": void red, mortar orange, core green"});
  r.pictures(pics);
  r.write(a.out);
  fmt::print("report: {} ({} charts)\n", a.out, r.charts());
  return 0;
}

// What a roller run's speed-ups cost, from the roller's recorded curves (bench/results/tradeoff_roller_*.csv:
// roller_small against unscaled physics where measured, else against the curve's reference).
void add_roller_costs(compare::HtmlReport& r, const nlohmann::json& simsum) {
  const auto curves = paper::data_dir() / ".." / "bench" / "results";
  if (!std::filesystem::exists(curves) || !simsum.contains("speedup")) return;
  const auto& sp = simsum["speedup"];
  std::vector<std::vector<std::string>> cost;
  for (const char* knob : {"stiffness_scale", "density_scale", "time_compression", "fines_mass_scale"}) {
    if (!sp.contains(knob)) continue;
    const double value = sp[knob].get<double>();
    const auto [file, unscaled] = compare::recorded_curve(curves, fmt::format("tradeoff_roller_{}", knob));
    if (file.empty()) continue;
    const CsvTable t = CsvTable::load(file);
    const std::string key = fmt::format("speedup.{}", knob);
    std::string found = "not measured at this value";
    for (std::size_t i = 0; i < t.rows(); ++i) {
      if (std::abs(t.number(i, key, dims::none) - value) > 1e-6 * std::abs(value)) continue;
      found = fmt::format("{:.2f} points of air void after the curve's last pass, {:.2f} mm of drum height", 100 * t.number(i, "error: last pass air void", dims::none),
                          t.number(i, "error: drum height", dims::length) * 1e3);
      if (t.has_column("spread: last pass air void")) {
        found += fmt::format(" (the packings' spread over seeds: {:.2f} points, {:.2f} mm)", 100 * t.number(i, "spread: last pass air void", dims::none),
                             t.number(i, "spread: drum height", dims::length) * 1e3);
      }
    }
    cost.push_back({key, fmt::format("{:g}", value), fmt::format("{}{:g}", unscaled ? "unscaled: a run at " : "", t.number(0, key, dims::none)), found});
  }
  if (cost.empty()) return;
  r.heading("What the speed-ups cost (measured)");
  r.paragraph("From bench/results/tradeoff_roller_*.csv: roller_small's pour and first pass (the time compression and the fines' mass: "
              "both passes, the fines kept), each knob varied alone (the others at their bundled values), against a run at the reference "
              "value (unscaled where marked).");
  r.table({"setting", "this run", "reference", "error against the reference"}, cost);
}

// A report of a roller run (a field mat: `pavetwin compare` measures gyratory samples only) beside
// the lab scan: the scan's profile and the mat's after each pass over their normalised heights (the
// paper's Fig. 18), the passes, the tracked particle, the sectors, and the run's settings.
int run_roller_report(const ReportArgs& a) {
  const std::filesystem::path lab = a.lab, sim = a.sim;
  const nlohmann::json labsum = read_json(lab / "summary.json");
  const nlohmann::json simsum = read_json(sim / "summary.json");
  compare::HtmlReport r(a.title);
  r.paragraph(fmt::format("Lab: {} ({}). Simulation: scene '{}' ({} particles), a roller run. Generated by pavetwin.",
                          labsum["stack"].get<std::string>(), labsum["method"].get<std::string>(), simsum["scene"].get<std::string>(),
                          simsum["particles"].get<long>()));
  const CsvTable binned = CsvTable::load(lab / "binned_profile.csv");
  std::vector<double> h;
  for (std::size_t i = 0; i < binned.rows(); ++i) h.push_back(0.5 * (binned.number(i, "height_from", dims::none) + binned.number(i, "height_to", dims::none)));
  const compare::Series scan{"lab (CT)", h, percent(column(binned, "void")), "#000000"};
  compare::add_roller_section(r, sim, &scan);
  r.heading("Settings and speed-ups");
  r.table({"setting", "value"},
          {{"scene", simsum["scene_file"].get<std::string>()},
           {"speed-up", simsum.contains("speedup") ? simsum["speedup"]["description"].get<std::string>() : "none"},
           {"time step", fmt::format("{:.3g} s ({:.2f} of the critical)", simsum["time_step_s"].get<double>(),
                                     simsum["time_step_fraction_of_critical"].get<double>())},
           {"temperature", simsum.contains("temperature_C") ? fmt::format("{:.0f} C", simsum["temperature_C"].get<double>()) : "none"},
           {"ranks", fmt::format("{}", simsum.value("ranks", 1))}});
  add_roller_costs(r, simsum);
  r.paragraph("The mat's air void is the voxel union of the coated spheres in each cell of the mat (dem/packing_voids.h); the lab's is "
              "its segmentation's. Speed-ups change the answer: bench/results/tradeoff.md gives their measured cost.");
  r.write(a.out);
  nlohmann::json j;
  j["report"] = a.out;
  j["charts"] = r.charts();
  write_file_atomically(std::filesystem::path(a.out).replace_extension(".json"), j.dump(2) + "\n");
  fmt::print("report: {} ({} charts)\n", a.out, r.charts());
  return 0;
}

int run_report(const ReportArgs& a) {
  // A roller run has no sample for `compare` to measure: its report stands beside the scan without one.
  const bool roller = !a.sim.empty() && a.compare.empty() && std::filesystem::exists(std::filesystem::path(a.sim) / "passes.csv");
  if (roller) return run_roller_report(a);
  if (a.sim.empty() != a.compare.empty()) {
    throw InputError("report: give --sim and --compare together (or neither, for a report of the scan alone; a roller run's --sim "
                     "needs no --compare)");
  }
  if (a.sim.empty()) return run_scan_report(a);
  const std::filesystem::path lab = a.lab, sim = a.sim, cmp = a.compare;
  const nlohmann::json metrics = read_json(cmp / "metrics.json");
  const nlohmann::json simsum = read_json(sim / "summary.json");
  const nlohmann::json labsum = read_json(lab / "summary.json");
  const CsvTable prof = CsvTable::load(cmp / "profiles.csv");
  compare::HtmlReport r(a.title);
  r.paragraph(fmt::format("Lab: {} ({}). Simulation: scene '{}' ({} particles). Generated by pavetwin.", labsum["stack"].get<std::string>(),
                          labsum["method"].get<std::string>(), simsum["scene"].get<std::string>(), simsum["particles"].get<long>()));
  r.heading("Air-void profiles");
  const auto h = column(prof, "height_mid");
  compare::Chart pc{"Air void over the sample's height (normalised)", "height [-]", "air void [%]", {}, false, true};
  compare::Series lab_series{"lab (CT)", h, percent(column(prof, "lab_void")), "#d62728"};
  std::string band_note;
  if (std::filesystem::exists(lab / "band.csv")) {
    // The lab profile's uncertainty band, resampled onto the comparison's bins.
    const CsvTable bt = CsvTable::load(lab / "band.csv");
    const auto lo = compare::resample(column(bt, "void_min"), static_cast<int>(h.size()));
    const auto hi = compare::resample(column(bt, "void_max"), static_cast<int>(h.size()));
    lab_series.band_lo = percent(lo);
    lab_series.band_hi = percent(hi);
    const auto sim = column(prof, "sim_exact_void");
    int inside = 0;
    for (std::size_t i = 0; i < sim.size(); ++i) inside += sim[i] >= lo[i] && sim[i] <= hi[i];
    band_note = fmt::format("The simulated profile (exact) lies inside the lab's uncertainty band (shaded: {}) in {} of {} bins.",
                            labsum["uncertainty"]["choices"].get<std::string>(), inside, sim.size());
  }
  pc.series.push_back(lab_series);
  pc.series.push_back({"simulation, exact", h, percent(column(prof, "sim_exact_void")), "#1f77b4"});
  pc.series.push_back({"simulation, virtual scan", h, percent(column(prof, "sim_virtual_scan_void")), "#2ca02c", true});
  r.chart(pc);
  if (!band_note.empty()) r.paragraph(band_note);
  const auto& me = metrics["lab_vs_exact"];
  const auto& mv = metrics["lab_vs_virtual_scan"];
  const auto& ma = metrics["exact_vs_virtual_scan"];
  auto row = [](const std::string& name, const nlohmann::json& m) {
    return std::vector<std::string>{name,
                                    pct(m["mean_lab"].get<double>()),
                                    pct(m["mean_sim"].get<double>()),
                                    pct(m["bias"].get<double>()),
                                    pct(m["rmse"].get<double>()),
                                    fmt::format("{} at {:.2f}", pct(m["max_abs_diff"].get<double>()), m["max_at_height"].get<double>()),
                                    fmt::format("{:.3f}", m["correlation"].get<double>())};
  };
  r.table({"comparison", "mean (first)", "mean (second)", "bias", "RMSE", "largest difference at height", "correlation"},
          {row("lab / simulation (exact)", me), row("lab / simulation (virtual scan)", mv), row("exact / virtual scan", ma)});
  if (std::filesystem::exists(sim / "gyrations.csv")) {
    r.heading("Compaction curve");
    const CsvTable g = CsvTable::load(sim / "gyrations.csv");
    const auto n = column(g, "gyration");
    std::vector<double> height_mm, pressure_kPa;
    for (double v : column(g, "height", dims::length)) height_mm.push_back(v * 1e3);
    for (double v : column(g, "mean_ram_pressure", dims::pressure)) pressure_kPa.push_back(v * 1e-3);
    compare::Chart hc{"Sample height against gyrations", "gyrations", "height [mm]", {{"simulation", n, height_mm, "#1f77b4"}}, true};
    if (!a.lab_curve.empty()) {
      const CsvTable lc = CsvTable::load(a.lab_curve);
      std::vector<double> lh;
      for (double v : column(lc, "height", dims::length)) lh.push_back(v * 1e3);
      hc.series.push_back({"lab", column(lc, "gyration"), lh, "#d62728"});
    }
    r.chart(hc);
    r.chart(compare::Chart{"Air void against gyrations", "gyrations", "air void [%]",
                           {{"simulation", n, percent(column(g, "air_void")), "#1f77b4"}}, true});
    r.paragraph(fmt::format("{} gyrations; final height {:.2f} mm; the ram pressure averaged per gyration between {:.1f} and {:.1f} kPa.",
                            g.rows(), height_mm.back(), *std::min_element(pressure_kPa.begin(), pressure_kPa.end()),
                            *std::max_element(pressure_kPa.begin(), pressure_kPa.end())));
  }
  // Radial rings and sectors: the lab stack and the virtual scan, through the same segmentation.
  const auto vseg = cmp / "virtual_segment";
  if (std::filesystem::exists(lab / "radial_profile.csv") && std::filesystem::exists(vseg / "radial_profile.csv")) {
    const CsvTable lr = CsvTable::load(lab / "radial_profile.csv"), vr = CsvTable::load(vseg / "radial_profile.csv");
    auto mid = [&](const CsvTable& t) {
      std::vector<double> m;
      for (std::size_t i = 0; i < t.rows(); ++i) m.push_back(0.5 * (t.number(i, "r_from", dims::none) + t.number(i, "r_to", dims::none)));
      return m;
    };
    r.heading("Radial profile");
    compare::Chart rc{"Air void in rings of equal width (0: axis, 1: the core's edge)", "radius [-]", "air void [%]",
                      {{"lab (CT)", mid(lr), percent(column(lr, "void")), "#d62728"},
                       {"simulation, virtual scan", mid(vr), percent(column(vr, "void")), "#2ca02c", true}}};
    if (std::filesystem::exists(cmp / "radial.csv")) {
      const CsvTable ex = CsvTable::load(cmp / "radial.csv");
      rc.series.push_back({"simulation, exact", column(ex, "r_mid"), percent(column(ex, "sim_exact_void")), "#1f77b4"});
    }
    r.chart(rc);
    const nlohmann::json vs = read_json(vseg / "summary.json");
    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 0; i < labsum["sector_void"].size() && i < vs["sector_void"].size(); ++i) {
      rows.push_back({fmt::format("{}", i + 1), pct(labsum["sector_void"][i].get<double>()), pct(vs["sector_void"][i].get<double>())});
    }
    if (!rows.empty()) r.table({"sector (counter-clockwise from +x)", "lab air void", "simulation air void (virtual scan)"}, rows);
  }
  if (!a.temperature_study.empty()) {
    r.heading("Temperature study");
    const CsvTable ts = CsvTable::load(a.temperature_study);
    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 0; i < ts.rows(); ++i) rows.push_back({ts.text(i, "temperature"), ts.text(i, "gyrations")});
    r.table({"temperature [C]", "gyrations to the target height"}, rows);
    r.paragraph("The paper: 5.3 times the gyrations from 150 to 100 C, 2.0 from 150 to 125 C, 2.7 from 125 to 100 C.");
  }
  if (simsum.contains("sample")) add_sample_section(r, simsum["sample"], a.grains);
  if (!a.reconstruct.empty()) add_reconstruction_section(r, a.reconstruct);
  r.heading("CT slice and virtual slice at mid-height");
  std::vector<std::pair<std::filesystem::path, std::string>> pics;
  auto middle_png = [](const std::filesystem::path& dir) {
    const auto pngs = pngs_in(dir);
    return pngs.empty() ? std::filesystem::path() : pngs[pngs.size() / 2];
  };
  if (const auto p = middle_png(lab); !p.empty()) pics.push_back({p, "lab CT: void red, mortar orange, core green"});
  if (const auto p = middle_png(cmp / "virtual_segment"); !p.empty()) pics.push_back({p, "simulated sample, virtual scan"});
  r.pictures(pics);
  r.heading("Settings and speed-ups");
  std::vector<std::vector<std::string>> settings{
      {"scene", simsum["scene_file"].get<std::string>()},
      {"speed-up", simsum.contains("speedup") ? simsum["speedup"]["description"].get<std::string>() : "none"},
      {"time step", fmt::format("{:.3g} s ({:.2f} of the critical)", simsum["time_step_s"].get<double>(),
                                simsum["time_step_fraction_of_critical"].get<double>())},
      {"temperature", simsum.contains("temperature_C") ? fmt::format("{:.0f} C", simsum["temperature_C"].get<double>()) : "none"},
      {"mortar constants extrapolated", simsum["temperature_extrapolated"].get<bool>() ? "YES" : "no"},
      {"inertial number", simsum.contains("inertial_number") ? fmt::format("{:.2g}", simsum["inertial_number"].get<double>()) : "-"},
      {"lab thresholds", labsum["thresholds"].dump()},
      {"lab core", describe_core(labsum["core"])},
      {"virtual scan voxel", fmt::format("{:.3g} mm", metrics["virtual_scan_voxel_m"].get<double>() * 1e3)}};
  for (const auto& n : a.notes) settings.push_back({"note", n});
  r.table({"setting", "value"}, settings);
  // What this run's speed-up settings cost, from the recorded curves (bench/results/tradeoff_*.csv).
  const auto curves = paper::data_dir() / ".." / "bench" / "results";
  if (std::filesystem::exists(curves)) {
    std::vector<std::vector<std::string>> cost;
    const auto& sp = simsum["speedup"];
    struct Knob {
      std::string key;
      double value;              // this run's, in SI
      units::Dimension dim;      // of the curve's values ("5.6 mm")
    };
    std::vector<Knob> knobs{{"speedup.time_compression", sp["time_compression"].get<double>(), dims::none},
                            {"speedup.stiffness_scale", sp["stiffness_scale"].get<double>(), dims::none},
                            {"speedup.density_scale", sp["density_scale"].get<double>(), dims::none},
                            {"time.step_fraction", simsum["time_step_fraction_of_critical"].get<double>(), dims::none}};
    if (sp.contains("fines_mass_scale")) knobs.push_back({"speedup.fines_mass_scale", sp["fines_mass_scale"].get<double>(), dims::none});
    if (simsum.contains("fines_cutoff_m")) knobs.push_back({"particles.table5.fines_cutoff", simsum["fines_cutoff_m"].get<double>(), dims::length});
    double together_mm = 0;  // the errors' sum, at this run's settings
    for (const auto& [knob, value, dim] : knobs) {
      const auto [file, unscaled] = compare::recorded_curve(curves, fmt::format("tradeoff_{}", knob.substr(knob.find('.') + 1)));
      if (file.empty()) continue;
      const CsvTable t = CsvTable::load(file);
      std::string found = "not measured at this value";
      for (std::size_t i = 0; i < t.rows(); ++i) {
        if (std::abs(units::parse_quantity(t.text(i, knob), dim) - value) <= 1e-6 * std::abs(value)) {
          const double height_mm = t.number(i, "error: final height", dims::length) * 1e3;
          found = fmt::format("{:.2f} mm of final height, {:.2f} points of air void", height_mm,
                              100 * t.number(i, "error: final air void", dims::none));
          if (t.has_column("spread: final height")) {
            found += fmt::format(" (the packings' spread over seeds: {:.2f} mm)", t.number(i, "spread: final height", dims::length) * 1e3);
          }
          together_mm += height_mm;
        }
      }
      // The curve's reference: its comment (`tradeoff --reference` / `--extrapolate-to`), else its first value;
      // an extrapolated reference brings its standard error.
      const std::string& c = t.comments();
      std::string reference = t.text(0, knob);
      if (const auto at = c.find("reference: "); at != std::string::npos) reference = c.substr(at + 11, c.find('\n', at) - at - 11);
      if (const auto at = c.find("final height [mm] "); at != std::string::npos && c.find("reference outcomes: ") < at) {
        const auto end = c.find(';', at), pm = c.find(" +- ", at);
        if (pm != std::string::npos && pm < end) reference += fmt::format(" (standard error {} mm)", c.substr(pm + 4, c.find(' ', pm + 4) - pm - 4));
      }
      if (unscaled) {
        if (reference.starts_with("the first value, ")) reference = "a run at " + reference.substr(17);
        reference = "unscaled: " + reference;
      }
      cost.push_back({knob, dim == dims::none ? fmt::format("{:g}", value) : fmt::format("{:g} mm", value * 1e3), reference, found});
    }
    if (cost.size() > 1) {
      cost.push_back({"all together", "this run's settings", "the references above",
                      fmt::format("at most {:.2f} mm of final height if the errors add (the sum of the rows measured at this run's values; "
                                  "signs may cancel)", together_mm)});
    }
    if (!cost.empty()) {
      r.heading("What the speed-ups cost (measured)");
      r.paragraph("From bench/results/tradeoff_*.csv: the small gyratory scene after 12 gyrations, each knob varied alone "
                  "(the others at their bundled values) against unscaled physics where the knob's unscaled curve was measured "
                  "(bench/tradeoff/run_unscaled.sh: the unscaled value run, or a ladder extrapolated to it with its standard "
                  "error), else against the reference its curve names (its most accurate measured value).");
      r.table({"setting", "this run", "reference", "error against the reference"}, cost);
    }
  }
  r.heading("Assumptions");
  r.list({"Aggregate density 2650 kg/m^3 (not printed in the paper).",
          "Mortar bond strengths 30 kPa (tension, shear) and 300 kPa (compression) at 150 C, rising 1.5 % per kelvin of cooling (the paper prints none; Fig. 7's shape).",
          "Table 2's Burgers constants interpolated log-linearly in temperature; refused outside 100-150 C unless extrapolation is named.",
          "The simulated profile counts the union of the coated spheres in the mould cylinder; the lab profile counts voxels below the void threshold inside the core.",
          "Profiles are aligned on normalised height (each sample's bottom 0, top 1) and compared on equal bins.",
          "Speed-ups change the answer: see bench/ and docs/physics.md for their measured cost."});
  r.write(a.out);
  nlohmann::json j = metrics;
  j["report"] = a.out;
  j["charts"] = r.charts();
  write_file_atomically(std::filesystem::path(a.out).replace_extension(".json"), j.dump(2) + "\n");
  fmt::print("report: {} ({} charts)\n", a.out, r.charts());
  return 0;
}

void add_compare_commands(CLI::App& app, Outcome& outcome) {
  auto c = std::make_shared<CompareArgs>();
  CLI::App* cmp = app.add_subcommand("compare", "a lab void profile against a simulated gyratory sample (exact and by virtual scan)");
  cmp->add_option("--lab", c->lab, "output folder of `pavetwin segment` (profile.csv)")->required();
  cmp->add_option("--sim", c->sim, "output folder of a gyratory `pavetwin simulate` (particles_final.csv, summary.json)")->required();
  cmp->add_option("--bins", c->bins, "equal bins over the normalised height (the paper: 30)");
  cmp->add_option("--voxel", c->voxel, "voxel size of the virtual scan, with its unit");
  cmp->add_option("--out", c->out, "output folder");
  cmp->callback([c, &outcome] { outcome.exit_code = run_compare(*c); });
  auto r = std::make_shared<ReportArgs>();
  CLI::App* rep = app.add_subcommand("report", "one self-contained HTML report of a lab-versus-simulation comparison");
  rep->add_option("--lab", r->lab, "output folder of `pavetwin segment`")->required();
  rep->add_option("--sim", r->sim, "output folder of `pavetwin simulate` (without --sim and --compare: a report of the scan alone)");
  rep->add_option("--compare", r->compare, "output folder of `pavetwin compare` (not for a roller run, whose passes the report reads)");
  rep->add_option("--out", r->out, "the HTML file to write");
  rep->add_option("--lab-curve", r->lab_curve, "CSV of the lab compaction: gyration, height [mm]");
  rep->add_option("--temperature-study", r->temperature_study, "CSV of gyrations per temperature (bench/compaction)");
  rep->add_option("--grains", r->grains, "output folder of `pavetwin grains` on the scan (its gradation beside the sample's)");
  rep->add_option("--reconstruct", r->reconstruct, "output folder of `pavetwin reconstruct` on the scan's labels (library.csv)");
  rep->callback([r, &outcome] { outcome.exit_code = run_report(*r); });
}

}  // namespace pavetwin::app
