// A scene with clump templates: poured dumbbells and spheres settle inside their mould.
#include <cmath>
#include <filesystem>

#include <catch2/catch.hpp>

#include "common/config.h"
#include "dem/scene.h"
#include "dem/insertion.h"
#include "dem/system.h"

using namespace pavetwin;
using namespace pavetwin::dem;

TEST_CASE("clump scene: dumbbells and spheres poured into a mould settle inside it", "[dem][clumps]") {
  const auto scene_file = std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "scenes" / "clump_pour.yaml";
  const auto doc = config::Document::load(scene_file);
  const Scene sc = read_scene(doc);
  REQUIRE(sc.clumps.size() == 60);
  REQUIRE(sc.particles.size() == 220);
  // Each clump's volume-equivalent diameter lies in the group's range.
  for (std::size_t c = 0; c < sc.clumps.size(); ++c) {
    const double d = std::cbrt(6.0 * sc.clumps.mass[c] / 2650.0 / 3.14159265358979);
    CHECK(d >= 0.006 - 1e-12);
    CHECK(d <= 0.009 + 1e-12);
  }
  System s(sc.model, sc.particles, sc.walls, sc.options, sc.clumps);
  SettleOptions so;
  so.kinetic_ratio = 1e-4;
  so.max_time_s = 1.0;
  CHECK(settle(s, so).settled);
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    const Vec3& x = s.particles().x[i];
    const double r = s.particles().radius[i];
    CHECK(std::hypot(x.x(), x.y()) + r < 0.030 + 0.05 * r);
    CHECK(x.z() - r > -0.05 * r);
  }
}
