// The CLI's parameter grids: single values, lists, lin and log ranges, and their errors.
#include <catch2/catch.hpp>

#include <cmath>

#include "gouge/support/error.hpp"
#include "gouge/theory/io/parameter_range.hpp"

using gouge::theory::io::parse_range;
using Catch::Matchers::WithinRel;

TEST_CASE("parse_range: single values and lists", "[unit]") {
  CHECK(parse_range("I", "1e-4") == std::vector<double>{1e-4});
  CHECK(parse_range("I", "1,2.5,-3") == std::vector<double>{1.0, 2.5, -3.0});
}

TEST_CASE("parse_range: log range keeps typed ends and is geometric", "[unit]") {
  const auto v = parse_range("I", "1e-6:1e-1:60log");
  REQUIRE(v.size() == 60);
  CHECK(v.front() == 1e-6);
  CHECK(v.back() == 1e-1);
  const double ratio = std::pow(1e5, 1.0 / 59.0);
  for (std::size_t k = 1; k < v.size(); ++k) CHECK_THAT(v[k] / v[k - 1], WithinRel(ratio, 1e-12));  // exp/log round-off
}

TEST_CASE("parse_range: lin range, with and without the suffix", "[unit]") {
  const auto a = parse_range("V", "0:0.3:4lin");
  const auto b = parse_range("V", "0:0.3:4");
  REQUIRE(a.size() == 4);
  CHECK(a == b);
  CHECK(a[0] == 0.0);
  CHECK_THAT(a[1], WithinRel(0.1, 1e-15));
  CHECK(a[3] == 0.3);
  CHECK(parse_range("V", "2:2:1") == std::vector<double>{2.0});
}

TEST_CASE("parse_range: bad input names the key", "[unit]") {
  for (const char* bad : {"", "abc", "1e-4x", "1:2", "1:2:0log", "1:2:-3", "0:1:5log", "-1:1:3log", "1:2:1", "1:2:3xyz",
                          "1,,2", "nan", "1e999", "1:2:3:4"}) {
    INFO(bad);
    CHECK_THROWS_AS(parse_range("--I", bad), gouge::ConfigError);
    CHECK_THROWS_WITH(parse_range("--I", bad), Catch::Contains("--I"));
  }
}

TEST_CASE("parse_range: a lin range across the whole double range stays finite", "[unit]") {
  // Found by fuzz/parameter_range: hi − lo overflowed to inf and the middle point was inf.
  const auto v = parse_range("V", "-1e308:1e308:3");
  REQUIRE(v.size() == 3);
  CHECK(v[0] == -1e308);
  CHECK(v[1] == 0.0);
  CHECK(v[2] == 1e308);
  const auto w = parse_range("V", "-1.7e308:1.7e308:101lin");
  for (double x : w) CHECK(std::isfinite(x));
  for (std::size_t k = 1; k < w.size(); ++k) CHECK(w[k] > w[k - 1]);
}
