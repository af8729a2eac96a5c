// Mix files and the particle bands of their samples (the derivation is in mixture.h).
#include "dem/mixture.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::dem {
namespace {

namespace dims = units::dims;
using config::Range;
using config::Section;

double ball_volume(double d) { return std::numbers::pi / 6.0 * d * d * d; }

}  // namespace

double Specimen::footprint_m2() const {
  return mould_diameter_m ? std::numbers::pi / 4.0 * *mould_diameter_m * *mould_diameter_m : *length_m * *width_m;
}

Specimen read_specimen(const Section& s) {
  Specimen sp;
  sp.mould_diameter_m = s.optional_quantity("mould_diameter", dims::length, Range::positive());
  if (s.has("footprint")) {
    const auto lw = s.quantity_list("footprint", dims::length, Range::positive());
    if (lw.size() != 2) s.fail("footprint", "give the slab's length and width: [600 mm, 400 mm]");
    sp.length_m = lw[0];
    sp.width_m = lw[1];
  }
  if (sp.mould_diameter_m.has_value() == sp.length_m.has_value()) {
    s.fail("mould_diameter", "give the mould_diameter of a cylinder or the footprint [length, width] of a slab, one of them");
  }
  sp.mass_kg = s.optional_quantity("mass", dims::mass, Range::positive());
  sp.height_m = s.optional_quantity("height", dims::length, Range::positive());
  sp.air_void = s.has("air_void") ? std::optional<double>(s.number("air_void", Range{0.0, 1.0, false, true})) : std::nullopt;
  if (sp.air_void && !sp.height_m) s.fail("air_void", "an air void needs the height it is reached at: add height");
  if (sp.mass_kg && sp.air_void) s.fail("air_void", "give the mix mass, or the height and air void it fills, not both");
  if (!sp.mass_kg && !sp.air_void) {
    s.fail("mass", "give the mix mass (mass: 1805 g) or the target height and air void (height: 55 mm, air_void: 25 %)");
  }
  return sp;
}

Mixture read_mixture(const Section& root, const std::string& file) {
  Mixture mix;
  mix.file = file;
  mix.name = root.string_or("name", std::filesystem::path(file).stem().string());
  const auto rows = root.sections("gradation");
  if (rows.size() < 2) root.fail("gradation", "list at least two sieves: [{sieve: 22.4 mm, passing: 100 %}, {sieve: 16 mm, passing: 98.3 %}, ...]");
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Sieve s{rows[k].quantity("sieve", dims::length, Range::positive()), rows[k].number("passing", Range::closed(0.0, 1.0))};
    if (k == 0 && std::abs(s.passing - 1.0) > 1e-9) {
      rows[k].fail("passing", "the largest sieve must pass 100 %; add the sieve above it that everything passes");
    }
    if (k > 0 && !(s.size_m < mix.gradation.back().size_m)) {
      rows[k].fail("sieve", fmt::format("{:g} mm is not below the sieve above it ({:g} mm); list the sieves from the largest down",
                                        s.size_m * 1e3, mix.gradation.back().size_m * 1e3));
    }
    if (k > 0 && s.passing > mix.gradation.back().passing + 1e-12) {
      rows[k].fail("passing", fmt::format("{:g} % passes this sieve but only {:g} % the larger one above it: passing cannot grow "
                                          "as the sieves get finer",
                                          100 * s.passing, 100 * mix.gradation.back().passing));
    }
    mix.gradation.push_back(s);
  }
  mix.aggregate_density_kg_m3 = root.quantity("aggregate_density", dims::density, Range::positive());
  const Section binder = root.section("binder");
  mix.binder_content = binder.number("content", Range{0.0, 1.0, false, true});
  mix.binder_density_kg_m3 = binder.quantity("density", dims::density, Range::positive());
  mix.particles_from_m = root.quantity("particles_from", dims::length, Range::positive());
  bool is_sieve = false;
  for (const auto& s : mix.gradation) is_sieve = is_sieve || std::abs(s.size_m - mix.particles_from_m) <= 1e-9 * s.size_m;
  if (!is_sieve) {
    std::string sizes;
    for (const auto& s : mix.gradation) sizes += fmt::format("{}{:g} mm", sizes.empty() ? "" : ", ", s.size_m * 1e3);
    root.fail("particles_from", fmt::format("{:g} mm is not a sieve of the gradation; use one of {}", mix.particles_from_m * 1e3, sizes));
  }
  if (mix.particles_from_m >= mix.gradation.front().size_m * (1.0 - 1e-9)) {
    root.fail("particles_from", "is the largest sieve: no aggregate is left for particles; use a finer sieve");
  }
  mix.specimen = read_specimen(root.section("specimen"));
  return mix;
}

