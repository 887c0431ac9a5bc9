#pragma once
// A test that cannot run in this build (a missing dependency or CPU feature) ends its process
// with skip_return_code, which ctest reports as "Skipped" (SKIP_RETURN_CODE in
// tests/CMakeLists.txt): never a silent pass. Each TEST_CASE runs in its own process under ctest.
#include <cstdio>
#include <cstdlib>

namespace gouge::testing {

inline constexpr int skip_return_code = 77;

[[noreturn]] inline void skip_test(const char* why) {
  std::fprintf(stderr, "SKIPPED: %s\n", why);
  std::fflush(stderr);
  std::exit(skip_return_code);
}

}  // namespace gouge::testing
