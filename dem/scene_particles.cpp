// A scene's particles (dem/scene_read.h): a CSV file, spheres listed one by one, the paper's Table 5
// sample, the sample of a user's mix file (dem/mixture.h), or groups of sizes; the last three are
// inserted at random in a region as spheres or as clumps of a template library (docs/scenes.md).
//
// A sample's grains drawn from a library: each body one of the library's templates scaled to its
// drawn volume-equivalent core diameter and coated by the sample's lambda. By size (the default),
// a band draws from the templates whose grain (as scanned) has an equivalent diameter inside the
// band, so a scan's grains stand in for the sizes they were; a band with none draws from the three
// templates nearest its middle size (log ratio), and the summary says so per band.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string_view>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/errors.h"
#include "common/paper_tables.h"
#include "dem/insertion.h"
#include "dem/mixture.h"
#include "dem/sample_sizes.h"
#include "dem/scene_read.h"

namespace pavetwin::dem {
namespace dims = units::dims;
using config::Range;
using config::Section;

namespace {

InsertionRegion read_region(const Section& s) {
  static constexpr std::array<std::string_view, 2> kShapes{"box", "cylinder"};
  InsertionRegion r;
  const std::string shape = s.choice("shape", kShapes);
  if (shape == "box") {
    r.shape = InsertionRegion::Shape::box;
    r.lo = read_vec3(s, "min", dims::length);
    r.hi = read_vec3(s, "max", dims::length);
    if ((r.hi - r.lo).minCoeff() <= 0.0) s.fail("max", "must exceed min in x, y and z");
  } else {
    r.shape = InsertionRegion::Shape::cylinder;
    r.centre = read_vec3(s, "centre", dims::length);
    r.radius_m = s.quantity("radius", dims::length, Range::positive());
    r.lo = Vec3(0, 0, s.quantity("bottom", dims::length));
    r.hi = Vec3(0, 0, s.quantity("top", dims::length));
    if (r.hi.z() <= r.lo.z()) s.fail("top", "must be above bottom");
  }
  return r;
}

// A uniformly distributed random orientation (Shoemake's method).
Quat random_orientation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(rng), u2 = 2.0 * std::numbers::pi * u(rng), u3 = 2.0 * std::numbers::pi * u(rng);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return Quat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)).normalized();
}

std::filesystem::path path_at(const Section& s, std::string_view key, const std::filesystem::path& base) {
  std::filesystem::path file = s.string(key);
  return file.is_relative() ? base / file : file;
}

// The templates a section's `template` key names (a file or a library; none without the key), kept
// alive in `store`.
std::vector<const ClumpTemplate*> templates_of(const Section& s, const std::filesystem::path& base,
                                               std::vector<std::unique_ptr<ClumpTemplate>>& store,
                                               const std::filesystem::path& instead = {}) {
  std::vector<const ClumpTemplate*> out;
  if (!s.has("template") && instead.empty()) return out;
  try {
    for (auto& t : load_clump_templates(instead.empty() ? path_at(s, "template", base) : instead)) {
      store.push_back(std::make_unique<ClumpTemplate>(std::move(t)));
      out.push_back(store.back().get());
    }
  } catch (const InputError& e) {
    s.fail("template", e.what());
  }
  return out;
}

// The templates each band draws from (see the header comment); fills the bands' template counts.
std::vector<std::vector<const ClumpTemplate*>> templates_by_band(const std::vector<const ClumpTemplate*>& library, bool by_size,
                                                                 std::vector<SampleBand>& bands) {
  std::vector<std::vector<const ClumpTemplate*>> out(bands.size());
  for (std::size_t k = 0; k < bands.size(); ++k) {
    SampleBand& band = bands[k];
    if (!by_size) {
      out[k] = library;
    } else {
      for (const ClumpTemplate* t : library) {
        const double d = t->equivalent_diameter();
        if (d >= band.lower_m && d < band.upper_m) out[k].push_back(t);
      }
      if (out[k].empty() && !library.empty()) {
        std::vector<const ClumpTemplate*> nearest = library;
        const double mid = 0.5 * (band.lower_m + band.upper_m);
        auto distance = [&](const ClumpTemplate* t) { return std::abs(std::log(t->equivalent_diameter() / mid)); };
        std::stable_sort(nearest.begin(), nearest.end(), [&](auto* a, auto* b) { return distance(a) < distance(b); });
        nearest.resize(std::min<std::size_t>(3, nearest.size()));
        out[k] = nearest;
      } else {
        band.templates_in_band = !library.empty();
      }
    }
    band.templates = out[k].size();
  }
  return out;
}

