// Compaction devices (issue 7): the gyrating mould, the floating and rolling drum, the air voids of a
// packing, the speed-up settings, and end-to-end runs of the small gyratory and roller scenes.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "scene_run.h"
#include "temp_dir.h"

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/csv_table.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/paper_tables.h"
#include "dem/binary_io.h"
#include "dem/packing_voids.h"
#include "dem/roller.h"
#include "dem/sample_sizes.h"
#include "dem/scene.h"
#include "dem/simulation.h"
#include "dem/vtk_output.h"
#include "dem/walls.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using Catch::Matchers::Contains;
using pavetwin::test::fresh_dir;

namespace {

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}

std::string bundled(const std::string& name) { return read_file(paper::data_dir() / "scenes" / name); }

std::string scene_error(const std::string& text) { return test::scene_error(text, (paper::data_dir() / "scenes" / "x.yaml").string()); }

}  // namespace

TEST_CASE("gyration: the mould's axis keeps its tilt, turns once per period and the mould does not spin", "[compaction]") {
  Wall w;
  w.shape = WallShape::cylinder;
  w.radius_m = 0.075;
  w.gyrating = true;
  w.gyration_tilt_rad = 0.82 * std::numbers::pi / 180.0;
  w.gyration_rate_rad_s = std::numbers::pi;  // 30 rpm
  const double dt = 1e-4;
  for (int i = 0; i < 5000; ++i) {  // a quarter of the 2 s period
    advance_wall(w, dt);
    REQUIRE(std::acos(w.axis.dot(Vec3::UnitZ())) == Approx(w.gyration_tilt_rad).epsilon(1e-9));
  }
  // Tilt direction turned from +x to +y.
  CHECK(w.axis.x() == Approx(0.0).margin(1e-9));
  CHECK(w.axis.y() == Approx(std::sin(w.gyration_tilt_rad)).epsilon(1e-9));
  // omega = rate (up - axis): the axis moves as d(axis)/dt = omega x axis, and there is no spin about it.
  CHECK(w.omega.dot(w.axis) == Approx(w.gyration_rate_rad_s * (std::cos(w.gyration_tilt_rad) - 1.0)).margin(1e-12));
  const Vec3 up = Vec3::UnitZ();
  const Vec3 dadt = w.gyration_rate_rad_s * up.cross(w.axis);
  CHECK((w.omega.cross(w.axis) - dadt).norm() < 1e-12);
}

TEST_CASE("drum: floating under a load falls at load / mass, ends and rims push spheres beside it", "[compaction]") {
  Wall drum;
  drum.shape = WallShape::drum;
  drum.radius_m = 0.61;
  drum.half_length_m = 0.1;
  drum.axis = Vec3::UnitY();
  drum.floating = true;
  drum.float_mass_kg = 100.0;
  drum.float_load_N = 981.0;
  for (int i = 0; i < 1000; ++i) advance_wall(drum, 1e-4);
  CHECK(drum.velocity.z() == Approx(-9.81 * 0.1).epsilon(1e-12));
  CHECK(drum.point.z() == Approx(-0.5 * 9.81 * 0.01).epsilon(2e-3));

  Wall d2 = drum;
  d2.point = Vec3::Zero();
  WallTouch t;
  // Beside the flat end, inside the radius: pushed along the axis.
  REQUIRE(touch_wall(d2, Vec3(0.0, 0.103, -0.3), 0.005, 0.0, t));
  CHECK(t.overlap_m == Approx(0.002));
  CHECK(t.normal.y() == Approx(-1.0));
  // Past the rim (beyond the end and outside the radius): pushed away from the rim circle.
  const Vec3 rim(0.0, 0.1, -0.61);
  const Vec3 x = rim + 0.004 * Vec3(0.0, 1.0, -1.0).normalized();
  REQUIRE(touch_wall(d2, x, 0.005, 0.0, t));
  CHECK(t.overlap_m == Approx(0.001));
  CHECK((t.point - rim).norm() < 1e-12);
  // A mould (cylinder) is open at its ends.
  Wall mould = d2;
  mould.shape = WallShape::cylinder;
  CHECK_FALSE(touch_wall(mould, Vec3(0.0, 0.103, -0.3), 0.005, 0.0, t));
}

