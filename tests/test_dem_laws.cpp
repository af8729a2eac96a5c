// One conformance checker over every registered contact law, and the tangential and rolling
// behaviour against theory: sliding at mu g, rolling to rest, oblique impacts.
#include <cmath>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

#include "dem_fixtures.h"
#include "dem/laws/rolling_resistance.h"

using namespace pavetwin;
using namespace pavetwin::dem;

namespace {

// Every combination of the registry a scene can name, with damping and friction.
std::vector<std::pair<std::string, InteractionSpec>> all_laws() {
  std::vector<std::pair<std::string, InteractionSpec>> out;
  for (const auto& [name, factory] : normal_law_registry()) {
    for (const std::string tangential : {"mindlin", "linear", "none"}) {
      // mindlin goes with hertz and evcm, linear with linear.
      if (tangential == "mindlin" && name == "linear") continue;
      if (tangential == "linear" && name != "linear") continue;
      if (name == "evcm" && tangential == "none") continue;
      for (const char* rolling : {"none", "constant_torque"}) {
        InteractionSpec s;
        s.normal = name;
        s.tangential = tangential;
        s.restitution = 0.4;
        s.friction = 0.5;
        s.rolling = rolling;
        s.rolling_friction = 0.05;
        s.k_n_N_m = 1e6;
        s.k_t_N_m = 3e5;
        s.mortar = {15.12e6, 530.09e6, 10.52e6, 2.05e6, 0.35};  // Table 2 at 150 C
        out.emplace_back(name + "/" + tangential + "/" + rolling, s);
      }
    }
  }
  return out;
}

}  // namespace

TEST_CASE("laws: conformance of every registered law", "[dem][laws]") {
  const auto laws = all_laws();
  REQUIRE(laws.size() >= 6);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& [name, spec] : laws) {
    INFO(name);
    const ContactModel model = test::model_with(spec);
    // Two spheres with random velocities and spins: action equals reaction (forces and the
    // torques' balance with the force couple), zero force at zero overlap.
    for (int trial = 0; trial < 20; ++trial) {
      Particles p;
      const double r = 0.005;
      const Vec3 dir = Vec3(u(rng), u(rng), u(rng)).normalized();
      p.add(Vec3::Zero(), r, 2500, 0, Vec3(u(rng), u(rng), u(rng)));
      p.add(dir * (2 * r - 1e-5 * (1 + u(rng))), r * 1.3, 2500, 0, Vec3(u(rng), u(rng), u(rng)));
      p.omega[0] = Vec3(u(rng), u(rng), u(rng)) * 50;
      p.omega[1] = Vec3(u(rng), u(rng), u(rng)) * 50;
      if (spec.normal == "evcm" && trial % 2 == 0) {
        // Coated particles: a Burgers mortar bond (with bending and torsion) instead of the bare contact.
        p.set_core(0, r / 1.1);
        p.set_core(1, 1.3 * r / 1.1);
      }
      System s(model, std::move(p), {}, test::options(1e-7));
      s.step();
      const auto& q = s.particles();
      CHECK((q.force[0] + q.force[1]).norm() <= 1e-9 * q.force[0].norm());
      // Total angular momentum change: torques plus the moment of the pair force about the origin.
      const Vec3 total = q.torque[0] + q.torque[1] + q.x[0].cross(q.force[0]) + q.x[1].cross(q.force[1]);
      CHECK(total.norm() <= 1e-6 * q.force[0].norm() * r + 1e-15);
    }
    {
      Particles p;
      p.add(Vec3::Zero(), 0.005, 2500, 0, Vec3(1, 0, 0));
      p.add(Vec3(0.0100001, 0, 0), 0.005, 2500, 0);
      System s(model, std::move(p), {}, test::options(1e-7));
      CHECK(s.particles().force[0].norm() == 0.0);
    }
    // Load-unload cycle with no damping and no sliding: no energy gained.
    {
      InteractionSpec elastic = spec;
      elastic.restitution = 1.0;
      elastic.friction = 10.0;
      elastic.rolling = "none";
      Particles p;
      p.add(Vec3::Zero(), 0.005, 2500, 0, Vec3(0.3, 0.1, 0));
      p.add(Vec3(0.0101, 0, 0), 0.005, 2500, 0, Vec3(-0.3, -0.1, 0));
      System s(test::model_with(elastic), std::move(p), {}, test::options(2e-8));
      const double e0 = s.energy().total();
      for (int k = 0; k < 20000 && s.contact_count() + (k < 10 ? 1 : 0) > 0; ++k) s.step();
      s.run(200);
      CHECK(s.energy().total() <= e0 * (1 + 1e-4));
    }
  }
}

