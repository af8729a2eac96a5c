// Imaging: slice stacks and their errors, thresholds, core detection, and the void profile of
// phantoms against their exact voids (issue 3).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <catch2/catch.hpp>

#include "temp_dir.h"

#include "common/atomic_file.h"
#include "common/errors.h"
#include "imaging/dicom_series.h"
#include "imaging/grains.h"
#include "imaging/phantom.h"
#include "imaging/slice_stack.h"
#include "imaging/thresholds.h"
#include "imaging/uncertainty.h"
#include "imaging/void_profile.h"

using namespace pavetwin;
using namespace pavetwin::imaging;
using Catch::Matchers::Contains;
using pavetwin::test::fresh_dir;

namespace {

// Random coated spheres (cores 2-4 mm) filling a 27 mm cylinder 15 mm high; overlapping coats and
// cores count once (a union), about a third of the volume is void.
std::vector<PhantomSphere> random_spheres(int n, std::uint64_t seed, double cx, double cy, double R, double H) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<PhantomSphere> out;
  while (static_cast<int>(out.size()) < n) {
    const double x = (2 * u(rng) - 1) * R, y = (2 * u(rng) - 1) * R;
    if (x * x + y * y > R * R) continue;
    const double core = 1e-3 + 1e-3 * u(rng);
    out.push_back({cx + x, cy + y, u(rng) * H, 1.25 * core, core, {}});
  }
  return out;
}

PhantomOptions small_phantom() {
  PhantomOptions o;
  o.voxel_m = 0.25e-3;
  o.width = o.height = 120;
  o.depth = 40;
  o.core_radius_m = 0.45 * 120 * 0.25e-3;
  o.noise_grey = 5.0;
  o.blur_px = 0.7;
  return o;
}

// The small phantom's specimen circle, given: no inset, no trimming.
SegmentOptions known_core() {
  SegmentOptions so;
  so.core = CoreMode::circle;
  so.circle_cx = so.circle_cy = 60.0;
  so.circle_r = 54.0;
  so.inset_px = 0.0;
  so.trim_ends = false;
  return so;
}

