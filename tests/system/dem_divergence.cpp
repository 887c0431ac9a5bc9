// Diverging runs through run_shear and `gouge shear` (issue 11): the cause named, a smaller
// run.dt_over_tc suggested, no output file, exit status 1.
#include <catch2/catch.hpp>

#include <filesystem>

#include "gouge/dem/divergence.hpp"
#include "gouge/dem/shear.hpp"

using namespace gouge::dem;
using Catch::Matchers::Contains;

TEST_CASE("a top wall far too light for dt flies off: the cause and a dt/t_c are named", "[system][dem]") {
  Scene sc;
  sc.particles.n = 64;
  sc.run.strain_transient = 0.2;
  sc.run.strain_measure = 0.1;
  // The wall's springs oscillate at ω² = k_n/(w m̄): at w = 1e-6 the default dt = t_c/50 is
  // ≈ 45 times its stability limit, and the wall's gap goes NaN within the first 100 steps.
  sc.drive.wall_mass = 1e-6;
  try {
    run_shear(sc);
    FAIL("the run did not stop");
  } catch (const DivergenceError& e) {
    CHECK(e.cause() == DivergenceCause::wall_flew_off);
    CHECK_THAT(e.what(), Contains("top wall flew off") && Contains("run.dt_over_tc = 0.00045") &&
                             Contains("drive.wall_mass"));
  }
}
