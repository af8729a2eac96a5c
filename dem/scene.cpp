// Scene files to systems.
#include "dem/scene.h"

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <string_view>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/csv_table.h"
#include "common/errors.h"
#include "dem/cooling.h"
#include "dem/scene_read.h"
#include "dem/time_step.h"

namespace pavetwin::dem {
namespace dims = units::dims;
using config::Range;
using config::Section;

Vec3 read_vec3(const Section& s, std::string_view key, const units::Dimension& dim) {
  const auto v = s.quantity_list(key, dim);
  if (v.size() != 3) s.fail(key, fmt::format("needs 3 components [x, y, z], got {}", v.size()));
  return {v[0], v[1], v[2]};
}

std::optional<Vec3> read_optional_vec3(const Section& s, std::string_view key, const units::Dimension& dim) {
  if (!s.has(key)) return std::nullopt;
  return read_vec3(s, key, dim);
}

std::uint16_t material_at(const ContactModel& model, const Section& s, std::string_view key) {
  const std::string name = s.string(key);
  try {
    return model.material_index(name);
  } catch (const InputError& e) {
    s.fail(key, e.what());
  }
}

namespace {

Vec3 read_direction(const Section& s, std::string_view key) {
  const Vec3 v = read_vec3(s, key, dims::none);
  if (v.norm() <= 0.0) s.fail(key, "must not be the zero vector");
  return v.normalized();
}

std::vector<Material> read_materials(const Section& root, const SpeedUp& speedup) {
  std::vector<Material> out;
  for (const auto& m : root.sections("materials")) {
    Material mat;
    mat.name = m.string("name");
    mat.density_kg_m3 = m.quantity("density", dims::density, Range::positive());
    mat.youngs_modulus_Pa = m.quantity("youngs_modulus", dims::pressure, Range::positive());
    mat.poisson_ratio = m.number("poisson_ratio", Range{-1.0, 0.5, true, true});
    mat.mortar_core = m.boolean_or("mortar_core", false);
    if (speedup.scales(mat.name)) {
      mat.youngs_modulus_Pa *= speedup.stiffness_scale;
      mat.density_kg_m3 *= speedup.density_scale;
    }
    for (const auto& other : out) {
      if (other.name == mat.name) m.fail("name", fmt::format("material '{}' is defined twice", mat.name));
    }
    out.push_back(mat);
  }
  if (out.empty()) root.fail("materials", "is required: list at least one material (name, density, youngs_modulus, poisson_ratio)");
  for (const auto& name : speedup.materials) {
    if (std::none_of(out.begin(), out.end(), [&](const Material& m) { return m.name == name; })) {
      root.section("speedup").fail("materials", fmt::format("no material named '{}'", name));
    }
  }
  return out;
}

void read_interactions(const Section& root, ContactModel& model, const BurgersMaterial& mortar, double temperature_K) {
  for (const auto& s : root.sections("interactions")) {
    const auto names = s.string_list("between");
    if (names.size() != 2) s.fail("between", "needs two material names, e.g. [aggregate, steel]");
    std::uint16_t a = 0, b = 0;
    try {
      a = model.material_index(names[0]);
      b = model.material_index(names[1]);
    } catch (const InputError& e) {
      s.fail("between", e.what());
    }
    const InteractionSpec spec = read_interaction(s, mortar, temperature_K);
    try {
      model.set(a, b, make_pair_law(spec, model.materials()[a], model.materials()[b], s.where()));
    } catch (const InputError& e) {
      s.fail("normal", e.what());
    }
  }
}

// Every pair of materials that can meet (particle-particle, particle-wall) needs a law.
void check_pairs_covered(const Section& root, const ContactModel& model, const Particles& p, const std::vector<Wall>& walls) {
  // Spheres that can meet per material: a free sphere meets any other, a clump's members only other
  // bodies' spheres, prescribed spheres only free ones (a single sphere needs no sphere-sphere law).
  const std::size_t nm = model.materials().size();
  std::vector<std::size_t> free_count(nm, 0), count(nm, 0);
  std::vector<bool> wall_used(nm, false);
  std::vector<std::set<std::int32_t>> bodies(nm);
  for (std::size_t i = 0; i < p.size(); ++i) {
    ++count[p.material[i]];
    if (!p.prescribed(i)) ++free_count[p.material[i]];
    bodies[p.material[i]].insert(p.has_clumps() && p.clump[i] >= 0 ? p.clump[i] : -2 - static_cast<std::int32_t>(i));
  }
  for (const auto& w : walls) wall_used[w.material] = true;
  auto can_meet = [&](std::uint16_t a, std::uint16_t b) {
    if (free_count[a] == 0 && free_count[b] == 0) return false;  // prescribed spheres never meet each other
    if (a != b) return count[a] > 0 && count[b] > 0;
    return bodies[a].size() > 1;
  };
  for (std::uint16_t a = 0; a < nm; ++a) {
    for (std::uint16_t b = 0; b < nm; ++b) {
      if (!can_meet(a, b) && !(wall_used[b] && free_count[a] > 0)) continue;
      if (model.law(a, b).normal == NormalLaw::none) {
        root.fail("interactions", fmt::format("no interaction between '{}' and '{}'; add an entry with between: [{}, {}]",
                                              model.materials()[a].name, model.materials()[b].name,
                                              model.materials()[a].name, model.materials()[b].name));
      }
    }
  }
}

std::vector<Wall> read_walls(const Section& root, const ContactModel& model, double rate_scale) {
  static constexpr std::array<std::string_view, 3> kShapes{"plane", "cylinder", "drum"};
  std::vector<Wall> out;
  for (const auto& s : root.sections("walls")) {
    Wall w;
    w.name = s.string("name");
    for (const auto& o : out) {
      if (o.name == w.name) s.fail("name", fmt::format("wall '{}' is defined twice", w.name));
    }
    const std::string shape = s.choice("shape", kShapes);
    w.material = material_at(model, s, "material");
    if (shape == "plane") {
      w.shape = WallShape::plane;
      w.point = read_vec3(s, "point", dims::length);
      w.axis = read_direction(s, "normal");
    } else {
      w.shape = shape == "cylinder" ? WallShape::cylinder : WallShape::drum;
      w.point = read_vec3(s, "centre", dims::length);
      w.axis = read_direction(s, "axis");
      w.radius_m = s.quantity("radius", dims::length, Range::positive());
      if (const auto len = s.optional_quantity("length", dims::length, Range::positive())) w.half_length_m = 0.5 * *len;
    }
    if (auto v = read_optional_vec3(s, "velocity", dims::velocity)) w.velocity = rate_scale * *v;
    if (auto v = read_optional_vec3(s, "angular_velocity", dims::angular_velocity)) w.omega = rate_scale * *v;
    out.push_back(w);
  }
  return out;
}

WallMotion read_motion(const Section& s, const std::vector<Wall>& walls, double rate_scale, const std::filesystem::path& base) {
  WallMotion m;
  m.wall = s.string("wall");
  const auto it = std::find_if(walls.begin(), walls.end(), [&](const Wall& w) { return w.name == m.wall; });
  if (it == walls.end()) s.fail("wall", fmt::format("no wall named '{}'", m.wall));
  m.velocity = read_optional_vec3(s, "velocity", dims::velocity);
  m.omega = read_optional_vec3(s, "angular_velocity", dims::angular_velocity);
  if (m.velocity) *m.velocity *= rate_scale;
  if (m.omega) *m.omega *= rate_scale;
  if (const auto servo = s.optional_section("servo")) {
    if (it->shape != WallShape::plane) s.fail("servo", "force control is for planes only");
    const double pressure = servo->quantity("pressure", dims::pressure, Range::positive());
    const double area = servo->quantity("area", dims::area, Range::positive());
    m.servo_force_N = pressure * area;
    m.servo_max_speed_m_s = rate_scale * servo->quantity("max_speed", dims::velocity, Range::positive());
    // Default gain: the maximum speed at a force error equal to the target.
    m.servo_gain_m_per_Ns = rate_scale * servo->quantity_or("gain", units::dims::velocity / units::dims::force,
                                                            fmt::format("{} m/s/N", m.servo_max_speed_m_s / rate_scale / *m.servo_force_N),
                                                            Range::positive());
  }
  m.stop_servo = s.boolean_or("stop_servo", false);
  // A prescribed path: a sine about where the stage finds the wall, or a table of offsets from there.
  if (const auto osc = s.optional_section("oscillation")) {
    const Vec3 amplitude = read_vec3(*osc, "amplitude", dims::length);
    const double f = rate_scale * osc->quantity("frequency", dims::frequency, Range::positive());
    const double phase = osc->quantity_or("phase", dims::angle, "0 deg");
    m.path = std::make_shared<const TimeFunction>(sine_function(amplitude, f, phase));
  }
  if (s.has("path")) {
    if (m.path) s.fail("path", "give either oscillation or path, not both");
    std::filesystem::path file = s.string("path");
    if (file.is_relative()) file = base / file;
    try {
      TimeFunction table = load_time_table(file, dims::length);
      for (double& t : table.t_s) t /= rate_scale;  // time compression runs the table faster
      m.path = std::make_shared<const TimeFunction>(std::move(table));
    } catch (const InputError& e) {
      s.fail("path", e.what());
    }
  }
  if (m.path && (m.velocity || m.servo_force_N)) s.fail(m.velocity ? "velocity" : "servo", "a wall follows one motion: a velocity, a servo or a path");
  if (m.path && it->floating) s.fail("path", "a floating wall moves under its own load, not on a path");
  return m;
}

// External loads: a force and torque on listed particles (by id) or on every particle of a material,
// constant or scaled by a sine or a table of a factor over time.
std::vector<ExternalLoad> read_loads(const Section& root, const ContactModel& model, const std::filesystem::path& base,
                                     double rate_scale, Particles& p) {
  std::vector<ExternalLoad> out;
  for (const auto& s : root.sections("loads")) {
    ExternalLoad load;
    load.force_N = read_optional_vec3(s, "force", dims::force).value_or(Vec3::Zero());
    load.torque_Nm = read_optional_vec3(s, "torque", dims::energy).value_or(Vec3::Zero());
    if (!s.has("force") && !s.has("torque")) s.fail("force", "give a force [N] or a torque [N m] (or both)");
    if (const auto sine = s.optional_section("sine")) {
      load.factor = sine_function(Vec3(1, 0, 0), rate_scale * sine->quantity("frequency", dims::frequency, Range::positive()),
                                  sine->quantity_or("phase", dims::angle, "0 deg"));
    }
    if (s.has("table")) {
      if (load.factor) s.fail("table", "give either sine or table, not both");
      std::filesystem::path file = s.string("table");
      if (file.is_relative()) file = base / file;
      try {
        load.factor = load_time_table(file, dims::none, "factor");
        for (double& t : load.factor->t_s) t /= rate_scale;
      } catch (const InputError& e) {
        s.fail("table", e.what());
      }
    }
    const auto k = static_cast<std::int32_t>(out.size());
    std::size_t hits = 0;
    auto put = [&](std::size_t i, const char* key) {
      if (p.has_clumps() && p.clump[i] >= 0) s.fail(key, fmt::format("particle {} is a clump's member; loads act on free spheres", p.id[i]));
      if (!p.load.empty() && p.load[i] >= 0) s.fail(key, fmt::format("particle {} has a load already (one load a particle)", p.id[i]));
      if (p.prescribed(i)) s.fail(key, fmt::format("particle {} is fixed or prescribed: a load would not move it", p.id[i]));
      p.set_load(i, k);
      ++hits;
    };
    if (s.has("particles")) {
      if (s.has("material")) s.fail("material", "give either particles (ids) or material, not both");
      for (const auto& text : s.string_list("particles")) {
        long long id = -1;
        try {
          id = std::stoll(text);
        } catch (const std::exception&) {
          s.fail("particles", fmt::format("'{}' is not a particle id (a whole number)", text));
        }
        if (id < 0 || id >= static_cast<long long>(p.size())) {
          s.fail("particles", fmt::format("particle {} does not exist (the scene has {})", id, p.size()));
        }
        put(static_cast<std::size_t>(id), "particles");
      }
    } else {
      const auto mat = material_at(model, s, "material");
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.material[i] == mat) put(i, "material");
      }
    }
    if (hits == 0) s.fail("particles", "selects no particle");
    out.push_back(load);
  }
  return out;
}

