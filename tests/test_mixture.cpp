// Mix files (dem/mixture.h): the paper's Table 3 as a mix gives Table 5's sample, another gradation
// conserves its specimen's mass, a scene's particles can be a mix's sample, and bad mix files are
// refused with the key and the fix.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include <catch2/catch.hpp>

#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/paper_tables.h"
#include "dem/mixture.h"
#include "dem/sample_sizes.h"
#include "dem/scene.h"
#include "temp_dir.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using Catch::Matchers::Contains;

namespace {

const std::filesystem::path kData = PAVETWIN_TEST_DATA_DIR;

double ball(double d) { return std::numbers::pi / 6.0 * d * d * d; }

// A mix file's text with one line replaced (the key before ':' names the line), for bad inputs.
std::string ac11_with(const std::string& key, const std::string& line) {
  std::string text = read_file(kData / "mixes" / "ac11_dense.yaml");
  const auto at = text.find("\n" + key);
  REQUIRE(at != std::string::npos);
  const auto end = text.find('\n', at + 1);
  return text.substr(0, at + 1) + line + text.substr(end);
}

Mixture parse_mix(const std::string& text) {
  const auto doc = config::Document::parse(text, "mix.yaml");
  CHECK(doc.root().string("format") == "pavetwin-mix/1");
  Mixture m = read_mixture(doc.root(), "mix.yaml");
  doc.finish();
  return m;
}

}  // namespace

TEST_CASE("mix: the paper's Table 3 as a mix file gives Table 5's counts, volumes and lambda", "[mix][sample]") {
  const auto tables = paper::load_tables(kData / "paper");
  const Mixture mix = load_mixture(kData / "mixes" / "paper_pa.yaml");
  const MixBands got = mixture_bands(mix);
  const BandTable want = table5_bands(tables.particles, Sample::lab);
  REQUIRE(got.table.bands.size() == want.bands.size());
  // Table 5's volumes are not exactly proportional to Table 3's masses (V_k / retained_k runs from
  // 6.78 to 6.83 cm^3 per percent over the bands: the paper's generated particles, not its gradation),
  // so no single density reproduces every printed count; the derivation lands within one particle
  // and 0.7 % of each printed volume.
  for (std::size_t k = 0; k < want.bands.size(); ++k) {
    const auto& g = got.table.bands[k];
    const auto& w = want.bands[k];
    INFO("band " << w.upper_m * 1e3 << "-" << w.lower_m * 1e3 << " mm");
    CHECK(g.upper_m == Approx(w.upper_m));
    CHECK(g.lower_m == Approx(w.lower_m));
    CHECK(std::abs(g.count - w.count) <= 1);
    CHECK(g.volume_m3 == Approx(w.volume_m3).epsilon(0.008));  // worst: 0.7 %, the 22.4-16 mm band
    // The mass fractions of the mix are Table 3's retained column.
    CHECK((1.0 - mix.binder_content) * got.band_mass_fraction[k] == Approx(tables.aggregate_gradation[k].retained).margin(2e-4));
  }
  // The specimen (150 mm at 55 mm with 25 % air) is Table 5's total volume of aggregate and mortar.
  CHECK(got.solid_volume_m3 == Approx(tables.particles.lab_total_m3).epsilon(1e-4));
  const double coarse = [&] {
    double v = 0;
    for (const auto& b : got.table.bands) v += b.volume_m3;
    return v;
  }();
  // lambda from the mortar (the fines, the filler and the binder at the assumed densities).
  const double lambda = paper::implied_coat_factor(got.table.mortar_m3, coarse);
  CHECK(lambda == Approx(paper::implied_coat_factor(tables.particles.lab_mortar_m3, 554.13e-6)).epsilon(1e-3));
  const SampleSizes s = sample_sizes(got.table, SampleSpec{});
  CHECK(s.coat_factor == Approx(lambda));
  long total = 0;
  for (const auto& b : s.bands) total += static_cast<long>(b.diameters_m.size());
  CHECK(std::abs(total - 3054) <= 3);
}

