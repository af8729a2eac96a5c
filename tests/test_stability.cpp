// The stability suite at the extremes (issue 9): stiffness from 1 kPa to 1 TPa, time steps from 1e-3
// to 1 of the critical one (above it refused), Burgers viscosities from 1e-3 to 1e9 Pa s with steps
// far beyond their relaxation times, temperatures at and far beyond the mortar table's ends. Each
// case asserts a bounded, finite and correct result within a stated tolerance, or a clear refusal.
// The other extremes live beside their subject: zero/one particle, size ratio 100, all in one cell,
// particles leaving the domain, spawned overlaps (test_dem_extremes.cpp); empty and mixed stacks
// (test_imaging.cpp); grains of one voxel, flat grains, open meshes (test_reconstruct.cpp).
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

#include "common/errors.h"
#include "common/paper_tables.h"
#include "dem/laws/burgers.h"
#include "dem/mortar_temperature.h"
#include "dem/time_step.h"
#include "hertz_impact.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using Catch::Matchers::Contains;

namespace {

constexpr double kRadius = 0.01;  // the impact's spheres [m]

// The impact speed at which two spheres of `m` reach a peak overlap of `fraction` of their radius.
double speed_for_overlap(const Material& m, double fraction) {
  const double mass = m.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3);
  const double e_eff = effective_youngs_modulus(m, m), r_eff = 0.5 * kRadius, m_eff = 0.5 * mass;
  const double d = fraction * kRadius;
  return std::sqrt(16.0 * e_eff * std::sqrt(r_eff) * std::pow(d, 2.5) / (15.0 * m_eff));
}

double rayleigh_step(const Material& m) { return rayleigh_time_step(kRadius, m.density_kg_m3, m); }

}  // namespace

TEST_CASE("stability: Hertz impacts from 1 kPa to 1 TPa keep the set restitution and Hertz's overlap", "[stability]") {
  InteractionSpec spec = test::elastic_frictionless();
  spec.restitution = 0.5;
  for (const double E : {1e3, 1e6, 1e9, 1e12}) {
    const Material m{"grain", 2650.0, E, 0.3};
    const double v = speed_for_overlap(m, 0.01);
    const double mass = m.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3);
    const test::HertzTheory elastic = test::hertz_theory(0.5 * mass, 0.5 * kRadius, effective_youngs_modulus(m, m), v);
    const test::Impact im = test::run_impact(false, v, spec, 0.2 * rayleigh_step(m), m);
    INFO("E = " << E << " Pa, v = " << v << " m/s");
    REQUIRE(std::isfinite(im.rebound_speed));
    CHECK(im.rebound_speed / v == Approx(0.5).epsilon(0.02));
    // Damped: the peak overlap lies below the elastic one, and not far below.
    CHECK(im.peak_overlap < elastic.peak_overlap);
    CHECK(im.peak_overlap > 0.7 * elastic.peak_overlap);
  }
}

TEST_CASE("stability: time steps from 1e-3 to 1 of the critical one stay bounded, above it refused", "[stability]") {
  const Material m = test::sphere_material();
  const double v = 1.0;
  const double mass = m.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3);
  const test::HertzTheory th = test::hertz_theory(0.5 * mass, 0.5 * kRadius, effective_youngs_modulus(m, m), v);
  const double crit = rayleigh_step(m);
  for (const double f : {1e-3, 1e-2, 0.1, 0.5, 1.0}) {
    const test::Impact im = test::run_impact(false, v, test::elastic_frictionless(), f * crit);
    INFO("step " << f << " of the critical one (" << th.contact_time / (f * crit) << " steps a contact)");
    REQUIRE(std::isfinite(im.rebound_speed));
    // Elastic: energy comes back; the larger steps resolve the contact in fewer steps and lose accuracy.
    CHECK(im.rebound_speed == Approx(v).epsilon(f <= 0.1 ? 1e-3 : 0.02));
    CHECK(im.peak_overlap == Approx(th.peak_overlap).epsilon(f <= 0.1 ? 0.01 : 0.1));
  }
  // A step so large that the first one drives the spheres a radius into each other is a blow-up in
  // step 1, not an overlap of the initial positions (which were apart).
  CHECK_THROWS_WITH(test::run_impact(false, v, test::elastic_frictionless(), 0.015), Contains("blew up") && Contains("at step 1") &&
                                                                                       !Contains("initial positions"));
  // Spheres placed a radius deep into each other are the initial positions' fault.
  Particles deep;
  deep.add(Vec3(0, 0, 0), kRadius, m.density_kg_m3, 0, Vec3::Zero());
  deep.add(Vec3(0.5 * kRadius, 0, 0), kRadius, m.density_kg_m3, 0, Vec3::Zero());
  CHECK_THROWS_WITH(System(test::model_with(test::elastic_frictionless(), m), std::move(deep), {}, test::options(0.1 * crit)),
                    Contains("initial positions"));
  // Coated spheres count their cores: a coat a radius deep into another coat, the cores apart, is no
  // blow-up (a small grain in a large one's mortar film); cores more than a core radius deep are.
  Particles coats;
  coats.add(Vec3(0, 0, 0), kRadius, m.density_kg_m3, 0, Vec3::Zero());
  coats.add(Vec3(0.9 * kRadius, 0, 0), kRadius, m.density_kg_m3, 0, Vec3::Zero());
  for (std::size_t i = 0; i < 2; ++i) coats.set_core(i, 0.5 * kRadius);
  Particles cores = coats;
  CHECK_NOTHROW(System(test::model_with(test::elastic_frictionless(), m), std::move(coats), {}, test::options(0.1 * crit)));
  cores.x[1] = Vec3(0.4 * kRadius, 0, 0);
  CHECK_THROWS_WITH(System(test::model_with(test::elastic_frictionless(), m), std::move(cores), {}, test::options(0.1 * crit)),
                    Contains("initial positions") && Contains("cores"));
  const CriticalStep c{crit, "the test's spheres"};
  CHECK(check_time_step(0.5 * crit, c, false) == Approx(0.5));
  CHECK_THROWS_WITH(check_time_step(1.5 * crit, c, false), Contains("critical"));
  CHECK(check_time_step(1.5 * crit, c, true) == Approx(1.5));
}