// time.before_bonds: {step_fraction: f} of the critical step without the bonds, or {step: dt}; the
// steps until the first bond_start take it (SystemOptions::dt_before_bonds_s). Physics a scene does
// not hold yet costs no steps: the bonds' springs are what set the critical step of a coated mix.
void read_step_before_bonds(const Section& s, Scene& sc) {
  if (!sc.model.any_evcm()) s.fail("step_fraction", "the scene has no evcm interaction, so no bonds form; remove before_bonds");
  const double start = sc.model.first_bond_start_s();
  if (!(start > 0.0)) {
    s.fail("step_fraction", "the bonds form at t = 0 (bond_start: 0 s); give the evcm interactions a later bond_start or remove "
                            "before_bonds");
  }
  if (s.has("step") == s.has("step_fraction")) {
    s.fail("step", "give exactly one of 'step' (e.g. 1e-5 s) or 'step_fraction' (of the critical step without the bonds, e.g. 0.2)");
  }
  sc.critical_before_bonds = critical_time_step(sc.particles, sc.model, sc.walls, sc.clumps, true);
  double dt = 0.0;
  if (s.has("step")) {
    dt = s.quantity("step", dims::time, Range::positive());
  } else {
    dt = s.number("step_fraction", Range{0.0, 10.0, true, false}) * sc.critical_before_bonds.dt_s;
  }
  try {
    check_time_step(dt, sc.critical_before_bonds, sc.force_time_step);
  } catch (const InputError& e) {
    s.fail(s.has("step") ? "step" : "step_fraction", fmt::format("{} (before the bonds form at {:g} s)", e.what(), start));
  }
  sc.options.dt_before_bonds_s = dt;
  sc.options.bonds_start_s = start;
}

}  // namespace

