// Fuzz target: the scene TOML parser with --set overrides (dem/io/scene_toml.cpp).
// Input: TOML text, then optionally a NUL byte and "--set" strings, one per line.
// Allowed outcomes: a Scene, or gouge::ConfigError. Anything else thrown, a crash, a hang or
// a leak is a finding. A parsed scene must be valid, and its resolved TOML must parse back
// to the same TOML (to_toml is what every run file stores). Scenes of up to 10⁴ disks also
// go through plan_run (step-count arithmetic on hostile values).
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "gouge/dem/io/scene_toml.hpp"
#include "gouge/dem/run_plan.hpp"
#include "gouge/support/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string toml_text = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) {
    std::size_t start = nul + 1;
    while (start <= input.size()) {
      const std::size_t end = std::min(input.find('\n', start), input.size());
      overrides.push_back(input.substr(start, end - start));
      start = end + 1;
    }
  }
  gouge::dem::Scene scene;
  try {
    scene = gouge::dem::io::parse_scene(toml_text, "fuzz.toml", overrides);
  } catch (const gouge::ConfigError&) {
    return 0;
  }
  gouge::dem::io::validate(scene);  // must not throw: parse_scene validated it
  const std::string resolved = gouge::dem::io::to_toml(scene);
  const gouge::dem::Scene back = gouge::dem::io::parse_scene(resolved, "resolved");
  FUZZ_CHECK(gouge::dem::io::to_toml(back) == resolved);
  if (scene.particles.n <= 10000) {
    try {
      const gouge::dem::RunPlan plan = gouge::dem::plan_run(scene);
      FUZZ_CHECK(plan.dt > 0 && plan.steps_transient >= 0 && plan.steps_per_sample >= 1 && plan.samples >= 1);
      FUZZ_CHECK(plan.estimated_seconds() >= 0);
    } catch (const gouge::ConfigError&) {
    }
  }
  return 0;
}