// One body to insert: a sphere, or a template scaled (and coated) to its size.
struct Body {
  double radius;  // of the sphere, or of the clump's bounding sphere
  std::uint16_t material;
  const ClumpTemplate* shape = nullptr;
  double scale = 1.0;
  double coat = 1.0;  // lambda
  Vec3 velocity = Vec3::Zero(), spin = Vec3::Zero();
  bool prescribed = false;
};

// The bands of a `table5` or `mix` section, and where they came from.
BandTable read_sample_bands(const Section& s, bool mix, const std::filesystem::path& base, SampleInfo& info) {
  if (!mix) {
    static constexpr std::array<std::string_view, 2> kSamples{"lab", "field"};
    const std::string which = s.choice("sample", kSamples);
    info.source = "Table 5 " + which;
    return table5_bands(paper::load_tables(paper::data_dir() / "paper").particles, which == "lab" ? Sample::lab : Sample::field);
  }
  const std::filesystem::path file = path_at(s, "file", base);
  Mixture m;
  try {
    m = load_mixture(file);
  } catch (const InputError& e) {
    s.fail("file", e.what());
  }
  // The scene's specimen (a lab mould, a field mat) in place of the mix file's.
  if (const auto sp = s.optional_section("specimen")) m.specimen = read_specimen(*sp);
  info.source = m.name;
  info.mix_file = file.string();
  MixBands bands;
  try {
    bands = mixture_bands(m);
  } catch (const InputError& e) {
    s.fail("file", e.what());
  }
  for (const auto& note : bands.notes) spdlog::warn("{}", note);
  return bands.table;
}

// The bodies of a Table 5 or mix sample: exact counts and volumes per band, coated by lambda.
void add_sample(const Section& s, bool mix, const std::filesystem::path& base, const std::filesystem::path& grains, std::uint64_t seed,
                std::mt19937_64& rng, Scene& sc, std::vector<Body>& bodies, std::vector<std::unique_ptr<ClumpTemplate>>& store) {
  SampleInfo info;
  const BandTable table = read_sample_bands(s, mix, base, info);
  SampleSpec spec;
  spec.coat_factor = s.optional_quantity("coat_factor", dims::none, Range{1.0, 2.0, false, false});
  spec.seed = seed;
  spec.fraction = s.number_or("fraction", 1.0, Range{0.0, 1.0, true, true});
  spec.fines_cutoff_m = s.quantity_or("fines_cutoff", dims::length, "0 mm", Range::non_negative());
  sc.fines_cutoff_m = spec.fines_cutoff_m;
  const auto mat = material_at(sc.model, s, "material");
  SampleSizes sizes;
  try {
    sizes = sample_sizes(table, spec);
  } catch (const InputError& e) {
    s.fail(mix ? "file" : "sample", e.what());
  }
  info.coat_factor = sizes.coat_factor;
  info.fines_cutoff_m = spec.fines_cutoff_m;
  double total_m3 = 0.0;
  for (const auto& b : sizes.bands) total_m3 += b.volume_m3;
  for (const auto& b : sizes.bands) {
    info.bands.push_back({b.upper_m, b.lower_m, static_cast<long>(b.diameters_m.size()), b.volume_m3 / total_m3, 0, false});
  }
  // Spheres, or grains of a template library (a scan's, `pavetwin reconstruct`).
  const std::vector<const ClumpTemplate*> library = templates_of(s, base, store, grains);
  static constexpr std::array<std::string_view, 2> kPicks{"by_size", "any"};
  if (!library.empty()) {
    info.template_file = grains.empty() ? path_at(s, "template", base).string() : grains.string();
    info.template_pick = s.choice_or("template_pick", kPicks, "by_size");
  } else if (s.has("template_pick")) {
    s.fail("template_pick", "picks among a library's templates: name one with template");
  }
  const auto per_band = templates_by_band(library, info.template_pick == "by_size", info.bands);
  const std::vector<int> band_of = sizes.band_of_radius();
  const std::vector<double> radii = sizes.coated_radii_m();
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const auto& choices = per_band[static_cast<std::size_t>(band_of[i])];
    const double r = radii[i];
    Body body{r, mat};
    body.coat = sizes.coat_factor;
    if (!choices.empty()) {
      std::uniform_int_distribution<std::size_t> pick(0, choices.size() - 1);
      body.shape = choices[pick(rng)];
      body.scale = 2.0 * r / sizes.coat_factor / body.shape->equivalent_diameter();
      body.radius = body.shape->scaled(body.scale).coated(sizes.coat_factor).bounding_radius();
    }
    bodies.push_back(body);
  }
  sc.sample = std::move(info);
}

