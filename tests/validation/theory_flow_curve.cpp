// Flow-curve extrema under external noise (Eq. 2 with Eq. 13): every local extremum found and
// refined, the creep maximum and the minimum reported, the loop's width, in the window of V
// where the minimum lies above μ(0⁺) (issue: Δ = 1e-4, V = 1e-5).
#include <catch2/catch.hpp>

#include <cmath>

#include "gouge/theory/flow_curve.hpp"

using namespace gouge::theory;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

FrictionLaw noise_law(double V, double Delta = 1e-4) {
  NoiseParams n;
  n.closure.Delta = Delta;
  n.V = V;
  return FrictionLaw({}, LinearWeakening{}, NoiseChi{n});
}

// Brute force: the extreme μ on [a, b] from a dense log grid (sign = +1 max, −1 min).
double dense_extreme(const FrictionLaw& law, double a, double b, double sign, double* where) {
  const int n = 4001;
  double best = -1e300;
  for (int k = 0; k < n; ++k) {
    const double I = a * std::pow(b / a, double(k) / (n - 1));
    const double v = sign * law.mu(I);
    if (v > best) {
      best = v;
      *where = I;
    }
  }
  return sign * best;
}

}  // namespace

TEST_CASE("flow curve: creep maximum and a minimum above mu(0+) under noise (Delta 1e-4, V 1e-5)", "[validation]") {
  const FrictionLaw law = noise_law(1e-5);
  const FlowCurveFeatures f = analyze_flow_curve(law);
  REQUIRE(f.regime == FlowRegime::creep);
  REQUIRE(f.extrema.size() == 2);
  CHECK(f.extrema[0].kind == ExtremumKind::maximum);
  CHECK(f.extrema[1].kind == ExtremumKind::minimum);
  REQUIRE(f.has_creep_maximum);
  REQUIRE(f.has_minimum);
  // The grid of the issue (1e-4:1e-2:9log) shows 0.19385 at I ≈ 5.6e-4 and 0.19373 at 1.8e-3.
  CHECK(f.I_barrier > 4e-4);
  CHECK(f.I_barrier < 8e-4);
  CHECK(f.I_star > 1.2e-3);
  CHECK(f.I_star < 2.6e-3);
  // Against a 4001-point brute-force scan: a smooth extremum is flat, so the dense grid's
  // value differs by curvature·(grid step)² ≈ 1e-11 at most; the refined one must not be worse.
  double I_max = 0, I_min = 0;
  const double mu_max = dense_extreme(law, 1e-4, 1e-3, +1, &I_max);
  const double mu_min = dense_extreme(law, 1e-3, 1e-2, -1, &I_min);
  CHECK(f.mu_barrier >= mu_max - 1e-15);
  CHECK_THAT(f.mu_barrier, WithinAbs(mu_max, 1e-10));
  CHECK(f.mu_star <= mu_min + 1e-15);
  CHECK_THAT(f.mu_star, WithinAbs(mu_min, 1e-10));
  CHECK_THAT(f.I_barrier, WithinRel(I_max, 2e-3));  // grid step ln(10)/4000 = 5.8e-4
  CHECK_THAT(f.I_star, WithinRel(I_min, 2e-3));
  // The minimum is above μ(0⁺): the old reading (minimum only below μ(0⁺)) missed it.
  CHECK(f.mu_star > f.mu_static);
  CHECK(f.mu_barrier > f.mu_star);
  // The loop: creep from μ_static, jump up at the creep maximum, drop at the minimum onto the
  // creep branch, back to rest at μ_static.
  CHECK(f.mu_start == f.mu_barrier);
  CHECK(f.mu_stop == f.mu_star);
  CHECK(f.mu_rest == f.mu_static);
  CHECK(f.hysteresis_width == f.mu_barrier - f.mu_star);
  CHECK(f.hysteresis_width > 1e-4);  // 1.15e-4 measured; the grid shows 1.2e-4
  REQUIRE(f.has_start_jump);
  CHECK(f.I_start > f.I_star);
  CHECK_THAT(law.mu(f.I_start), WithinAbs(f.mu_start, 1e-14));
  REQUIRE(f.drops_to_creep);
  CHECK(f.I_drop < f.I_barrier);
  CHECK_THAT(law.mu(f.I_drop), WithinAbs(f.mu_star, 1e-14));
  // The paper's depth μ(I₀) − μ(I*) is negative here: I₀ = 2e-5 is on the creep branch.
  CHECK(f.Delta_mu_hyst_defined);
  CHECK(f.Delta_mu_hyst < 0.0);
  CHECK(f.Delta_mu_hyst == f.mu_I0 - f.mu_star);
}

