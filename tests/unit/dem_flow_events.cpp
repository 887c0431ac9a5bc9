// The flow start / stop detector of a stress ramp (observe/flow_events.hpp) on synthetic I(t)
// series whose events are known by construction: a ramp that starts flowing at a set sample and
// stops at another, creep bursts that must not count, a layer that never starts or never stops.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "gouge/dem/observe/flow_events.hpp"

using namespace gouge::dem;

namespace {

struct Ramp {
  std::vector<double> I, mu, t;
};

// μ_app up from 0.2 by 1e-3 per sample for 200 samples (the ramp down starts at sample 200),
// then down; I = 0 (creep noise of ±1e-5, below any threshold) except where `flow` says.
constexpr std::size_t ramp_down = 200;
template <class Flow>
Ramp ramp(Flow flow) {
  Ramp r;
  for (int k = 0; k < 400; ++k) {
    r.t.push_back(k);
    r.mu.push_back(k < 200 ? 0.2 + 1e-3 * k : 0.4 - 1e-3 * (k - 200));
    r.I.push_back(1e-5 * std::sin(0.7 * k) + flow(k));
  }
  return r;
}

FlowEvents detect(const Ramp& r, std::size_t persist) {
  return detect_flow_events(r.I, r.mu, r.t, 1e-3, persist, ramp_down);
}

}  // namespace

TEST_CASE("flow events: a flow that starts at sample 120 and stops at sample 286", "[unit]") {
  // I grows exponentially from 2e-3 at k = 120, decays after k = 250 and is 0 from k = 300 on
  const Ramp r = ramp([](int k) {
    if (k < 120 || k >= 300) return 0.0;
    if (k < 250) return 2e-3 * std::exp(0.05 * (k - 120));
    return 2e-3 * std::exp(0.05 * 130) * std::exp(-0.2 * (k - 250));
  });
  for (std::size_t persist : {1u, 5u, 20u}) {
    INFO("persist " << persist);
    const FlowEvents e = detect(r, persist);
    REQUIRE(e.started);
    CHECK(e.start == 120);
    CHECK(e.mu_start == r.mu[120]);  // exactly the sample's μ_app: 0.32
    CHECK(e.t_start == 120);
    CHECK(e.bursts == 0);
    REQUIRE(e.stopped);
    // I < 1e-3 first at 2e-3 e^{6.5} e^{-0.2 (k − 250)} < 1e-3, k > 250 + (6.5 + ln 2)/0.2 = 285.97
    CHECK(e.stop == 286);
    CHECK(e.mu_stop == r.mu[286]);
  }
  // a persistence longer than the flow's run up to the top of the ramp (80 samples): no start
  CHECK_FALSE(detect(r, 81).started);
  CHECK(detect(r, 80).started);
}

TEST_CASE("flow events: creep bursts that stop again are not a start", "[unit]") {
  // a burst of 3 samples, one of 10 that decays, one of 30 that grows and then stops, and the
  // real start at 150, flowing into the ramp down until 260
  const Ramp r = ramp([](int k) {
    if (k >= 40 && k < 43) return 5e-3;
    if (k >= 60 && k < 70) return 5e-3 * std::exp(-0.05 * (k - 60));
    if (k >= 90 && k < 120) return 2e-3 * (1 + 0.1 * (k - 90));
    if (k >= 150 && k < 260) return 2e-3 * (1 + 0.1 * (k - 150));
    return 0.0;
  });
  for (std::size_t persist : {1u, 5u}) {
    INFO("persist " << persist);
    const FlowEvents e = detect(r, persist);
    REQUIRE(e.started);
    CHECK(e.start == 150);
    CHECK(e.bursts == 3);
    REQUIRE(e.stopped);
    CHECK(e.stop == 260);
  }
  // the same bursts without the real start: no start, three bursts
  const Ramp b = ramp([](int k) {
    if (k >= 40 && k < 43) return 5e-3;
    if (k >= 60 && k < 70) return 5e-3;
    if (k >= 90 && k < 120) return 2e-3 * (1 + 0.1 * (k - 90));
    return 0.0;
  });
  const FlowEvents eb = detect(b, 5);
  CHECK_FALSE(eb.started);
  CHECK_FALSE(eb.stopped);
  CHECK(eb.bursts == 3);
}

TEST_CASE("flow events: a layer that never starts, or never stops", "[unit]") {
  const FlowEvents none = detect(ramp([](int) { return 0.0; }), 5);
  CHECK_FALSE(none.started);
  CHECK_FALSE(none.stopped);
  CHECK(none.bursts == 0);
  const FlowEvents no_stop = detect(ramp([](int k) { return k >= 100 ? 1e-3 * (k - 98) : 0.0; }), 5);
  REQUIRE(no_stop.started);
  CHECK(no_stop.start == 100);
  CHECK_FALSE(no_stop.stopped);
  // a ramp up with no ramp down (ramp_down = the length): the start is still found
  const Ramp r = ramp([](int k) { return k >= 100 ? 1e-3 * (k - 98) : 0.0; });
  CHECK(detect_flow_events(r.I, r.mu, r.t, 1e-3, 5, r.I.size()).start == 100);
  // fewer samples than persist: nothing can be decided
  const std::vector<double> I{0.1, 0.2}, mu{0.3, 0.31}, t{0, 1};
  CHECK_FALSE(detect_flow_events(I, mu, t, 1e-3, 5, 2).started);
}
