// The Chung & Ooi (2011) particle-impact benchmarks, run from the plain scenes in
// data/scenes/verification/ (written by its generate.py) and checked against theory computed here
// from each scene's own values: Hertz's peak force, peak overlap and contact time (elastic impacts)
// within 1 %, the set restitution within 0.01, and in the regime of gross sliding, where rigid-body
// theory with Coulomb friction is exact, the rebound's tangential velocity, spin, rebound angle and
// the contact point's tangential restitution within 1 %; the tangential impulse never above mu times
// the normal one. Slow (about a hundred scenes): ctest -L slow.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include <catch2/catch.hpp>

#include "hertz_impact.h"
#include "temp_dir.h"

#include "common/config.h"
#include "common/csv_table.h"
#include "dem/scene.h"
#include "dem/simulation.h"

using namespace pavetwin;
using namespace pavetwin::dem;

namespace {

struct Outcome {
  Scene scene;
  CsvTable history;
  CsvTable final_state;
};

Outcome run(const std::filesystem::path& file) {
  const auto doc = config::Document::load(file);
  Scene sc = read_scene(doc);
  RunOptions ro;
  ro.progress = false;
  ro.output_folder = test::fresh_dir("verification") / file.stem();
  run_scene(sc, doc, ro);
  return {std::move(sc), CsvTable::load(ro.output_folder / "history.csv"), CsvTable::load(ro.output_folder / "particles_final.csv")};
}

// The final table's row of particle `id` (rows are in the engine's slot order).
std::size_t row_of(const CsvTable& t, std::size_t id) {
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.text(i, "id") == std::to_string(id)) return i;
  }
  FAIL("no particle " << id);
  return 0;
}
Vec3 final_v(const CsvTable& t, std::size_t id) {
  using units::dims::velocity;
  const std::size_t i = row_of(t, id);
  return {t.number(i, "vx", velocity), t.number(i, "vy", velocity), t.number(i, "vz", velocity)};
}
Vec3 final_w(const CsvTable& t, std::size_t id) {
  using units::dims::angular_velocity;
  const std::size_t i = row_of(t, id);
  return {t.number(i, "wx", angular_velocity), t.number(i, "wy", angular_velocity), t.number(i, "wz", angular_velocity)};
}

// The largest |F_t| / (mu F_n) over the history's steps in contact (the contact's own frame for a
// pair; the plane's normal z for a plane), and the impulse ratio sum |F_t| / sum F_n.
std::pair<double, double> coulomb_ratio(const CsvTable& h, bool plane, double mu) {
  using units::dims::force;
  double worst = 0, sum_t = 0, sum_n = 0;
  for (std::size_t i = 0; i < h.rows(); ++i) {
    const double fn = plane ? -h.number(i, "plane_fz", force) : h.number(i, "pair_normal_force", force);
    const double ft = plane ? std::hypot(h.number(i, "plane_fx", force), h.number(i, "plane_fy", force))
                            : h.number(i, "pair_tangential_force", force);
    if (fn <= 0) continue;
    worst = std::max(worst, ft / (mu * fn));
    sum_t += ft;
    sum_n += fn;
  }
  return {worst, sum_n > 0 ? sum_t / sum_n : 0.0};
}

// Peak normal force, peak overlap and contact time from the history (every step is a row).
struct Peaks {
  double force = 0, overlap = 0, contact_time = 0;
};
Peaks peaks(const Outcome& o, bool wall) {
  using namespace units::dims;
  const CsvTable& h = o.history;
  const double r = o.scene.particles.radius[0];
  Peaks out;
  double first = -1, last = -1;
  for (std::size_t i = 0; i < h.rows(); ++i) {
    const double f = wall ? -h.number(i, "plane_fz", force) : h.number(i, "pair_normal_force", force);
    const double d = wall ? r - h.number(i, "p0_z", length) : h.number(i, "pair_overlap", length);
    out.force = std::max(out.force, f);
    out.overlap = std::max(out.overlap, d);
    if (f > 0) {
      if (first < 0) first = h.number(i, "time", units::dims::time);
      last = h.number(i, "time", units::dims::time);
    }
  }
  out.contact_time = last - first + o.scene.options.dt_s;
  return out;
}

double restitution_set(const Scene& sc, std::uint16_t partner) { return hertz_restitution_for_eta(sc.model.law(0, partner).hertz.eta_n); }

std::string kind_of(const std::filesystem::path& f) { return f.stem().string().substr(0, 5); }

}  // namespace