TEST_CASE("voids: voxel union of spheres converges to the exact volume, overlaps counted once", "[compaction]") {
  Particles p;
  p.add(Vec3(0.0, 0.0, 0.0), 0.01, 2650.0, 0);
  VoidGrid g;
  g.min = Vec3(-0.02, -0.02, -0.02);
  g.max = Vec3(0.02, 0.02, 0.02);
  const double exact = 4.0 / 3.0 * std::numbers::pi * 1e-6;
  double last_error = 1.0;
  for (double voxel : {2e-3, 1e-3, 0.25e-3}) {
    g.voxel_m = voxel;
    const VoidCells c = void_cells(p, g);
    const double err = std::abs(c.solid_m3[0] - exact) / exact;
    CHECK(err < last_error + 1e-3);
    last_error = err;
  }
  CHECK(last_error < 2e-3);
  // Two coincident spheres are one volume.
  p.add(Vec3(0.0, 0.0, 0.0), 0.01, 2650.0, 0);
  CHECK(void_cells(p, g).solid_m3[0] == Approx(exact).epsilon(2e-3));
  // Cells: the sphere's halves in two slices; a cylinder region of radius 20 mm.
  g.nz = 2;
  g.cylinder_radius_m = 0.02;
  const VoidCells halves = void_cells(p, g);
  CHECK(halves.solid_m3[0] == Approx(exact / 2).epsilon(3e-3));
  CHECK(halves.region_m3[0] == Approx(std::numbers::pi * 4e-4 * 0.02).epsilon(3e-3));
  CHECK_THROWS_AS(void_cells(p, VoidGrid{Vec3::Zero(), Vec3::Zero()}), InputError);
}

TEST_CASE("voids: below the surface, a simple cubic lattice gives the analytic 1 - 4n / (6n - 1)", "[compaction]") {
  // n layers of a simple cubic lattice of spheres of radius r on the floor, in a box 1.5 times as
  // high: each column of the region below the surface ends on the top sphere's cap, so per lattice
  // cell the region is pi r^2 (2n - 1) r + (2/3) pi r^3 (the cap) and the solid n (4/3) pi r^3;
  // the corners of a cell, under no sphere, hold no region at all. Whole box: 1 - n (4/3) pi r^3 / (4 r^2 3 n r).
  const double r = 5e-3;
  const int n = 2;
  Particles p;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) p.add(Vec3((2 * i - 3) * r, (2 * j - 3) * r, (2 * k + 1) * r), r, 2650.0, 0);
    }
  }
  VoidGrid g;
  g.min = Vec3(-8 * r / 2, -8 * r / 2, 0.0);
  g.max = Vec3(8 * r / 2, 8 * r / 2, 3.0 * n * r);
  g.nz = 3;
  const double below = 1.0 - 4.0 * n / (6.0 * n - 1.0), whole = 1.0 - std::numbers::pi / 9.0;
  for (const auto& [voxel, tolerance] : {std::pair{0.05 * r, 5e-3}, std::pair{0.025 * r, 1.5e-3}}) {
    g.voxel_m = voxel;
    const VoidCells c = void_cells(p, g);
    INFO("voxel " << voxel);
    CHECK(c.below_surface.total_air_void() == Approx(below).margin(tolerance));
    CHECK(c.total_air_void() == Approx(whole).margin(tolerance));
    // The top slice lies above the lattice: in the box it is all air, below the surface it is empty.
    CHECK(c.air_void(2) == Approx(1.0));
    CHECK_FALSE(c.below_surface.measured(2));
    CHECK(c.below_surface.air_void(2) == 0.0);
  }
}

TEST_CASE("voids: a snapshot's spheres read back from its .vtp, and a file that is not one is named", "[compaction]") {
  const auto dir = fresh_dir("voids_vtp");
  Particles p;
  p.add(Vec3(0.01, -0.02, 0.03), 0.004, 2650.0, 0);
  p.add(Vec3(-0.01, 0.02, 0.05), 0.002, 2650.0, 0);
  write_particles_vtp(dir / "s.vtp", p);
  const Particles back = read_particles_vtp(dir / "s.vtp");
  REQUIRE(back.size() == 2);
  CHECK((back.x[1] - p.x[1]).norm() == 0.0);
  CHECK(back.radius[0] == p.radius[0]);
  std::ofstream(dir / "bad.vtp") << "not xml";
  CHECK_THROWS_WITH(read_particles_vtp(dir / "bad.vtp"), Catch::Contains("bad.vtp"));
  CHECK_THROWS_WITH(read_particles_vtp(dir / "none.vtp"), Catch::Contains("no such snapshot"));
}

