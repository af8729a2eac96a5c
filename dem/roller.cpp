// The roller device.
#include "dem/roller.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "dem/binary_io.h"
#include "dem/packing_voids.h"

namespace pavetwin::dem {
namespace dims = units::dims;
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A percentage for the tables; empty where not measured.
std::string percent_or_empty(double fraction) { return std::isnan(fraction) ? std::string() : fmt::format("{:.3f}", 100.0 * fraction); }
}  // namespace

RollerSpec read_roller(const config::Section& s, const std::vector<Wall>& walls, double rate_scale,
                       const Vec3& gravity) {
  RollerSpec r;
  const std::string name = s.string("drum");
  bool found = false;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    if (walls[i].name != name) continue;
    if (walls[i].shape != WallShape::drum) s.fail("drum", fmt::format("wall '{}' must be a drum", name));
    if (std::abs(walls[i].axis.y()) < 0.999) s.fail("drum", fmt::format("drum '{}' must have its axis along y (it rolls along x)", name));
    r.drum = i;
    found = true;
  }
  if (!found) s.fail("drum", fmt::format("no wall named '{}'", name));
  if (gravity.norm() <= 0.0 || std::abs(gravity.normalized().z()) < 0.999) s.fail("drum", "the roller needs gravity along -z");
  r.up = -gravity.normalized();
  r.speed_m_s = rate_scale * s.quantity_or("speed", dims::velocity, "1 m/s", config::Range::positive());
  r.load_N = s.quantity("load", dims::force, config::Range::positive());
  const double mass = s.quantity_or("mass", dims::mass, fmt::format("{} kg", r.load_N / gravity.norm()), config::Range::positive());
  // The drum is a wall, free of the time-step limit: its mass stays physical under density scaling,
  // so the load responds as the real drum's would.
  r.mass_kg = mass;
  r.travel_m = s.quantity("travel", dims::length, config::Range::positive());
  const config::Section mat = s.section("mat");
  const auto lo = mat.quantity_list("min", dims::length), hi = mat.quantity_list("max", dims::length);
  if (lo.size() != 3 || hi.size() != 3) mat.fail("min", "min and max need 3 components [x, y, z]");
  r.mat_min = Vec3(lo[0], lo[1], lo[2]);
  r.mat_max = Vec3(hi[0], hi[1], hi[2]);
  if (!((r.mat_max - r.mat_min).minCoeff() > 0.0)) mat.fail("max", "must exceed min in x, y and z");
  r.slices = static_cast<int>(s.integer_or("slices", 9, config::Range::closed(1, 1000)));
  if (s.has("sectors")) {
    r.sectors = s.string_list("sectors");
    if (r.sectors.empty()) s.fail("sectors", "needs at least one sector name");
  }
  const Wall& drum = walls[r.drum];
  const double width = (r.mat_max.y() - r.mat_min.y()) / static_cast<double>(r.sectors.size());
  for (std::size_t j = 0; j < r.sectors.size(); ++j) {
    const double lo = r.mat_min.y() + static_cast<double>(j) * width, hi = lo + width;
    const double covered = std::min(hi, drum.point.y() + drum.half_length_m) - std::max(lo, drum.point.y() - drum.half_length_m);
    r.under_drum.push_back(covered >= 0.5 * width);
  }
  r.voxel_m = s.quantity_or("voxel", dims::length, "1 mm", config::Range::positive());
  if (s.has("track")) {
    const auto t = s.quantity_list("track", dims::length);
    if (t.size() != 3) s.fail("track", "needs 3 components [x, y, z]");
    r.track_point = Vec3(t[0], t[1], t[2]);
  }
  return r;
}

RollerRecorder::RollerRecorder(RollerSpec spec, std::filesystem::path folder, std::string comment, bool writes)
    : spec_(std::move(spec)), folder_(std::move(folder)), comment_(std::move(comment)), writes_(writes) {}