Mixture load_mixture(const std::filesystem::path& file) {
  const auto doc = config::Document::load(file);
  const std::string format = doc.root().string("format");
  if (format != "pavetwin-mix/1") doc.root().fail("format", fmt::format("'{}' is not a mix file; write format: pavetwin-mix/1", format));
  Mixture mix = read_mixture(doc.root(), file.string());
  doc.finish();
  return mix;
}

MixBands mixture_bands(const Mixture& mix) {
  MixBands out;
  const double b = mix.binder_content;
  const double rho_a = mix.aggregate_density_kg_m3, rho_b = mix.binder_density_kg_m3;
  const Specimen& sp = mix.specimen;
  // Volume of a kilogram of mix with no air.
  const double specific_volume = (1.0 - b) / rho_a + b / rho_b;
  out.mix_mass_kg = sp.mass_kg ? *sp.mass_kg : sp.footprint_m2() * *sp.height_m * (1.0 - *sp.air_void) / specific_volume;
  out.solid_volume_m3 = out.mix_mass_kg * specific_volume;
  const double aggregate_kg = out.mix_mass_kg * (1.0 - b);
  out.binder_kg = out.mix_mass_kg * b;
  double moved_m3 = 0.0;
  double passing_cut = 0.0;
  for (std::size_t k = 0; k + 1 < mix.gradation.size(); ++k) {
    const Sieve& upper = mix.gradation[k];
    const Sieve& lower = mix.gradation[k + 1];
    if (lower.size_m < mix.particles_from_m * (1.0 - 1e-9)) break;
    passing_cut = lower.passing;
    const double share = upper.passing - lower.passing;
    if (share <= 0.0) continue;  // nothing retained between these sieves
    const double volume = aggregate_kg * share / rho_a;
    const double mid = 0.5 * (upper.size_m + lower.size_m);
    // The nearest whole count to equal spheres of the middle size, kept where the band can hold the
    // volume with every diameter inside it (1 % clear of either sieve, so a size law exists).
    const double most = std::floor(volume / (1.01 * ball_volume(lower.size_m)));
    const double least = std::ceil(volume / (0.99 * ball_volume(upper.size_m)));
    const double count = std::clamp(std::round(volume / ball_volume(mid)), least, most);
    if (!(least <= most) || count < 1.0) {
      moved_m3 += volume;
      out.notes.push_back(fmt::format("{}: the {:g}-{:g} mm band holds {:.3g} cm^3, too little for one particle inside the band; "
                                      "it joins the mortar",
                                      mix.file, upper.size_m * 1e3, lower.size_m * 1e3, volume * 1e6));
      continue;
    }
    out.table.bands.push_back({upper.size_m, lower.size_m, volume, 0.0, static_cast<long>(count)});
    out.band_mass_fraction.push_back(share);
  }
  out.mortar_aggregate_kg = aggregate_kg * passing_cut;
  out.table.mortar_m3 = out.mortar_aggregate_kg / rho_a + out.binder_kg / rho_b + moved_m3;
  if (out.table.bands.empty()) {
    throw InputError(fmt::format("{}: no aggregate is retained at or above particles_from ({:g} mm): the sample would have no "
                                 "particles; use a finer particles_from",
                                 mix.file, mix.particles_from_m * 1e3));
  }
  return out;
}

}  // namespace pavetwin::dem
