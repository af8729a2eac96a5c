// Clumps: templates (analytic volumes and inertia, files), rigid-body rotation (torque-free
// precession), and clumps in contact.
#include <cmath>
#include <filesystem>
#include <numbers>

#include <catch2/catch.hpp>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "dem/clumps.h"
#include "dem/portable_state.h"
#include "dem_fixtures.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using Catch::Matchers::Contains;

TEST_CASE("clumps: dumbbell template volume and inertia are exact", "[dem][clumps]") {
  const double r = 0.01, pi = std::numbers::pi;
  for (const double a : {0.0, 0.3 * r, 0.7 * r}) {
    const ClumpTemplate t = dumbbell_template(r, a);
    const double d = 2 * a;
    // Two balls minus their lens: V = 2 (4/3) pi r^3 - pi (4 r + d) (2 r - d)^2 / 12.
    const double lens = pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0;
    CHECK(t.volume_m3 == Approx(2 * 4.0 / 3.0 * pi * r * r * r - lens).epsilon(1e-6));
  }
  const ClumpTemplate one = dumbbell_template(r, 0.0);
  CHECK(one.inertia_per_density_m5.z() == Approx(0.4 * one.volume_m3 * r * r).epsilon(1e-6));
  CHECK(one.inertia_per_density_m5.x() == Approx(one.inertia_per_density_m5.z()).epsilon(1e-6));
  const ClumpTemplate big = dumbbell_template(r, 0.5 * r).scaled(2.0);
  CHECK(big.volume_m3 == Approx(8 * dumbbell_template(r, 0.5 * r).volume_m3));
  CHECK(big.bounding_radius() == Approx(2 * 1.5 * r));
}

TEST_CASE("clumps: template files round-trip and bad files are refused", "[dem][clumps]") {
  const auto dir = std::filesystem::temp_directory_path() / "pavetwin_clump_files";
  std::filesystem::create_directories(dir);
  const ClumpTemplate t = dumbbell_template(0.004, 0.002);
  save_clump_template(t, dir / "t.json");
  const ClumpTemplate u = load_clump_template(dir / "t.json");
  CHECK(u.radii_m == t.radii_m);
  CHECK(u.volume_m3 == t.volume_m3);
  CHECK(u.inertia_per_density_m5 == t.inertia_per_density_m5);
  write_file_atomically(dir / "bad.json", R"({"format": "pavetwin-clump-template/1", "volume_m3": 1e-6,
    "principal_inertia_per_density_m5": [1, 1], "spheres": []})");
  CHECK_THROWS_WITH(load_clump_template(dir / "bad.json"), Contains("bad.json") && Contains("3 values"));
  write_file_atomically(dir / "neg.json", R"({"format": "pavetwin-clump-template/1", "volume_m3": 1e-6,
    "principal_inertia_per_density_m5": [1, 1, 1], "spheres": [{"x_m": 0, "y_m": 0, "z_m": 0, "radius_m": -1}]})");
  CHECK_THROWS_WITH(load_clump_template(dir / "neg.json"), Contains("neg.json") && Contains("radius"));
  write_file_atomically(dir / "junk.json", "{not json");
  CHECK_THROWS_WITH(load_clump_template(dir / "junk.json"), Contains("not valid JSON"));
}

TEST_CASE("clumps: torque-free precession of a symmetric top", "[dem][clumps]") {
  // Body-frame angular velocity of a symmetric top (I1 = I2 != I3), from Euler's equations:
  // omega3 constant, (omega1, omega2) = A (cos Omega t, sin Omega t) with Omega = (I3 - I1) / I1 omega3.
  const ClumpTemplate t = dumbbell_template(0.01, 0.006);
  Particles p;
  Clumps c;
  add_clump(p, c, t, Vec3::Zero(), Quat::Identity(), 2500.0, 0);
  const Vec3 I = c.inertia[0];
  const Vec3 w_body0(3.0, 0.0, 5.0);
  c.L[0] = Vec3(I.x() * w_body0.x(), I.y() * w_body0.y(), I.z() * w_body0.z());
  System s(test::model_with(test::elastic_frictionless()), p, {}, test::options(1e-5), c);
  const double e0 = s.energy().rotational;
  const double L0 = s.clumps().L[0].norm();
  const double T = 2.0;
  s.run(static_cast<long long>(T / 1e-5));
  const Quat q = s.clumps().q[0];
  const Vec3 Lb = q.conjugate() * s.clumps().L[0];
  const Vec3 w_body(Lb.x() / I.x(), Lb.y() / I.y(), Lb.z() / I.z());
  const double Omega = (I.z() - I.x()) / I.x() * w_body0.z();
  CHECK(w_body.z() == Approx(w_body0.z()).epsilon(1e-9));
  CHECK(w_body.x() == Approx(w_body0.x() * std::cos(Omega * T)).margin(1e-3 * w_body0.x()));
  CHECK(w_body.y() == Approx(w_body0.x() * std::sin(Omega * T)).margin(1e-3 * w_body0.x()));
  CHECK(s.energy().rotational == Approx(e0).epsilon(1e-9));
  CHECK(s.clumps().L[0].norm() == Approx(L0).epsilon(1e-12));
}

