// Scene files: parsing, range checks naming the key, --set overrides, round trip, docs.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gouge/dem/io/scene_toml.hpp"
#include "gouge/dem/shear_state.hpp"
#include "gouge/support/error.hpp"

using gouge::ConfigError;
using gouge::dem::io::parse_scene;

namespace {
// The message of the ConfigError thrown by parsing `text` with `overrides`.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "test.toml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("empty scene gives the documented defaults", "[unit]") {
  const auto s = parse_scene("", "empty");
  const gouge::dem::Scene d;
  CHECK(s.particles.n == d.particles.n);
  CHECK(s.contact.mu_p == d.contact.mu_p);
  CHECK(s.drive.mode == gouge::dem::DriveMode::walls);
  CHECK(s.run.dt_over_tc == d.run.dt_over_tc);
}

TEST_CASE("keys are read with their types", "[unit]") {
  const auto s = parse_scene(R"(
[particles]
n = 123
polydispersity = "uniform"
[contact]
mu_p = 0
delta = 1e-4
[drive]
mode = "lees-edwards"
control = "volume"
phi = 0.8
[measure]
pdf_x = false
)", "t");
  CHECK(s.particles.n == 123);
  CHECK(s.particles.polydispersity == gouge::dem::Polydispersity::uniform);
  CHECK(s.contact.mu_p == 0.0);
  CHECK(s.contact.delta == 1e-4);
  CHECK(s.drive.mode == gouge::dem::DriveMode::lees_edwards);
  CHECK(s.drive.control == gouge::dem::Control::volume);
  CHECK_FALSE(s.measure.pdf_x);
}

TEST_CASE("bad input names the key and the allowed range", "[unit]") {
  using Catch::Matchers::Contains;
  CHECK_THAT(error_of("[contact]\nmu_p = -0.1\n"), Contains("contact.mu_p") && Contains("[0, 10]"));
  CHECK_THAT(error_of("[contact]\ndelta = 0\n"), Contains("contact.delta") && Contains("(0, 0.1]"));
  CHECK_THAT(error_of("[contact]\nrestitution = 1.5\n"), Contains("contact.restitution"));
  CHECK_THAT(error_of("[particles]\nn = 1\n"), Contains("particles.n") && Contains("[8, 10000000]"));
  CHECK_THAT(error_of("[particles]\nn = 2.5\n"), Contains("particles.n") && Contains("integer"));
  CHECK_THAT(error_of("[contact]\nmu = 0.3\n"), Contains("contact.mu") && Contains("unknown key") && Contains("mu_p"));
  CHECK_THAT(error_of("[contacts]\nmu_p = 0.3\n"), Contains("contacts") && Contains("unknown section"));
  CHECK_THAT(error_of("[drive]\nmode = \"couette\"\n"), Contains("drive.mode") && Contains("lees-edwards"));
  CHECK_THAT(error_of("[measure]\nchi = 1\n"), Contains("measure.chi") && Contains("true or false"));
  CHECK_THAT(error_of("[contact]\nmu_p = \"high\"\n"), Contains("contact.mu_p") && Contains("number"));
  CHECK_THAT(error_of("[run]\nsample_every = 5\nstrain_measure = 1\n"), Contains("run.sample_every"));
  CHECK_THAT(error_of("[measure]\npdf_x_min = 1\npdf_x_max = 0.5\n"), Contains("measure.pdf_x_max"));
  CHECK_THAT(error_of("[contact\n"), Contains("test.toml") && Contains("line"));
}

TEST_CASE("overrides (--set) apply one key after the file, with the same checks", "[unit]") {
  using Catch::Matchers::Contains;
  const auto s = parse_scene("[contact]\nmu_p = 0.3\n", "t", {"contact.mu_p=0", "drive.mode=lees-edwards",
                                                               "measure.chi=false", "particles.n=64"});
  CHECK(s.contact.mu_p == 0.0);
  CHECK(s.drive.mode == gouge::dem::DriveMode::lees_edwards);
  CHECK_FALSE(s.measure.chi);
  CHECK(s.particles.n == 64);
  CHECK_THAT(error_of("", {"contact.mu_p=abc"}), Contains("contact.mu_p") && Contains("not a number"));
  CHECK_THAT(error_of("", {"contact.mu_p=-1"}), Contains("contact.mu_p") && Contains("[0, 10]"));
  CHECK_THAT(error_of("", {"contact.nope=1"}), Contains("contact.nope"));
  CHECK_THAT(error_of("", {"mu_p"}), Contains("section.key=value"));
  CHECK_THAT(error_of("", {"particles.n=10x"}), Contains("particles.n"));
}