PassRow RollerRecorder::measure(Engine& e, int pass, int direction, double temperature_K) const {
  const System& s = e.system();
  PassRow row;
  row.pass = pass;
  row.direction = direction;
  row.temperature_K = temperature_K;
  row.drum_height_m = s.walls()[spec_.drum].point.dot(spec_.up);
  if (tracked_id_ >= 0) row.tracked = e.particle(tracked_id_).x;
  VoidGrid g;
  g.min = spec_.mat_min;
  g.max = spec_.mat_max;
  g.nx = 1;
  g.ny = static_cast<int>(spec_.sectors.size());
  g.nz = spec_.slices;
  g.voxel_m = spec_.voxel_m;
  const VoidCells cells = void_cells(e.bed(), g);
  row.air_void = cells.total_air_void();
  row.air_void_below_surface = cells.below_surface.total_air_void();
  for (std::size_t c = 0; c < cells.solid_m3.size(); ++c) {
    row.cell_air_void.push_back(cells.air_void(c));
    row.cell_air_void_below_surface.push_back(cells.below_surface.air_void_or_nan(c));
  }
  return row;
}

void RollerRecorder::place_drum_on_mat(Engine& e) const {
  // Lower (or raise) the drum until its surface just meets the highest sphere under it, so the
  // first pass starts from rest on the loose mat instead of with a drop.
  Wall& drum = e.system().walls()[spec_.drum];
  const Particles& p = e.bed();
  for (int it = 0; it < 4; ++it) {
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 rel = p.x[i] - drum.point;
      const double axial = rel.dot(drum.axis);
      if (std::abs(axial) > drum.half_length_m || rel.dot(spec_.up) > 0.0) continue;
      gap = std::min(gap, (rel - axial * drum.axis).norm() - drum.radius_m - p.radius[i]);
    }
    if (!std::isfinite(gap)) return;
    drum.point -= gap * spec_.up;
  }
}

void RollerRecorder::start_pass(Engine& e, int direction, double temperature_K) {
  if (rows_.empty()) {
    if (spec_.track_point) {
      const Particles& p = e.bed();
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double d = (p.x[i] - *spec_.track_point).squaredNorm();
        if (d < best) {
          best = d;
          tracked_id_ = p.id[i];
        }
      }
    }
    place_drum_on_mat(e);
    rows_.push_back(measure(e, 0, 0, temperature_K));
    write_tables();
  }
  direction_ = direction;
  Wall& drum = e.system().walls()[spec_.drum];
  const Vec3 v = (direction * spec_.speed_m_s) * Vec3::UnitX();
  const double vertical = drum.floating ? drum.velocity.dot(spec_.up) : 0.0;
  drum.velocity = v + vertical * spec_.up;
  drum.omega = spec_.up.cross(v) / drum.radius_m;  // no slip at the drum's lowest line
  drum.floating = true;
  drum.float_axis = spec_.up;
  drum.float_mass_kg = spec_.mass_kg;
  drum.float_load_N = spec_.load_N;
  force_time_ = 0.0;
  time_ = 0.0;
  steady_force_time_ = 0.0;
  steady_time_ = 0.0;
}

void RollerRecorder::after_step(const System& s) {
  const double dt = s.step_s();
  const double f = s.walls()[spec_.drum].force.dot(spec_.up);
  force_time_ += f * dt;
  time_ += dt;
  const double done = time_ / spec_.pass_duration_s();
  if (done >= 0.25 && done < 0.75) {
    steady_force_time_ += f * dt;
    steady_time_ += dt;
  }
}

void RollerRecorder::end_pass(Engine& e, double temperature_K) {
  PassRow row = measure(e, static_cast<int>(rows_.size()), direction_, temperature_K);
  row.mean_contact_force_N = time_ > 0.0 ? force_time_ / time_ : 0.0;
  row.steady_contact_force_N = steady_time_ > 0.0 ? steady_force_time_ / steady_time_ : 0.0;
  rows_.push_back(row);
  write_tables();
}