std::string open_error(const std::filesystem::path& p, const StackOptions& o = {}) {
  try {
    SliceStack::open(p, o).read(SliceStack::open(p, o).depth() - 1);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("imaging: the phantom's per-slice air void is recovered within 1 point, the mean within 0.5", "[imaging]") {
  const auto dir = fresh_dir("imaging_phantom");
  const PhantomOptions o = small_phantom();
  const double c = 0.5 * o.width * o.voxel_m;
  const auto spheres = random_spheres(300, 11, c, c, o.core_radius_m, o.depth * o.voxel_m);
  const PhantomTruth truth = write_phantom(spheres, o, dir);
  REQUIRE(truth.void_fraction.size() == 40);
  CHECK(truth.total_void > 0.2);
  CHECK(truth.total_void < 0.5);
  const auto stack = SliceStack::open(dir, {.glob = "*.tif", .voxel_m = {}});
  SegmentOptions so = known_core();
  const VoidProfile p = segment_stack(stack, so);
  REQUIRE(p.slices.size() == 40);
  double worst = 0.0;
  for (std::size_t k = 0; k < 40; ++k) worst = std::max(worst, std::abs(p.slices[k].void_fraction - truth.void_fraction[k]));
  CHECK(worst < 0.01);
  CHECK(std::abs(p.total_void - truth.total_void) < 0.005);
  REQUIRE(p.thresholds.size() == 2);
  CHECK(p.thresholds[0] > o.void_grey);
  CHECK(p.thresholds[0] < o.mortar_grey);
  CHECK(p.thresholds[1] > o.mortar_grey);
  CHECK(p.thresholds[1] < o.aggregate_grey);
  CHECK(p.binned_void.size() == 30);
  CHECK(p.ring_void.size() == 5);
  CHECK(p.sector_void.size() == 4);
  // Two classes on a two-phase phantom (bare aggregate, no mortar) recover its voids too.
  auto bare = spheres;
  for (auto& b : bare) b.radius_m = b.core_m;
  const auto dir2 = fresh_dir("imaging_phantom_bare");
  const PhantomTruth truth2 = write_phantom(bare, o, dir2);
  so.method = ThresholdMethod::otsu2;
  const VoidProfile p2 = segment_stack(SliceStack::open(dir2, {.glob = "*.tif", .voxel_m = {}}), so);
  CHECK(p2.two_phase);
  CHECK(std::abs(p2.total_void - truth2.total_void) < 0.005);
}

TEST_CASE("imaging: the core is found inside a container ring, and outside air is not void", "[imaging]") {
  const auto dir = fresh_dir("imaging_ring");
  PhantomOptions o = small_phantom();
  o.ring_gap_m = 3e-3;
  o.depth = 12;
  const double c = 0.5 * o.width * o.voxel_m;
  write_phantom(random_spheres(300, 3, c, c, o.core_radius_m, o.depth * o.voxel_m), o, dir);
  const auto stack = SliceStack::open(dir, {.glob = "*.tif", .voxel_m = {}});
  SegmentOptions so;
  so.sample_every = 3;
  const VoidProfile p = segment_stack(stack, so);
  CHECK(p.core.cx == Approx(60.0).margin(1.5));
  CHECK(p.core.cy == Approx(60.0).margin(1.5));
  CHECK(p.core.r == Approx(54.0).margin(2.5));  // the specimen, not the ring at 58-70 px
  // With no core the air outside and the ring's gap would count as void.
  so.core = CoreMode::none;
  CHECK(segment_stack(stack, so).total_void > p.total_void + 0.1);
}

TEST_CASE("imaging: multi-level Otsu splits three grey populations at their valleys, on 8 and 16 bits", "[imaging]") {
  for (const int bits : {8, 16}) {
    const double scale = bits == 8 ? 1.0 : 16.0;  // 16 bit: a 12-bit scan, one grey a bin
    std::vector<std::uint64_t> levels(bits == 8 ? 256 : 65536, 0);
    std::mt19937_64 rng(1);
    for (const auto& [mean, n] : std::vector<std::pair<double, int>>{{40, 30000}, {120, 50000}, {200, 20000}}) {
      std::normal_distribution<double> g(mean * scale, 6 * scale);
      for (int i = 0; i < n; ++i) ++levels[static_cast<std::size_t>(std::lround(std::clamp(g(rng), 0.0, 255.0 * scale)))];
    }
    const GreyRange r = robust_range(levels);
    CHECK(level_bin_width(r) == 1.0);
    const GreyHistogram h = level_histogram(levels, r);
    const auto t = otsu_thresholds(h, 3);
    // Each threshold lies in its valley, three standard deviations clear of both populations,
    // and the classes' peaks are the populations' means.
    CHECK(t[0] / scale > 40 + 3 * 6);
    CHECK(t[0] / scale < 120 - 3 * 6);
    CHECK(t[1] / scale > 120 + 3 * 6);
    CHECK(t[1] / scale < 200 - 3 * 6);
    const auto peaks = class_peaks(h, t);
    CHECK(peaks[0].grey / scale == Approx(40).margin(2));
    CHECK(peaks[1].grey / scale == Approx(120).margin(2));
    CHECK(peaks[2].grey / scale == Approx(200).margin(2));
    std::vector<std::string> rules;
    const auto mid = midpoint_thresholds(h, peaks, t, &rules);
    CHECK(mid[0] / scale == Approx(80).margin(2));
    CHECK_THAT(rules[0], Contains("midpoint"));
    // A class without a peak of its own (a ramp) keeps Otsu's threshold.
    GreyHistogram ramp = make_histogram(0, 256 * scale, 1.0);
    for (int v = 0; v < 200; ++v) ramp.add(v * scale, v < 60 ? 50 : v < 140 ? v : 2000);
    const std::vector<double> rt{60 * scale - 0.5, 140 * scale - 0.5};
    CHECK(midpoint_thresholds(ramp, class_peaks(ramp, rt), rt)[0] == Approx(rt[0]));
    CHECK(otsu_thresholds(h, 2)[0] / scale > 40);
  }
  CHECK_THROWS_WITH(otsu_thresholds(make_histogram(0, 256, 1), 2), Contains("empty"));
}

TEST_CASE("imaging: thresholds on quantised greys lie in the gaps, where scikit-image's classes put them", "[imaging]") {
  // Three populations stored in steps of 6 greys (a scan rescaled to 8 bits): every occupied level
  // is a multiple of 6, the bins between are empty.
  std::vector<std::uint64_t> levels(256, 0);
  std::mt19937_64 rng(3);
  for (const auto& [mean, n] : std::vector<std::pair<double, int>>{{60, 40000}, {130, 30000}, {190, 30000}}) {
    std::normal_distribution<double> g(mean, 14);
    for (int i = 0; i < n; ++i) ++levels[static_cast<std::size_t>(6 * std::lround(std::clamp(g(rng), 0.0, 252.0) / 6))];
  }
  const GreyRange r = robust_range(levels);
  CHECK(r.grey_step == 6.0);
  const GreyHistogram h = level_histogram(levels, r);
  // Brute force over the occupied levels: the largest between-class variance (scikit-image's rule).
  std::vector<double> g, c;
  for (int v = 0; v < 256; ++v) {
    if (levels[v]) g.push_back(v), c.push_back(static_cast<double>(levels[v]));
  }
  double best = -1, n = 0, m = 0;
  for (std::size_t i = 0; i < g.size(); ++i) n += c[i], m += c[i] * g[i];
  std::size_t at0 = 0, at1 = 0;
  for (std::size_t a = 0; a + 2 < g.size(); ++a) {
    for (std::size_t b = a + 1; b + 1 < g.size(); ++b) {
      double w[3] = {0, 0, 0}, s[3] = {0, 0, 0};
      for (std::size_t i = 0; i < g.size(); ++i) {
        const int k = i <= a ? 0 : i <= b ? 1 : 2;
        w[k] += c[i];
        s[k] += c[i] * g[i];
      }
      const double v = s[0] * s[0] / w[0] + s[1] * s[1] / w[1] + s[2] * s[2] / w[2];
      if (v > best + 1e-9 * best) best = v, at0 = a, at1 = b;
    }
  }
  const auto t = otsu_thresholds(h, 3);
  CHECK(t[0] == Approx(0.5 * (g[at0] + 1 + g[at0 + 1])));  // the middle of the gap after the last void level
  CHECK(t[1] == Approx(0.5 * (g[at1] + 1 + g[at1 + 1])));
  // The refinement reads no dip in the empty bins between levels: the density per grey is smooth.
  std::vector<std::string> rules;
  const auto mid = midpoint_thresholds(h, class_peaks(h, t), t, &rules);
  for (std::size_t i = 0; i < mid.size(); ++i) {
    // Wherever it lands, a threshold sits in a gap, never on an occupied level.
    CHECK(levels[static_cast<std::size_t>(std::floor(mid[i]))] == 0);
    CHECK(std::fmod(mid[i], 6.0) == Approx(3.5).margin(1e-9));
  }
  // A shift by one level moves to the neighbouring gap: 6 greys.
  CHECK(shift_by_levels(h, t[0], 1) - t[0] == Approx(6.0));
  CHECK(shift_by_levels(h, t[0], -1) - t[0] == Approx(-6.0));
}

TEST_CASE("imaging: the robust grey range clips hot and dead pixels and keeps a 12-bit scan's own levels", "[imaging]") {
  std::vector<std::uint64_t> levels(65536, 0);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(1800, 400);
  for (int i = 0; i < 200000; ++i) ++levels[static_cast<std::size_t>(std::clamp(std::lround(g(rng)), 0L, 4095L))];
  levels[65535] = 10;  // saturated
  levels[0] += 7;      // dead
  const GreyRange r = robust_range(levels);
  CHECK(r.clipped_high == 10);
  CHECK(r.hi < 5000);
  CHECK(level_bin_width(r) == 1.0);
  CHECK(r.levels > 2000);
}

TEST_CASE("imaging: stacks sort naturally, read MetaImage and raw, and refuse bad input by name", "[imaging]") {
  const auto dir = fresh_dir("imaging_stacks");
  PhantomOptions o = small_phantom();
  o.depth = 3;
  o.width = o.height = 20;
  write_phantom({}, o, dir / "ok");
  // Natural order: slice_2 before slice_10.
  std::filesystem::create_directories(dir / "nat");
  std::filesystem::copy_file(dir / "ok" / "slice_0000.tif", dir / "nat" / "s10.tif");
  std::filesystem::copy_file(dir / "ok" / "slice_0001.tif", dir / "nat" / "s2.tif");
  const auto nat = SliceStack::open(dir / "nat");
  CHECK_THAT(nat.slice_name(0), Contains("s2.tif"));
  CHECK_THAT(nat.slice_name(1), Contains("s10.tif"));

  CHECK_THAT(open_error(dir / "missing"), Contains("no such file"));
  std::filesystem::create_directories(dir / "empty");
  CHECK_THAT(open_error(dir / "empty"), Contains("no slice images"));
  write_file_atomically(dir / "ok" / "notes.tif.txt", "x");
  write_file_atomically(dir / "ok" / "slice_9999.tif", "this is not a TIFF");
  CHECK_THAT(open_error(dir / "ok", {.glob = "slice_*", .voxel_m = {}}), Contains("notes") || Contains("slice_9999"));
  CHECK_THAT(open_error(dir / "ok", {.glob = "slice_*.tif", .voxel_m = {}}), Contains("slice_9999.tif") && Contains("cannot be read"));
  std::filesystem::remove(dir / "ok" / "slice_9999.tif");
  // A slice of another size.
  PhantomOptions big = o;
  big.width = 24;
  write_phantom({}, big, dir / "big");
  std::filesystem::copy_file(dir / "big" / "slice_0000.tif", dir / "ok" / "slice_0003.tif");
  CHECK_THAT(open_error(dir / "ok", {.glob = "slice_*.tif", .voxel_m = {}}), Contains("slice_0003.tif") && Contains("24x20") && Contains("one size"));
  const auto ok = SliceStack::open(dir / "ok", {.glob = "slice_*.tif", .last = 2, .voxel_m = {}});
  CHECK(ok.depth() == 3);
  CHECK_THAT([&] {
    try {
      ok.require_voxel_m("the air-void height profile");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  }(), Contains("--voxel"));

  // MetaImage with a raw file: 4 x 3 x 2, 16-bit little endian, spacing 0.1 mm.
  std::string raw;
  for (int i = 0; i < 24; ++i) {
    raw.push_back(static_cast<char>((i * 1000) & 0xff));
    raw.push_back(static_cast<char>((i * 1000) >> 8));
  }
  write_file_atomically(dir / "v.raw", raw);
  write_file_atomically(dir / "v.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_USHORT\n"
                                       "ElementSpacing = 0.1 0.1 0.1\nElementDataFile = v.raw\n");
  const auto mhd = SliceStack::open(dir / "v.mhd");
  CHECK(mhd.depth() == 2);
  CHECK(mhd.bits() == 16);
  CHECK(mhd.voxel_m().value() == Approx(1e-4));
  CHECK(mhd.read(1).at(3, 2) == 23000);
  StackOptions ro;
  ro.raw_width = 4;
  ro.raw_height = 3;
  ro.raw_depth = 3;
  CHECK_THAT(open_error(dir / "v.raw", ro), Contains("bytes") && Contains("need"));
  ro.raw_depth = 2;
  CHECK(SliceStack::open(dir / "v.raw", ro).read(0).at(1, 0) == 1000);
  CHECK_THAT(open_error(dir / "v.raw"), Contains("--raw-size"));
  // The phantom refuses impossible spheres.
  CHECK_THROWS_WITH(write_phantom({{0, 0, 0, -1e-3, 0, {}}}, o, dir / "bad"), Contains("radii must be positive"));
}

TEST_CASE("grains: the exact distance transform matches brute force", "[imaging][grains]") {
  const int nx = 9, ny = 7, nz = 5;
  std::mt19937_64 rng(4);
  std::vector<std::uint8_t> mask(nx * ny * nz);
  for (auto& m : mask) m = rng() % 4 != 0;
  const auto d = squared_distance_3d(mask, nx, ny, nz);
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        double best = 1e30;
        for (int k = 0; k < nz; ++k)
          for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
              if (!mask[(k * ny + j) * nx + i]) best = std::min(best, double((x - i) * (x - i) + (y - j) * (y - j) + (z - k) * (z - k)));
        REQUIRE(d[(z * ny + y) * nx + x] == Approx(best));
      }
    }
  }
}