TEST_CASE("sample: a fraction of Table 5 and a fines cut-off keep the coated volume", "[compaction]") {
  const auto tables = paper::load_tables(paper::data_dir() / "paper");
  SampleSpec full;
  const SampleSizes a = sample_sizes(table5_bands(tables.particles, Sample::lab), full);
  SampleSpec quarter;
  quarter.fraction = 0.25;
  quarter.fines_cutoff_m = 5.6e-3;
  const SampleSizes b = sample_sizes(table5_bands(tables.particles, Sample::lab), quarter);
  REQUIRE(b.bands.size() == 4);  // the 5.6-2.0 mm band went into the mortar
  CHECK(b.bands[1].diameters_m.size() == 26);   // 104 / 4
  CHECK(b.bands[0].diameters_m.size() == 1);    // 3 / 4 rounds to 1
  CHECK(b.coat_factor == Approx(std::cbrt(1.0 + (174.83 + 46.37) / (554.13 - 46.37))).epsilon(1e-3));
  // Coated volume per unit of kept count: the cut fines' volume is carried by the coats.
  double kept_share = 0.0;
  for (std::size_t k = 0; k < 4; ++k) kept_share += b.bands[k].table_volume_m3;
  CHECK(b.coated_volume_m3() == Approx(kept_share * std::pow(b.coat_factor, 3)).epsilon(1e-9));
  CHECK(a.bands.size() == 5);
  SampleSpec bad;
  bad.fines_cutoff_m = 0.03;
  CHECK_THROWS_WITH(sample_sizes(table5_bands(tables.particles, Sample::lab), bad), Contains("leaves no particle band"));
}

TEST_CASE("speed-up: stiffness, density and time compression are applied where the scene says", "[compaction]") {
  const std::string text = bundled("gyratory_small.yaml");
  const Scene sc = read_scene(config::Document::parse(text, (paper::data_dir() / "scenes" / "gyratory_small.yaml").string()));
  CHECK(sc.speedup.stiffness_scale == 0.01);
  CHECK(sc.model.materials()[0].youngs_modulus_Pa == Approx(52e9 * 0.01));
  CHECK(sc.model.materials()[0].density_kg_m3 == Approx(26500));
  CHECK(sc.model.materials()[1].youngs_modulus_Pa == Approx(200e9));  // steel is not listed
  CHECK(sc.options.gravity.z() == Approx(-0.981));                     // weights kept
  REQUIRE(sc.gyratory);
  CHECK(sc.gyratory->rate_rad_s == Approx(50 * std::numbers::pi));     // 30 rpm x 50
  CHECK(sc.gyratory->period_s() == Approx(0.04));
  CHECK(sc.stages[1].duration_s == Approx(5.0 / 50));                   // seat ram: 5 s compressed
  CHECK(sc.stages[0].settle->max_time_s == Approx(1.5));                // settling is not compressed
  // Viscosities / 50 (Table 2 at 150 C: eta1 = 530.09 MPa s).
  const EvcmParams& e = sc.model.law(0, 0).evcm;
  CHECK(e.mortar.eta1_Pa_s == Approx(530.09e6 / 50));
  CHECK(e.mortar.E1_Pa == Approx(15.12e6));
  CHECK_THAT(scene_error(replace(text, "materials: [aggregate]}", "materials: [granite]}")),
             Contains("speedup.materials") && Contains("granite"));
  CHECK_THAT(scene_error(replace(text, "gyrate: {gyrations: 60, stop_height: 55 mm}", "gyrate: {stop_height: 55 mm}")),
             Contains("gyrate.gyrations"));
  CHECK_THAT(scene_error(replace(text, "ram: ram,", "ram: mould,")), Contains("gyratory.ram") && Contains("plane"));
  CHECK_THAT(scene_error(replace(text, "time_compression: 50,", "time_compression: -5,")), Contains("speedup.time_compression"));
}

