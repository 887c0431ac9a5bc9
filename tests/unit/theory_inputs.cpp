// Every solver refuses bad input with a ConfigError that names the key (θ_s ∉ (−1, 0),
// Δ <= 0, χ_c >= 1, I <= 0, NaN, …) and never returns a value for it.
#include <catch2/catch.hpp>

#include <limits>

#include "gouge/support/error.hpp"
#include "gouge/theory/exponents.hpp"
#include "gouge/theory/external_noise.hpp"
#include "gouge/theory/finite_size.hpp"
#include "gouge/theory/hysteresis_loop.hpp"
#include "gouge/theory/yield_threshold.hpp"

using namespace gouge::theory;

namespace {
template <class F>
void expect_key(F&& f, const char* key) {
  INFO(key);
  try {
    f();
    FAIL("no exception");
  } catch (const gouge::ConfigError& e) {
    CHECK(e.key() == key);
  }
}
}  // namespace

TEST_CASE("closure: each bad input names its key", "[unit]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with = [](auto mutate) {
    ClosureParams p;
    mutate(p);
    return [p] { solve_closure(1e-3, p); };
  };
  expect_key(with([](ClosureParams& p) { p.theta_s = 0.0; }), "theta_s");
  expect_key(with([](ClosureParams& p) { p.theta_s = -1.0; }), "theta_s");
  expect_key(with([nan](ClosureParams& p) { p.theta_s = nan; }), "theta_s");
  expect_key(with([](ClosureParams& p) { p.Delta = 0.0; }), "Delta");
  expect_key(with([](ClosureParams& p) { p.Delta = -1e-4; }), "Delta");
  expect_key(with([](ClosureParams& p) { p.Q = 0.0; }), "Q");
  expect_key(with([](ClosureParams& p) { p.chi_c = 1.0; }), "chi_c");
  expect_key(with([](ClosureParams& p) { p.chi_c = -0.1; }), "chi_c");
  expect_key(with([](ClosureParams& p) { p.C_R = 0.0; }), "C_R");
  expect_key(with([](ClosureParams& p) { p.C_L = -1.0; }), "C_L");
  expect_key(with([nan](ClosureParams& p) { p.C_chi = nan; }), "C_chi");
  expect_key([] { solve_closure(0.0, ClosureParams{}); }, "I");
  expect_key([] { solve_closure(-1.0, ClosureParams{}); }, "I");
  expect_key([] { solve_closure(std::numeric_limits<double>::infinity(), ClosureParams{}); }, "I");
  expect_key([] { exponents(0.5); }, "theta_s");
}

TEST_CASE("finite-size, noise, yield and loop: bad inputs", "[unit]") {
  expect_key([] { solve_finite_size(1e-3, FiniteSizeParams{1e-4, 1.0, -1.0 / 3.0, 0.0, 0.0}); }, "C");
  expect_key([] { solve_finite_size(1e-3, FiniteSizeParams{1e-4, 1.0, -1.0 / 3.0, 1.5, 1.0}); }, "chi_c");
  NoiseParams n;
  n.V = -1.0;
  expect_key([n] { solve_external_noise(1e-3, n); }, "V");
  n.V = 1e-5;
  n.C_ext = 0.0;
  expect_key([n] { solve_external_noise(1e-3, n); }, "C_ext");
  expect_key([] { yield_threshold(0.3, 0.2, LinearWeakening{}, NoiseParams{}); }, "delta_mu");
  expect_key([] { yield_threshold(0.0, 0.2, LinearWeakening{}, NoiseParams{}); }, "delta_mu");
  const FrictionLaw law({}, LinearWeakening{}, ClosureChi{});
  LoopParams lp;
  lp.rate = 0.0;
  expect_key([&] { run_hysteresis_loop(law, lp); }, "rate");
  lp = {};
  lp.mu_max = 0.0;
  expect_key([&] { run_hysteresis_loop(law, lp); }, "mu_max");
  lp = {};
  lp.tau = -1.0;
  expect_key([&] { run_hysteresis_loop(law, lp); }, "tau");
}

TEST_CASE("no silent values: yield flags, chi_yield > 1, V overflow", "[unit]") {
  NoiseParams n;
  n.closure.chi_c = 0.1;
  const YieldThreshold free = yield_threshold(1e-3, 0.2, LinearWeakening{}, n);
  CHECK(free.flows_without_noise);
  CHECK(free.V == 0.0);
  NoiseParams q;
  const YieldThreshold y = yield_threshold(1e-3, 0.2, LinearWeakening{}, q);
  CHECK_FALSE(y.flows_without_noise);
  CHECK(y.V > 0.0);
  CHECK(y.log10_V == Approx(std::log10(y.V)).epsilon(1e-12));
  // δμ > b μ_c needs χ > 1 at yield: an error naming delta_mu.
  expect_key([] { yield_threshold(0.1, 0.2, LinearWeakening{}, NoiseParams{}); }, "delta_mu");
  // θ_s → −1: V underflows; a NumericalError instead of a silent 0.
  NoiseParams t;
  t.closure.theta_s = -0.999999;
  CHECK_THROWS_AS(yield_threshold(1e-3, 0.2, LinearWeakening{}, t), gouge::NumericalError);
}