TEST_CASE("grains: touching grains are split, counts within 5 %, volumes within 10 %", "[imaging][grains]") {
  const auto dir = fresh_dir("imaging_grains");
  PhantomOptions o = small_phantom();
  o.depth = 48;
  const double h = o.voxel_m;
  const double c = 0.5 * o.width * h;
  // Bare aggregate spheres of 10-18 voxels across, apart or touching (in pairs along x), none cut.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<PhantomSphere> spheres;
  int tries = 0;
  while (spheres.size() < 40 && ++tries < 20000) {
    const double r = (5.0 + 4.0 * u(rng)) * h;
    const double x = c + (2 * u(rng) - 1) * (o.core_radius_m - r - 2 * h), y = c + (2 * u(rng) - 1) * (o.core_radius_m - r - 2 * h);
    const double z = r + 2 * h + u(rng) * (o.depth * h - 2 * r - 4 * h);
    if (std::hypot(x - c, y - c) > o.core_radius_m - r - 2 * h) continue;
    bool free = true;
    for (const auto& s : spheres) free = free && std::hypot(s.x_m - x, s.y_m - y, s.z_m - z) > s.radius_m + r + (spheres.size() % 3 == 0 ? 0.0 : 2 * h);
    // Every third sphere may touch its neighbour (no gap); the others keep two voxels apart.
    if (free) spheres.push_back({x, y, z, r, r, {}});
  }
  REQUIRE(spheres.size() >= 30);
  write_phantom(spheres, o, dir);
  const auto stack = SliceStack::open(dir, {.glob = "*.tif", .voxel_m = {}});
  SegmentOptions so = known_core();
  so.method = ThresholdMethod::otsu2;
  so.envelope = EnvelopeMode::off;  // grains in air: the air is the specimen's void here
  const VoidProfile p = segment_stack(stack, so);
  const GrainLabels g = label_grains(stack, p, so);
  CHECK(std::abs(static_cast<double>(g.grains.size()) - static_cast<double>(spheres.size())) <= 0.05 * spheres.size());
  int matched = 0;
  for (const auto& s : spheres) {
    const int x = static_cast<int>(s.x_m / h), y = static_cast<int>(s.y_m / h), z = static_cast<int>(s.z_m / h);
    const auto l = g.at(x, y, z);
    REQUIRE(l > 0);
    const Grain& gr = g.grains[static_cast<std::size_t>(l - 1)];
    const double exact = 4.0 / 3.0 * M_PI * std::pow(s.radius_m / h, 3);
    CHECK(static_cast<double>(gr.voxels) == Approx(exact).epsilon(0.10));
    CHECK(gr.equivalent_diameter_px == Approx(2 * s.radius_m / h).epsilon(0.05));
    CHECK(gr.axis_lengths_px[0] / gr.axis_lengths_px[2] < 1.2);  // a sphere: equal axes
    ++matched;
  }
  CHECK(matched == static_cast<int>(spheres.size()));
  // Without the watershed, touching grains merge.
  GrainOptions plain;
  plain.split = false;
  CHECK(label_grains(stack, p, so, plain).grains.size() < g.grains.size());
  // The memory limit is stated and enforced.
  GrainOptions tight;
  tight.max_bytes = 1000;
  CHECK_THROWS_WITH(label_grains(stack, p, so, tight), Contains("GiB") && Contains("--first/--last"));
  write_labels_vti(g, h, dir / "labels.vti");
  CHECK(std::filesystem::file_size(dir / "labels.vti") > 100);
}

