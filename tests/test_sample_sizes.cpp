// The paper's samples from Table 5: exact counts, volumes per band, diameters inside the bands, the
// coat factor and the loose air void (PHYSICS.md §0-1).
#include <cmath>
#include <filesystem>
#include <numbers>

#include <catch2/catch.hpp>

#include "common/config.h"
#include "common/paper_tables.h"
#include "dem/sample_sizes.h"
#include "dem/scene.h"

using namespace pavetwin;
using namespace pavetwin::dem;

namespace {
const paper::ParticleTable& table5() {
  static const auto t = paper::load_tables(std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "paper").particles;
  return t;
}
}  // namespace

TEST_CASE("sample: the lab sample has Table 5's counts and volumes per band", "[sample]") {
  for (const Sample which : {Sample::lab, Sample::field}) {
    SampleSpec spec;
    const SampleSizes s = sample_sizes(table5_bands(table5(), which), spec);
    REQUIRE(s.bands.size() == 5);
    long total = 0;
    for (const auto& b : s.bands) {
      CHECK(static_cast<long>(b.diameters_m.size()) == b.table_count);
      CHECK(b.volume_m3 == Approx(b.table_volume_m3).epsilon(1e-9));
      // Coated volumes within 2 % of Table 5's "increased" ones.
      CHECK(b.coated_volume_m3 == Approx(b.table_coated_volume_m3).epsilon(0.02));
      for (const double d : b.diameters_m) {
        CHECK(d >= b.lower_m);
        CHECK(d <= b.upper_m);
      }
      total += static_cast<long>(b.diameters_m.size());
    }
    CHECK(total == (which == Sample::lab ? 3054 : 60321));
    CHECK(s.coat_factor == Approx(1.0957).margin(2e-4));
  }
}

TEST_CASE("sample: the loose lab sample is 33 % air at 61.23 mm, the text's lambda gives a little more", "[sample]") {
  const double mould = std::numbers::pi * 0.075 * 0.075 * 0.06123;
  const SampleSizes derived = sample_sizes(table5_bands(table5(), Sample::lab), SampleSpec{});
  CHECK(1.0 - derived.coated_volume_m3() / mould == Approx(0.33).margin(0.01));
  SampleSpec text;
  text.coat_factor = 1.08736;
  const SampleSizes s = sample_sizes(table5_bands(table5(), Sample::lab), text);
  CHECK(s.coat_factor == 1.08736);
  CHECK(1.0 - s.coated_volume_m3() / mould == Approx(0.342).margin(0.002));
  CHECK(s.coated_radii_m().size() == 3054);
  CHECK(s.band_of_radius().front() == 0);
  CHECK(s.band_of_radius().back() == 4);
}

TEST_CASE("sample: a scene's particles can be the Table 5 sample", "[sample]") {
  const auto doc = config::Document::parse(R"(name: t5
materials:
  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
interactions:
  - {between: [aggregate, aggregate], restitution: 0.3, friction: 0.7}
particles:
  region: {shape: cylinder, centre: [0 mm, 0 mm, 0 mm], radius: 75 mm, bottom: 0 mm, top: 400 mm}
  table5: {sample: lab, coat_factor: 1.08736, material: aggregate}
time: {step_fraction: 0.2}
stages: [{name: fall, duration: 1 ms}]
output: {folder: /tmp/pavetwin_t5}
)",
                                           "t5.yaml");
  const Scene sc = read_scene(doc);
  CHECK(sc.particles.size() == 3054);
  double volume = 0.0;
  for (const double r : sc.particles.radius) volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  CHECK(volume == Approx(554.13e-6 * std::pow(1.08736, 3)).epsilon(1e-6));
}