void RollerRecorder::write_tables() const {
  if (!writes_) return;
  std::string passes = comment_ +
                       "pass,direction,temperature [C],mean_drum_contact_force [N],steady_drum_contact_force [N],drum_load [N],drum_centre_z [mm],"
                       "tracked_x [mm],tracked_y [mm],tracked_z [mm],air_void [%],air_void_below_surface [%]\n";
  std::string cells = comment_ + "pass,slice,z_bottom [mm],z_top [mm],sector,under_drum,air_void [%],air_void_below_surface [%]\n";
  const double dz = (spec_.mat_max.z() - spec_.mat_min.z()) / spec_.slices;
  for (const PassRow& r : rows_) {
    passes += fmt::format("{},{},{},{:.2f},{:.2f},{:.2f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{}\n", r.pass, r.direction,
                          r.temperature_K > 0 ? fmt::format("{:.1f}", r.temperature_K - 273.15) : std::string(),
                          r.mean_contact_force_N, r.steady_contact_force_N, r.pass > 0 ? spec_.load_N : 0.0, r.drum_height_m * 1e3, r.tracked.x() * 1e3,
                          r.tracked.y() * 1e3, r.tracked.z() * 1e3, 100.0 * r.air_void, percent_or_empty(r.air_void_below_surface));
    for (int k = 0; k < spec_.slices; ++k) {
      for (std::size_t j = 0; j < spec_.sectors.size(); ++j) {
        const std::size_t c = static_cast<std::size_t>(k) * spec_.sectors.size() + j;
        cells += fmt::format("{},{},{:.2f},{:.2f},{},{},{:.3f},{}\n", r.pass, k + 1, (spec_.mat_min.z() + k * dz) * 1e3,
                             (spec_.mat_min.z() + (k + 1) * dz) * 1e3, spec_.sectors[j], j < spec_.under_drum.size() && spec_.under_drum[j] ? 1 : 0, 100.0 * r.cell_air_void[c],
                             percent_or_empty(r.cell_air_void_below_surface[c]));
      }
    }
  }
  write_file_atomically(folder_ / "passes.csv", passes);
  write_file_atomically(folder_ / "sector_voids.csv", cells);
}

std::string RollerRecorder::save() const {
  BinaryWriter w;
  w.put(tracked_id_);
  w.put(direction_);
  for (const double v : {force_time_, time_, steady_force_time_, steady_time_}) w.put(v);
  w.put<std::uint64_t>(rows_.size());
  for (const PassRow& r : rows_) {
    w.put(r.pass);
    w.put(r.direction);
    for (const double v : {r.mean_contact_force_N, r.steady_contact_force_N, r.drum_height_m, r.air_void, r.temperature_K}) w.put(v);
    w.put(r.tracked);
    w.put(r.cell_air_void);
  }
  // Appended after the rows so that a checkpoint written before the below-surface measure still reads.
  for (const PassRow& r : rows_) {
    w.put(r.air_void_below_surface);
    w.put(r.cell_air_void_below_surface);
  }
  return w.bytes();
}

void RollerRecorder::restore(std::string_view bytes) {
  BinaryReader r(bytes, (folder_ / "checkpoint.bin").string());
  tracked_id_ = r.get<std::int64_t>();
  direction_ = r.get<int>();
  for (double* v : {&force_time_, &time_, &steady_force_time_, &steady_time_}) *v = r.get<double>();
  rows_.resize(r.get<std::uint64_t>());
  for (PassRow& row : rows_) {
    row.pass = r.get<int>();
    row.direction = r.get<int>();
    for (double* v : {&row.mean_contact_force_N, &row.steady_contact_force_N, &row.drum_height_m, &row.air_void, &row.temperature_K}) {
      *v = r.get<double>();
    }
    row.tracked = r.get<Vec3>();
    r.get(row.cell_air_void);
  }
  const bool below_surface_saved = !r.done();
  for (PassRow& row : rows_) {
    if (below_surface_saved) {
      row.air_void_below_surface = r.get<double>();
      r.get(row.cell_air_void_below_surface);
    } else {
      row.air_void_below_surface = kNaN;
      row.cell_air_void_below_surface.assign(row.cell_air_void.size(), kNaN);
    }
  }
}

}  // namespace pavetwin::dem
