// The hysteresis loop's jumps between the creep branch and the fast branch (events jump_up,
// jump_down), and μ_start, μ_stop, width in every regime against the flow curve's extrema.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "gouge/theory/flow_curve.hpp"
#include "gouge/theory/hysteresis_loop.hpp"

using namespace gouge::theory;
using Catch::Matchers::WithinAbs;

namespace {

FrictionLaw noise_law(double V) {
  NoiseParams n;
  n.closure.Delta = 1e-4;
  n.V = V;
  return FrictionLaw({}, LinearWeakening{}, NoiseChi{n});
}

LoopResult loop(const FrictionLaw& law, double rate, double mu_min, double mu_max) {
  LoopParams lp;
  lp.rate = rate;
  lp.mu_min = mu_min;
  lp.mu_max = mu_max;
  return run_hysteresis_loop(law, lp);
}

std::vector<LoopEventKind> kinds(const LoopResult& r) {
  std::vector<LoopEventKind> k;
  for (const auto& e : r.events) k.push_back(e.kind);
  return k;
}

}  // namespace

TEST_CASE("loop: creep regime with the minimum above mu(0+) (Delta 1e-4, V 1e-5)", "[validation]") {
  const FrictionLaw law = noise_law(1e-5);
  const FlowCurveFeatures f = analyze_flow_curve(law);
  REQUIRE(f.regime == FlowRegime::creep);
  REQUIRE(f.drops_to_creep);
  double last_err = 1.0;
  for (double rate : {1e-6, 1e-7, 1e-8}) {
    INFO("rate = " << rate);
    const LoopResult r = loop(law, rate, 0.19, 0.196);
    CHECK(r.regime == FlowRegime::creep);
    // Leave rest at μ(0⁺), creep, jump up, drop onto the creep branch, creep back to rest.
    CHECK(kinds(r) == std::vector<LoopEventKind>{LoopEventKind::start, LoopEventKind::jump_up,
                                                 LoopEventKind::jump_down, LoopEventKind::stop});
    REQUIRE(r.reached_fast);
    REQUIRE(r.left_fast);
    // The jumps lag the flow curve's extrema by the saddle-node delay, ∝ (rate τ)^{2/3}:
    // always late (above the maximum going up, below the minimum going down) and shrinking.
    CHECK(r.mu_start > f.mu_barrier);
    CHECK(r.mu_stop < f.mu_star);
    const double err = std::max(r.mu_start - f.mu_barrier, f.mu_star - r.mu_stop);
    CHECK(err < last_err / 3.0);  // 10× slower ramp: 10^{2/3} = 4.6× smaller lag
    last_err = err;
    CHECK(r.width == r.mu_start - r.mu_stop);
    // Rest is left and reached at μ(0⁺): the creep branch is reversible.
    CHECK_THAT(r.mu_flow, WithinAbs(f.mu_static, 1e-12));
    CHECK_THAT(r.mu_rest, WithinAbs(f.mu_static, 1e-6));
  }
  CHECK(last_err < 3e-6);  // measured 2.1e-6 at rate 1e-8, 1.8 % of the width 1.15e-4
}

TEST_CASE("loop: creep regime with the minimum below mu(0+) drops straight to rest (V 1e-6)", "[validation]") {
  const FrictionLaw law = noise_law(1e-6);
  const FlowCurveFeatures f = analyze_flow_curve(law);
  REQUIRE(f.regime == FlowRegime::creep);
  REQUIRE_FALSE(f.drops_to_creep);
  const LoopResult r = loop(law, 1e-6, 0.18, 0.21);
  CHECK(kinds(r) == std::vector<LoopEventKind>{LoopEventKind::start, LoopEventKind::jump_up,
                                               LoopEventKind::jump_down, LoopEventKind::stop});
  CHECK(r.mu_start > f.mu_barrier);
  CHECK_THAT(r.mu_start, WithinAbs(f.mu_barrier, 1e-5));
  CHECK(r.mu_stop < f.mu_star);
  CHECK_THAT(r.mu_stop, WithinAbs(f.mu_star, 1e-4));   // the minimum's saddle-node lag at rate 1e-6
  CHECK_THAT(r.width, WithinAbs(f.hysteresis_width, 1e-4));
  CHECK(r.mu_rest <= r.mu_stop);  // the stop follows the drop
}

TEST_CASE("loop: no noise, no jumps: mu_start = mu(0+), mu_stop -> mu(I*)", "[validation]") {
  const FrictionLaw law = noise_law(0.0);
  const FlowCurveFeatures f = analyze_flow_curve(law);
  const LoopResult r = loop(law, 1e-6, 0.18, 0.21);
  CHECK(r.regime == FlowRegime::weakening);
  CHECK(kinds(r) == std::vector<LoopEventKind>{LoopEventKind::start, LoopEventKind::stop});
  CHECK(r.mu_start == r.mu_flow);
  CHECK(r.mu_stop == r.mu_rest);
  CHECK_THAT(r.mu_start, WithinAbs(f.mu_start, 1e-12));
  CHECK_THAT(r.mu_stop, WithinAbs(f.mu_stop, 1e-4));
  CHECK_THAT(r.width, WithinAbs(f.hysteresis_width, 1e-4));
}

TEST_CASE("loop: noise above the threshold for a monotonic mu(I): the loop closes", "[validation]") {
  const FrictionLaw law = noise_law(3e-5);
  const FlowCurveFeatures f = analyze_flow_curve(law);
  REQUIRE(f.regime == FlowRegime::monotonic);
  const LoopResult r = loop(law, 1e-6, 0.17, 0.2);
  CHECK(kinds(r) == std::vector<LoopEventKind>{LoopEventKind::start, LoopEventKind::stop});
  CHECK(r.width >= 0.0);
  CHECK(r.width < 1e-5);  // only the quasi-static lag, O(rate τ / μ'(I))
  CHECK(f.hysteresis_width == 0.0);
  // A ramp that never goes below μ(0⁺): the packing flows from the start and never stops.
  const LoopResult above = loop(law, 1e-6, f.mu_static + 1e-3, 0.2);
  CHECK(above.started);
  CHECK(above.mu_flow == f.mu_static + 1e-3);
  CHECK_FALSE(above.stopped);
  CHECK_FALSE(above.left_fast);
  CHECK(above.width == 0.0);
}
