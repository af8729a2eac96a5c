// The paper's tables load with their printed values, and the derived sizes match PHYSICS.md §1.
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "common/atomic_file.h"
#include "common/paper_tables.h"

using namespace pavetwin;

namespace {
const paper::Tables& tables() {
  static const paper::Tables t = paper::load_tables(std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "paper");
  return t;
}
double sum_retained(const std::vector<paper::GradationRow>& rows) {
  double s = 0.0;
  for (const auto& r : rows) s += r.retained;
  return s;
}
}  // namespace

TEST_CASE("paper: gradations total 100 % (Tables 1 and 3)", "[paper]") {
  CHECK(sum_retained(tables().mortar_gradation) == Approx(1.0).margin(2e-4));
  CHECK(sum_retained(tables().aggregate_gradation) == Approx(1.0).margin(2e-4));
  CHECK(tables().aggregate_gradation.back().cumulative == Approx(1.0));
  // The printed cumulative column agrees with the running sum to rounding.
  double running = 0.0;
  for (const auto& r : tables().aggregate_gradation) {
    running += r.retained;
    CHECK(running == Approx(r.cumulative).margin(2e-4));
  }
  CHECK(tables().aggregate_gradation[0].upper_m.value() == Approx(0.0224));
  CHECK_FALSE(tables().aggregate_gradation.back().upper_m.has_value());
}

TEST_CASE("paper: Table 2 Burgers values as printed", "[paper]") {
  const auto& b = tables().burgers;
  REQUIRE(b.size() == 3);
  CHECK(b[0].temperature_K == Approx(423.15));
  CHECK(b[0].E1_Pa == Approx(15.12e6));
  CHECK(b[0].eta1_Pa_s == Approx(530.09e6));
  CHECK(b[1].E2_Pa == Approx(11.63e6));
  CHECK(b[2].temperature_K == Approx(373.15));
  CHECK(b[2].eta2_Pa_s == Approx(3.33e6));
}

TEST_CASE("paper: Table 4 materials and interactions", "[paper]") {
  CHECK(tables().material("steel").youngs_modulus_Pa.value() == Approx(200e9));
  CHECK(tables().material("crushed_stone").youngs_modulus_Pa.value() == Approx(350e6));
  CHECK(tables().material("aggregate").poisson_ratio == Approx(0.3));
  CHECK(tables().material("aggregate").assumed == "density");
  CHECK(tables().material("mortar").poisson_ratio == Approx(0.35));
  CHECK_FALSE(tables().material("mortar").youngs_modulus_Pa.has_value());
  CHECK(tables().interaction("particle-particle").static_friction == Approx(0.7));
  CHECK(tables().interaction("particle-geometry").restitution == Approx(0.5));
}

TEST_CASE("paper: Table 5 bands add up to the printed totals", "[paper]") {
  const auto& p = tables().particles;
  REQUIRE(p.bands.size() == 5);
  long lab = 0, field = 0;
  double coated = 0.0, original = 0.0, field_coated = 0.0;
  for (const auto& b : p.bands) {
    lab += b.lab_count;
    field += b.field_count;
    coated += b.lab_coated_volume_m3;
    original += b.lab_volume_m3;
    field_coated += b.field_coated_volume_m3;
  }
  CHECK(lab == 3054);
  CHECK(field == 60321);
  CHECK(p.lab_total_count == 3054);
  CHECK(coated == Approx(p.lab_coated_total_m3).epsilon(1e-4));
  CHECK(original + p.lab_mortar_m3 == Approx(p.lab_total_m3).epsilon(1e-4));
  CHECK(field_coated == Approx(p.field_coated_total_m3).epsilon(1e-4));
}

TEST_CASE("paper: derived sphere sizes and coat factor (PHYSICS.md §1)", "[paper]") {
  const auto sizes = paper::derived_band_sizes(tables().particles);
  const double expected_mm[] = {19.2, 13.6, 9.6, 6.8, 3.8};
  for (std::size_t i = 0; i < 5; ++i) CHECK(sizes[i].lab_mean_diameter_m * 1e3 == Approx(expected_mm[i]).margin(0.05));
  double coarse = 0.0;
  for (const auto& b : tables().particles.bands) coarse += b.lab_volume_m3;
  CHECK(paper::implied_coat_factor(tables().particles.lab_mortar_m3, coarse) == Approx(1.096).margin(5e-4));
  // The lab sample in the 150 mm mould: 33 % voids at 61.23 mm and 25 % at 55 mm (PHYSICS.md §0).
  const double area = std::numbers::pi * 0.075 * 0.075;
  CHECK(1.0 - tables().particles.lab_coated_total_m3 / (area * 0.06123) == Approx(0.33).margin(0.01));
  CHECK(1.0 - tables().particles.lab_coated_total_m3 / (area * 0.055) == Approx(0.25).margin(0.01));
}

TEST_CASE("paper: data/paper/table5_band_sizes.csv is what the derivation gives", "[paper]") {
  const auto file = std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "paper" / "table5_band_sizes.csv";
  CHECK(read_file(file) == paper::band_sizes_csv(paper::derived_band_sizes(tables().particles)));
}

TEST_CASE("paper: Table 6 tracked particle", "[paper]") {
  const auto& t = tables().tracked_particle;
  REQUIRE(t.size() == 4);
  CHECK(t[0].position_m[2] == Approx(0.087));
  CHECK(t[3].temperature_K == Approx(373.15));
  CHECK(t[1].time_s == Approx(0.6));
}