// The bodies of a group: `count` diameters uniform in [min_diameter, max_diameter].
void add_group(const Section& g, const std::filesystem::path& base, std::mt19937_64& rng, const ContactModel& model,
               std::vector<Body>& bodies, std::vector<std::unique_ptr<ClumpTemplate>>& store) {
  const auto count = g.integer("count", Range::at_least(0));
  const double dmin = g.quantity("min_diameter", dims::length, Range::positive());
  const double dmax = g.quantity_or("max_diameter", dims::length, fmt::format("{} m", dmin), Range::positive());
  if (dmax < dmin) g.fail("max_diameter", "must not be below min_diameter");
  const auto mat = material_at(model, g, "material");
  const Vec3 velocity = read_optional_vec3(g, "velocity", dims::velocity).value_or(Vec3::Zero());
  const Vec3 spin = read_optional_vec3(g, "angular_velocity", dims::angular_velocity).value_or(Vec3::Zero());
  static constexpr std::array<std::string_view, 3> kMotions{"free", "fixed", "prescribed"};
  const std::string motion = g.choice_or("motion", kMotions, "free");
  // Mortar coat: the sphere's radius is lambda x the drawn (core) radius.
  const double coat = g.number_or("coat_factor", 1.0, Range{1.0, 2.0, false, false});
  // A template file, or a library of them (each body draws one, uniformly).
  const std::vector<const ClumpTemplate*> library = templates_of(g, base, store);
  if (!library.empty() && (motion != "free" || spin != Vec3::Zero())) {
    g.fail("motion", "clumps are free bodies here: give them a velocity only (no angular_velocity or motion)");
  }
  std::uniform_real_distribution<double> u(dmin, dmax);
  std::uniform_int_distribution<std::size_t> pick(0, library.empty() ? 0 : library.size() - 1);
  for (long long i = 0; i < count; ++i) {
    const double d = u(rng);
    Body body{0.5 * d * coat, mat};
    body.shape = library.empty() ? nullptr : library.size() == 1 ? library[0] : library[pick(rng)];
    if (body.shape) {
      body.scale = d / body.shape->equivalent_diameter();
      body.radius = body.scale * body.shape->bounding_radius();
    } else {
      body.coat = coat;
    }
    body.velocity = motion == "fixed" ? Vec3::Zero() : velocity;
    body.spin = motion == "fixed" ? Vec3::Zero() : spin;
    body.prescribed = motion != "free";
    bodies.push_back(body);
  }
}

// Spheres listed one by one (benchmarks, small set-ups): centre, radius, material and optionally
// velocity, angular velocity and motion.
void read_sphere_list(const Section& ps, const ContactModel& model, Particles& out) {
  for (const auto& sp : ps.sections("spheres")) {
    const auto mat = material_at(model, sp, "material");
    const double r = sp.quantity("radius", dims::length, Range::positive());
    const std::size_t slot = out.add(read_vec3(sp, "centre", dims::length), r, model.materials()[mat].density_kg_m3, mat,
                                     read_optional_vec3(sp, "velocity", dims::velocity).value_or(Vec3::Zero()));
    out.omega[slot] = read_optional_vec3(sp, "angular_velocity", dims::angular_velocity).value_or(Vec3::Zero());
    static constexpr std::array<std::string_view, 3> kMotions{"free", "fixed", "prescribed"};
    const std::string motion = sp.choice_or("motion", kMotions, "free");
    if (motion == "fixed") {
      out.v[slot].setZero();
      out.omega[slot].setZero();
    }
    if (motion != "free") out.prescribe(slot);
    const double coat = sp.number_or("coat_factor", 1.0, Range{1.0, 2.0, false, false});
    if (coat != 1.0) out.set_core(slot, r / coat);
  }
  if (out.size() == 0) ps.fail("spheres", "lists no sphere");
}

}  // namespace

