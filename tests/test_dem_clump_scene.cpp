// A scene with clump templates: poured dumbbells and spheres settle inside their mould.
#include <algorithm>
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

TEST_CASE("clump scene: bodies renumbered by the Morton reorder checkpoint and resume bit for bit", "[dem][clumps]") {
  const auto scene_file = std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "scenes" / "clump_pour.yaml";
  const Scene sc = read_scene(config::Document::load(scene_file));
  System whole(sc.model, sc.particles, sc.walls, sc.options, sc.clumps);
  whole.run(6000);
  System half(sc.model, sc.particles, sc.walls, sc.options, sc.clumps);
  half.run(3000);
  // The pour has reordered its particles, and with them the bodies (by their first member's slot).
  const auto& ids = half.clumps().id;
  REQUIRE_FALSE(std::is_sorted(ids.begin(), ids.end()));
  const auto& clump = half.particles().clump;
  std::int32_t last = -1;
  for (const std::int32_t c : clump) {
    if (c <= last) continue;  // a member of a body already met
    CHECK(c == last + 1);     // each body first met in slot order
    last = c;
  }
  const std::string state = half.save_state();
  System resumed(sc.model, sc.particles, sc.walls, sc.options, sc.clumps);
  resumed.restore_state(state, "memory");
  CHECK(resumed.save_state() == state);
  resumed.run(3000);
  CHECK(resumed.save_state() == whole.save_state());
  // A checkpoint naming a body the scene lacks is refused.
  std::string foreign = state;
  const std::string id_bytes(reinterpret_cast<const char*>(ids.data()), ids.size() * sizeof(std::int64_t));  // the saved order
  const auto at = foreign.find(id_bytes);
  REQUIRE(at != std::string::npos);
  const std::int64_t stranger = 1000000;
  foreign.replace(at, sizeof stranger, reinterpret_cast<const char*>(&stranger), sizeof stranger);
  System other(sc.model, sc.particles, sc.walls, sc.options, sc.clumps);
  CHECK_THROWS_WITH(other.restore_state(foreign, "memory"), Catch::Matchers::Contains("not one of this scene's bodies"));
}