TEST_CASE("mix: another gradation's particles and mortar weigh its specimen's mass", "[mix][sample]") {
  const Mixture mix = load_mixture(kData / "mixes" / "ac11_dense.yaml");
  REQUIRE(mix.specimen.mass_kg);
  const MixBands bands = mixture_bands(mix);
  CHECK(bands.table.bands.size() == 5);  // 16-11.2 ... 4-2 mm
  const SampleSizes s = sample_sizes(bands.table, SampleSpec{});
  double particles_kg = 0.0;
  for (const auto& b : s.bands) {
    CHECK(std::abs(static_cast<double>(b.diameters_m.size()) - b.table_count) == 0);
    // Counts near equal spheres of the band's middle size (within the rounding).
    CHECK(static_cast<double>(b.table_count) == Approx(b.table_volume_m3 / ball(0.5 * (b.upper_m + b.lower_m))).margin(0.5));
    for (const double d : b.diameters_m) particles_kg += mix.aggregate_density_kg_m3 * ball(d);
  }
  // The fines (32 % of the aggregate passes 2 mm) and the binder are the mortar's mass.
  const double mortar_kg = *mix.specimen.mass_kg * ((1 - mix.binder_content) * 0.32 + mix.binder_content);
  CHECK(particles_kg + mortar_kg == Approx(*mix.specimen.mass_kg).epsilon(1e-3));
  CHECK(bands.mortar_aggregate_kg + bands.binder_kg == Approx(mortar_kg).epsilon(1e-12));
  // The coat holds the mortar's volume: lambda^3 - 1 = V_mortar / V_particles.
  CHECK(std::pow(s.coat_factor, 3) - 1.0 ==
        Approx((bands.mortar_aggregate_kg / mix.aggregate_density_kg_m3 + bands.binder_kg / mix.binder_density_kg_m3) /
               (particles_kg / mix.aggregate_density_kg_m3))
            .epsilon(1e-6));
}

TEST_CASE("mix: a band too small for one particle joins the mortar, and the mass is kept", "[mix][sample]") {
  // 0.001 % of 1.2 kg is 12 mg: less than one 11.2 mm grain.
  const Mixture mix = parse_mix(ac11_with("  - {sieve: 11.2 mm", "  - {sieve: 11.2 mm, passing: 99.999 %}"));
  const MixBands b = mixture_bands(mix);
  REQUIRE(b.notes.size() == 1);
  CHECK_THAT(b.notes[0], Contains("16-11.2 mm") && Contains("joins the mortar"));
  CHECK(b.table.bands.front().upper_m == Approx(11.2e-3));
  double v = b.table.mortar_m3;
  for (const auto& band : b.table.bands) v += band.volume_m3;
  CHECK(v == Approx(b.solid_volume_m3).epsilon(1e-12));
}