namespace {

// The largest |F_t| / (mu F_n) over every step of an oblique impact (a sphere on a wall, or two
// spheres), with spin, for one law; 0 when the contact never carried a normal force.
double worst_coulomb_ratio(const InteractionSpec& spec, bool wall, double angle_deg, bool coated) {
  const double r = 0.005, v = 2.0, th = angle_deg * std::numbers::pi / 180;
  Particles p;
  p.add(Vec3(0, 0, r * 1.0001), r, 2500, 0, Vec3(v * std::sin(th), 0, -v * std::cos(th)));
  p.omega[0] = Vec3(30, -200, 50);
  std::vector<Wall> walls;
  if (wall) {
    Wall w;
    w.material = 1;
    walls.push_back(w);
  } else {
    p.add(Vec3(0, 0, -r * 1.0001), r, 2500, 0, Vec3(-v * std::sin(th), 0, v * std::cos(th)));
  }
  if (coated) {
    for (std::size_t i = 0; i < p.size(); ++i) p.set_core(i, r / 1.1);
  }
  System s(test::model_with(spec), std::move(p), std::move(walls), test::options(2e-8));
  double worst = 0.0;
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    s.step();
    const auto& q = s.particles();
    const Vec3 n = wall ? Vec3(0, 0, -1) : Vec3(q.x[1] - q.x[0]).normalized();
    const Vec3 f = q.force[0];
    const double fn = -f.dot(n);  // compressive: the force on 0 points away from its partner
    const double ft = (f + fn * n).norm();
    if (fn > 0) {
      touched = true;
      worst = std::max(worst, ft / (spec.friction * fn));
    } else if (touched) {
      break;
    }
    CHECK(ft <= spec.friction * std::max(fn, 0.0) * (1 + 1e-12) + 1e-12);
  }
  CHECK(touched);
  return worst;
}

}  // namespace

TEST_CASE("laws: |F_t| <= mu F_n at every step of damped oblique impacts, for every law", "[dem][laws]") {
  for (auto [name, spec] : all_laws()) {
    spec.restitution = 0.3;  // strong damping: the dashpot alone can exceed the limit at the onset
    const bool evcm = spec.normal == "evcm";
    if (evcm) spec.bond_start_s = 1e9;  // coated and never bonded: the unbonded Hertz-Mindlin contact
    for (const bool wall : {true, false}) {
      for (const double angle : {10.0, 30.0, 60.0, 85.0}) {
        INFO(name << (wall ? " on a wall" : " sphere on sphere") << " at " << angle << " deg");
        worst_coulomb_ratio(spec, wall, angle, evcm);
      }
    }
  }
  // The bare-aggregate EVCM pair (its elastic core contact, eq. 7-10) as well.
  InteractionSpec bare;
  bare.normal = "evcm";
  bare.friction = 0.5;
  bare.mortar = {15.12e6, 530.09e6, 10.52e6, 2.05e6, 0.35};
  worst_coulomb_ratio(bare, false, 30.0, false);
}

TEST_CASE("laws: LIGGGHTS' spring-only Coulomb cap is kept as an option and exceeds mu F_n", "[dem][laws]") {
  InteractionSpec spec;
  spec.restitution = 0.3;
  spec.friction = 0.4;
  const double capped = worst_coulomb_ratio(spec, true, 30.0, false);
  CHECK(capped <= 1.0 + 1e-12);
  spec.coulomb_cap = "liggghts";
  const ContactModel model = test::model_with(spec);
  // The same impact with the spring alone capped: the dashpot adds on top of mu F_n while sticking.
  const double r = 0.005, v = 2.0, th = 30 * std::numbers::pi / 180;
  Particles p;
  p.add(Vec3(0, 0, r * 1.0001), r, 2500, 0, Vec3(v * std::sin(th), 0, -v * std::cos(th)));
  p.omega[0] = Vec3(30, -200, 50);
  Wall w;
  w.material = 1;
  System s(model, std::move(p), {w}, test::options(2e-8));
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    s.step();
    const Vec3 f = s.particles().force[0];
    if (f.z() > 0) worst = std::max(worst, Vec3(f.x(), f.y(), 0).norm() / (spec.friction * f.z()));
    if (k > 100 && f.z() <= 0) break;
  }
  CHECK(worst > 1.5);
}

