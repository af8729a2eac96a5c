// CSV tables with units in the header.
#include <catch2/catch.hpp>

#include "common/csv_table.h"
#include "common/errors.h"

using namespace pavetwin;
namespace dims = pavetwin::units::dims;
using Catch::Matchers::Contains;

TEST_CASE("csv: units in headers convert to SI, comments, quotes and empty cells", "[csv]") {
  const auto t = CsvTable::parse("# source: test\nname,d [mm],E [GPa],note\na,2.5,52,\"x, y\"\nb,,0.35,\n", "t.csv");
  REQUIRE(t.rows() == 2);
  CHECK(t.comments() == "source: test");
  CHECK(t.number(0, "d", dims::length) == Approx(0.0025));
  CHECK(t.number(1, "E", dims::pressure) == Approx(0.35e9));
  CHECK(t.text(0, "note") == "x, y");
  CHECK_FALSE(t.optional_number(1, "d", dims::length).has_value());
  CHECK(t.where(1) == "t.csv:4");  // the comment, the header, row 0, row 1
}

TEST_CASE("csv: errors name the file, line and column", "[csv]") {
  const auto t = CsvTable::parse("d [mm],E [GPa]\n1,x\n", "t.csv");
  CHECK_THROWS_WITH(t.number(0, "E", dims::pressure), Contains("t.csv:2") && Contains("'E'"));
  CHECK_THROWS_WITH(t.number(0, "d", dims::pressure), Contains("t.csv:2") && Contains("'d'") && Contains("length"));
  CHECK_THROWS_WITH(t.number(0, "F", dims::force), Contains("no column 'F'") && Contains("d, E"));
  CHECK_THROWS_WITH(CsvTable::parse("a,b\n1,2,3\n", "t.csv"), Contains("t.csv:2") && Contains("3 cells"));
  CHECK_THROWS_WITH(CsvTable::parse("a [furlong]\n1\n", "t.csv"), Contains("t.csv:1") && Contains("unknown unit"));
  CHECK_THROWS_WITH(CsvTable::parse("# only comments\n", "t.csv"), Contains("no header"));
  CHECK_THROWS_WITH(CsvTable::parse("a\n\"open\n", "t.csv"), Contains("not closed"));
}