TEST_CASE("mix: bad mix files are refused with the key and the fix", "[mix][inputs]") {
  auto refused = [](const std::string& text, const std::string& key, const std::string& fix) {
    INFO(text);
    CHECK_THROWS_WITH(parse_mix(text), Contains(key) && Contains(fix));
  };
  refused(ac11_with("  - {sieve: 16 mm", "  - {sieve: 16 mm, passing: 99 %}"), "passing", "must pass 100 %");
  refused(ac11_with("  - {sieve: 8 mm", "  - {sieve: 12 mm, passing: 74 %}"), "sieve", "from the largest down");
  refused(ac11_with("  - {sieve: 8 mm", "  - {sieve: 8 mm, passing: 97 %}"), "passing", "cannot grow");
  refused(ac11_with("particles_from", "particles_from: 2.5 mm"), "particles_from", "use one of 16 mm, 11.2 mm");
  refused(ac11_with("particles_from", "particles_from: 16 mm"), "particles_from", "use a finer sieve");
  refused(ac11_with("aggregate_density", "aggregate_density: 2700"), "aggregate_density", "kg/m^3");
  refused(ac11_with("specimen", "specimen: {mould_diameter: 101.6 mm}"), "mass", "air_void");
  refused(ac11_with("specimen", "specimen: {mould_diameter: 101.6 mm, mass: 1 kg, height: 60 mm, air_void: 4 %}"), "air_void",
          "not both");
  refused(ac11_with("specimen", "specimen: {mould_diameter: 101.6 mm, footprint: [1 m, 1 m], mass: 1 kg}"), "mould_diameter",
          "one of them");
  refused(ac11_with("specimen", "specimen: {mould_diameter: 101.6 mm, air_void: 4 %}"), "air_void", "add height");
  // Unknown keys (a typo) are named with the valid ones.
  CHECK_THROWS_WITH(parse_mix(read_file(kData / "mixes" / "ac11_dense.yaml") + "binder_contnet: 5 %\n"),
                    Contains("binder_contnet"));
  // A file that is not a mix file.
  const auto dir = test::fresh_dir("mix_format");
  write_file_atomically(dir / "scene.yaml", "format: pavetwin-scene/1\n");
  CHECK_THROWS_WITH(load_mixture(dir / "scene.yaml"), Contains("format") && Contains("pavetwin-mix/1"));
}

TEST_CASE("mix: a scene's particles can be a mix's sample, with the scene's own specimen", "[mix][sample]") {
  const auto dir = test::fresh_dir("mix_scene");
  auto scene = [&](const std::string& mix) {
    const std::string text = "name: mix\nmaterials:\n  - {name: aggregate, density: 2700 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}\n"
                             "interactions:\n  - {between: [aggregate, aggregate], restitution: 0.3, friction: 0.7}\n"
                             "particles:\n  region: {shape: box, min: [0 mm, 0 mm, 0 mm], max: [300 mm, 300 mm, 600 mm]}\n"
                             "  mix: {file: " + (kData / "mixes" / "ac11_dense.yaml").string() + ", material: aggregate" + mix + "}\n"
                             "time: {step_fraction: 0.2}\nstages:\n  - {name: hold, duration: 1 ms}\noutput: {folder: out/mix}\n";
    write_file_atomically(dir / "scene.yaml", text);
    return read_scene(config::Document::load(dir / "scene.yaml"));
  };
  const Scene full = scene(", fraction: 0.1");
  const MixBands bands = mixture_bands(load_mixture(kData / "mixes" / "ac11_dense.yaml"));
  long want = 0;
  for (const auto& b : bands.table.bands) want += std::lround(0.1 * static_cast<double>(b.count));
  CHECK(static_cast<long>(full.particles.size()) == want);
  REQUIRE(full.sample);
  CHECK(full.sample->source == "dense asphalt concrete AC 11 (example)");
  CHECK(full.sample->bands.size() == 5);
  CHECK(full.sample->template_file.empty());
  // The cores are the aggregate, the coated radius lambda times it.
  const double lambda = full.sample->coat_factor;
  CHECK(lambda == Approx(std::cbrt(1.0 + bands.table.mortar_m3 / (bands.solid_volume_m3 - bands.table.mortar_m3))).epsilon(1e-9));
  CHECK(full.particles.radius[0] / full.particles.core_radius[0] == Approx(lambda));
  // A field mat of the same mix: the specimen from the scene, ten times the mix mass.
  const Scene mat = scene(", fraction: 0.1, specimen: {footprint: [300 mm, 300 mm], mass: 12 kg}");
  CHECK(static_cast<double>(mat.particles.size()) == Approx(10.0 * static_cast<double>(full.particles.size())).epsilon(0.01));
  CHECK_THROWS_WITH(scene(", template_pick: any"), Contains("template_pick") && Contains("name one with template"));
}
