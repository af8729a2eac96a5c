// Progress line text, and the cancellation flag.
#include <cstdio>

#include <catch2/catch.hpp>

#include "common/cancel.h"
#include "common/progress.h"

using namespace pavetwin;
using Catch::Matchers::Contains;

TEST_CASE("progress: fraction, rate and time left", "[progress]") {
  const std::string l = Progress::line("simulate", 250, 1000, "steps", 10.0);
  CHECK_THAT(l, Contains("25.0 %") && Contains("25 steps/s") && Contains("30s left"));
  CHECK(Progress::duration(3725) == "1h 02m");
  CHECK(Progress::duration(125) == "2m 05s");
  CHECK(Progress::duration(-1) == "?");
  CHECK_THAT(Progress::line("x", 0, 0, "u", 0), Contains("0.0 %"));
}

TEST_CASE("progress: draws to a given stream and ends the line", "[progress]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  {
    Progress p("work", 10, "items", f);
    p.update(10);
    p.finish();
  }
  std::rewind(f);
  char buf[256] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string s(buf, n);
  CHECK_THAT(s, Contains("work") && Contains("100.0 %"));
  CHECK(s.back() == '\n');
}

TEST_CASE("cancel: the flag is set and cleared", "[progress]") {
  reset_cancel();
  CHECK_FALSE(cancel_requested());
  request_cancel();
  CHECK(cancel_requested());
  reset_cancel();
  CHECK_FALSE(cancel_requested());
}