void read_particle_file(const std::filesystem::path& file, std::optional<std::uint16_t> material, const ContactModel& model,
                        Particles& out) {
  const CsvTable t = CsvTable::load(file);
  auto column = [&t](const char* name) -> std::pair<std::string, bool> {
    if (t.has_column(name)) return {name, true};
    const std::string suffixed = std::string(name) + "_m";
    if (t.has_column(suffixed)) return {suffixed, false};
    throw InputError(fmt::format("{}: needs a column '{} [unit]' (or '{}_m' in metres)", t.name(), name, name));
  };
  const std::array<std::pair<std::string, bool>, 4> cols{column("x"), column("y"), column("z"), column("radius")};
  auto value = [&t](std::size_t row, const std::pair<std::string, bool>& c) {
    if (c.second) return t.number(row, c.first, dims::length);
    try {
      return units::parse_quantity(t.text(row, c.first) + " m", dims::length);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: column '{}': {}", t.where(row), c.first, e.what()));
    }
  };
  // Optional vectors: all three components or none.
  auto optional_vec = [&t](std::size_t row, const char* a, const char* b, const char* c, const units::Dimension& dim) -> Vec3 {
    const int given = int(t.has_column(a)) + int(t.has_column(b)) + int(t.has_column(c));
    if (given == 0) return Vec3::Zero();
    if (given != 3) throw InputError(fmt::format("{}: give all of the columns {}, {}, {} or none", t.name(), a, b, c));
    return {t.number(row, a, dim), t.number(row, b, dim), t.number(row, c, dim)};
  };
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const double r = value(i, cols[3]);
    if (!(r > 0.0) || !std::isfinite(r)) throw InputError(fmt::format("{}: radius {} m is not positive", t.where(i), r));
    if (!material && !t.has_column("material")) {
      throw InputError(fmt::format("{}: no 'material' column and no material given; add one (a material name per row)", t.name()));
    }
    std::uint16_t mat = material.value_or(0);
    if (t.has_column("material")) {
      try {
        mat = model.material_index(t.text(i, "material"));
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: column 'material': {}", t.where(i), e.what()));
      }
    }
    const std::size_t slot = out.add(Vec3(value(i, cols[0]), value(i, cols[1]), value(i, cols[2])), r,
                                     model.materials()[mat].density_kg_m3, mat, optional_vec(i, "vx", "vy", "vz", dims::velocity));
    out.omega[slot] = optional_vec(i, "wx", "wy", "wz", dims::angular_velocity);
    if (t.has_column("motion")) {
      const std::string& motion = t.text(i, "motion");
      if (motion == "fixed") {
        out.v[slot].setZero();
        out.omega[slot].setZero();
        out.prescribe(slot);
      } else if (motion == "prescribed") {
        out.prescribe(slot);
      } else if (motion != "free") {
        throw InputError(fmt::format("{}: column 'motion' is '{}'; give free, fixed or prescribed", t.where(i), motion));
      }
    }
  }
  if (t.rows() == 0) throw InputError(fmt::format("{}: no spheres in the file", t.name()));
}