TEST_CASE("imaging: vertical and radial intensity drift are found and corrected before the thresholds", "[imaging][drift]") {
  const auto dir = fresh_dir("imaging_drift");
  PhantomOptions o = small_phantom();
  o.vertical_drift = 0.3;   // grey x 0.85 at the bottom to x 1.15 at the top
  o.beam_hardening = 0.15;  // x 1.15 at the rim
  const double c = 0.5 * o.width * o.voxel_m;
  const PhantomTruth truth = write_phantom(random_spheres(300, 11, c, c, o.core_radius_m, o.depth * o.voxel_m), o, dir);
  const auto stack = SliceStack::open(dir, {.glob = "*.tif", .voxel_m = {}});
  SegmentOptions so = known_core();
  auto worst = [&](const VoidProfile& p) {
    double w = 0.0;
    for (std::size_t k = 0; k < truth.void_fraction.size(); ++k) w = std::max(w, std::abs(p.slices[k].void_fraction - truth.void_fraction[k]));
    return w;
  };
  const VoidProfile raw = segment_stack(stack, so);
  CHECK(worst(raw) > 0.02);  // visibly wrong without the correction
  so.correct_vertical_drift = true;
  so.correct_radial_drift = true;
  const VoidProfile fixed = segment_stack(stack, so);
  CHECK(worst(fixed) < 0.01);
  CHECK(std::abs(fixed.total_void - truth.total_void) < 0.005);
  // The drift found: the solid peak rises along the height by about the imposed 30 %.
  REQUIRE(fixed.drift.slice_solid_fit.size() == 40);
  CHECK(fixed.drift.slice_solid_fit.back() / fixed.drift.slice_solid_fit.front() == Approx(1.15 / 0.85).epsilon(0.06));
  CHECK(fixed.drift.ring_solid_fit.back() > fixed.drift.ring_solid_fit.front());
}

