// Closure (Eqs. 4, 5, 8) against its closed forms: the power law of Eqs. 9–12 for χ_c = 0,
// the exponents α, −α, γ, β as numerical log-derivatives, Q only through Δ/Q², χ_c → 0, the
// exact inverse s(χ) for χ_c > 0, and the finite-size equation (Eq. A.2) as the same closure.
#include <catch2/catch.hpp>

#include <cmath>

#include "gouge/theory/closure.hpp"
#include "gouge/theory/exponents.hpp"
#include "gouge/theory/finite_size.hpp"
#include "gouge/support/error.hpp"

using namespace gouge::theory;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
const double thetas[] = {-0.95, -0.8, -0.6, -1.0 / 3.0, -0.1, -0.02};
const double svals[] = {1e-12, 1e-8, 1e-4, 1e-2, 1.0, 1e2, 1e4};

// d ln q / d ln s by central differences in ln s at fixed Δ.
template <class Q>
double log_slope(double s, double Delta, double h, Q q) {
  const double I = s * std::pow(Delta, 0.25);
  return (std::log(q(I * std::exp(h))) - std::log(q(I * std::exp(-h)))) / (2.0 * h);
}

// The closure's χ, L_T, R, δf at χ_c = 0 have the power laws of Eqs. 9–12 in s: their
// log-derivatives are α, −α, γ, β. h = 1e-3: the power law is exact, so only round-off
// ~ 1e-15·|ln q|/h ~ 1e-11 remains.
void check_power_laws(const ClosureParams& p, const Exponents& e) {
  const SolverOptions tight{1e-14, 200};
  const double h = 1e-3;
  for (double s : svals) {
    INFO("theta_s = " << p.theta_s << ", s = " << s);
    CHECK_THAT(log_slope(s, p.Delta, h, [&](double I) { return solve_closure(I, p, tight).chi; }), WithinAbs(e.alpha, 1e-8));
    CHECK_THAT(log_slope(s, p.Delta, h, [&](double I) { return solve_closure(I, p, tight).L_T; }), WithinAbs(-e.alpha, 1e-8));
    CHECK_THAT(log_slope(s, p.Delta, h, [&](double I) { return solve_closure(I, p, tight).R; }), WithinAbs(e.gamma, 1e-8));
    CHECK_THAT(log_slope(s, p.Delta, h, [&](double I) { return solve_closure(I, p, tight).delta_f; }), WithinAbs(e.beta, 1e-8));
  }
}

// The parameters of the power-law checks, at θ_s and the contact law.
ClosureParams power_law_params(double th, ContactLaw law) {
  ClosureParams p;
  p.law = law;
  p.theta_s = th;
  p.Delta = 1e-4;
  p.Q = 30.0;
  p.C_R = 2.0;
  p.C_L = 0.7;
  p.C_chi = 1.5;
  return p;
}
}  // namespace

TEST_CASE("closure, chi_c = 0: exponents alpha, -alpha, gamma, beta from log-derivatives", "[validation]") {
  for (double th : thetas) check_power_laws(power_law_params(th, ContactLaw::linear), exponents(th));
}

TEST_CASE("closure, chi_c = 0: amplitudes of Eqs. 9-12 with prefactors", "[validation]") {
  for (double th : thetas) {
    ClosureParams p;
    p.theta_s = th;
    p.Delta = 3e-5;
    p.Q = 0.2;
    p.C_R = 5.0;
    p.C_L = 0.3;
    p.C_chi = 2.5;
    const double nu = 0.5 * (1.0 + th), I = 2e-4;
    const double s = I / std::pow(p.Delta, 0.25);
    const double K = p.C_R * p.C_L * p.C_L * p.Q;
    // χ^{2+θ_s} = ½C_χ (K s²)^ν
    const double chi = std::pow(0.5 * p.C_chi * std::pow(K * s * s, nu), 1.0 / (2.0 + th));
    const ClosureSolution r = solve_closure(I, p);
    INFO("theta_s = " << th);
    REQUIRE(r.converged);
    CHECK_THAT(r.chi, WithinRel(chi, 1e-13));            // pow chains: ~10 ulp
    CHECK_THAT(r.L_T, WithinRel(p.C_L / chi, 1e-13));
    CHECK_THAT(r.R, WithinRel(K * s * s / (chi * chi), 1e-13));
    CHECK_THAT(r.delta_f, WithinRel(std::sqrt(r.R), 1e-14));
    CHECK(r.residual < 1e-13);
  }
}

