// Compare (issue 8): exact union-of-disks areas and slab profiles of packings, the virtual scan
// against them, profile metrics, the HTML report and which recorded trade-off curve it reads.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

#include "common/atomic_file.h"
#include "compare/html_report.h"
#include "compare/packing_profile.h"
#include "compare/profile_metrics.h"
#include "compare/recorded_curve.h"
#include "temp_dir.h"

using namespace pavetwin;
using namespace pavetwin::compare;

namespace {

double lens(double r1, double r2, double d) {  // intersection area of two disks
  const double a = r1 * r1 * std::acos((d * d + r1 * r1 - r2 * r2) / (2 * d * r1));
  const double b = r2 * r2 * std::acos((d * d + r2 * r2 - r1 * r1) / (2 * d * r2));
  const double c = 0.5 * std::sqrt((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2));
  return a + b - c;
}

std::vector<Sphere> random_packing(int n, std::uint64_t seed, double R, double H) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Sphere> s;
  while (static_cast<int>(s.size()) < n) {
    const double x = (2 * u(rng) - 1) * R, y = (2 * u(rng) - 1) * R;
    const double r = 1.5e-3 + 1.5e-3 * u(rng);
    if (std::hypot(x, y) > R - r) continue;
    s.push_back({x, y, r + u(rng) * (H - 2 * r), 1.1 * r, r});
  }
  return s;
}

}  // namespace

TEST_CASE("compare: the union of disks is exact", "[compare]") {
  const double pi = std::numbers::pi;
  CHECK(union_area({{0, 0, 1}}) == Approx(pi));
  CHECK(union_area({{0, 0, 1}, {3, 0, 1}}) == Approx(2 * pi));
  CHECK(union_area({{0, 0, 1}, {1.2, 0, 0.8}}) == Approx(pi + pi * 0.64 - lens(1, 0.8, 1.2)).epsilon(1e-12));
  CHECK(union_area({{0, 0, 1}, {0.1, 0, 0.5}}) == Approx(pi));         // one inside the other
  CHECK(union_area({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}) == Approx(pi));  // identical disks count once
  // Random disks against a fine grid count.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Disk> d;
  for (int i = 0; i < 25; ++i) d.push_back({u(rng) * 4, u(rng) * 4, 0.3 + 0.5 * u(rng)});
  long in = 0;
  const int n = 1600;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double x = -1 + 6.0 * (i + 0.5) / n, y = -1 + 6.0 * (j + 0.5) / n;
      for (const auto& k : d) {
        if ((x - k.x) * (x - k.x) + (y - k.y) * (y - k.y) <= k.r * k.r) {
          ++in;
          break;
        }
      }
    }
  }
  CHECK(union_area(d) == Approx(in * 36.0 / n / n).epsilon(2e-3));
}

TEST_CASE("compare: the exact slab profile of a sphere is its caps", "[compare]") {
  const double r = 0.01;
  Cylinder c{0, 0, 0.02, 0.0, 0.02};
  const auto p = exact_void_profile({{0, 0, 0.01, r, r}}, c, 2);
  const double cyl_half = std::numbers::pi * 0.02 * 0.02 * 0.01;
  const double half_sphere = 2.0 / 3.0 * std::numbers::pi * r * r * r;
  CHECK(p[0] == Approx(1.0 - half_sphere / cyl_half).epsilon(1e-6));
  CHECK(p[1] == Approx(p[0]).epsilon(1e-9));
  // Four slabs: the caps of height r/2 and the rest.
  const auto q = exact_void_profile({{0, 0, 0.01, r, r}}, c, 4);
  const double cap = std::numbers::pi * 0.005 * 0.005 * (3 * r - 0.005) / 3.0;
  CHECK(q[0] == Approx(1.0 - cap / (cyl_half / 2)).epsilon(1e-5));
}

