// The documentation's examples are valid input: the scene in docs/scenes.md reads and builds.
#include <filesystem>

#include <catch2/catch.hpp>

#include "common/atomic_file.h"
#include "common/config.h"
#include "dem/scene.h"
#include "dem/system.h"

using namespace pavetwin;

TEST_CASE("docs: the example scene of docs/scenes.md is a valid scene", "[docs]") {
  const auto md = read_file(std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / ".." / "docs" / "scenes.md");
  const auto start = md.find("```yaml\n");
  REQUIRE(start != std::string::npos);
  const auto end = md.find("```", start + 8);
  const std::string yaml = md.substr(start + 8, end - start - 8);
  const auto doc = config::Document::parse(yaml, "docs/scenes.md");
  const dem::Scene sc = dem::read_scene(doc);
  CHECK(sc.particles.size() == 100);
  CHECK(sc.walls.size() == 4);
  dem::System s(sc.model, sc.particles, sc.walls, sc.options, sc.clumps);
  s.run(10);
  CHECK(s.step_count() == 10);
}

TEST_CASE("docs: every bundled scene reads", "[docs]") {
  const auto root = std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "scenes";
  int count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".yaml") continue;
    INFO(entry.path().string());
    const auto doc = config::Document::load(entry.path());
    CHECK_NOTHROW(dem::read_scene(doc));
    ++count;
  }
  CHECK(count >= 10);
}