TEST_CASE("closure, chi_c > 0: log-slope matches the implicit derivative", "[validation]") {
  // (χ−χ_c) χ^{2ν} ∝ s^{2ν}  ⇒  d ln χ / d ln s = 2ν / (χ/(χ−χ_c) + 2ν).
  const SolverOptions tight{1e-15, 200};
  for (double th : thetas) {
    ClosureParams p;
    p.theta_s = th;
    p.chi_c = 0.05;
    const double nu = 0.5 * (1.0 + th);
    for (double s : {1e-8, 1e-4, 1e-2, 1.0, 1e3}) {
      INFO("theta_s = " << th << ", s = " << s);
      const double I = s * std::pow(p.Delta, 0.25);
      const double chi = solve_closure(I, p, tight).chi;
      const double expect = 2.0 * nu / (chi / (chi - p.chi_c) + 2.0 * nu);
      // h = 1e-4: truncation O(h²) ~ 1e-8; root error 1e-15/h ~ 1e-11.
      CHECK_THAT(log_slope(s, p.Delta, 1e-4, [&](double J) { return solve_closure(J, p, tight).chi; }),
                 WithinAbs(expect, 1e-7));
    }
  }
}

TEST_CASE("closure, chi_c > 0: round trip through the exact inverse s(chi)", "[validation]") {
  for (double th : thetas) {
    for (double chi_c : {1e-6, 0.02, 0.3, 0.9}) {
      ClosureParams p;
      p.theta_s = th;
      p.chi_c = chi_c;
      p.Q = 4.0;
      p.C_R = 0.5;
      p.C_L = 2.0;
      p.C_chi = 0.8;
      const double nu = 0.5 * (1.0 + th);
      const double K = p.C_R * p.C_L * p.C_L * p.Q;
      for (double excess : {1e-9, 1e-4, 0.1, 1.0, 30.0}) {
        const double chi = chi_c * (1.0 + excess);
        // s² = ((χ−χ_c)/(½C_χ))^{1/ν} χ²/K
        const double s = std::sqrt(std::pow((chi - chi_c) / (0.5 * p.C_chi), 1.0 / nu) * chi * chi / K);
        if (!(s > 1e-300 && s < 1e300)) continue;
        const double I = s * std::pow(p.Delta, 0.25);
        const ClosureSolution r = solve_closure(I, p);
        INFO("theta_s = " << th << " chi_c = " << chi_c << " excess = " << excess);
        REQUIRE(r.converged);
        // Default tol 1e-12 in ln(χ−χ_c) bounds χ's relative error; pow() in the inverse adds
        // ~1e-15/ν relative to s, i.e. ~1e-13 to χ.
        CHECK_THAT(r.chi, WithinRel(chi, 2e-12));
      }
    }
  }
}

TEST_CASE("closure: Q enters only through Delta -> Delta/Q^2", "[validation]") {
  for (double th : {-0.7, -1.0 / 3.0}) {
    for (double chi_c : {0.0, 0.05}) {
      for (double Q : {1e-3, 10.0, 1e5}) {
        ClosureParams a, b;
        a.theta_s = b.theta_s = th;
        a.chi_c = b.chi_c = chi_c;
        a.Delta = 1e-3;
        a.Q = Q;
        b.Delta = a.Delta / (Q * Q);
        b.Q = 1.0;
        for (double I : {1e-7, 1e-4, 1e-1}) {
          const ClosureSolution ra = solve_closure(I, a), rb = solve_closure(I, b);
          INFO("theta_s = " << th << " chi_c = " << chi_c << " Q = " << Q << " I = " << I);
          // Both solves converge to 1e-12 in a log variable; Δ^{1/4} round-off ~1e-16.
          CHECK_THAT(ra.chi, WithinRel(rb.chi, 1e-11));
          CHECK_THAT(ra.L_T, WithinRel(rb.L_T, 1e-11));
          CHECK_THAT(ra.R, WithinRel(rb.R, 1e-11));
          CHECK_THAT(ra.delta_f, WithinRel(rb.delta_f, 1e-11));
        }
      }
    }
  }
}

