// Planted λ collapse and planted a₁…a₄ of the χ fit form (Eq. A.1), with interval checks.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include "../unit/fits_planted.hpp"
#include "gouge/fits/chi_fit.hpp"
#include "gouge/fits/collapse.hpp"

using namespace gouge::fits;

namespace {
const ChiParams truth{4e-4, 0.25, 0.45, 1.5};  // χ_c = 0.02, χ → 1/3 at large s

std::vector<Curve> planted_chi_curves(gsl_rng* r, double lambda, double rel) {
  std::vector<Curve> cs;
  for (double delta : {1e-5, 1e-4, 1e-3, 1e-2}) {
    Curve c{fmt::format("Delta={:g}", delta), delta, {}, {}};
    for (double I : planted::logspace(1e-5, 1e-1, 10)) {
      const double chi = chi_form(truth, I / std::pow(delta, lambda));
      const double y = chi * (1 + rel * gsl_ran_gaussian(r, 1.0));
      c.points.push(I, y, rel * y);
    }
    cs.push_back(c);
  }
  return cs;
}
}  // namespace

TEST_CASE("collapse finds lambda on exact data", "[unit]") {
  auto r = planted::rng(21);
  for (double lambda : {0.25, 0.5}) {
    const auto cs = planted_chi_curves(r.get(), lambda, 0.0 + 1e-9);
    CollapseOptions o;
    o.bootstrap = 0;
    const CollapseFit f = fit_collapse(cs, o);
    // linear interpolation in (ln u, ln y) between points 0.44 decades apart on a curved master
    // curve biases λ by about 2e-4 on exact data (measured); the golden-section tolerance is 1e-7
    CHECK(f.lambda == Approx(lambda).margin(1e-3));
  }
}

TEST_CASE("collapse recovers a planted lambda = 1/4 within its interval", "[validation]") {
  auto r = planted::rng(22);
  const auto cs = planted_chi_curves(r.get(), 0.25, 0.03);
  const CollapseFit f = fit_collapse(cs);
  std::cout << "collapse: lambda = " << f.lambda << " bootstrap CI [" << f.ci_bootstrap->lo << ", "
            << f.ci_bootstrap->hi << "], S_min = " << f.quality << "\n";
  REQUIRE(f.ci_bootstrap.has_value());
  CHECK(f.ci_bootstrap->contains(0.25));
  CHECK(f.quality < 3.0);  // a true collapse with correct 3 % errors gives S ≈ 1–2 (interpolation adds scatter)
  REQUIRE(f.hh_interval.has_value());
  CHECK(f.hh_interval->contains(0.25));
}

TEST_CASE("collapse bootstrap intervals cover the planted lambda over repeated trials", "[validation]") {
  // 80 trials × 100 resamples; binomial σ at 0.95 is 0.024. The bootstrap over 10 points per
  // curve may under-cover slightly, so we require ≥ 0.85 (4σ below 0.95) and print the rate.
  auto r = planted::rng(23);
  int hit = 0, hh_hit = 0;
  const int trials = 80;
  for (int t = 0; t < trials; ++t) {
    const auto cs = planted_chi_curves(r.get(), 0.25, 0.03);
    CollapseOptions o;
    o.bootstrap = 100;
    o.seed = 500 + t;
    o.grid_step = 0.01;
    const CollapseFit f = fit_collapse(cs, o);
    hit += f.ci_bootstrap && f.ci_bootstrap->contains(0.25);
    hh_hit += f.hh_interval && f.hh_interval->contains(0.25);
  }
  std::cout << "coverage(collapse bootstrap) = " << double(hit) / trials
            << ", coverage(Houdayer-Hartmann S_min+1) = " << double(hh_hit) / trials << "\n";
  CHECK(double(hit) / trials >= 0.85);
}