TEST_CASE("imaging: voids in 3D split into a percolating channel and an isolated pore", "[imaging][grains]") {
  const auto dir = fresh_dir("imaging_voids3d");
  const int n = 20, depth = 10;
  std::string raw(static_cast<std::size_t>(n * n * depth), static_cast<char>(200));
  auto set = [&](int x, int y, int z) { raw[static_cast<std::size_t>((z * n + y) * n + x)] = static_cast<char>(40); };
  for (int z = 0; z < depth; ++z)
    for (int y = 5; y < 8; ++y)
      for (int x = 5; x < 8; ++x) set(x, y, z);  // a 3 x 3 channel through the height
  for (int z = 4; z < 7; ++z)
    for (int y = 13; y < 16; ++y)
      for (int x = 13; x < 16; ++x) set(x, y, z);  // a closed 3 x 3 x 3 pore
  write_file_atomically(dir / "v.raw", raw);
  write_file_atomically(dir / "v.mhd", "NDims = 3\nDimSize = 20 20 10\nElementType = MET_UCHAR\nElementSpacing = 0.1 0.1 0.1\nElementDataFile = v.raw\n");
  const auto stack = SliceStack::open(dir / "v.mhd");
  SegmentOptions so;
  so.core = CoreMode::none;
  so.trim_ends = false;
  so.method = ThresholdMethod::otsu2;
  const VoidProfile p = segment_stack(stack, so);
  const VoidConnectivity v = void_connectivity(stack, p, so);
  REQUIRE(v.clusters.size() == 2);
  CHECK(v.void_voxels == 90 + 27);
  CHECK(v.percolating_voxels == 90);
  CHECK(v.isolated_voxels == 27);
  CHECK(v.clusters[0].percolates);
  CHECK_FALSE(v.clusters[1].touches_end);
  CHECK(v.clusters[1].equivalent_diameter_px == Approx(std::cbrt(6.0 * 27 / M_PI)));
}

TEST_CASE("imaging: a sentinel value and a mask file keep voxels outside the specimen out of the voids", "[imaging]") {
  const auto dir = fresh_dir("imaging_sentinel");
  // 20 x 20 x 4: the left half is the export's sentinel 255; the right half alternates void and solid rows.
  const int n = 20, depth = 4;
  std::string raw;
  for (int z = 0; z < depth; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) raw.push_back(static_cast<char>(x < 10 ? 255 : (y % 2 ? 40 : 160)));
  write_file_atomically(dir / "v.raw", raw);
  write_file_atomically(dir / "v.mhd", "NDims = 3\nDimSize = 20 20 4\nElementType = MET_UCHAR\nElementDataFile = v.raw\n");
  const auto stack = SliceStack::open(dir / "v.mhd");
  SegmentOptions so;
  so.core = CoreMode::none;
  so.trim_ends = false;
  so.method = ThresholdMethod::manual;
  so.thresholds = {100.0};
  CHECK(segment_stack(stack, so).total_void == Approx(0.25));  // the sentinel counts as solid
  so.sentinel = 255.0;
  const VoidProfile s = segment_stack(stack, so);
  CHECK(s.total_void == Approx(0.5));
  CHECK(s.slices[0].core_pixels == 200);
  // The same by a mask file (an ASCII PGM: the right half is the specimen).
  std::string pgm = "P2\n20 20\n255\n";
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) pgm += x < 10 ? "0 " : "255 ";
  write_file_atomically(dir / "mask.pgm", pgm);
  so.sentinel.reset();
  so.mask_file = dir / "mask.pgm";
  CHECK(segment_stack(stack, so).total_void == Approx(0.5));
  write_file_atomically(dir / "small.pgm", "P2\n4 4\n255\n" + std::string(16 * 2, ' '));
  so.mask_file = dir / "small.pgm";
  CHECK_THROWS_WITH(segment_stack(stack, so), Contains("small.pgm"));
}