Scene read_scene(const config::Document& doc, const SceneOverrides& overrides) {
  const Section root = doc.root();
  Scene sc;
  sc.file = doc.name();
  const std::filesystem::path base = sc.file.parent_path();
  sc.name = root.string_or("name", sc.file.stem().string());
  sc.speedup = read_speedup(root);
  const double compress = sc.speedup.time_compression;
  sc.model = ContactModel(read_materials(root, sc.speedup));
  // The mortar's temperature and its Burgers table (PHYSICS.md §6), read before the laws need them.
  BurgersMaterial mortar{};
  if (root.has("temperature")) {
    sc.temperature_K = root.quantity("temperature", dims::temperature, Range::positive());
    static constexpr std::array<std::string_view, 2> kExtrapolation{"none", "log_linear"};
    double poisson = 0.35;
    std::filesystem::path table_file = paper::data_dir() / "paper" / "table2_burgers.csv";
    if (const auto ms = root.optional_section("mortar")) {
      poisson = ms->number_or("poisson_ratio", 0.35, Range{0.0, 0.5, false, true});
      sc.extrapolation = ms->choice_or("extrapolation", kExtrapolation, "none") == "log_linear" ? Extrapolation::log_linear
                                                                                                : Extrapolation::none;
      if (ms->has("table")) {
        table_file = ms->string("table");
        if (table_file.is_relative()) table_file = base / table_file;
      }
    }
    try {
      sc.mortar_table.emplace(paper::load_burgers_table(table_file), poisson);
      const auto at = sc.mortar_table->at(*sc.temperature_K, sc.extrapolation);
      mortar = sc.speedup.compress(at.burgers);
      sc.temperature_extrapolated = at.extrapolated;
    } catch (const InputError& e) {
      root.fail("temperature", e.what());
    }
  }
  read_interactions(root, sc.model, mortar, sc.temperature_K.value_or(293.15));
  // Bond strengths at the scene's temperature (their decay from strength_temperature, Fig. 7).
  if (sc.temperature_K) sc.model.update_mortar(mortar, *sc.temperature_K);
  read_particles(root, base, overrides, sc);
  if (!overrides.sample_grains.empty() && !sc.sample) {
    root.section("particles").fail("table5", "grains from a library were asked for, but the particles are no Table 5 or mix sample: "
                                             "give the scene's particles a table5 or mix section");
  }
  if (sc.speedup.fines_mass_scale != 1.0 && scale_fines(sc.speedup, sc.model.materials(), sc.particles) == 0) {
    root.section("speedup").fail("fines_below", fmt::format("no sphere of a scaled material has an aggregate diameter below {:g} mm; "
                                                            "lower fines_mass_scale to 1 or raise fines_below",
                                                            sc.speedup.fines_below_m * 1e3));
  }
  sc.walls = read_walls(root, sc.model, compress);
  check_pairs_covered(root, sc.model, sc.particles, sc.walls);
  sc.options.loads = read_loads(root, sc.model, base, compress, sc.particles);

  const auto g = root.quantity_list_or("gravity", dims::acceleration, "[0 m/s^2, 0 m/s^2, -9.81 m/s^2]");
  if (g.size() != 3) root.fail("gravity", "needs 3 components [x, y, z]");
  // Density scaling keeps weights physical: gravity / m on m times the mass.
  sc.options.gravity = Vec3(g[0], g[1], g[2]) / sc.speedup.density_scale;
  if (const auto gs = root.optional_section("gyratory")) sc.gyratory = read_gyratory(*gs, sc.walls, compress, sc.options.gravity);
  if (const auto rs = root.optional_section("roller")) {
    if (sc.gyratory) rs->fail("drum", "a scene has one compaction device: gyratory or roller");
    sc.roller = read_roller(*rs, sc.walls, compress, Vec3(g[0], g[1], g[2]));
  }
  if (const auto nb = root.optional_section("neighbors")) {
    sc.options.skin_m = nb->quantity_or("skin", dims::length, "0 m", Range::non_negative());
    sc.options.reorder_every_builds = static_cast<int>(nb->integer_or("reorder_every", 10, Range::closed(0, 1e6)));
  }
  sc.options.track_energy = root.boolean_or("track_energy", false);

  // A cooling model of the mat (PHYSICS.md §6): stages may take its mean temperature at a time
  // since laying (`cooling_time`).
  std::optional<MatCooling> cooling;
  if (const auto cs = root.optional_section("cooling")) {
    CoolingSpec c;
    c.mat_thickness_m = cs->quantity_or("mat_thickness", dims::length, "90 mm", Range::positive());
    c.initial_K = cs->quantity_or("laying_temperature", dims::temperature, "150 C", Range::positive());
    c.air_K = cs->quantity_or("air_temperature", dims::temperature, "20 C", Range::positive());
    c.base_K = cs->quantity_or("base_temperature", dims::temperature, "20 C", Range::positive());
    c.base_thickness_m = cs->quantity_or("base_thickness", dims::length, "300 mm", Range::non_negative());
    c.convection_W_m2K = cs->quantity_or("convection", dims::energy / dims::time / dims::area / dims::temperature,
                                         "15 W/m^2/K", Range::non_negative());
    c.emissivity = cs->number_or("emissivity", 0.9, Range::closed(0.0, 1.0));
    c.mat_conductivity_W_mK = cs->quantity_or("mat_conductivity", dims::energy / dims::time / dims::length / dims::temperature,
                                              "1.2 W/m/K", Range::positive());
    c.mat_heat_capacity_J_m3K = cs->quantity_or("mat_heat_capacity", dims::energy / dims::volume / dims::temperature,
                                                "2e6 J/m^3/K", Range::positive());
    c.base_conductivity_W_mK = cs->quantity_or("base_conductivity", dims::energy / dims::time / dims::length / dims::temperature,
                                               "1.0 W/m/K", Range::positive());
    c.base_heat_capacity_J_m3K = cs->quantity_or("base_heat_capacity", dims::energy / dims::volume / dims::temperature,
                                                 "1.8e6 J/m^3/K", Range::positive());
    try {
      cooling.emplace(c);
    } catch (const InputError& e) {
      cs->fail("mat_thickness", e.what());
    }
  }
  for (const auto& st : root.sections("stages")) {
    Stage stage;
    stage.name = st.string("name");
    if (st.has("cooling_time")) {
      if (!cooling) st.fail("cooling_time", "needs a top-level cooling: section (the mat's cooling model)");
      if (st.has("temperature")) st.fail("cooling_time", "give either temperature or cooling_time, not both");
      const double t = st.quantity("cooling_time", dims::time, Range::non_negative());
      if (t < cooling->time_s()) st.fail("cooling_time", "must not go back in time from the previous stage's");
      cooling->advance_to(t);
      stage.temperature_K = cooling->mean_mat_K();
      spdlog::info("stage '{}': the mat's mean temperature {:.1f} C after {:.0f} s of cooling", stage.name,
                   *stage.temperature_K - 273.15, t);
      if (!sc.mortar_table) st.fail("cooling_time", "a stage temperature needs the scene's temperature (and mortar) first");
      try {
        sc.temperature_extrapolated = sc.mortar_table->at(*stage.temperature_K, sc.extrapolation).extrapolated ||
                                      sc.temperature_extrapolated;
      } catch (const InputError& e) {
        st.fail("cooling_time", e.what());
      }
    }
    if (st.has("temperature")) {
      if (!sc.mortar_table) st.fail("temperature", "a stage temperature needs the scene's temperature (and mortar) first");
      stage.temperature_K = st.quantity("temperature", dims::temperature, Range::positive());
      try {
        sc.temperature_extrapolated = sc.mortar_table->at(*stage.temperature_K, sc.extrapolation).extrapolated ||
                                      sc.temperature_extrapolated;
      } catch (const InputError& e) {
        st.fail("temperature", e.what());
      }
    }
    const int kinds = int(st.has("duration")) + int(st.has("settle")) + int(st.has("gyrate")) + int(st.has("pass"));
    if (kinds != 1) st.fail("duration", "give exactly one of 'duration', 'settle', 'gyrate' or 'pass'");
    if (st.has("duration")) {
      stage.duration_s = st.quantity("duration", dims::time, Range::positive()) / compress;
    } else if (st.has("gyrate")) {
      if (!sc.gyratory) st.fail("gyrate", "needs a top-level gyratory: section (mould, ram, base, angle, speed, pressure)");
      const Section gy = st.section("gyrate");
      stage.gyrations = gy.integer("gyrations", Range::closed(1, 1e6));
      stage.stop_height_m = gy.optional_quantity("stop_height", dims::length, Range::positive());
      stage.duration_s = static_cast<double>(stage.gyrations) * sc.gyratory->period_s();  // + slack, below
    } else if (st.has("pass")) {
      if (!sc.roller) st.fail("pass", "needs a top-level roller: section (drum, load, travel, mat)");
      static constexpr std::array<std::string_view, 2> kDirections{"forward", "backward"};
      stage.pass = st.choice("pass", kDirections) == "forward" ? 1 : -1;
      stage.duration_s = sc.roller->pass_duration_s();
    } else {
      const Section s = st.section("settle");
      SettleOptions so;
      so.kinetic_ratio = s.number_or("kinetic_ratio", 1e-5, Range::positive());
      so.max_time_s = s.quantity_or("max_time", dims::time, "5 s", Range::positive());
      so.min_time_s = s.quantity_or("min_time", dims::time, "0 s", Range::non_negative());
      if (so.min_time_s >= so.max_time_s) s.fail("min_time", "must be below max_time");
      stage.settle = so;
    }
    for (const auto& m : st.sections("walls")) stage.walls.push_back(read_motion(m, sc.walls, compress, base));
    sc.stages.push_back(stage);
  }
  if (sc.stages.empty()) root.fail("stages", "is required: list at least one stage (name and duration, or name and settle)");

  const Section time = root.section("time");
  if (time.has("step") == time.has("step_fraction")) {
    time.fail("step", "give exactly one of 'step' (e.g. 1e-6 s) or 'step_fraction' (of the critical step, e.g. 0.2)");
  }
  sc.force_time_step = time.boolean_or("force_time_step", false);
  if (time.has("step")) {
    sc.options.dt_s = time.quantity("step", dims::time, Range::positive());
  } else {
    sc.step_fraction = time.number("step_fraction", Range{0.0, 10.0, true, false});
  }
  // The critical step at the stiffest mortar the scene runs (its temperature and every stage's).
  CriticalStep crit = critical_time_step(sc.particles, sc.model, sc.walls, sc.clumps);
  for (const Stage& stage : sc.stages) {
    if (!stage.temperature_K || !sc.model.any_evcm()) continue;
    ContactModel at = sc.model;
    at.update_mortar(sc.speedup.compress(sc.mortar_table->at(*stage.temperature_K, sc.extrapolation).burgers), *stage.temperature_K);
    const CriticalStep c = critical_time_step(sc.particles, at, sc.walls, sc.clumps);
    if (c.dt_s < crit.dt_s) crit = {c.dt_s, fmt::format("{} at stage '{}' ({:.0f} C)", c.limited_by, stage.name, *stage.temperature_K - 273.15)};
  }
  if (sc.step_fraction) sc.options.dt_s = *sc.step_fraction * crit.dt_s;
  sc.critical = crit;
  try {
    check_time_step(sc.options.dt_s, crit, sc.force_time_step);
  } catch (const InputError& e) {
    time.fail(time.has("step") ? "step" : "step_fraction", e.what());
  }
  if (time.has("before_bonds")) read_step_before_bonds(time.section("before_bonds"), sc);

  // One step of slack so the last gyration's phase is reached.
  for (Stage& stage : sc.stages) {
    if (stage.gyrations > 0) stage.duration_s += 2.0 * sc.options.dt_s;
  }

  const Section out = root.section("output");
  sc.output.folder = out.string_or("folder", "out/" + sc.name);
  sc.output.snapshot_every_s = out.quantity_or("snapshot_every", dims::time, "0 s", Range::non_negative());
  sc.output.history_every_s = out.quantity_or("history_every", dims::time, "0 s", Range::non_negative());
  sc.output.checkpoint_every_s = out.quantity_or("checkpoint_every", dims::time, "0 s", Range::non_negative());
  sc.output.contacts = out.boolean_or("contacts", false);
  auto particle_ids = [&](std::string_view key) {
    std::vector<std::int64_t> ids;
    for (const auto& id : out.string_list(key)) {
      long long v = -1;
      try {
        v = std::stoll(id);
      } catch (const std::exception&) {
        out.fail(key, fmt::format("'{}' is not a particle id (a whole number)", id));
      }
      if (v < 0 || v >= static_cast<long long>(sc.particles.size())) {
        out.fail(key, fmt::format("particle {} does not exist (the scene has {})", v, sc.particles.size()));
      }
      ids.push_back(v);
    }
    return ids;
  };
  if (out.has("pair")) {
    sc.output.pair = particle_ids("pair");
    if (sc.output.pair.size() != 2) out.fail("pair", "needs two particle ids, e.g. [0, 1]");
    sc.options.watched_pair = sc.output.pair;
  }
  if (out.has("track")) sc.output.track = particle_ids("track");
  doc.finish();
  return sc;
}

}  // namespace pavetwin::dem
