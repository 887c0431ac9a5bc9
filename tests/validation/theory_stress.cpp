// Numerical stability over the whole admissible domain, edges included: thousands of
// random parameter points. Every call must converge with a small residual and finite,
// consistent outputs, or throw a gouge error that names the point; never a NaN or a silent
// wrong value. Fixed seed: the same points on every run.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include "gouge/support/error.hpp"
#include "gouge/theory/external_noise.hpp"
#include "gouge/theory/finite_size.hpp"
#include "gouge/theory/flow_curve.hpp"

using namespace gouge::theory;

namespace {

struct Draw {
  std::mt19937_64 rng{20170425};
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  double log_uniform(double a, double b) { return std::pow(10.0, uniform(a, b)); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  // θ_s over (−1, 0) with 10% of draws pinned near each edge.
  double theta_s() {
    if (chance(0.1)) return -1.0 + log_uniform(-12, -2);
    if (chance(0.1)) return -log_uniform(-12, -2);
    return uniform(-1.0, 0.0) * (1.0 - 1e-12) - 0.5e-12;
  }
  double chi_c() {
    if (chance(0.25)) return 0.0;
    if (chance(0.1)) return 1.0 - log_uniform(-12, -2);
    if (chance(0.1)) return log_uniform(-300, -3);
    return uniform(0.0, 1.0);
  }
  ClosureParams closure() {
    ClosureParams p;
    p.theta_s = theta_s();
    p.Delta = log_uniform(-8, 0);
    p.Q = log_uniform(-3, 6);
    p.chi_c = chi_c();
    p.C_R = log_uniform(-3, 3);
    p.C_L = log_uniform(-3, 3);
    p.C_chi = log_uniform(-3, 3);
    return p;
  }
  // I such that s = I/Δ^{1/4} spans 1e−12 … 1e4.
  double I(double Delta) { return log_uniform(-12, 4) * std::pow(Delta, 0.25); }
};

constexpr int n_points = 4000;
// Residuals are |G(y)|, the closure's log form (slope <= 1 + 2ν <= 3 in y), at a 1e-12 bracket:
// <= 3e-12 plus round-off of logs of size <= 100 (~1e-14). Eq. A.2's own log form is that
// divided by ν = (1+θ_s)/2, which is large near θ_s = −1.
constexpr double closure_residual_bound = 1e-11;
double finite_size_residual_bound(double theta_s) { return closure_residual_bound * 2.0 / (1.0 + theta_s); }

}  // namespace

TEST_CASE("stress: closure over the admissible domain", "[validation]") {
  Draw d;
  int converged = 0;
  for (int k = 0; k < n_points; ++k) {
    const ClosureParams p = d.closure();
    const double I = d.I(p.Delta);
    INFO(detail::point(I, p));
    try {
      const ClosureSolution r = solve_closure(I, p);
      REQUIRE(r.converged);
      REQUIRE(std::isfinite(r.chi));
      REQUIRE(std::isfinite(r.R));
      REQUIRE(std::isfinite(r.L_T));
      REQUIRE(r.chi > p.chi_c * (1.0 - 1e-15));
      REQUIRE(r.R > 0.0);
      REQUIRE(r.residual <= closure_residual_bound);
      // Eqs. 4, 5, 8 re-checked in their linear forms (well conditioned as written here).
      const double nu = 0.5 * (1.0 + p.theta_s);
      REQUIRE(std::abs(r.chi - (p.chi_c + 0.5 * p.C_chi * std::pow(r.R, nu))) <= 1e-10 * r.chi);
      REQUIRE(std::abs(r.L_T * r.chi - p.C_L) <= 1e-14 * p.C_L);
      ++converged;
    } catch (const gouge::NumericalError& e) {
      // Allowed only with the point in the message (e.g. χ beyond the double range).
      REQUIRE(std::string(e.what()).find("I=") != std::string::npos);
    }
  }
  CHECK(converged == n_points);  // in this domain nothing is out of double range
}

TEST_CASE("stress: finite-size equation over the admissible domain", "[validation]") {
  Draw d;
  for (int k = 0; k < n_points; ++k) {
    const ClosureParams c = d.closure();
    const FiniteSizeParams p{c.Delta, c.Q, c.theta_s, c.chi_c, d.log_uniform(-3, 3)};
    const double I = d.I(p.Delta);
    INFO("I=" << I << " Delta=" << p.Delta << " Q=" << p.Q << " theta_s=" << p.theta_s << " chi_c=" << p.chi_c
              << " C=" << p.C);
    const FiniteSizeSolution r = solve_finite_size(I, p);
    REQUIRE(r.converged);
    REQUIRE(std::isfinite(r.chi));
    REQUIRE(r.chi >= p.chi_c);
    REQUIRE(r.residual <= finite_size_residual_bound(p.theta_s));
  }
}

TEST_CASE("stress: external noise over the admissible domain", "[validation]") {
  Draw d;
  for (int k = 0; k < n_points; ++k) {
    NoiseParams n;
    n.closure = d.closure();
    n.V = d.chance(0.1) ? 0.0 : d.log_uniform(-12, 0);
    n.C_ext = d.log_uniform(-3, 3);
    const double I = d.I(n.closure.Delta);
    INFO(detail::point(I, n.closure) << " V=" << n.V << " C_ext=" << n.C_ext);
    const NoiseSolution r = solve_external_noise(I, n);
    REQUIRE(r.converged);
    REQUIRE(std::isfinite(r.R_tot));
    REQUIRE(std::isfinite(r.chi));
    REQUIRE(r.residual <= closure_residual_bound);
    REQUIRE(r.R_tot >= r.R_ext * (1.0 - 1e-12));  // R_tot = R + R_ext, R > 0
    REQUIRE(std::abs(r.R_tot - (r.R + r.R_ext)) <= 1e-11 * r.R_tot);
  }
}

TEST_CASE("stress: flow-curve features for random laws never produce NaN", "[validation]") {
  Draw d;
  for (int k = 0; k < 60; ++k) {
    ClosureParams c = d.closure();
    c.Delta = d.log_uniform(-6, -1);
    c.chi_c = d.chance(0.5) ? 0.0 : d.uniform(0.0, 0.2);
    FrictionParams fp{d.uniform(0.1, 0.6), d.uniform(0.0, 3.0), d.chance(0.3), 0.3};
    const FrictionLaw law(fp, LinearWeakening{d.uniform(0.05, 1.0)}, ClosureChi{c});
    INFO(detail::point(1.0, c));
    FlowCurveFeatures f;
    try {
      f = analyze_flow_curve(law);
    } catch (const gouge::NumericalError& e) {
      // Large prefactors can make μ fall all the way to I = 1: a clear error, and true.
      REQUIRE(std::string(e.what()).find("still decreases") != std::string::npos);
      REQUIRE(law.mu(1.0) < law.mu(0.5));
      continue;
    }
    REQUIRE(std::isfinite(f.mu_start));
    REQUIRE(std::isfinite(f.mu_stop));
    REQUIRE(std::isfinite(f.Delta_mu_hyst));
    REQUIRE(f.mu_stop <= f.mu_start);
    REQUIRE(f.mu_static <= f.mu_start);
    REQUIRE(f.mu_rest <= f.mu_static);
    REQUIRE(f.hysteresis_width == f.mu_start - f.mu_stop);
    if (f.has_minimum) REQUIRE(f.I_star > 0.0);
    for (std::size_t j = 1; j < f.extrema.size(); ++j) {  // extrema alternate, increasing I
      REQUIRE(f.extrema[j].I > f.extrema[j - 1].I);
      REQUIRE(f.extrema[j].kind != f.extrema[j - 1].kind);
    }
  }
}

TEST_CASE("stress: mu(I) for every chi model and g over the domain is finite and converged", "[validation]") {
  Draw d;
  for (int k = 0; k < 2000; ++k) {
    const ClosureParams c = d.closure();
    ChiModel chi;
    switch (k % 4) {
      case 0: chi = ClosureChi{c}; break;
      case 1: chi = FiniteSizeChi{{c.Delta, c.Q, c.theta_s, c.chi_c, d.log_uniform(-3, 3)}}; break;
      case 2: chi = NoiseChi{{c, d.chance(0.2) ? 0.0 : d.log_uniform(-12, 0), d.log_uniform(-3, 3)}}; break;
      default:
        chi = FitFormChi{{d.chance(0.5) ? 0.0 : d.uniform(0.0, 0.1), d.uniform(1e-3, 2.0), d.uniform(0.05, 2.0),
                          d.uniform(0.0, 5.0)},
                         c.Delta};
    }
    const Weakening g = d.chance(0.5) ? Weakening{LinearWeakening{d.uniform(0.01, 2.0)}}
                                      : Weakening{ExponentialWeakening{d.uniform(0.01, 2.0)}};
    const FrictionLaw law({d.uniform(0.05, 1.0), d.uniform(0.0, 3.0), d.chance(0.5), d.log_uniform(-2, 0)}, g, chi);
    const double I = d.chance(0.05) ? 0.0 : d.I(c.Delta);
    INFO("model " << k % 4 << " " << detail::point(I, c));
    const FrictionPoint p = law.evaluate(I);
    REQUIRE(p.converged);
    REQUIRE(std::isfinite(p.mu));
    REQUIRE(std::isfinite(p.chi));
    REQUIRE(p.chi >= 0.0);
  }
}

TEST_CASE("stress: every corner of the admissible domain", "[validation]") {
  int n = 0;
  for (double th : {-1.0 + 1e-12, -0.5, -1e-12})
    for (double s : {1e-12, 1.0, 1e4})
      for (double Delta : {1e-8, 1.0})
        for (double Q : {1e-3, 1e6})
          for (double chi_c : {0.0, 1e-300, 0.5, 1.0 - 1e-12})
            for (double C : {1e-3, 1e3})
              for (double V : {0.0, 1e-12, 1.0}) {
                ClosureParams p;
                p.theta_s = th;
                p.Delta = Delta;
                p.Q = Q;
                p.chi_c = chi_c;
                p.C_R = p.C_L = p.C_chi = C;
                const double I = s * std::pow(Delta, 0.25);
                INFO(detail::point(I, p) << " V=" << V);
                const ClosureSolution c = solve_closure(I, p);
                REQUIRE(c.converged);
                REQUIRE(std::isfinite(c.chi));
                REQUIRE(std::isfinite(c.R));
                REQUIRE(c.residual <= closure_residual_bound);
                const FiniteSizeSolution f = solve_finite_size(I, {Delta, Q, th, chi_c, C});
                REQUIRE(f.converged);
                REQUIRE(std::isfinite(f.chi));
                REQUIRE(f.residual <= finite_size_residual_bound(th));
                const NoiseSolution z = solve_external_noise(I, {p, V, C});
                REQUIRE(z.converged);
                REQUIRE(std::isfinite(z.R_tot));
                REQUIRE(std::isfinite(z.chi));
                REQUIRE(z.residual <= closure_residual_bound);
                ++n;
              }
  CHECK(n == 864);
}

TEST_CASE("stress: inadmissible points are ConfigErrors, never values", "[validation]") {
  Draw d;
  for (int k = 0; k < 1000; ++k) {
    ClosureParams p = d.closure();
    double I = d.I(p.Delta);
    switch (k % 6) {
      case 0: p.theta_s = d.chance(0.5) ? d.uniform(0.0, 3.0) : d.uniform(-5.0, -1.0); break;
      case 1: p.Delta = -d.log_uniform(-8, 0) * (d.chance(0.5) ? 1.0 : 0.0); break;
      case 2: p.chi_c = d.uniform(1.0, 5.0); break;
      case 3: I = -d.log_uniform(-12, 0) * (d.chance(0.5) ? 1.0 : 0.0); break;
      case 4: p.Q = -d.log_uniform(-3, 3); break;
      default: p.C_chi = std::nan(""); break;
    }
    CHECK_THROWS_AS(solve_closure(I, p), gouge::ConfigError);
  }
}