TEST_CASE("the resolved scene round-trips through TOML", "[unit]") {
  const auto s = parse_scene("", "t", {"contact.delta=3.2e-5", "drive.inertial_number=2e-5", "particles.seed=987654321",
                                       "drive.mode=lees-edwards", "measure.profile=false"});
  const auto text = gouge::dem::io::to_toml(s);
  const auto back = parse_scene(text, "resolved");
  CHECK(gouge::dem::io::to_toml(back) == text);
  CHECK(back.contact.delta == s.contact.delta);  // exact: fmt's shortest round-trip format
  CHECK(back.particles.seed == 987654321u);
}

TEST_CASE("docs/scene.md lists every key with its range and default", "[unit]") {
  std::ifstream in(std::string(GOUGE_SOURCE_DIR) + "/docs/scene.md");
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& k : gouge::dem::io::key_docs()) {
    INFO(k.name);
    const std::string row = "| `" + k.name + "` | " + k.type + " | " + k.allowed + " | `" + k.default_value + "` |";
    CHECK(doc.find(row) != std::string::npos);
  }
}

TEST_CASE("every shipped scene file parses", "[unit]") {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(GOUGE_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    INFO(entry.path());
    CHECK_NOTHROW(gouge::dem::io::load_scene(entry.path().string()));
    ++count;
  }
  CHECK(count >= 5);  // default, two bench twins, paper scenes
}

TEST_CASE("the simulator refuses a dt the tangential spring cannot take", "[unit]") {
  using Catch::Matchers::Contains;
  // k_t/k_n = 10: the stick mode blows up from dt/t_c ≈ 0.15 (docs/work_precision.md), inside
  // the key's own range (0, 0.2]; validate_scene lowers the limit to 0.2·sqrt(0.05) = 0.0447.
  auto s = parse_scene("", "t", {"contact.kt_over_kn=10", "run.dt_over_tc=0.1"});
  CHECK_THROWS_WITH(gouge::dem::validate_scene(s), Contains("run.dt_over_tc") && Contains("tangential"));
  s.run.dt_over_tc = 0.04;
  CHECK_NOTHROW(gouge::dem::validate_scene(s));
  // And the key table's ranges are enforced there too, for scenes built in code.
  s.contact.mu_p = -1;
  CHECK_THROWS_WITH(gouge::dem::validate_scene(s), Contains("contact.mu_p"));
}

TEST_CASE("the vibrating wall's keys are refused outside their range and outside forcing.mode = \"wall\"", "[unit]") {
  using Catch::Matchers::Contains;
  const std::string wall = "[forcing]\nmode = \"wall\"\n";
  const auto s = parse_scene(wall + "amplitude = 0.05\nomega = 2\n", "t");
  CHECK(s.forcing.mode == gouge::dem::ForcingMode::wall);
  CHECK(s.forcing.amplitude == 0.05);
  CHECK(s.forcing.omega == 2.0);
  CHECK_NOTHROW(gouge::dem::validate_scene(s));
  CHECK_THAT(error_of(wall + "omega = 2\n"), Contains("forcing.amplitude") && Contains("(0, 2]"));
  CHECK_THAT(error_of(wall + "amplitude = 0.05\n"), Contains("forcing.omega") && Contains("under forcing.mode"));
  CHECK_THAT(error_of(wall + "amplitude = 3\nomega = 2\n"), Contains("forcing.amplitude") && Contains("[0, 2]"));
  CHECK_THAT(error_of(wall + "amplitude = 0.05\nomega = -1\n"), Contains("forcing.omega"));
  // a wall's amplitude or frequency without the wall, and the bulk forcing's 𝒱 under the wall
  CHECK_THAT(error_of("[forcing]\namplitude = 0.05\n"), Contains("forcing.amplitude") && Contains("0 unless"));
  CHECK_THAT(error_of("[forcing]\nmode = \"bulk\"\nV = 1e-4\nomega = 1\n"), Contains("forcing.omega") && Contains("0 unless"));
  CHECK_THAT(error_of(wall + "amplitude = 0.05\nomega = 2\nV = 1e-4\n"), Contains("forcing.V") && Contains("0 unless"));
  // Lees–Edwards has no wall
  CHECK_THAT(error_of(wall + "amplitude = 0.05\nomega = 2\n[drive]\nmode = \"lees-edwards\"\n"),
             Contains("forcing.mode") && Contains("lees-edwards") && Contains("no wall"));
  // the stress walls vibrate too
  CHECK_NOTHROW(parse_scene(wall + "amplitude = 0.05\nomega = 2\n[drive]\nmode = \"stress-walls\"\n", "t"));
  // a vibration the step cannot resolve: ω·dt > 0.3 (dt = 0.02 t_c ≈ 9·10⁻⁴ at Δ = 10⁻³)
  auto fast = parse_scene(wall + "amplitude = 0.001\nomega = 1000\n", "t");
  CHECK_THROWS_WITH(gouge::dem::validate_scene(fast), Contains("forcing.omega") && Contains("21 steps per period"));
  fast.forcing.omega = 100;
  CHECK_NOTHROW(gouge::dem::validate_scene(fast));
}
