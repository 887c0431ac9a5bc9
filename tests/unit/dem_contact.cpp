// Contact law and contact parameters: closed forms, the Coulomb cap, never-attractive normal force.
#include <catch2/catch.hpp>

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "gouge/dem/contact/contact_parameters.hpp"
#include "gouge/dem/contact/linear_spring_dashpot.hpp"
#include "gouge/support/error.hpp"

using namespace gouge::dem;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("contact parameters: elastic limit is the undamped half period", "[unit][dem]") {
  const double m = 0.5;
  const auto p = normal_contact_parameters(1e-3, 1.0, m, m);
  CHECK(p.k_n == 1e3);  // k_n = p/Δ, p = 1
  CHECK(p.eta_n == 0);
  // t_c = π sqrt(m_red/k_n), m_red = m/2; rel 1e-15: closed form, only round-off
  CHECK_THAT(p.t_c, WithinRel(std::numbers::pi * std::sqrt(0.25 / 1e3), 1e-14));
}

TEST_CASE("contact parameters: restitution <-> damping ratio round trip", "[unit][dem]") {
  for (double e : {0.14, 0.2, 0.35, 0.5, 0.7, 0.9, 0.99, 0.999999}) {
    const double z = damping_ratio_of_restitution(e);
    CHECK(z > 0);
    CHECK(z < 1);
    // TOMS 748 to 52 bits; e(ζ) has slope O(1): rel 1e-12 leaves margin for round-off
    CHECK_THAT(restitution_of_damping_ratio(z), WithinRel(e, 1e-12));
    // the non-attractive contact ends before h = 0, so it restitutes more than the textbook
    // attractive oscillator exp(-πζ/sqrt(1-ζ²)) at the same ζ
    CHECK(restitution_of_damping_ratio(z) > std::exp(-std::numbers::pi * z / std::sqrt(1 - z * z)));
  }
  CHECK_THROWS_AS(damping_ratio_of_restitution(0.05), gouge::ConfigError);
  CHECK_THROWS_AS(damping_ratio_of_restitution(1.01), gouge::ConfigError);
  CHECK_THROWS_AS(normal_contact_parameters(-1, 0.5, 1, 1), gouge::ConfigError);
}

TEST_CASE("contact parameters: closed forms agree with an ODE solution of the clipped oscillator", "[unit][dem]") {
  // m ḧ = -max(0, k h + η ḣ), h(0)=0, ḣ(0)=1, integrated by Dormand–Prince to 1e-12 until the
  // force vanishes; independent of the closed forms in contact_parameters.cpp.
  namespace odeint = boost::numeric::odeint;
  for (double e : {0.3, 0.5, 0.8}) {
    const double m1 = 0.7, m2 = 1.3;
    const auto p = normal_contact_parameters(1e-4, e, m1, m2);
    const double m = m1 * m2 / (m1 + m2);
    using State = std::array<double, 2>;
    auto rhs = [&](const State& s, State& d, double) {
      d[0] = s[1];
      d[1] = -(p.k_n * s[0] + p.eta_n * s[1]) / m;
    };
    State s{0.0, 1.0};
    auto stepper = odeint::make_dense_output(1e-13, 1e-13, odeint::runge_kutta_dopri5<State>());
    stepper.initialize(s, 0.0, p.t_c / 1000);
    double t_prev = 0;
    State prev = s;
    while (true) {
      stepper.do_step(rhs);
      const State& cur = stepper.current_state();
      const double f = p.k_n * cur[0] + p.eta_n * cur[1];
      if (f < 0 && stepper.current_time() > 0.1 * p.t_c) break;
      t_prev = stepper.current_time();
      prev = cur;
    }
    // bisection on the dense output for the zero of the force
    double a = t_prev, b = stepper.current_time();
    State mid;
    for (int it = 0; it < 100; ++it) {
      const double c = 0.5 * (a + b);
      stepper.calc_state(c, mid);
      ((p.k_n * mid[0] + p.eta_n * mid[1]) > 0 ? a : b) = c;
    }
    stepper.calc_state(a, mid);
    (void)prev;
    // 1e-8: dopri5 at 1e-13 tolerances and a 100-step bisection
    CHECK_THAT(a, WithinRel(p.t_c, 1e-8));
    CHECK_THAT(-mid[1], WithinRel(e, 1e-8));
  }
}

TEST_CASE("linear spring-dashpot: normal force at a known overlap, never attractive", "[unit][dem]") {
  FrictionalDamped law{1e3, 5e2, 0.3, 1e-3};
  double xi = 0;
  PairState s{2e-3, -0.1, 0.0, 4.0};
  auto f = law(s, xi);
  CHECK_THAT(f.f_n, WithinRel(1e3 * 2e-3 + 4.0 * 0.1, 1e-15));  // k h − η u_N, u_N < 0 approaching
  s.u_n = +10.0;                                                // separating fast: k h − η u_N < 0
  f = law(s, xi);
  CHECK(f.f_n == 0);
  CHECK(f.f_t == 0);
  FrictionlessElastic fe{1e3, 0, 0, 1e-3};
  double dummy = 0;
  auto g = fe(PairState{2e-3, -5.0, 1.0, 0}, dummy);
  CHECK(g.f_n == 2.0);  // no dashpot compiled in at e = 1
  CHECK(g.f_t == 0);
  CHECK(g.sliding);     // frictionless contacts always slip freely
  CHECK(dummy == 0);    // and have no history
}

TEST_CASE("Coulomb cap: stick below, slide at the cone, flag from the cap itself", "[unit][dem]") {
  const double k_n = 1e3, k_t = 5e2, mu = 0.3, dt = 1e-3;
  FrictionalElastic law{k_n, k_t, mu, dt};
  const PairState base{1e-3, 0, 0, 0};  // f_N = 1
  SECTION("sticking: the spring grows by g_t dt and stays below the cap") {
    double xi = 0;
    PairState s = base;
    s.g_t = 0.1;
    auto f = law(s, xi);
    CHECK_FALSE(f.sliding);
    CHECK_THAT(xi, WithinRel(0.1 * dt, 1e-15));
    CHECK_THAT(f.f_t, WithinRel(-k_t * 0.1 * dt, 1e-15));
  }
  SECTION("sliding: force capped at μ_p f_N, spring ratcheted to the cap") {
    double xi = 0;
    PairState s = base;
    s.g_t = 10.0;  // k_t g_t dt = 5 > μ f_N = 0.3
    auto f = law(s, xi);
    CHECK(f.sliding);
    CHECK_THAT(std::abs(f.f_t), WithinRel(mu * f.f_n, 1e-15));
    // the ratchet leaves spring and force consistent, f_T = −k_t ξ (a sign slip of the capped ξ fails it)
    CHECK(f.f_t == -k_t * xi);
    CHECK_THAT(xi, WithinRel(mu * f.f_n / k_t, 1e-15));
    // steady sliding: every further evaluation is flagged, although |f_T| = μ f_N up to round-off
    for (int k = 0; k < 1000; ++k) {
      auto f2 = law(s, xi);
      CHECK(f2.sliding);
      CHECK(std::abs(f2.f_t) <= mu * f2.f_n);
    }
    // reversing the slip unloads the spring: sticking again, no tolerance involved
    s.g_t = -1.0;
    const double xi_capped = xi;
    auto f3 = law(s, xi);
    CHECK_FALSE(f3.sliding);
    // from the capped spring: ξ = ξ_cap + g_t dt (a spring reset at the cap would give −k_t g_t dt)
    CHECK_THAT(f3.f_t, WithinRel(-k_t * (xi_capped - 1.0 * dt), 1e-14));
  }
}
