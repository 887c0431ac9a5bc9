// Fuzz target: the CLI's value / list / range parser (theory/io/parameter_range.cpp), as in
// `gouge theory closure --I 1e-6:1e-1:60log`. Allowed outcomes: a non-empty list of finite
// numbers, or gouge::ConfigError naming the key. A range lo:hi:N gives N points from lo to hi.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "gouge/support/error.hpp"
#include "gouge/theory/io/parameter_range.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<double> v;
  try {
    v = gouge::theory::io::parse_range("--I", text);
  } catch (const gouge::ConfigError& e) {
    FUZZ_CHECK(e.key() == "--I");
    return 0;
  }
  FUZZ_CHECK(!v.empty());
  for (double x : v) FUZZ_CHECK(std::isfinite(x));
  return 0;
}