TEST_CASE("clumps: an asymmetric body keeps its energy and angular momentum", "[dem][clumps]") {
  ClumpTemplate t = dumbbell_template(0.01, 0.004);
  t.inertia_per_density_m5 = Vec3(1.0, 2.0, 3.0) * t.inertia_per_density_m5.z();
  Particles p;
  Clumps c;
  add_clump(p, c, t, Vec3::Zero(), Quat(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized())), 2500.0, 0);
  const Vec3 I = c.inertia[0];
  c.L[0] = c.q[0] * Vec3(I.x() * 4.0, I.y() * 0.1, I.z() * 0.2);  // mostly about the minor axis, tumbling
  System s(test::model_with(test::elastic_frictionless()), p, {}, test::options(1e-5), c);
  const double e0 = s.energy().rotational;
  const Vec3 L0 = s.clumps().L[0];
  s.run(100000);
  CHECK(s.energy().rotational == Approx(e0).epsilon(1e-4));
  CHECK((s.clumps().L[0] - L0).norm() < 1e-12 * L0.norm());
}

TEST_CASE("clumps: a clump's own spheres never push each other", "[dem][clumps]") {
  Particles p;
  Clumps c;
  add_clump(p, c, dumbbell_template(0.005, 0.002), Vec3::Zero(), Quat::Identity(), 2500.0, 0, Vec3(0.1, 0, 0));
  System s(test::model_with(test::elastic_frictionless()), p, {}, test::options(1e-6), c);
  s.run(1000);
  CHECK(s.neighbors().pair_count() == 0);
  CHECK(s.clumps().v[0].x() == Approx(0.1));
  CHECK(s.clumps().x[0].x() == Approx(0.1 * 1e-3));
}

TEST_CASE("clumps: a one-sphere clump bounces like a free sphere", "[dem][clumps]") {
  InteractionSpec spec = test::elastic_frictionless();
  spec.restitution = 0.5;
  auto bounce = [&](bool as_clump) {
    Particles p;
    Clumps c;
    const Vec3 x(0, 0, 0.0101), v(0, 0, -1.0);
    if (as_clump) {
      add_clump(p, c, sphere_template(0.01), x, Quat::Identity(), 2500.0, 0, v);
    } else {
      p.add(x, 0.01, 2500.0, 0, v);
    }
    Wall w;
    w.material = 1;
    System s(test::model_with(spec), p, {w}, test::options(1e-7), c);
    s.run(2000);
    return as_clump ? s.clumps().v[0].z() : s.particles().v[0].z();
  };
  const double free_v = bounce(false);
  CHECK(free_v == Approx(0.5).epsilon(0.01));
  CHECK(bounce(true) == Approx(free_v).epsilon(1e-9));
}