TEST_CASE("collapse with per-point scales: the effective Delta moving along a curve", "[unit]") {
  // At fixed volume the pressure, hence Δ_eff = ⟨p⟩/k_n, changes with I along one series.
  // Plant χ = f(I/Δ_eff^λ) with Δ_eff = Δ (1 + 30 I^{1/2}) (a factor up to 10 along a curve):
  // with per-point scales λ comes back; with the series' scene Δ only, it does not.
  for (double lambda : {0.25, 0.4}) {
    std::vector<Curve> per_point, per_curve;
    for (double delta : {1e-5, 1e-4, 1e-3, 1e-2}) {
      Curve c{fmt::format("Delta={:g}", delta), delta, {}, {}};
      for (double I : planted::logspace(1e-5, 1e-1, 10)) {
        const double d_eff = delta * (1 + 30 * std::sqrt(I));
        const double chi = chi_form(truth, I / std::pow(d_eff, lambda));
        c.points.push(I, chi, 1e-4 * chi);
        c.scales.push_back(d_eff);
      }
      per_point.push_back(c);
      c.scales.clear();
      per_curve.push_back(c);
    }
    CollapseOptions o;
    o.bootstrap = 0;
    // interpolation bias on exact data ≈ 2e-4 (test above); per-point scales reorder nothing here
    CHECK(fit_collapse(per_point, o).lambda == Approx(lambda).margin(1e-3));
    CHECK(std::abs(fit_collapse(per_curve, o).lambda - lambda) > 0.01);
  }
  Curve bad{"bad", 1.0, {}, {1.0}};
  bad.points.push(1.0, 1.0, 0.1); bad.points.push(2.0, 1.0, 0.1);
  Curve ok{"ok", 2.0, {}, {}};
  ok.points.push(1.0, 1.0, 0.1); ok.points.push(2.0, 1.0, 0.1);
  CHECK_THROWS_WITH(fit_collapse({bad, ok}), Catch::Contains("1 scales for 2 points"));
  bad.scales = {1.0, -1.0};
  CHECK_THROWS_WITH(fit_collapse({bad, ok}), Catch::Contains("scales[1]"));
}

TEST_CASE("collapse refuses one curve, one scale, or no overlap", "[unit]") {
  auto r = planted::rng(24);
  auto cs = planted_chi_curves(r.get(), 0.25, 0.03);
  CHECK_THROWS_WITH(fit_collapse({cs[0]}), Catch::Contains("at least 2 curves"));
  auto same = cs;
  for (auto& c : same) c.scale = 1e-3;
  CHECK_THROWS_WITH(fit_collapse(same), Catch::Contains("same scale"));
  Curve a{"a", 1.0, {}, {}}, b{"b", 10.0, {}, {}};
  a.points.push(1.0, 1.0, 0.1); a.points.push(2.0, 1.0, 0.1);
  b.points.push(1e6, 1.0, 0.1); b.points.push(2e6, 1.0, 0.1);
  CollapseOptions o;
  o.lambda_max = 1.0;
  CHECK_THROWS_WITH(fit_collapse({a, b}, o), Catch::Contains("overlapping"));
}

TEST_CASE("chi fit form recovers planted a1..a4 on exact data", "[unit]") {
  Points p;
  for (double s : planted::logspace(1e-4, 10.0, 25)) p.push(s, chi_form(truth, s), 1e-3 * chi_form(truth, s));
  const ChiFit f = fit_chi_form(p);
  for (int k = 0; k < 4; ++k) CHECK(f.a[k] == Approx(truth[k]).epsilon(1e-5));  // solver tolerances 1e-10 on exact data
  CHECK(f.chi_c == Approx(0.02).epsilon(1e-5));
  CHECK(f.status == "ok");
}

TEST_CASE("chi fit form recovers planted a1..a4 within their intervals under noise", "[validation]") {
  // 100 noisy data sets (3 % errors, 25 points): every parameter's 95 % linearised interval
  // must cover its truth in ≥ 85 % of them (binomial σ = 0.022; nonlinearity can cost a few %).
  auto r = planted::rng(25);
  std::array<int, 4> hit{};
  int chic_hit = 0;
  const int trials = 100;
  for (int t = 0; t < trials; ++t) {
    Points p;
    for (double s : planted::logspace(1e-4, 10.0, 25)) {
      const double chi = chi_form(truth, s);
      const double y = chi * (1 + 0.03 * gsl_ran_gaussian(r.get(), 1.0));
      p.push(s, y, 0.03 * y);
    }
    const ChiFit f = fit_chi_form(p);
    for (int k = 0; k < 4; ++k) hit[k] += f.interval(k).contains(truth[k]);
    chic_hit += f.chi_c_interval.contains(0.02);
  }
  std::cout << "coverage(chi fit a1..a4) = " << hit[0] / double(trials) << " " << hit[1] / double(trials) << " "
            << hit[2] / double(trials) << " " << hit[3] / double(trials) << ", chi_c " << chic_hit / double(trials) << "\n";
  for (int k = 0; k < 4; ++k) CHECK(hit[k] / double(trials) >= 0.85);
  CHECK(chic_hit / double(trials) >= 0.85);
}

TEST_CASE("chi fit form refuses too few points and NaNs", "[unit]") {
  Points p;
  for (double s : {0.1, 1.0, 10.0}) p.push(s, 0.1, 0.01);
  CHECK_THROWS_WITH(fit_chi_form(p), Catch::Contains("at least 5"));
  p.push(20.0, std::nan(""), 0.01);
  CHECK_THROWS_WITH(fit_chi_form(p), Catch::Contains("y[3]"));
}