TEST_CASE("closure: chi_c -> 0 recovers Eq. 9", "[validation]") {
  ClosureParams p0;
  const double I = 1e-4;
  const double chi0 = solve_closure(I, p0).chi;
  double previous = 1.0;
  for (double eps : {1e-3, 1e-6, 1e-9, 1e-12}) {
    ClosureParams p = p0;
    p.chi_c = eps;
    const double rel = std::abs(solve_closure(I, p, {1e-15, 200}).chi - chi0) / chi0;
    INFO("chi_c = " << eps << " rel = " << rel);
    // First order: δχ/χ = χ_c/((2+θ_s)χ) < χ_c/χ; plus solver tolerance 1e-15.
    CHECK(rel <= eps / chi0 + 1e-14);
    CHECK(rel <= previous);
    previous = rel;
  }
}

TEST_CASE("closure: chi saturates at chi_c for s -> 0 (SI, dash-dotted line of Fig. 2)", "[validation]") {
  ClosureParams p;
  p.chi_c = 0.04;
  CHECK_THAT(solve_closure(1e-14, p).chi, WithinRel(0.04, 1e-6));  // excess ½(K s²/χ_c²)^ν ~ 4e-9
  // Far above the plateau the chi_c = 0 power law takes over (χ_c/χ ~ 4%).
  ClosureParams q = p;
  q.chi_c = 0.0;
  const double I = 1e-1;
  CHECK_THAT(solve_closure(I, p).chi, WithinRel(solve_closure(I, q).chi, 0.05));
}

TEST_CASE("Eq. A.2 is the closure with C = (C_chi/2)^{2/(1+theta_s)} C_R C_L^2", "[validation]") {
  for (double th : thetas) {
    ClosureParams c;
    c.theta_s = th;
    c.chi_c = 0.03;
    c.Q = 7.0;
    c.C_R = 1.7;
    c.C_L = 0.4;
    c.C_chi = 3.0;
    FiniteSizeParams f{c.Delta, c.Q, th, c.chi_c, std::pow(0.5 * c.C_chi, 2.0 / (1.0 + th)) * c.C_R * c.C_L * c.C_L};
    for (double I : {1e-9, 1e-5, 1e-3, 1e-1, 10.0}) {
      const FiniteSizeSolution fs = solve_finite_size(I, f);
      INFO("theta_s = " << th << " I = " << I);
      REQUIRE(fs.converged);
      CHECK(fs.residual < 1e-11);  // 1e-12 tolerance in y times slope 1/ν <= 20 (θ_s = −0.95)
      CHECK_THAT(fs.chi, WithinRel(solve_closure(I, c).chi, 1e-11));
      // Eq. A.2 literally: χ² (χ − χ_c)^{2/(1+θ_s)} = C Q s².
      if (fs.chi - c.chi_c > 1e-3 * c.chi_c) {
        const double s = I / std::pow(c.Delta, 0.25);
        CHECK_THAT(fs.chi * fs.chi * std::pow(fs.chi - c.chi_c, 2.0 / (1.0 + th)), WithinRel(f.C * f.Q * s * s, 1e-8));
      }
    }
  }
}

// ---- Hertzian contacts (exponents.hpp): δf = (5R/4)^{3/5}, ν = 3(1+θ_s)/5 ------------------

TEST_CASE("Hertz closure, chi_c = 0: log-derivatives are the Hertz exponents", "[validation]") {
  for (double th : thetas) {
    const Exponents e = exponents(th, ContactLaw::hertz);
    // the closed forms: ν = 3(1+θ)/5, γ = 2/(1+2ν), α = 2ν/(1+2ν), β = (6/5)/(1+2ν)
    const double nu = 0.6 * (1 + th), d = 1 + 2 * nu;
    CHECK_THAT(e.alpha, WithinRel(2 * nu / d, 1e-15));
    CHECK_THAT(e.gamma, WithinRel(2 / d, 1e-15));
    CHECK_THAT(e.beta, WithinRel(1.2 / d, 1e-15));
    CHECK_THAT(sliding_exponent(th, ContactLaw::hertz) / sliding_exponent(th), WithinRel(1.2, 1e-15));
    check_power_laws(power_law_params(th, ContactLaw::hertz), e);
  }
  // θ_s = −1/3: ν = 2/5, α = 4/9, γ = 10/9, β = 2/3 (linear: 1/3, 2/5, 6/5, 3/5)
  const Exponents h = exponents(-1.0 / 3.0, ContactLaw::hertz);
  CHECK_THAT(h.alpha, WithinRel(4.0 / 9.0, 1e-14));
  CHECK_THAT(h.gamma, WithinRel(10.0 / 9.0, 1e-14));
  CHECK_THAT(h.beta, WithinRel(2.0 / 3.0, 1e-14));
}

