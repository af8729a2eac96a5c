// The gyratory compactor device.
#include "dem/gyratory.h"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "dem/binary_io.h"
#include "dem/packing_voids.h"

namespace pavetwin::dem {
namespace dims = units::dims;

double GyratorySpec::period_s() const { return 2.0 * std::numbers::pi / rate_rad_s; }

GyratorySpec read_gyratory(const config::Section& s, const std::vector<Wall>& walls, double rate_scale, const Vec3& gravity) {
  auto wall = [&](std::string_view key, WallShape shape, const char* what) {
    const std::string name = s.string(key);
    for (std::size_t i = 0; i < walls.size(); ++i) {
      if (walls[i].name != name) continue;
      if (walls[i].shape != shape) s.fail(key, fmt::format("wall '{}' must be {}", name, what));
      return i;
    }
    s.fail(key, fmt::format("no wall named '{}'", name));
  };
  GyratorySpec g;
  g.mould = wall("mould", WallShape::cylinder, "a cylinder (the mould)");
  g.ram = wall("ram", WallShape::plane, "a plane (the ram plate, normal pointing down into the sample)");
  g.base = wall("base", WallShape::plane, "a plane (the base plate, normal pointing up)");
  if (gravity.norm() <= 0.0) s.fail("mould", "the gyratory compactor needs gravity (its 'up' is against it)");
  g.up = -gravity.normalized();
  if (walls[g.ram].axis.dot(g.up) > -0.999) s.fail("ram", "the ram's normal must point down (against gravity)");
  if (walls[g.base].axis.dot(g.up) < 0.999) s.fail("base", "the base's normal must point up");
  if (walls[g.mould].axis.dot(g.up) < 0.999) s.fail("mould", "the mould's axis must start vertical (the device tilts it)");
  g.tilt_rad = s.quantity_or("angle", dims::angle, "0.82 deg", config::Range{0.0, 0.2, false, false});
  g.rate_rad_s = rate_scale * s.quantity_or("speed", dims::angular_velocity, "30 rpm", config::Range::positive());
  g.pressure_Pa = s.quantity_or("pressure", dims::pressure, "600 kPa", config::Range::positive());
  g.ram_max_speed_m_s = rate_scale * s.quantity_or("ram_max_speed", dims::velocity, "10 mm/s", config::Range::positive());
  g.voxel_m = s.quantity_or("voxel", dims::length, "0.5 mm", config::Range::positive());
  const double r = walls[g.mould].radius_m;
  g.area_m2 = std::numbers::pi * r * r;
  // The ram's PI servo: by default the gain of 10 mm/s per full target force of error, and an
  // integral time of a tenth of a gyration, so the pressure's mean per gyration holds while the
  // sample yields.
  const double target = g.pressure_Pa * g.area_m2;
  g.ram_gain_m_per_Ns = rate_scale * s.quantity_or("ram_gain", dims::velocity / dims::force, fmt::format("{} m/s/N", 0.01 / target),
                                                   config::Range::positive());
  g.ram_integral_time_s = s.quantity_or("ram_integral_time", dims::time, fmt::format("{} s", 0.1 * 2.0 * std::numbers::pi / g.rate_rad_s * rate_scale),
                                        config::Range::non_negative()) / rate_scale;
  return g;
}

GyrationRecorder::GyrationRecorder(GyratorySpec spec, std::filesystem::path file, std::string comment, bool writes)
    : spec_(spec), file_(std::move(file)), comment_(std::move(comment)), writes_(writes) {}

void GyrationRecorder::write_table() const {
  if (!writes_) return;
  std::string t = comment_ + "gyration,time [s],height [mm],mean_ram_pressure [kPa],air_void [%],temperature [C],escaped\n";
  for (const GyrationRow& r : rows_) {
    t += fmt::format("{},{:.6g},{:.4f},{:.3f},{:.3f},{},{}\n", r.gyration, r.time_s, r.height_m * 1e3, r.mean_pressure_Pa * 1e-3,
                     100.0 * r.air_void, r.temperature_K > 0 ? fmt::format("{:.1f}", r.temperature_K - 273.15) : std::string(),
                     r.escaped);
  }
  write_file_atomically(file_, t);
}

void GyrationRecorder::start(System& s) const {
  auto& walls = s.walls();
  Wall& mould = walls[spec_.mould];
  mould.gyrating = true;
  mould.gyration_up = spec_.up;
  mould.gyration_ref = spec_.up.unitOrthogonal();
  mould.gyration_tilt_rad = spec_.tilt_rad;
  mould.gyration_rate_rad_s = spec_.rate_rad_s;
  Wall& ram = walls[spec_.ram];
  ram.servo = true;
  ram.servo_target_N = spec_.pressure_Pa * spec_.area_m2;
  ram.servo_max_speed_m_s = spec_.ram_max_speed_m_s;
  ram.servo_gain_m_per_Ns = spec_.ram_gain_m_per_Ns;
  ram.servo_integral_time_s = spec_.ram_integral_time_s;
  ram.servo_integral_Ns = 0.0;
}

void GyrationRecorder::begin_stage() { stage_first_ = done_; }

double GyrationRecorder::height_m(const System& s) const {
  return (s.walls()[spec_.ram].point - s.walls()[spec_.base].point).dot(spec_.up);
}

bool GyrationRecorder::after_step(Engine& e, long max_gyrations, std::optional<double> stop_height_m, double temperature_K) {
  if (reached_) return true;
  const System& s = e.system();
  const double dt = s.step_s();
  const Wall& ram = s.walls()[spec_.ram];
  push_time_ += -ram.force.dot(ram.axis) * dt;
  time_ += dt;
  const Wall& mould = s.walls()[spec_.mould];
  if (mould.gyration_phase_rad < 2.0 * std::numbers::pi * static_cast<double>(done_ + 1) - 1e-12) return false;
  ++done_;
  GyrationRow row;
  row.gyration = done_;
  row.time_s = s.time_s();
  row.height_m = height_m(s);
  row.mean_pressure_Pa = push_time_ / time_ / spec_.area_m2;
  row.temperature_K = temperature_K;
  VoidGrid grid;
  const Vec3 base = s.walls()[spec_.base].point;
  const double r = mould.radius_m;
  grid.min = Vec3(base.x() - r, base.y() - r, base.z());
  grid.max = Vec3(base.x() + r, base.y() + r, base.z() + row.height_m);
  grid.voxel_m = spec_.voxel_m;
  grid.cylinder_radius_m = r;
  grid.cylinder_x_m = base.x();
  grid.cylinder_y_m = base.y();
  const Particles& p = e.bed();
  row.air_void = void_cells(p, grid).total_air_void();
  const Wall& ram_wall = s.walls()[spec_.ram];
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 rel = p.x[i] - mould.point;
    const double rho = (rel - rel.dot(mould.axis) * mould.axis).norm();
    const bool out = rho > r || (p.x[i] - base).dot(spec_.up) < 0.0 || (p.x[i] - ram_wall.point).dot(spec_.up) > 0.0;
    row.escaped += out ? 1 : 0;
  }
  rows_.push_back(row);
  push_time_ = 0.0;
  time_ = 0.0;
  write_table();
  reached_ = stop_height_m && row.height_m <= *stop_height_m;
  return reached_ || done_ - stage_first_ >= max_gyrations;
}

std::string GyrationRecorder::save() const {
  BinaryWriter w;
  w.put(done_);
  w.put(stage_first_);
  w.put(reached_);
  w.put(push_time_);
  w.put(time_);
  w.put<std::uint64_t>(rows_.size());
  for (const GyrationRow& r : rows_) w.put(r);
  return w.bytes();
}

void GyrationRecorder::restore(std::string_view bytes) {
  BinaryReader r(bytes, file_.string());
  done_ = r.get<long>();
  stage_first_ = r.get<long>();
  reached_ = r.get<bool>();
  push_time_ = r.get<double>();
  time_ = r.get<double>();
  rows_.resize(r.get<std::uint64_t>());
  for (GyrationRow& row : rows_) row = r.get<GyrationRow>();
}

}  // namespace pavetwin::dem