TEST_CASE("compare: the virtual scan agrees with the exact profile, better at finer voxels", "[compare]") {
  const auto dir = std::filesystem::temp_directory_path() / "pavetwin_compare_scan";
  std::filesystem::remove_all(dir);
  const double R = 0.015, H = 0.012;
  const auto spheres = random_packing(180, 5, R, H);
  const Cylinder c{0, 0, R, 0, H};
  double previous = 1.0;
  for (const double voxel : {0.6e-3, 0.3e-3, 0.15e-3}) {
    VirtualScanOptions o;
    o.voxel_m = voxel;
    const VirtualScan v = virtual_scan(spheres, c, o, (dir / std::to_string(int(voxel * 1e6))).string());
    const auto exact = exact_void_profile(spheres, c, static_cast<int>(v.void_fraction.size()));
    double worst = 0.0;
    for (std::size_t k = 0; k < exact.size(); ++k) worst = std::max(worst, std::abs(v.void_fraction[k] - exact[k]));
    INFO("voxel " << voxel << ": worst per-slice difference " << worst);
    CHECK(worst < previous);
    previous = worst;
  }
  CHECK(previous < 0.005);  // within 0.5 points per slice at 0.15 mm
}

TEST_CASE("compare: a profile against itself gives zeros, a shifted one gives the shift", "[compare]") {
  std::vector<double> lab;
  for (int i = 0; i < 106; ++i) lab.push_back(0.2 + 0.05 * std::sin(i * 0.1));
  const ProfileMetrics self = compare_profiles(lab, lab, 30);
  CHECK(self.bias == Approx(0.0).margin(1e-15));
  CHECK(self.rmse == Approx(0.0).margin(1e-15));
  CHECK(self.max_abs_diff == Approx(0.0).margin(1e-15));
  CHECK(self.correlation == Approx(1.0));
  std::vector<double> shifted;
  for (int i = 0; i < 45; ++i) shifted.push_back(0.2 + 0.05 * std::sin(i * 0.1 * 106.0 / 45.0) + 0.03);
  const ProfileMetrics m = compare_profiles(lab, shifted, 30);
  CHECK(m.bias == Approx(0.03).margin(2e-3));
  CHECK(m.rmse == Approx(0.03).margin(3e-3));
  CHECK(m.correlation > 0.98);
  CHECK(resample({1.0, 3.0}, 1)[0] == Approx(2.0));
  CHECK(resample({1.0, 3.0}, 4)[1] == Approx(1.0));
}

TEST_CASE("compare: the report is one self-contained HTML file with its charts", "[compare]") {
  HtmlReport r("test report");
  r.heading("Profiles");
  Chart c{"air void", "height [-]", "air void [%]", {{"lab", {0, 0.5, 1}, {20, 22, 25}, "#d62728"}}, false, true};
  compare::Series sim{"sim", {0, 0.5, 1}, {21, 23, 24}, "#1f77b4", true};
  sim.band_lo = {20, 22, 23};
  sim.band_hi = {22, 24, 25};
  c.series.push_back(sim);
  r.chart(c);
  r.chart(Chart{"height", "gyration", "height [mm]", {{"sim", {1, 10, 100}, {60, 57, 55}}}, true});
  r.table({"metric", "value"}, {{"bias", "1.0 %"}, {"<script>", "escaped"}});
  const std::string html = r.html();
  CHECK(r.charts() == 2);
  std::size_t svgs = 0;
  for (auto p = html.find("<svg"); p != std::string::npos; p = html.find("<svg", p + 1)) ++svgs;
  CHECK(svgs == 2);
  CHECK(html.find("<script>") == std::string::npos);
  CHECK(html.find("&lt;script&gt;") != std::string::npos);
  CHECK(html.find("src=\"http") == std::string::npos);
  CHECK(html.find("polygon") != std::string::npos);  // the band
}

