// Burgers constants from DSR curves: synthetic curves made from Table 2 give Table 2 back; noise
// gives honest uncertainties; bad or too few points are refused.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <catch2/catch.hpp>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/paper_tables.h"
#include "dem/burgers_fit.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using Catch::Matchers::Contains;

namespace {
const std::vector<paper::BurgersRow>& table2() {
  static const auto t = paper::load_tables(std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "paper").burgers;
  return t;
}
}  // namespace

TEST_CASE("fit-burgers: synthetic DSR curves of Table 2 give Table 2 back", "[burgers_fit]") {
  const auto data = synthetic_dsr(table2(), 0.35, 0.01, 100.0, 5);
  const DsrFitResult r = fit_dsr(data, 0.35, ShiftModel::free, 0.0);
  REQUIRE(r.fits.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& got = r.fits[i].tensile;
    const auto& want = table2()[i];
    INFO("T = " << want.temperature_K - 273.15 << " C");
    CHECK(got.temperature_K == Approx(want.temperature_K));
    CHECK(got.E1_Pa == Approx(want.E1_Pa).epsilon(1e-3));
    CHECK(got.eta1_Pa_s == Approx(want.eta1_Pa_s).epsilon(1e-3));
    CHECK(got.E2_Pa == Approx(want.E2_Pa).epsilon(1e-3));
    CHECK(got.eta2_Pa_s == Approx(want.eta2_Pa_s).epsilon(1e-3));
    CHECK(r.fits[i].rms_log_modulus < 1e-6);
  }
  CHECK(r.reference_K == Approx(423.15));
  // Colder mortar is stiffer and more viscous: its curve shifts to lower reduced frequency... or
  // higher log aT; the reference's shift is zero.
  CHECK(r.shifts[0].log10_aT == 0.0);
  CHECK(r.shifts[2].log10_aT > r.shifts[1].log10_aT);
}

TEST_CASE("fit-burgers: noisy curves give the constants within their stated uncertainty", "[burgers_fit]") {
  auto data = synthetic_dsr(table2(), 0.35, 0.01, 100.0, 8);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (auto& d : data) {
    d.G_star_Pa *= std::pow(10.0, 0.005 * noise(rng));  // about 1 % scatter in |G*|
    d.phase_rad += 0.005 * noise(rng);                  // about 0.3 deg
  }
  const DsrFitResult r = fit_dsr(data, 0.35, ShiftModel::arrhenius, 0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& f = r.fits[i];
    const double got[4] = {f.tensile.E1_Pa, f.tensile.eta1_Pa_s, f.tensile.E2_Pa, f.tensile.eta2_Pa_s};
    const double want[4] = {table2()[i].E1_Pa, table2()[i].eta1_Pa_s, table2()[i].E2_Pa, table2()[i].eta2_Pa_s};
    for (int k = 0; k < 4; ++k) {
      INFO("T row " << i << " constant " << k << ": rel std " << f.relative_std[static_cast<std::size_t>(k)]);
      CHECK(f.relative_std[static_cast<std::size_t>(k)] > 0.0);
      CHECK(std::abs(std::log(got[k] / want[k])) < 4.0 * f.relative_std[static_cast<std::size_t>(k)] + 1e-9);
    }
  }
  REQUIRE(r.model_params.size() == 1);
  CHECK(r.model_params[0] > 0.0);  // an activation energy
}

TEST_CASE("fit-burgers: bad and too few points are refused", "[burgers_fit]") {
  auto data = synthetic_dsr(table2(), 0.35, 1.0, 10.0, 1);
  CHECK_THROWS_WITH(fit_dsr(data, 0.35, ShiftModel::free, 0.0), Contains("at least 5"));
  CHECK_THROWS_WITH(fit_dsr({}, 0.35, ShiftModel::free, 0.0), Contains("no DSR points"));
  // One frequency repeated six times is one point of the curve, not six.
  auto repeated = synthetic_dsr(table2(), 0.35, 1.0, 10.0, 6);
  for (auto& q : repeated) q.omega_rad_s = 2.0 * M_PI * 1.0;
  CHECK_THROWS_WITH(fit_dsr(repeated, 0.35, ShiftModel::free, 0.0), Contains("1 distinct frequency") && Contains("at least 5 distinct"));
  // A curve stiffer than the reference model's glassy modulus at every frequency lies on no shift
  // of it: the search ends at its bound, and the result says so.
  auto stiff = synthetic_dsr(table2(), 0.35, 0.1, 100.0, 4);
  const double hottest = std::max_element(stiff.begin(), stiff.end(), [](const auto& a, const auto& b) { return a.temperature_K < b.temperature_K; })->temperature_K;
  for (auto& q : stiff) {
    if (q.temperature_K != hottest) q.G_star_Pa *= 1e6;
  }
  const auto fit = fit_dsr(stiff, 0.35, ShiftModel::free, 0.0);
  REQUIRE_FALSE(fit.warnings.empty());
  CHECK_THAT(fit.warnings.front(), Contains("search bound"));
  CHECK(std::any_of(fit.shifts.begin(), fit.shifts.end(), [](const auto& sh) { return sh.at_search_bound; }));
  CHECK_THROWS_WITH(fit_dsr(synthetic_dsr(table2(), 0.35, 0.1, 100.0, 3), 0.35, ShiftModel::free, 300.0),
                    Contains("reference temperature"));
  const auto dir = std::filesystem::temp_directory_path() / "pavetwin_dsr";
  write_file_atomically(dir / "bad.csv", "temperature [C],frequency [Hz],G_star [Pa],phase_angle [deg]\n150,1,1000,95\n");
  CHECK_THROWS_WITH(read_dsr(dir / "bad.csv"), Contains("bad.csv:2") && Contains("(0, 90) deg"));
  write_file_atomically(dir / "neg.csv", "temperature [C],frequency [Hz],G_star [Pa],phase_angle [deg]\n150,1,-5,45\n");
  CHECK_THROWS_WITH(read_dsr(dir / "neg.csv"), Contains("neg.csv:2") && Contains("G_star"));
  write_file_atomically(dir / "unit.csv", "temperature [C],frequency [Hz],G_star [m],phase_angle [deg]\n150,1,5,45\n");
  CHECK_THROWS_WITH(read_dsr(dir / "unit.csv"), Contains("G_star") && Contains("pressure"));
}

TEST_CASE("fit-burgers: with 5 % noise the constants come back within 10 %", "[burgers_fit]") {
  auto data = synthetic_dsr(table2(), 0.35, 0.01, 100.0, 10);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (auto& d : data) {
    d.G_star_Pa *= 1.0 + noise(rng);
    d.phase_rad *= 1.0 + 0.2 * noise(rng);  // 1 % on the phase
  }
  const DsrFitResult r = fit_dsr(data, 0.35, ShiftModel::free, 0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& f = r.fits[i].tensile;
    const auto& w = table2()[i];
    INFO("T row " << i);
    CHECK(f.E1_Pa == Approx(w.E1_Pa).epsilon(0.10));
    CHECK(f.eta1_Pa_s == Approx(w.eta1_Pa_s).epsilon(0.10));
    CHECK(f.E2_Pa == Approx(w.E2_Pa).epsilon(0.10));
    CHECK(f.eta2_Pa_s == Approx(w.eta2_Pa_s).epsilon(0.10));
  }
}