TEST_CASE("laws: gross sliding impact: impulse ratio mu, tangential restitution and spin as rigid-body theory", "[dem][laws]") {
  // Sphere on a rigid plane at a large angle, no initial spin, sliding throughout: the tangential
  // impulse is mu (1 + e) m v_n, so v_t' = v_t - mu (1 + e) v_n, omega' = (5/2) mu (1 + e) v_n / R and
  // the contact point's tangential restitution e_t = 1 - (7/2) mu (1 + e) v_n / v_t (Chung & Ooi 2011, test 4).
  const Material soft{"polyethylene", 1400.0, 1e9, 0.4};
  for (const char* lever : {"radius", "contact_point"}) {
    InteractionSpec spec;
    spec.restitution = 0.5;
    spec.friction = 0.4;
    spec.lever_arm = lever;
    const double r = 0.0025, vn = 1.0, vt = 3.0;
    Particles p;
    p.add(Vec3(0, 0, r * 1.0001), r, soft.density_kg_m3, 0, Vec3(vt, 0, -vn));
    Wall w;
    w.material = 1;
    System s(test::model_with(spec, soft), std::move(p), {w}, test::options(1e-8));
    double impulse_n = 0, impulse_t = 0, max_overlap = 0;
    for (int k = 0; k < 2000000; ++k) {
      s.step();
      const Vec3 f = s.particles().force[0];
      impulse_n += f.z() * 1e-8;
      impulse_t += -f.x() * 1e-8;
      max_overlap = std::max(max_overlap, r - s.particles().x[0].z());
      if (k > 100 && f.z() <= 0) break;
    }
    const auto& q = s.particles();
    const double e = q.v[0].z() / vn;
    INFO(lever << ": e = " << e << ", overlap/R = " << max_overlap / r);
    CHECK(impulse_t / impulse_n == Approx(spec.friction).epsilon(1e-3));
    CHECK(impulse_t / impulse_n <= spec.friction * (1 + 1e-9));
    CHECK(q.v[0].x() == Approx(vt - spec.friction * (1 + e) * vn).epsilon(1e-3));
    const double spin = 2.5 * spec.friction * (1 + e) * vn / r;
    const double e_t = 1 - 3.5 * spec.friction * (1 + e) * vn / vt;
    const double e_t_sim = (q.v[0].x() - q.omega[0].y() * r) / vt;
    if (std::string(lever) == "radius") {
      CHECK(q.omega[0].y() == Approx(spin).epsilon(1e-3));
      CHECK(e_t_sim == Approx(e_t).epsilon(1e-3));
    } else {
      // The lever R - delta/2 turns the sphere less: about 0.4 delta_max / R short of theory.
      CHECK(q.omega[0].y() < spin);
      CHECK(q.omega[0].y() == Approx(spin * (1 - 0.4 * max_overlap / r)).epsilon(0.1 * max_overlap / r));
    }
  }
}

TEST_CASE("laws: a sliding sphere decelerates at mu g, then rolls at 5/7 of its speed", "[dem][laws]") {
  InteractionSpec spec;
  spec.restitution = 0.5;
  spec.friction = 0.3;
  const double r = 0.01, v0 = 1.0, g = 9.81;
  Particles p;
  // Resting on the wall at its static overlap, moving without spin.
  const double m = 2500 * 4.0 / 3 * std::numbers::pi * r * r * r;
  const double e_eff = effective_youngs_modulus(test::sphere_material(), test::wall_material());
  const double overlap = std::pow(m * g / (4.0 / 3 * e_eff * std::sqrt(r)), 2.0 / 3);
  p.add(Vec3(0, 0, r - overlap), r, 2500, 0, Vec3(v0, 0, 0));
  Wall w;
  w.material = 1;
  System s(test::model_with(spec), std::move(p), {w}, test::options(2e-6, true));
  const double t1 = 0.05;
  s.run(static_cast<long long>(t1 / 2e-6));
  const double a = (s.particles().v[0].x() - v0) / t1;
  CHECK(a == Approx(-spec.friction * g).epsilon(0.01));
  // Sliding ends at t = 2 v0 / (7 mu g); after it the sphere rolls at 5/7 v0.
  s.run(static_cast<long long>((2 * v0 / (7 * spec.friction * g)) / 2e-6));
  CHECK(s.particles().v[0].x() == Approx(5.0 / 7.0 * v0).epsilon(0.01));
  CHECK(s.particles().omega[0].y() * r == Approx(5.0 / 7.0 * v0).epsilon(0.01));
}