TEST_CASE("verification: the eight Chung & Ooi benchmarks against theory", "[slow][verification]") {
  const auto dir = std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "scenes" / "verification";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 100);
  int sliding_checked = 0, hertz_checked = 0;
  for (const auto& file : files) {
    INFO(file.filename().string());
    const std::string kind = kind_of(file);
    const Outcome o = run(file);
    const Scene& sc = o.scene;
    const Particles& p = sc.particles;
    const auto& mats = sc.model.materials();
    const bool plane = !sc.walls.empty();
    const bool fixed = p.size() == 2 && p.prescribed(1);
    const bool pair = p.size() == 2 && !fixed;
    const std::uint16_t partner = plane ? sc.walls[0].material : 0;
    const double e_set = restitution_set(sc, partner);
    const double mu = sc.model.law(0, partner).hertz.friction;
    const double r = p.radius[0], m = p.mass[0], inertia = 0.4 * m * r * r;
    // Normal approach speed (relative), the normal rebound and the measured restitution.
    const Vec3 v0 = p.v[0], w0 = p.omega[0], v1 = final_v(o.final_state, 0), w1 = final_w(o.final_state, 0);
    double vn = -v0.z(), vn_after = v1.z(), m_eff = m, r_eff = r;
    if (pair) {
      vn = v0.z() - p.v[1].z();
      vn_after = final_v(o.final_state, 1).z() - v1.z();
      m_eff = m * p.mass[1] / (m + p.mass[1]);
      r_eff = r * p.radius[1] / (r + p.radius[1]);
    } else if (fixed) {
      r_eff = r * p.radius[1] / (r + p.radius[1]);
    }
    const double e = vn_after / vn;
    CHECK(e == Approx(e_set).margin(0.01));
    // Hertz (elastic impacts).
    if (sc.model.law(0, partner).hertz.eta_n == 0.0) {  // undamped: restitution 1
      const double e_star = effective_youngs_modulus(mats[0], mats[partner]);
      const test::HertzTheory th = test::hertz_theory(m_eff, r_eff, e_star, vn);
      const Peaks pk = peaks(o, plane);
      CHECK(pk.force == Approx(th.peak_force).epsilon(0.01));
      CHECK(pk.overlap == Approx(th.peak_overlap).epsilon(0.01));
      CHECK(pk.contact_time == Approx(th.contact_time).epsilon(0.01));
      ++hertz_checked;
    }
    if (mu == 0.0) continue;
    // Rigid-body theory with Coulomb friction. Sphere 0 on a plane or a fixed sphere below it: its
    // contact point (at -r z) slides at u = v_x - r w_y; two spheres (0 below, 1 above, spinning
    // about y): u = v0_x - v1_x + r (w0_y + w1_y).
    const double pn = (pair ? m_eff : m) * (1 + e) * vn;  // normal impulse on 0 (+z for the plane: up)
    if (!pair) {
      const double u = v0.x() - r * w0.y();
      const double pt = -mu * pn * (u > 0 ? 1 : -1);     // tangential impulse on 0 while sliding
      const double du = pt / m - r * (-r * pt / inertia);  // the change of u: (1/m + r^2/I) pt
      // |F_t| <= mu F_n at every step, so the impulse ratio never exceeds mu.
      const auto [worst, impulse_ratio] = coulomb_ratio(o.history, plane, mu);
      CHECK(worst <= 1 + 1e-7);  // the history prints 9 digits
      CHECK(impulse_ratio <= mu * (1 + 1e-7));
      if (std::abs(du) < 0.5 * std::abs(u)) {
        const double vt_after = v0.x() + pt / m, w_after = w0.y() - r * pt / inertia;
        CHECK(v1.x() == Approx(vt_after).epsilon(0.01));
        CHECK(w1.y() - w0.y() == Approx(w_after - w0.y()).epsilon(0.01));
        CHECK(std::atan2(v1.x(), v1.z()) == Approx(std::atan2(vt_after, e * vn)).epsilon(0.01));
        CHECK((v1.x() - r * w1.y()) / u == Approx((vt_after - r * w_after) / u).epsilon(0.01));
        ++sliding_checked;
      }
    } else {
      const Vec3 v1b = final_v(o.final_state, 1), w1b = final_w(o.final_state, 1);
      const double u = v0.x() - p.v[1].x() + r * (w0.y() + p.omega[1].y());
      const double pt = -mu * pn * (u > 0 ? 1 : -1);
      const auto [worst, impulse_ratio] = coulomb_ratio(o.history, false, mu);
      CHECK(worst <= 1 + 1e-7);  // the history prints 9 digits
      CHECK(impulse_ratio <= mu * (1 + 1e-7));
      if (std::abs(7 * pt / m) < 0.5 * std::abs(u)) {
        CHECK(v1.x() == Approx(v0.x() + pt / m).epsilon(0.01));
        CHECK(v1b.x() == Approx(p.v[1].x() - pt / m).epsilon(0.01));
        CHECK(w1.y() - w0.y() == Approx(r * pt / inertia).epsilon(0.01));
        CHECK(w1b.y() - p.omega[1].y() == Approx(r * pt / inertia).epsilon(0.01));
        ++sliding_checked;
      }
    }
  }
  // Every test with friction has cases in the sliding regime.
  CHECK(sliding_checked >= 40);
  CHECK(hertz_checked >= 6);
}
