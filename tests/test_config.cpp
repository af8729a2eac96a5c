// The YAML reader: typed, unit-checked values; every kind of bad input gives an error that names
// the file, the line and the key; the resolved copy is complete and readable again.
#include <array>
#include <filesystem>
#include <string_view>

#include <catch2/catch.hpp>

#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"

using namespace pavetwin;
using namespace pavetwin::config;
namespace dims = pavetwin::units::dims;
using Catch::Matchers::Contains;

namespace {

constexpr std::array<std::string_view, 2> kModes{"gyratory", "roller"};

// Reads a small gyratory-like scene; the shape every scene reader has.
struct Scene {
  double diameter, height, pressure, angle, rate, temperature;
  long long gyrations;
  std::string mode;
};

Scene read_scene(const Document& doc) {
  const Section root = doc.root();
  Scene s{};
  s.mode = root.choice("mode", kModes);
  const Section mould = root.section("mould");
  s.diameter = mould.quantity("diameter", dims::length, Range::positive());
  s.height = mould.quantity_or("height", dims::length, "61.23 mm", Range::positive());
  const Section load = root.section("load");
  s.pressure = load.quantity("pressure", dims::pressure, Range::positive());
  s.angle = load.quantity("angle", dims::angle, Range::closed(0.0, 0.1));
  s.rate = load.quantity("rate", dims::angular_velocity, Range::positive());
  s.gyrations = load.integer_or("gyrations", 100, Range::at_least(1));
  s.temperature = root.quantity("temperature", dims::temperature, Range::closed(273.15, 473.15));
  doc.finish();
  return s;
}

constexpr const char* kGood = R"(mode: gyratory
mould:
  diameter: 150 mm
load:
  pressure: 600 kPa
  angle: 0.82 deg
  rate: 30 rpm
temperature: 150 C
)";

// Replaces the first occurrence of `from` in the good scene by `to`.
std::string variant(std::string_view from, std::string_view to) {
  std::string s = kGood;
  const auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  s.replace(pos, from.size(), to);
  return s;
}