void read_particles(const Section& root, const std::filesystem::path& base, const SceneOverrides& overrides, Scene& sc) {
  const ContactModel& model = sc.model;
  Particles& out = sc.particles;
  const Section ps = root.section("particles");
  if (ps.has("file")) {
    // The material of the spheres, unless the file names one per row.
    const std::optional<std::uint16_t> mat =
        ps.has("material") ? std::optional<std::uint16_t>(material_at(model, ps, "material")) : std::nullopt;
    try {
      read_particle_file(path_at(ps, "file", base), mat, model, out);
    } catch (const InputError& e) {
      ps.fail("file", e.what());
    }
    // The file's radii are the coated ones; the cores are radius / lambda.
    const double coat = ps.number_or("coat_factor", 1.0, Range{1.0, 2.0, false, false});
    if (coat != 1.0) {
      for (std::size_t i = 0; i < out.size(); ++i) out.set_core(i, out.radius[i] / coat);
    }
    return;
  }
  const int sources = int(ps.has("spheres")) + int(ps.has("table5")) + int(ps.has("mix")) + int(ps.has("groups"));
  if (sources == 0) {
    ps.fail("groups", "give 'file' (a CSV of spheres), 'spheres' (a list), 'table5' (the paper's sample), 'mix' (a mix file's "
                      "sample) or 'groups' (sizes to insert)");
  }
  if (ps.has("spheres")) {
    if (sources > 1) ps.fail("spheres", "give spheres, file, table5, mix or groups, one of them");
    read_sphere_list(ps, model, out);
    return;
  }
  if (ps.has("table5") && ps.has("mix")) ps.fail("mix", "give table5 or mix, one sample");
  const InsertionRegion region = read_region(ps.section("region"));
  const auto seed = static_cast<std::uint64_t>(ps.integer_or("seed", 1, Range::at_least(0)));
  std::mt19937_64 rng(seed);
  std::vector<Body> bodies;
  std::vector<std::unique_ptr<ClumpTemplate>> templates;
  if (const auto t5 = ps.optional_section("table5")) add_sample(*t5, false, base, overrides.sample_grains, seed, rng, sc, bodies, templates);
  if (const auto mix = ps.optional_section("mix")) add_sample(*mix, true, base, overrides.sample_grains, seed, rng, sc, bodies, templates);
  for (const auto& g : ps.sections("groups")) add_group(g, base, rng, model, bodies, templates);
  std::vector<double> radii;
  for (const auto& b : bodies) radii.push_back(b.radius);
  std::vector<Vec3> centres;
  try {
    centres = insert_random(region, radii, seed);
  } catch (const InputError& e) {
    ps.fail("region", e.what());
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    const double density = model.materials()[b.material].density_kg_m3;
    if (b.shape == nullptr) {
      const std::size_t slot = out.add(centres[i], b.radius, density, b.material, b.velocity);
      out.omega[slot] = b.spin;
      if (b.prescribed) out.prescribe(slot);
      if (b.coat != 1.0) out.set_core(slot, b.radius / b.coat);
    } else {
      const std::size_t first = out.size();
      const ClumpTemplate grain = b.shape->scaled(b.scale);
      add_clump(out, sc.clumps, grain.coated(b.coat), centres[i], random_orientation(rng), density, b.material, b.velocity);
      if (b.coat != 1.0) {
        const double film = grain.coat_thickness_m(b.coat);
        for (std::size_t slot = first; slot < out.size(); ++slot) out.set_core(slot, out.radius[slot] - film);
      }
    }
  }
}

}  // namespace pavetwin::dem