TEST_CASE("flow curve: the three regimes as V grows at Delta 1e-4", "[validation]") {
  // V = 0: μ falls from μ(0⁺) = μ_c to I*; the loop is between rest and the fast branch.
  const FlowCurveFeatures quiet = analyze_flow_curve(noise_law(0.0));
  CHECK(quiet.regime == FlowRegime::weakening);
  CHECK(quiet.extrema.size() == 1);
  CHECK(quiet.mu_start == quiet.mu_static);
  CHECK(quiet.mu_stop == quiet.mu_star);
  CHECK(quiet.mu_rest == quiet.mu_star);
  CHECK(quiet.hysteresis_width == quiet.mu_static - quiet.mu_star);
  CHECK_FALSE(quiet.drops_to_creep);
  // V = 1e-6: a creep maximum, and a minimum below μ(0⁺): the drop goes straight to rest.
  const FlowCurveFeatures weak = analyze_flow_curve(noise_law(1e-6));
  CHECK(weak.regime == FlowRegime::creep);
  CHECK(weak.mu_star < weak.mu_static);
  CHECK(weak.mu_start > weak.mu_static);
  CHECK_FALSE(weak.drops_to_creep);
  CHECK(weak.mu_rest == weak.mu_star);
  // The width shrinks as V grows, through the window where μ* > μ(0⁺), and vanishes.
  double last = quiet.hysteresis_width;
  for (double V : {1e-6, 3e-6, 1e-5, 1.1e-5}) {
    INFO("V = " << V);
    const FlowCurveFeatures f = analyze_flow_curve(noise_law(V));
    CHECK(f.regime == FlowRegime::creep);
    CHECK(f.hysteresis_width > 0.0);
    CHECK(f.hysteresis_width < last);
    last = f.hysteresis_width;
  }
  for (double V : {1.2e-5, 3e-5, 1e-4}) {
    INFO("V = " << V);
    const FlowCurveFeatures f = analyze_flow_curve(noise_law(V));
    CHECK(f.regime == FlowRegime::monotonic);
    CHECK(f.extrema.empty());
    CHECK(f.mu_start == f.mu_static);
    CHECK(f.mu_stop == f.mu_static);
    CHECK(f.hysteresis_width == 0.0);
    CHECK_FALSE(f.Delta_mu_hyst_defined);
    CHECK(f.Delta_mu_hyst == 0.0);
  }
}

TEST_CASE("flow curve: an extremum outside the scan window is still found", "[validation]") {
  const FrictionLaw law = noise_law(1e-7);  // creep maximum near I = 1.8e-9
  const FlowCurveFeatures wide = analyze_flow_curve(law);
  FlowCurveOptions narrow;
  // The maximum lies below the window; μ(3e-9) is above μ(0⁺) and falls with I, so the scan
  // knows a maximum lies further left. (A window starting where μ is already below μ(0⁺)
  // cannot tell a creep maximum from weakening: the window must start where creep is.)
  narrow.I_min = 3e-9;
  narrow.I_max = 1e-3;  // the minimum (2.6e-3) lies above
  const FlowCurveFeatures f = analyze_flow_curve(law, narrow);
  REQUIRE(f.regime == FlowRegime::creep);
  CHECK(f.I_barrier < 3e-9);
  CHECK_THAT(f.I_barrier, WithinRel(wide.I_barrier, 1e-4));
  CHECK_THAT(f.mu_barrier, WithinAbs(wide.mu_barrier, 1e-15));
  CHECK_THAT(f.I_star, WithinRel(wide.I_star, 1e-4));
  CHECK_THAT(f.mu_star, WithinAbs(wide.mu_star, 1e-15));
}

TEST_CASE("flow curve: Delta_mu_hyst is flagged, not negative, when I0 is beyond I*", "[validation]") {
  FlowCurveOptions o;
  o.I0 = 1e-2;  // above I* ≈ 2.6e-3
  const FlowCurveFeatures f = analyze_flow_curve(noise_law(0.0), o);
  REQUIRE(f.has_minimum);
  CHECK_FALSE(f.Delta_mu_hyst_defined);
  CHECK(f.Delta_mu_hyst == 0.0);
}