TEST_CASE("clumps: a dumbbell on a floor settles and its checkpoint restores", "[dem][clumps]") {
  InteractionSpec spec;
  spec.restitution = 0.3;
  spec.friction = 0.5;
  Particles p;
  Clumps c;
  add_clump(p, c, dumbbell_template(0.005, 0.003), Vec3(0, 0, 0.02), Quat(Eigen::AngleAxisd(0.7, Vec3::UnitX())), 2500.0, 0);
  for (int i = 0; i < 5; ++i) p.add(Vec3(0.02 * (i + 1), 0, 0.01), 0.004, 2500.0, 0);
  Wall floor;
  floor.material = 1;
  SystemOptions o = test::options(2e-6, true);
  System s(test::model_with(spec), p, {floor}, o, c);
  s.run(300000);
  CHECK(s.clumps().v[0].norm() < 1e-3);
  // Lying on the floor: the axis horizontal, the centre one radius up.
  const Vec3 axis = s.clumps().q[0] * Vec3::UnitZ();
  CHECK(std::abs(axis.z()) < 0.02);
  CHECK(s.clumps().x[0].z() == Approx(0.005).epsilon(0.01));
  const std::string state = s.save_state();
  System r(test::model_with(spec), p, {floor}, o, c);
  r.restore_state(state, "memory");
  s.run(100);
  r.run(100);
  CHECK(r.save_state() == s.save_state());
}

TEST_CASE("clumps: the portable state (a decomposed run's checkpoint) carries the bodies", "[dem][clumps]") {
  // Three dumbbells and four spheres dropped onto a floor, stopped as the first lands, written in
  // the form any rank count reads (dem/portable_state.h) and resumed by one process.
  InteractionSpec spec;
  spec.restitution = 0.3;
  spec.friction = 0.5;
  Particles p;
  Clumps c;
  for (int k = 0; k < 3; ++k) {
    add_clump(p, c, dumbbell_template(0.005, 0.003), Vec3(0.012 * k, 0.001 * k, 0.008 + 0.011 * k),
              Quat(Eigen::AngleAxisd(0.7 + k, Vec3(1, k, 0).normalized())), 2500.0, 0);
  }
  for (int i = 0; i < 4; ++i) p.add(Vec3(0.0082 * i, 0.0005 * i, 0.045), 0.004, 2500.0, 0);
  Wall floor;
  floor.material = 1;
  const SystemOptions o = test::options(2e-6, true);
  System s(test::model_with(spec), p, {floor}, o, c);
  s.run(30000);  // the lowest dumbbell rocks on the floor, the others are still falling
  INFO(s.contact_count() << " contacts, " << s.wall_contact_count() << " with the floor");
  REQUIRE(s.wall_contact_count() > 0);  // their frictional springs with the floor travel with them
  const PortableState st = read_portable_state(portable_state(s), {floor}, o, "memory");
  REQUIRE(st.clumps.size() == 3);
  // Each sphere names its body as the running system does (by the body's id).
  bool members = true;
  for (std::size_t i = 0; i < st.particles.size(); ++i) {
    const std::int32_t mine = s.particles().clump[s.slot_of(st.particles.id[i])];
    members = members && (mine < 0 ? st.particles.clump[i] < 0 : st.clumps.id[st.particles.clump[i]] == s.clumps().id[mine]);
  }
  CHECK(members);
  SystemOptions ro = o;
  ro.warn_overlaps = false;
  System r(test::model_with(spec), st.particles, st.walls, ro, st.clumps);
  apply_portable_state(r, st, true);
  CHECK(r.step_count() == s.step_count());
  s.run(20000);
  r.run(20000);
  double worst = 0.0, spin = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    worst = std::max(worst, (r.clumps().x[k] - s.clumps().x[k]).norm());
    spin = std::max(spin, (r.clumps().L[k] - s.clumps().L[k]).norm() / (s.clumps().L[k].norm() + 1e-30));
  }
  double fell = 0.0;
  for (std::size_t k = 0; k < 3; ++k) fell = std::max(fell, std::abs(s.clumps().x[k].z() - st.clumps.x[k].z()));
  INFO("largest body difference after 20 000 more steps: " << worst << " m (the bodies moved up to " << fell << " m); angular momentum "
                                                               << spin << " relative");
  CHECK(fell > 1e-3);
  // Rounding only: the resumed system builds its own neighbour list (its sums run in another order).
  CHECK(worst < 1e-9);
}

TEST_CASE("clumps: the bundled dumbbell template is the analytic one", "[dem][clumps]") {
  const auto file = std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "clumps" / "dumbbell.json";
  const ClumpTemplate t = load_clump_template(file);
  const ClumpTemplate a = dumbbell_template(0.5, 0.25);
  CHECK(t.volume_m3 == Approx(a.volume_m3).epsilon(1e-12));
  CHECK((t.inertia_per_density_m5 - a.inertia_per_density_m5).norm() < 1e-12);
}
