// `gouge shear` given values that are each in range but make no sense together, tried as a
// new user would (issue 11): refused before any output, exit 2, the keys named; a removed key
// is unknown; the estimate is printed before the run starts.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "cli_run.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using gouge::testing::run_cli;

namespace {

fs::path scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("gouge-hostile-test-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

const std::string default_scene = std::string(GOUGE_SOURCE_DIR) + "/scenes/default.toml";

}  // namespace

TEST_CASE("gouge shear refuses a run that cannot run, before any output", "[system]") {
  const fs::path out = scratch() / "never.h5";
  for (const std::string set : {"drive.inertial_number=1e-300", "contact.delta=1e-300", "run.sample_every=1e-9"}) {
    INFO(set);
    const auto r = run_cli("shear " + default_scene + " --out " + out.string() + " --set " + set);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Contains(set.substr(0, set.find('='))));
    CHECK_FALSE(fs::exists(out));
    CHECK_THAT(r.out, !Contains("particle-steps/s)"));  // no summary line
  }
}

TEST_CASE("run.integrator is no longer a scene key", "[system]") {
  const auto r = run_cli("shear " + default_scene + " --out " + (scratch() / "x.h5").string() +
                         " --set run.integrator=velocity-verlet");
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Contains("run.integrator") && Contains("unknown key"));
}

TEST_CASE("gouge shear prints the steps and the estimated time before it starts", "[system]") {
  const fs::path out = scratch() / "short.h5";
  // 64 disks, strain 0.05 + 0.05: a second or two
  const auto r = run_cli("shear " + default_scene + " --out " + out.string() +
                         " --set particles.n=64 --set run.strain_transient=0.05 --set run.strain_measure=0.05"
                         " --set run.sample_every=0.01 --set drive.inertial_number=0.05");
  INFO(r.out);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("gouge shear: 64 disks") && Contains("samples x") && Contains("estimated") &&
                        Contains("of CPU time"));
  // the estimate comes before the first progress line
  CHECK(r.out.find("estimated") < r.out.find("prepare time"));
  CHECK(fs::exists(out));
  fs::remove_all(scratch());
}