TEST_CASE("gyratory: the small scene holds 600 kPa per gyration, keeps every particle and compacts", "[compaction]") {
  const auto dir = fresh_dir("compaction_gyratory");
  std::string text = replace(bundled("gyratory_small.yaml"), "gyrate: {gyrations: 60, stop_height: 55 mm}",
                             "gyrate: {gyrations: 8, stop_height: 40 mm}");
  const auto doc = config::Document::parse(text, (paper::data_dir() / "scenes" / "gyratory_small.yaml").string());
  const Scene sc = read_scene(doc);
  RunOptions ro;
  ro.progress = false;
  ro.output_folder = dir;
  const RunSummary s = run_scene(sc, doc, ro);
  REQUIRE(s.gyrations.size() == 8);
  CHECK_FALSE(s.stop_height_reached);
  for (const auto& g : s.gyrations) CHECK(g.mean_pressure_Pa == Approx(600e3).epsilon(0.02));
  for (std::size_t k = 1; k < s.gyrations.size(); ++k) CHECK(s.gyrations[k].height_m <= s.gyrations[k - 1].height_m + 2e-5);
  CHECK(s.gyrations.back().height_m < s.gyrations.front().height_m - 0.5e-3);
  CHECK(s.inertial_number < kQuasiStaticInertialNumber);
  for (const auto& g : s.gyrations) CHECK(g.escaped == 0);
  CHECK(CsvTable::load(dir / "gyrations.csv").rows() == 8);
  CHECK(std::filesystem::exists(dir / "particles.pvd"));
  CHECK(read_file(dir / "gyrations.csv").find("stiffness x 0.01") != std::string::npos);
}

namespace {

// A tiny gyratory compactor (tests/fixtures/tiny_gyratory.yaml): 60 spheres in a 40 mm mould,
// fast gyrations under 50 kPa; `gyrate` replaces its gyrate stage's settings.
std::string tiny_gyratory(const std::string& gyrate) {
  return replace(read_file(std::filesystem::path(PAVETWIN_TEST_FIXTURES_DIR) / "tiny_gyratory.yaml"), "{gyrations: 3}", gyrate);
}


}  // namespace

TEST_CASE("gyratory: it stops at the stop height, and a killed run resumes to the same gyrations", "[compaction]") {
  const auto dir = fresh_dir("compaction_tiny");
  const RunSummary full = test::run_scene_text(tiny_gyratory("{gyrations: 3}"), dir);
  REQUIRE(full.gyrations.size() == 3);
  const std::string table = read_file(dir / "out" / "gyrations.csv");

  // Killed part-way through the second gyration, then resumed: the same table, bit for bit.
  const auto dir2 = fresh_dir("compaction_tiny_resume");
  const long long kill_at = static_cast<long long>(std::llround((full.gyrations[0].time_s + 0.5 * 0.02) / full.dt_s));
  const RunSummary part = test::run_scene_text(tiny_gyratory("{gyrations: 3}"), dir2, kill_at);
  CHECK_FALSE(part.finished);
  const RunSummary rest = test::run_scene_text(tiny_gyratory("{gyrations: 3}"), dir2, 0, true);
  CHECK(rest.resumed);
  CHECK(read_file(dir2 / "out" / "gyrations.csv") == table);

  // Told to stop above the height after the first gyration: one gyration, then done.
  const auto dir3 = fresh_dir("compaction_tiny_stop");
  const double h1 = full.gyrations[0].height_m;
  const RunSummary stop = test::run_scene_text(tiny_gyratory(fmt::format("{{gyrations: 3, stop_height: {} mm}}", h1 * 1e3 + 0.01)), dir3);
  REQUIRE(stop.gyrations.size() == 1);
  CHECK(stop.stop_height_reached);
}