TEST_CASE("laws: rolling resistance stops a rolling sphere where theory says", "[dem][laws]") {
  // Constant rolling torque mu_r m g r on a rolling solid sphere: a = -(5/7) mu_r g,
  // stopping distance v0^2 / (2 |a|).
  InteractionSpec spec;
  spec.restitution = 0.5;
  spec.friction = 0.5;
  spec.rolling = "constant_torque";
  spec.rolling_friction = 0.05;
  const double r = 0.01, v0 = 0.1, g = 9.81;
  const double m = 2500 * 4.0 / 3 * std::numbers::pi * r * r * r;
  const double e_eff = effective_youngs_modulus(test::sphere_material(), test::wall_material());
  const double overlap = std::pow(m * g / (4.0 / 3 * e_eff * std::sqrt(r)), 2.0 / 3);
  Particles p;
  p.add(Vec3(0, 0, r - overlap), r, 2500, 0, Vec3(v0, 0, 0));
  p.omega[0] = Vec3(0, v0 / r, 0);
  Wall w;
  w.material = 1;
  System s(test::model_with(spec), std::move(p), {w}, test::options(2e-6, true));
  const double a = 5.0 / 7.0 * spec.rolling_friction * g;
  const double t_stop = v0 / a;
  s.run(static_cast<long long>(1.5 * t_stop / 2e-6));
  CHECK(s.particles().x[0].x() == Approx(v0 * v0 / (2 * a)).epsilon(0.01));
  CHECK(std::abs(s.particles().v[0].x()) < 1e-3 * v0);
}

TEST_CASE("laws: oblique impacts stick at small angles and slide at large ones", "[dem][laws]") {
  // Sphere onto a wall at speed V and angle theta from the normal, no initial spin. Gross sliding
  // throughout the impact needs tan(theta) > (7/2) mu (1 + e) (theta > 75 deg here): then the
  // tangential impulse is mu times the normal one and the spin after impact is
  // omega = 5 mu (1 + e) v_n / (2 r), and the contact point still slides forward. At small angles the
  // contact sticks: the spin stays below that limit and the contact point's tangential velocity is
  // mostly arrested (rigid sticking would stop it; the Mindlin spring's recoil leaves a little).
  InteractionSpec spec;
  spec.restitution = 0.8;
  spec.friction = 0.3;
  const double r = 0.01, v = 1.0;
  auto impact = [&](double theta_deg) {
    const double th = theta_deg * std::numbers::pi / 180;
    Particles p;
    p.add(Vec3(0, 0, r * 1.0001), r, 2500, 0, Vec3(v * std::sin(th), 0, -v * std::cos(th)));
    Wall w;
    w.material = 1;
    System s(test::model_with(spec), std::move(p), {w}, test::options(2e-8));
    s.run(10);
    while (s.particles().x[0].z() < r * 1.00011) s.step();
    return std::pair{s.particles().omega[0].y(), s.particles().v[0].x() - s.particles().omega[0].y() * r};
  };
  const double vn = v;
  // Large angle (80 deg): sliding throughout.
  {
    const double vn80 = v * std::cos(80 * std::numbers::pi / 180);
    const auto [omega, vt_contact] = impact(80);
    CHECK(omega == Approx(5 * spec.friction * (1 + spec.restitution) * vn80 / (2 * r)).epsilon(0.02));
    CHECK(vt_contact > 0);
  }
  // Small angle (2 deg): sticking; spin below the sliding limit, contact velocity reversed.
  {
    const double vn2 = vn * std::cos(2 * std::numbers::pi / 180);
    const auto [omega, vt_contact] = impact(2);
    CHECK(omega < 5 * spec.friction * (1 + spec.restitution) * vn2 / (2 * r));
    CHECK(std::abs(vt_contact) < 0.6 * v * std::sin(2 * std::numbers::pi / 180));
  }
}