TEST_CASE("imaging: a single-slice stack segments, and a stack of one grey is refused by name", "[imaging][stability]") {
  const auto dir = fresh_dir("imaging_one_slice");
  PhantomOptions o = small_phantom();
  o.depth = 1;
  const double c = 0.5 * o.width * o.voxel_m;
  const PhantomTruth truth = write_phantom(random_spheres(200, 5, c, c, o.core_radius_m, o.voxel_m), o, dir);
  const VoidProfile p = segment_stack(SliceStack::open(dir, {.glob = "*.tif", .voxel_m = {}}), known_core());
  REQUIRE(p.slices.size() == 1);
  CHECK(std::abs(p.total_void - truth.total_void) < 0.02);
  // No grains at all and no noise: one grey inside the specimen.
  const auto flat = fresh_dir("imaging_one_grey");
  o.depth = 3;
  o.noise_grey = 0;
  o.blur_px = 0;
  write_phantom({}, o, flat);
  CHECK_THROWS_WITH(segment_stack(SliceStack::open(flat, {.glob = "*.tif", .voxel_m = {}}), known_core()),
                    Contains("imaging_one_grey") && Contains("1 grey level") && Contains("no phases"));
}

namespace {

// The small phantom with `change` applied, written and segmented with `so`: the worst per-slice
// error against the truth over the kept slices, and the profile.
struct PhantomRun {
  VoidProfile profile;
  PhantomTruth truth;
  double worst = 0.0, mean_error = 0.0;
};

template <class Change>
PhantomRun run_phantom(const std::string& name, Change&& change, const SegmentOptions& so, std::uint64_t seed = 11) {
  const auto dir = fresh_dir(name);
  PhantomOptions o = small_phantom();
  change(o);
  const double c = 0.5 * o.width * o.voxel_m;
  PhantomRun r;
  r.truth = write_phantom(random_spheres(300, seed, c, c, o.core_radius_m, o.depth * o.voxel_m), o, dir);
  r.profile = segment_stack(SliceStack::open(dir, {.glob = "*.tif", .voxel_m = {}}), so);
  double tv = 0, tn = 0;
  for (const auto& s : r.profile.slices) {
    r.worst = std::max(r.worst, std::abs(s.void_fraction - r.truth.void_fraction[static_cast<std::size_t>(s.index)]));
    tv += r.truth.void_fraction[static_cast<std::size_t>(s.index)] * s.core_pixels;
    tn += s.core_pixels;
  }
  r.mean_error = std::abs(r.profile.total_void - tv / tn);
  return r;
}

}  // namespace

TEST_CASE("imaging: greys quantised in steps of 6 are segmented within 1 point per slice, the refinement no worse than Otsu", "[imaging]") {
  auto six = [](PhantomOptions& o) { o.grey_step = 6; };
  SegmentOptions so = known_core();
  const PhantomRun refined = run_phantom("imaging_q6", six, so);
  so.midpoint = false;
  const PhantomRun otsu = run_phantom("imaging_q6", six, so);
  CHECK(refined.worst < 0.01);
  CHECK(refined.mean_error < 0.005);
  CHECK(refined.mean_error <= otsu.mean_error + 1e-4);
  CHECK(refined.profile.range.grey_step == 6.0);
  for (const double t : refined.profile.thresholds) CHECK(std::fmod(t, 6.0) == Approx(3.5));  // in the gaps
}

TEST_CASE("imaging: a 12-bit scan in 16-bit files with ten hot pixels a slice: the core is found, the hot pixels clipped, the voids right",
          "[imaging]") {
  auto twelve = [](PhantomOptions& o) {
    o.bits = 16;
    o.full_scale = 4095;
    o.hot_pixels = 10;
  };
  SegmentOptions found;  // the core found from the data
  found.trim_ends = false;
  const PhantomRun f = run_phantom("imaging_12bit_hot", twelve, found);
  CHECK(f.profile.core.cx == Approx(60.0).margin(1.5));
  CHECK(f.profile.core.r == Approx(54.0).margin(2.5));
  // The voids against the truth over the whole specimen: its circle given.
  const PhantomRun r = run_phantom("imaging_12bit_hot", twelve, known_core());
  CHECK(r.profile.range.clipped_high > 0);
  CHECK(r.profile.range.clipped_high >= 200);  // 10 a slice, 40 slices, 64 % of them inside the specimen
  CHECK(r.profile.range.hi < 65535);
  REQUIRE_FALSE(r.profile.warnings.empty());
  CHECK_THAT(r.profile.warnings.front(), Contains("clipped") && Contains("saturated"));
  CHECK(r.worst < 0.01);
  CHECK(r.mean_error < 0.005);
  // The thresholds sit on the scan's own grey resolution (one grey a bin), between the phases.
  CHECK(r.profile.thresholds[0] > 40 * 4095 / 255.0);
  CHECK(r.profile.thresholds[0] < 120 * 4095 / 255.0);
}