TEST_CASE("roller: the drum carries its load, the rolled sectors densify most and the tracked particle sinks",
          "[compaction]") {
  const auto dir = fresh_dir("compaction_roller");
  const auto doc = config::Document::parse(bundled("roller_small.yaml"), (paper::data_dir() / "scenes" / "roller_small.yaml").string());
  const Scene sc = read_scene(doc);
  RunOptions ro;
  ro.progress = false;
  ro.output_folder = dir;
  const RunSummary s = run_scene(sc, doc, ro);
  REQUIRE(s.passes.size() == 3);  // pass 0 (loose) and two passes
  // Pass 2 rolls over the mat pass 1 left: its mean vertical contact force is the drum's load.
  // (Pass 1 starts at rest on the loose mat and sinks into it: recorded, not asserted.)
  CHECK(s.passes[2].mean_contact_force_N == Approx(1380.0).epsilon(0.02));
  // Sectors LL, CL, CR, RR: the middle two lie under the drum.
  auto sector_mean = [&](const PassRow& r, std::size_t j) {
    double sum = 0.0;
    for (int k = 0; k < sc.roller->slices; ++k) sum += r.cell_air_void[static_cast<std::size_t>(k) * 4 + j];
    return sum / sc.roller->slices;
  };
  std::array<double, 4> drop{};
  for (std::size_t j = 0; j < 4; ++j) drop[j] = sector_mean(s.passes[0], j) - sector_mean(s.passes[2], j);
  CHECK(std::min(drop[1], drop[2]) > std::max(drop[0], drop[3]));
  CHECK(s.passes[2].air_void < s.passes[0].air_void);
  // The tracked particle (nearest the given point at the start) goes down.
  CHECK(s.passes[1].tracked.z() < s.passes[0].tracked.z() - 1e-3);
  CHECK(s.passes[2].tracked.z() <= s.passes[1].tracked.z() + 1e-4);
  // Below the mat's surface: the air above the sunk surface left out, so less void than the fixed box.
  for (const PassRow& r : s.passes) CHECK(r.air_void_below_surface < r.air_void);
  CHECK(s.passes[2].air_void_below_surface < s.passes[0].air_void_below_surface);
  const CsvTable cells = CsvTable::load(dir / "sector_voids.csv");
  CHECK(cells.rows() == 3 * 9 * 4);
  CHECK(cells.has_column("air_void_below_surface"));
  // The 60 mm drum covers the middle two of the four 30 mm sectors.
  CHECK(sc.roller->under_drum == std::vector<bool>{false, true, true, false});
  CHECK(cells.text(0, "sector") == "LL");
  CHECK(cells.text(0, "under_drum") == "0");
  CHECK(cells.text(1, "under_drum") == "1");
  const CsvTable passes = CsvTable::load(dir / "passes.csv");
  REQUIRE(passes.rows() == 3);
  CHECK(passes.number(2, "air_void_below_surface", units::dims::none) == Approx(s.passes[2].air_void_below_surface).margin(1e-5));
}

TEST_CASE("roller: a checkpoint written before the below-surface measure restores, that measure left empty", "[compaction]") {
  // The recorder's bytes as they were: tracked id, direction, four sums, then per row its pass,
  // direction, five numbers, the tracked centre and the cell voids; nothing after the rows.
  BinaryWriter w;
  w.put<std::int64_t>(7);
  w.put(1);
  for (const double v : {1.0, 2.0, 3.0, 4.0}) w.put(v);
  w.put<std::uint64_t>(1);
  w.put(0);
  w.put(0);
  for (const double v : {0.0, 0.0, 0.7, 0.4, 423.15}) w.put(v);
  w.put(Vec3(0.0, 0.0, 0.08));
  w.put(std::vector<double>(36, 0.4));
  const auto dir = fresh_dir("roller_old_checkpoint");
  RollerRecorder old(RollerSpec{}, dir, "", false);
  old.restore(w.bytes());
  REQUIRE(old.rows().size() == 1);
  CHECK(old.rows()[0].air_void == 0.4);
  CHECK(std::isnan(old.rows()[0].air_void_below_surface));
  CHECK(old.rows()[0].cell_air_void_below_surface.size() == 36);
  // And today's bytes round-trip the measure.
  RollerRecorder again(RollerSpec{}, dir, "", false);
  again.restore(old.save());
  CHECK(std::isnan(again.rows()[0].air_void_below_surface));
  CHECK(again.save() == old.save());
}