std::string error_of(const std::string& text) {
  try {
    read_scene(Document::parse(text, "scene.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("no error for:\n" << text);
  return {};
}

}  // namespace

TEST_CASE("config: a valid scene reads to SI values with defaults", "[config]") {
  const Scene s = read_scene(Document::parse(kGood, "scene.yaml"));
  CHECK(s.diameter == Approx(0.15));
  CHECK(s.height == Approx(0.06123));
  CHECK(s.pressure == Approx(600e3));
  CHECK(s.angle == Approx(0.0143117));
  CHECK(s.rate == Approx(3.14159265));
  CHECK(s.temperature == Approx(423.15));
  CHECK(s.gyrations == 100);
  CHECK(s.mode == "gyratory");
}

TEST_CASE("config: the resolved file holds the defaults and reads back the same", "[config]") {
  const auto doc = Document::parse(kGood, "scene.yaml");
  const Scene a = read_scene(doc);
  const std::string resolved = doc.resolved_yaml();
  CHECK_THAT(resolved, Contains("height: 61.23 mm"));
  CHECK_THAT(resolved, Contains("gyrations: 100"));
  const Scene b = read_scene(Document::parse(resolved, "resolved.yaml"));
  CHECK(a.height == b.height);
  CHECK(a.gyrations == b.gyrations);
  CHECK(a.temperature == b.temperature);

  const auto dir = std::filesystem::temp_directory_path() / "pavetwin_test_config";
  std::filesystem::remove_all(dir);
  doc.write_resolved(dir / "scene.resolved.yaml");
  CHECK(read_file(dir / "scene.resolved.yaml") == resolved);
  CHECK_FALSE(std::filesystem::exists(dir / "scene.resolved.yaml.tmp"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("config bad input: unknown key, with the nearest valid one", "[config]") {
  const auto e = error_of(variant("  diameter: 150 mm", "  diameter: 150 mm\n  diamter: 150 mm"));
  CHECK_THAT(e, Contains("scene.yaml:4") && Contains("unknown key 'mould.diamter'") && Contains("did you mean 'diameter'"));
}

TEST_CASE("config bad input: missing unit", "[config]") {
  const auto e = error_of(variant("150 mm", "150"));
  CHECK_THAT(e, Contains("scene.yaml:3") && Contains("'mould.diameter'") && Contains("has no unit") && Contains("mm"));
}

TEST_CASE("config bad input: wrong dimension", "[config]") {
  const auto e = error_of(variant("600 kPa", "600 mm"));
  CHECK_THAT(e, Contains("scene.yaml:5") && Contains("'load.pressure'") && Contains("length") && Contains("kPa"));
}

TEST_CASE("config bad input: NaN", "[config]") {
  const auto e = error_of(variant("0.82 deg", ".nan deg"));
  CHECK_THAT(e, Contains("'load.angle'"));
  const auto e2 = error_of(variant("0.82 deg", "nan deg"));
  CHECK_THAT(e2, Contains("scene.yaml:6") && Contains("'load.angle'") && Contains("NaN"));
}

TEST_CASE("config bad input: out of range", "[config]") {
  const auto e = error_of(variant("150 C", "250 C"));
  CHECK_THAT(e, Contains("scene.yaml:8") && Contains("'temperature'") && Contains("out of range") && Contains("[0 C, 200 C]"));
  const auto e2 = error_of(variant("150 mm", "-150 mm"));
  CHECK_THAT(e2, Contains("'mould.diameter'") && Contains("> 0 m"));
}

TEST_CASE("config bad input: missing required key", "[config]") {
  const auto e = error_of(variant("  rate: 30 rpm\n", ""));
  CHECK_THAT(e, Contains("scene.yaml:5") && Contains("'load.rate'") && Contains("is required") && Contains("rpm"));
}

TEST_CASE("config bad input: unknown unit", "[config]") {
  const auto e = error_of(variant("30 rpm", "30 rpn"));
  CHECK_THAT(e, Contains("scene.yaml:7") && Contains("'load.rate'") && Contains("unknown unit"));
}

TEST_CASE("config bad input: malformed number", "[config]") {
  const auto e = error_of(variant("600 kPa", "six hundred kPa"));
  CHECK_THAT(e, Contains("'load.pressure'") && Contains("does not start with a number"));
}

TEST_CASE("config bad input: a value where a mapping belongs", "[config]") {
  const auto e = error_of(variant("mould:\n  diameter: 150 mm", "mould: 150 mm"));
  CHECK_THAT(e, Contains("'mould'") && Contains("mapping"));
}

TEST_CASE("config bad input: a mapping where a value belongs", "[config]") {
  const auto e = error_of(variant("temperature: 150 C", "temperature:\n  value: 150 C"));
  CHECK_THAT(e, Contains("'temperature'") && Contains("single value"));
}

TEST_CASE("config bad input: a word outside the choices", "[config]") {
  const auto e = error_of(variant("mode: gyratory", "mode: gyratroy"));
  CHECK_THAT(e, Contains("scene.yaml:1") && Contains("'mode'") && Contains("gyratory, roller") &&
                    Contains("did you mean 'gyratory'"));
}

TEST_CASE("config bad input: duplicate key", "[config]") {
  const auto e = error_of(variant("  angle: 0.82 deg", "  angle: 0.82 deg\n  angle: 1 deg"));
  CHECK_THAT(e, Contains("scene.yaml:7") && Contains("'load.angle'") && Contains("twice"));
}

TEST_CASE("config bad input: not a whole number", "[config]") {
  const auto e = error_of(variant("  rate: 30 rpm", "  rate: 30 rpm\n  gyrations: 12.5"));
  CHECK_THAT(e, Contains("'load.gyrations'") && Contains("whole number"));
}

TEST_CASE("config bad input: infinity", "[config]") {
  const auto e = error_of(variant("600 kPa", "inf kPa"));
  CHECK_THAT(e, Contains("'load.pressure'") && Contains("infinite"));
}

TEST_CASE("config bad input: key without a value", "[config]") {
  const auto e = error_of(variant("temperature: 150 C", "temperature:"));
  CHECK_THAT(e, Contains("scene.yaml:8") && Contains("'temperature'") && Contains("has no value"));
}

TEST_CASE("config bad input: broken YAML names the line", "[config]") {
  CHECK_THROWS_WITH(Document::parse("a: 1\nb: [1, 2\n", "scene.yaml"), Contains("scene.yaml:") && Contains("not valid YAML"));
}

TEST_CASE("config bad input: empty and missing files", "[config]") {
  CHECK_THROWS_WITH(Document::parse("", "scene.yaml"), Contains("scene.yaml") && Contains("empty"));
  CHECK_THROWS_WITH(Document::load("/nonexistent/scene.yaml"), Contains("/nonexistent/scene.yaml") && Contains("does not exist"));
}

TEST_CASE("config: lists of quantities and of mappings", "[config]") {
  const auto doc = Document::parse(R"(passes: [150 C, 100 C]
walls:
  - {type: plane, z: 0 mm}
  - {type: plane, z: 90 mm}
)",
                                   "s.yaml");
  const auto temps = doc.root().quantity_list("passes", dims::temperature);
  REQUIRE(temps.size() == 2);
  CHECK(temps[1] == Approx(373.15));
  const auto walls = doc.root().sections("walls");
  REQUIRE(walls.size() == 2);
  CHECK(walls[1].path() == "walls[1]");
  CHECK(walls[1].quantity("z", dims::length) == Approx(0.09));
  CHECK_THROWS_WITH(doc.finish(), Contains("walls[0].type"));
  const auto bad = Document::parse("passes: [150 C, 100 mm]\n", "s.yaml");
  CHECK_THROWS_WITH(bad.root().quantity_list("passes", dims::temperature), Contains("'passes'") && Contains("item 2"));
}

TEST_CASE("config: edit distance", "[config]") {
  CHECK(edit_distance("diameter", "diamter") == 1);
  CHECK(edit_distance("", "abc") == 3);
  CHECK(edit_distance("kitten", "sitting") == 3);
}