TEST_CASE("imaging: a vertical drift of 15 % on greys quantised in steps of 6 is corrected to within 1 point per slice", "[imaging][drift]") {
  auto drifting = [](PhantomOptions& o) {
    o.vertical_drift = 0.3;  // x 0.85 at the bottom to x 1.15 at the top
    o.grey_step = 6;
  };
  SegmentOptions so = known_core();
  const PhantomRun raw = run_phantom("imaging_drift_q6", drifting, so);
  CHECK(raw.worst > 0.02);
  so.correct_vertical_drift = true;
  const PhantomRun fixed = run_phantom("imaging_drift_q6", drifting, so);
  CHECK(fixed.worst < 0.01);
  CHECK(fixed.mean_error < 0.005);
  // The maps are smooth: no steps between neighbouring slices.
  const auto& g = fixed.profile.drift.slice_gain;
  for (std::size_t k = 1; k < g.size(); ++k) CHECK(std::abs(g[k] - g[k - 1]) < 0.02);
  CHECK(g.front() / g.back() == Approx(1.15 / 0.85).epsilon(0.04));
}

TEST_CASE("imaging: the air above a free surface is not void: it is found in 3D and the slices above are left out", "[imaging][envelope]") {
  auto surface = [](PhantomOptions& o) {
    o.depth = 48;
    o.surface_m = 30 * o.voxel_m;
    o.surface_amplitude_m = 3 * o.voxel_m;
  };
  SegmentOptions so = known_core();
  const PhantomRun r = run_phantom("imaging_surface", surface, so);
  CHECK(r.profile.open_faces[1]);   // the top is air
  CHECK_FALSE(r.profile.open_faces[0]);
  CHECK(r.profile.outer_air_voxels > 0);
  CHECK(r.profile.slices_low_cover >= 15);  // the 15 air slices above the surface's crests
  CHECK(r.worst < 0.01);
  CHECK(r.mean_error < 0.005);
  // The distance transforms' memory is asked for only once a face is open: a stack without open
  // faces segments under a limit that the free surface's envelope is refused under, by name.
  SegmentOptions tight = so;
  tight.max_bytes = 4u << 20;
  CHECK_NOTHROW(run_phantom("imaging_tight", [](PhantomOptions& o) { o.depth = 48; }, tight));
  CHECK_THROWS_WITH(run_phantom("imaging_surface", surface, tight), Contains("outer air") && Contains("--envelope off"));
  // Without the envelope the air above reads as void.
  so.envelope = EnvelopeMode::off;
  const PhantomRun off = run_phantom("imaging_surface", surface, so);
  CHECK(off.profile.total_void > r.profile.total_void + 0.1);
}

TEST_CASE("imaging: a core inside air: the found core leaves the air out; with no core the envelope finds the air around it", "[imaging][envelope]") {
  SegmentOptions found;  // the default: the core found from the data
  found.trim_ends = false;
  const PhantomRun r = run_phantom("imaging_core_in_air", [](PhantomOptions&) {}, found);
  CHECK(r.profile.core.r == Approx(54.0).margin(2.5));
  // No air is counted: the void inside the found circle equals the void inside the true centre's
  // circle of the same radius (the phantom's truth is over the whole cylinder, whose rim holds more
  // void: the wall effect of a random packing).
  SegmentOptions same = known_core();
  same.circle_r = r.profile.core.r;
  same.inset_px = found.inset_px;
  const PhantomRun s = run_phantom("imaging_core_in_air", [](PhantomOptions&) {}, same);
  CHECK(std::abs(r.profile.total_void - s.profile.total_void) < 0.005);
  for (std::size_t k = 0; k < s.profile.slices.size(); ++k) {
    CHECK(std::abs(r.profile.slices[k].void_fraction - s.profile.slices[k].void_fraction) < 0.01);
  }
  SegmentOptions none;
  none.core = CoreMode::none;
  none.trim_ends = false;
  const PhantomRun n = run_phantom("imaging_core_in_air", [](PhantomOptions&) {}, none);
  CHECK(n.profile.open_faces[2]);
  // The air outside the specimen's 54 px circle in a 120 px frame: 5 239 px a slice.
  const double air = (120.0 * 120.0 - M_PI * 54.0 * 54.0) * 40;
  CHECK(static_cast<double>(n.profile.outer_air_voxels) > 0.98 * air);
  // The rolling ball also takes the pores open to the lateral surface (measured: 3-5 points on this
  // small phantom, whose rim is 4 % of its section): the documented cost of --core none here.
  CHECK(n.worst < 0.06);
}

TEST_CASE("imaging: the uncertainty band holds every variant it names, none twice, all on the reported profile's voxels", "[imaging]") {
  const auto dir = fresh_dir("imaging_band");
  PhantomOptions o = small_phantom();
  o.depth = 12;
  o.grey_step = 6;
  const double c = 0.5 * o.width * o.voxel_m;
  write_phantom(random_spheres(120, 2, c, c, o.core_radius_m, o.depth * o.voxel_m), o, dir);
  const auto stack = SliceStack::open(dir, {.glob = "*.tif", .voxel_m = {}});
  SegmentOptions so = known_core();
  so.trim_ends = true;
  const VoidProfile p = segment_stack(stack, so);
  const ProfileBand b = uncertainty_band(stack, so, p);
  CHECK(b.variants.size() >= 10);
  CHECK(b.contains(p.binned_void));
  std::set<std::string> keys;
  for (const auto& v : b.variants) {
    CHECK(b.contains(v.binned));
    keys.insert(fmt::format("{}|{}|{}", v.denoise, v.inset_px, fmt::join(v.thresholds, ",")));
  }
  CHECK(keys.size() == b.variants.size());
  // The shifted variants move by at least one grey step (6).
  for (const auto& v : b.variants) {
    if (v.shift_levels == 0) continue;
    const auto same = std::find_if(b.variants.begin(), b.variants.end(), [&](const auto& u) {
      return u.shift_levels == 0 && u.method == v.method && u.denoise == v.denoise && u.inset_px == v.inset_px;
    });
    if (same != b.variants.end()) CHECK(std::abs(v.thresholds[0] - same->thresholds[0]) >= 6.0 - 1e-9);
  }
}