TEST_CASE("stability: Burgers viscosities from 1e-3 to 1e9 Pa s, steps far beyond their times", "[stability][burgers]") {
  // A 10 mm bond's normal mode (A/L = pi L / 4) with Table 2's stiffnesses at 150 C and the
  // viscosities at their extremes; held force, displacement against the creep J(t) once the step
  // resolves the slower times; always finite and within the creep's bounds.
  const double g = std::numbers::pi * 0.01 / 4.0;
  const double F0 = 10.0;
  for (const double eta_m : {1e-3, 1e3, 1e9})
    for (const double eta_k : {1e-3, 1e3, 1e9})
      for (const double h : {1e-6, 1e-3}) {
        const BurgersConstants k{15.12e6 * g, eta_m * g, 10.52e6 * g, eta_k * g};
        const BurgersStep s = burgers_step(k, h);
        double F = 0.0, uk = 0.0, u = 0.0;
        const int n = 2000;
        bool finite = true;
        double worst = 0.0;
        for (int i = 1; i <= n; ++i) {
          const double du = F0 / s.inv_x - s.y * F - s.kk_over_a * uk;
          burgers_advance(s, F, uk, du);
          u += du;
          finite = finite && std::isfinite(u) && std::isfinite(F) && std::isfinite(uk);
          const double t = i * h;
          // Past 20 steps the creep is judged against J; a Kelvin or Maxwell time shorter than the step
          // is then over, and J(t - h/2) holds to the step's resolution.
          if (i > 20) worst = std::max(worst, std::abs(u - F0 * burgers_creep(k, t - 0.5 * h)) / (F0 * burgers_creep(k, t - 0.5 * h)));
        }
        INFO("eta_m " << eta_m << " Pa s, eta_k " << eta_k << " Pa s, step " << h << " s");
        CHECK(finite);
        CHECK(F == Approx(F0).epsilon(1e-9));
        CHECK(worst < 1e-3);
      }
}

TEST_CASE("stability: mortar constants at the table's ends, beyond it refused or extrapolated finite", "[stability][bond]") {
  const auto tables = paper::load_tables(std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "paper");
  const MortarTable t(tables.burgers);
  for (const double T : {t.min_K(), t.max_K()}) {
    const auto at = t.at(T);
    CHECK_FALSE(at.extrapolated);
    CHECK(at.burgers.E1_Pa > 0);
  }
  CHECK_THROWS_WITH(t.at(t.min_K() - 0.01), Contains("extrapolation"));
  CHECK_THROWS_WITH(t.at(t.max_K() + 0.01), Contains("extrapolation"));
  for (const double T : {273.15 + 20.0, 273.15 + 250.0}) {
    const auto far = t.at(T, Extrapolation::log_linear);
    INFO("T = " << T - 273.15 << " C");
    CHECK(far.extrapolated);
    for (const double value : {far.burgers.E1_Pa, far.burgers.eta1_Pa_s, far.burgers.E2_Pa, far.burgers.eta2_Pa_s}) {
      CHECK(std::isfinite(value));
      CHECK(value > 0);
    }
  }
}

TEST_CASE("stability: a soft material with stiff mortar bonds runs at 0.2 of the bond-aware critical step", "[stability][bond]") {
  // Issue 16's case: particles of E = 1 MPa whose bonds have E1 = 50.9 MPa. The Rayleigh step of the
  // particle material alone is about 7x too long; the critical step must come from the bonds.
  const Material soft{"soft", 2500.0, 1e6, 0.3};
  InteractionSpec spec;
  spec.normal = "evcm";
  spec.restitution = 0.5;
  spec.friction = 0.5;
  spec.mortar = {50.9e6, 600e6, 15e6, 3e6, 0.35};
  const ContactModel model = test::model_with(spec, soft);
  auto lattice = [] {
    Particles p;
    const double r = 0.005, coat = 1.1, gap = 2 * r * 0.999;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) {
          const std::size_t s = p.add(Vec3(i * gap, j * gap, k * gap), r, 2500, 0, Vec3(u(rng), u(rng), u(rng)));
          p.set_core(s, r / coat);
        }
    return p;
  };
  const CriticalStep crit = critical_time_step(lattice(), model, {});
  INFO(crit.limited_by);
  CHECK_THAT(crit.limited_by, Contains("mortar bonds"));
  const double rayleigh = rayleigh_time_step(0.005, 2500, soft);
  CHECK(crit.dt_s < 0.2 * rayleigh);
  // Stable at 0.2 of it: bonded and viscoelastic, the motion decays.
  {
    System s(model, lattice(), {}, test::options(0.2 * crit.dt_s));
    const double e0 = s.energy().kinetic + s.energy().rotational;
    REQUIRE_NOTHROW(s.run(20000));
    CHECK(s.bond_count() > 0);
    CHECK(s.energy().kinetic + s.energy().rotational <= e0);
  }
  // At 0.2 of the particle material's Rayleigh step (the old estimate) it blows up.
  {
    System s(model, lattice(), {}, test::options(0.2 * rayleigh));
    CHECK_THROWS_AS(s.run(20000), InputError);
  }
}