TEST_CASE("compare: the union of disks inside a clip disk, and a sphere's exact radial profile", "[compare]") {
  const double pi = std::numbers::pi;
  CHECK(union_area_within({{0, 0, 1}}, {0, 0, 2}) == Approx(pi));
  CHECK(union_area_within({{0, 0, 2}}, {0.5, 0, 1}) == Approx(pi));          // the clip inside the disk
  CHECK(union_area_within({{3, 0, 1}}, {0, 0, 1}) == Approx(0.0).margin(1e-12));
  CHECK(union_area_within({{1.2, 0, 0.8}}, {0, 0, 1}) == Approx(lens(1, 0.8, 1.2)).epsilon(1e-12));
  // Random disks clipped, against a grid count.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Disk> d;
  for (int i = 0; i < 20; ++i) d.push_back({u(rng) * 4 - 2, u(rng) * 4 - 2, 0.3 + 0.6 * u(rng)});
  const Disk clip{0.2, -0.1, 1.6};
  long in = 0;
  const int n = 1600;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double x = -3 + 6.0 * (i + 0.5) / n, y = -3 + 6.0 * (j + 0.5) / n;
      if ((x - clip.x) * (x - clip.x) + (y - clip.y) * (y - clip.y) > clip.r * clip.r) continue;
      for (const auto& k : d) {
        if ((x - k.x) * (x - k.x) + (y - k.y) * (y - k.y) <= k.r * k.r) {
          ++in;
          break;
        }
      }
    }
  }
  CHECK(union_area_within(d, clip) == Approx(in * 36.0 / n / n).epsilon(3e-3));
  // A sphere of radius a on the axis of a cylinder of radius 2a: inside radius rho it holds
  // 4/3 pi (a^3 - (a^2 - rho^2)^(3/2)).
  const double a = 0.01;
  const Cylinder c{0, 0, 2 * a, 0, 2 * a};
  const auto ring = exact_radial_profile({{0, 0, a, a, a}}, c, 4);
  auto within = [&](double rho) { return 4.0 / 3.0 * pi * (a * a * a - std::pow(std::max(0.0, a * a - rho * rho), 1.5)); };
  for (int k = 0; k < 4; ++k) {
    const double r0 = 2 * a * k / 4, r1 = 2 * a * (k + 1) / 4;
    const double expect = 1.0 - (within(r1) - within(r0)) / (pi * (r1 * r1 - r0 * r0) * 2 * a);
    CHECK(ring[k] == Approx(expect).epsilon(2e-3));
  }
}

TEST_CASE("compare: a report reads a knob's unscaled curve, else the one over the most seeds, else the plain one", "[compare]") {
  const auto dir = test::fresh_dir("recorded_curve");
  auto touch = [&](const std::string& name) { write_file_atomically(dir / name, "x\n"); };
  CHECK(recorded_curve(dir, "tradeoff_skin").file.empty());
  touch("tradeoff_skin.csv");
  CHECK(recorded_curve(dir, "tradeoff_skin").file == dir / "tradeoff_skin.csv");
  // The seed count is read as a number (10 > 9 > 2, whatever the listing's order); a name with more
  // than digits after "_seeds", or another knob that shares the prefix, is not this knob's curve.
  for (const char* n : {"tradeoff_skin_seeds2.csv", "tradeoff_skin_seeds10.csv", "tradeoff_skin_seeds9.csv", "tradeoff_skin_seeds.csv",
                        "tradeoff_skin_seeds40_old.csv", "tradeoff_skin_seeds3.svg", "tradeoff_skin_depth_seeds50.csv"}) {
    touch(n);
  }
  const RecordedCurve seeds = recorded_curve(dir, "tradeoff_skin");
  CHECK(seeds.file == dir / "tradeoff_skin_seeds10.csv");
  CHECK_FALSE(seeds.unscaled);
  touch("tradeoff_skin_unscaled.csv");
  const RecordedCurve unscaled = recorded_curve(dir, "tradeoff_skin");
  CHECK(unscaled.file == dir / "tradeoff_skin_unscaled.csv");
  CHECK(unscaled.unscaled);
}