TEST_CASE("imaging: a 3D mask stack keeps only its nonzero voxels in the specimen", "[imaging]") {
  const auto dir = fresh_dir("imaging_mask3d");
  const int n = 20, depth = 4;
  std::string raw, mask;
  for (int z = 0; z < depth; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        raw.push_back(static_cast<char>(y % 2 ? 40 : 160));
        // The mask keeps the lower half of the first two slices and all of the last two.
        mask.push_back(static_cast<char>(z >= 2 || y < 10 ? 1 : 0));
      }
  write_file_atomically(dir / "v.raw", raw);
  write_file_atomically(dir / "v.mhd", "NDims = 3\nDimSize = 20 20 4\nElementType = MET_UCHAR\nElementDataFile = v.raw\n");
  write_file_atomically(dir / "m.raw", mask);
  write_file_atomically(dir / "m.mhd", "NDims = 3\nDimSize = 20 20 4\nElementType = MET_UCHAR\nElementDataFile = m.raw\n");
  SegmentOptions so;
  so.core = CoreMode::none;
  so.trim_ends = false;
  so.min_cover = 0.0;
  so.method = ThresholdMethod::manual;
  so.thresholds = {100.0};
  so.mask_file = dir / "m.mhd";
  const VoidProfile p = segment_stack(SliceStack::open(dir / "v.mhd"), so);
  CHECK(p.slices[0].core_pixels == 200);
  CHECK(p.slices[3].core_pixels == 400);
  CHECK(p.total_void == Approx(0.5));
  write_file_atomically(dir / "s.raw", mask.substr(0, 1200));
  write_file_atomically(dir / "s.mhd", "NDims = 3\nDimSize = 20 20 3\nElementType = MET_UCHAR\nElementDataFile = s.raw\n");
  so.mask_file = dir / "s.mhd";
  CHECK_THROWS_WITH(segment_stack(SliceStack::open(dir / "v.mhd"), so), Contains("s.mhd") && Contains("20x20x3"));
}

TEST_CASE("imaging: a DICOM series is read in position order with its spacing and rescale to HU", "[imaging][dicom]") {
  const auto dir = fresh_dir("imaging_dicom");
  const int w = 24, h = 20, n = 6;
  // Signed CT numbers: air -1000 HU, a solid 1500 HU disc; stored = (HU - intercept) / slope.
  const double slope = 0.5, intercept = -1024.0;
  std::vector<std::vector<std::int16_t>> slices;
  for (int k = 0; k < n; ++k) {
    std::vector<std::int16_t> s(static_cast<std::size_t>(w * h));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double hu = (x - 12) * (x - 12) + (y - 10) * (y - 10) < 36 + 4 * k ? 1500.0 : -1000.0;
        s[static_cast<std::size_t>(y * w + x)] = static_cast<std::int16_t>(std::lround((hu - intercept) / slope));
      }
    slices.push_back(s);
  }
  // File names in the reverse order of the positions: the positions must decide.
  write_dicom_series(dir, slices, w, h, 0.2, slope, intercept, true);
  const auto stack = SliceStack::open(dir);
  REQUIRE(stack.depth() == n);
  CHECK(stack.width() == w);
  CHECK(stack.bits() == 16);
  CHECK(stack.voxel_m().value() == Approx(0.2e-3));
  REQUIRE(stack.rescale().has_value());
  const Rescale r = *stack.rescale();
  CHECK(r.unit == "HU");
  auto hu = [&](int k, int x, int y) { return r.slope * stack.read(k).at(x, y) + r.intercept; };
  CHECK(hu(0, 0, 0) == Approx(-1000.0));
  CHECK(hu(0, 12, 10) == Approx(1500.0));
  // The disc grows with the position: slice 5 is the last written, named IM0000.dcm.
  long solid0 = 0, solid5 = 0;
  for (const auto v : stack.read(0).pixels) solid0 += r.slope * v + r.intercept > 0;
  for (const auto v : stack.read(5).pixels) solid5 += r.slope * v + r.intercept > 0;
  CHECK(solid5 > solid0);
  CHECK_THAT(stack.slice_name(5), Contains("IM0000.dcm"));
  // A file of another series' size is refused by name.
  write_dicom_series(dir / "other", {std::vector<std::int16_t>(static_cast<std::size_t>(10 * 10), 0)}, 10, 10, 0.2, 1.0, 0.0);
  std::filesystem::copy_file(dir / "other" / "IM0000.dcm", dir / "odd.dcm");
  CHECK_THAT(open_error(dir), Contains("odd.dcm") && (Contains("series") || Contains("size")));
  std::filesystem::remove(dir / "odd.dcm");
  // Corrupt slices are named.
  write_file_atomically(dir / "bad.dcm", std::string(200, 'x'));
  CHECK_THAT(open_error(dir), Contains("bad.dcm"));
}