TEST_CASE("Hertz closure: amplitudes, delta_f = (5R/4)^(3/5), Eq. 8 with nu = 3(1+theta_s)/5", "[validation]") {
  for (double th : thetas) {
    ClosureParams p;
    p.law = ContactLaw::hertz;
    p.theta_s = th;
    p.Delta = 3e-5;
    p.Q = 0.2;
    p.C_R = 5.0;
    p.C_L = 0.3;
    p.C_chi = 2.5;
    const double nu = 0.6 * (1.0 + th), I = 2e-4;
    const double s = I / std::pow(p.Delta, 0.25);
    const double K = p.C_R * p.C_L * p.C_L * p.Q;
    const double chi = std::pow(0.5 * p.C_chi * std::pow(K * s * s, nu), 1.0 / (1.0 + 2.0 * nu));
    const ClosureSolution r = solve_closure(I, p);
    INFO("theta_s = " << th);
    REQUIRE(r.converged);
    CHECK_THAT(r.chi, WithinRel(chi, 1e-13));
    CHECK_THAT(r.L_T, WithinRel(p.C_L / chi, 1e-13));
    CHECK_THAT(r.R, WithinRel(K * s * s / (chi * chi), 1e-13));
    CHECK_THAT(r.delta_f, WithinRel(std::pow(1.25 * r.R, 0.6), 1e-14));
    CHECK_THAT(r.chi - p.chi_c, WithinRel(0.5 * p.C_chi * std::pow(r.R, nu), 1e-13));
    CHECK(r.residual < 1e-13);
  }
}

TEST_CASE("Hertz closure, chi_c > 0: log-slope matches the implicit derivative, and tends to the Hertz alpha",
          "[validation]") {
  const SolverOptions tight{1e-15, 200};
  for (double th : thetas) {
    ClosureParams p;
    p.law = ContactLaw::hertz;
    p.theta_s = th;
    p.chi_c = 0.05;
    const double nu = 0.6 * (1.0 + th);
    for (double s : {1e-8, 1e-4, 1e-2, 1.0, 1e3, 1e8}) {
      INFO("theta_s = " << th << ", s = " << s);
      const double I = s * std::pow(p.Delta, 0.25);
      const double chi = solve_closure(I, p, tight).chi;
      const double expect = 2.0 * nu / (chi / (chi - p.chi_c) + 2.0 * nu);
      const double slope = log_slope(s, p.Delta, 1e-4, [&](double J) { return solve_closure(J, p, tight).chi; });
      CHECK_THAT(slope, WithinAbs(expect, 1e-7));
      // asymptotically (χ ≫ χ_c) the power law of the Hertz exponents
      if (s >= 1e8 && th > -0.9) CHECK_THAT(slope, WithinAbs(exponents(th, ContactLaw::hertz).alpha, 1e-3));
    }
  }
}

TEST_CASE("contact law: the linear default is the law-free closure bit for bit", "[validation]") {
  for (double th : thetas) {
    const Exponents a = exponents(th), b = exponents(th, ContactLaw::linear);
    const double d = 2.0 + th;
    CHECK(a.alpha == (1.0 + th) / d);
    CHECK(a.gamma == 2.0 / d);
    CHECK(a.beta == 1.0 / d);
    CHECK(b.alpha == a.alpha);
    CHECK(sliding_exponent(th) == 0.5 * (1.0 + th));
    CHECK(closure_degree(th) == 2.0 + th);
    ClosureParams p, q;
    p.theta_s = q.theta_s = th;
    p.chi_c = q.chi_c = 0.02;
    q.law = ContactLaw::linear;
    for (double I : {1e-6, 1e-3, 1e-1}) {
      const ClosureSolution x = solve_closure(I, p), y = solve_closure(I, q);
      CHECK(x.chi == y.chi);
      CHECK(x.R == y.R);
      CHECK(x.delta_f == std::exp(0.5 * std::log(x.R)));
    }
  }
  CHECK(parse_contact_law("law", "hertz") == ContactLaw::hertz);
  CHECK_THROWS_AS(parse_contact_law("law", "hooke"), gouge::ConfigError);
}
