// The Hertz–Mindlin law and its parameters: force at a known overlap, the tangential stiffness
// convention, the Coulomb cap, the dimensionless collision (H1) against an independent
// integration, the e(c) inversion, the Hurwitz zeta of the onset factor, the scene key.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "dem_helpers.hpp"
#include "gouge/dem/contact/hertz_mindlin.hpp"
#include "gouge/dem/contact/hertz_parameters.hpp"
#include "gouge/dem/contact/scene_contact.hpp"
#include "gouge/dem/io/scene_toml.hpp"
#include "gouge/support/error.hpp"

using namespace gouge::dem;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("Hertz law: normal force k_h h^(3/2) and Tsuji dashpot at a known overlap", "[unit]") {
  HertzFrictionlessDamped law;
  law.k_h = 1e3;
  law.dt = 1e-3;
  PairState s;
  s.h = 4e-4;
  s.eta_n = 2.0;
  s.u_n = -0.1;
  double xi = 0;
  // 1e3 · (4e-4)^{3/2} = 8e-3; dashpot 2 · (4e-4)^{1/4} · 0.1 = 0.2 · 0.141421…
  CHECK_THAT(law(s, xi).f_n, WithinRel(8e-3 + 0.2 * std::pow(4e-4, 0.25), 1e-14));
  s.u_n = +10;  // separating fast: the force is clipped, never attractive
  CHECK(law(s, xi).f_n == 0.0);
  HertzFrictionlessElastic elastic;
  elastic.k_h = 1e3;
  CHECK_THAT(elastic(s, xi).f_n, WithinRel(8e-3, 1e-14));
}

TEST_CASE("Hertz law: k_t = kt_over_kn * dF/dh and the Coulomb cap", "[unit]") {
  HertzFrictionalElastic law;
  law.k_h = 1e3;
  law.kt_over_kn = 0.5;
  law.mu_p = 0.3;
  law.dt = 1e-3;
  PairState s;
  s.h = 1e-4;
  s.g_t = 1e-3;
  double xi = 0;
  const ContactForce f = law(s, xi);
  const double k_t = 0.5 * 1.5 * 1e3 * std::sqrt(1e-4);  // κ (3/2) k_h h^{1/2} = 7.5
  CHECK_THAT(xi, WithinRel(1e-6, 1e-14));                // ξ = g_t dt
  CHECK_THAT(f.f_t, WithinRel(-k_t * 1e-6, 1e-14));
  CHECK_FALSE(f.sliding);
  // a large spring: capped at μ_p f_N, and ξ set back onto the cone at this overlap's k_t
  xi = 1.0;
  const ContactForce g = law(s, xi);
  const double fn = 1e3 * std::pow(1e-4, 1.5);
  CHECK(g.sliding);
  CHECK_THAT(g.f_t, WithinRel(-0.3 * fn, 1e-14));
  CHECK_THAT(-k_t * xi, WithinRel(g.f_t, 1e-14));
  // a lane that does not touch (h = 0 exactly, as the vector kernel passes it): no force, no NaN
  PairState z;
  z.g_t = 1.0;
  double xz = 0.5;
  const ContactForce h0 = law(z, xz);
  CHECK(h0.f_n == 0.0);
  CHECK(h0.f_t == 0.0);
  CHECK(std::isfinite(xz));
}

TEST_CASE("Hertz collision ODE: elastic closed form, damped values of an independent integration", "[unit]") {
  // (H2): 2 (5/4)^{2/5} (2/5) B(2/5, 1/2)
  CHECK_THAT(hertz_collision(0).tau_c, WithinRel(3.2180654597, 1e-10));
  // scipy DOP853 at rtol 1e-12 (event at x^{5/4} + c x' = 0), an independent integrator
  const HertzCollision a = hertz_collision(0.5), b = hertz_collision(2.0);
  CHECK_THAT(a.tau_c, WithinRel(2.856980332825, 1e-9));
  CHECK_THAT(a.restitution, WithinRel(0.539421431411, 1e-9));
  CHECK_THAT(b.tau_c, WithinRel(2.346442362853, 1e-9));
  CHECK_THAT(b.restitution, WithinRel(0.156517033291, 1e-9));
}

TEST_CASE("Hertz e(c) inversion round-trips and refuses e outside its range", "[unit]") {
  for (double e : {0.2, 0.5, 0.9, 0.99}) {
    const double c = hertz_damping_of_restitution(e);
    CHECK_THAT(hertz_collision(c).restitution, WithinAbs(e, 1e-11));  // TOMS 748 to 40 bits
  }
  CHECK(hertz_damping_of_restitution(1.0) == 0.0);
  CHECK_THAT(hertz_min_restitution(), WithinRel(0.0114505, 1e-4));  // e at c = 10 (scipy: 0.011450519)
  CHECK_THROWS_AS(hertz_damping_of_restitution(0.001), gouge::ConfigError);
  try {
    hertz_damping_of_restitution(1.5);
  } catch (const gouge::ConfigError& err) {
    CHECK(err.key() == "contact.restitution");
  }
}

TEST_CASE("Hertz contact parameters: k_h h*^(3/2) = p D, t_c at v*, the elastic peak at h*", "[unit]") {
  const double m = std::numbers::pi * std::pow(0.5 / 1.2, 2);
  const auto hp = hertz_contact_parameters(1e-3, 1.0, m, m);
  CHECK_THAT(hp.k_h * std::pow(1e-3, 1.5), WithinRel(1.0, 1e-14));
  // t_c = τ_c(0) (5/4)^{1/10} sqrt(m_red Δ)
  CHECK_THAT(hp.t_c, WithinRel(3.2180654597 * std::pow(1.25, 0.1) * std::sqrt(0.5 * m * 1e-3), 1e-9));
  // elastic peak overlap at v*: x_max H, x_max = (5/4)^{2/5}, H = (m v*²/k_h)^{2/5}: equals Δ
  const double H = std::pow(0.5 * m * hp.v_ref * hp.v_ref / hp.k_h, 0.4);
  CHECK_THAT(std::pow(1.25, 0.4) * H, WithinRel(1e-3, 1e-12));
  // the run's reported stiffnesses at h* (scene_contact.hpp)
  ContactConfig c;
  c.law = ContactLawKind::hertz;
  c.restitution = 1.0;
  const SceneContact sc = scene_contact(c, m);
  CHECK_THAT(sc.k_n, WithinRel(1e3, 1e-14));
  CHECK_THAT(sc.k_t, WithinRel(0.5 * 1.5e3, 1e-12));
  CHECK(sc.t_c == hp.t_c);
  CHECK_THAT(max_dt_over_tc(c), WithinRel(0.2 / 1.2827, 1e-3));  // sqrt(1.5)·1.0473
}

TEST_CASE("Hurwitz zeta(-1/4, a) of the onset factor", "[unit]") {
  // mpmath.zeta(-0.25, a)
  CHECK_THAT(hurwitz_zeta_minus_quarter(1.0), WithinRel(-0.320451264228577, 1e-12));
  CHECK_THAT(hurwitz_zeta_minus_quarter(1.5), WithinRel(-0.789911470378469, 1e-12));
  CHECK_THAT(hurwitz_zeta_minus_quarter(1.9), WithinRel(-1.2103359298709, 1e-12));
  // ζ(s, a) − ζ(s, a + 1) = a^{−s}
  CHECK_THAT(hurwitz_zeta_minus_quarter(1.3) - hurwitz_zeta_minus_quarter(2.3), WithinRel(std::pow(1.3, 0.25), 1e-12));
  // the onset factor at θ = 0 (touching exactly at t): −ζ(−1/4, 2) = 1 − ζ(−1/4), h = |u| dt
  CHECK_THAT(hertz_onset_quarter_power(1e-4, 1.0), WithinRel((1 + 0.320451264228577) * 0.1, 1e-12));
}

TEST_CASE("scene key contact.law: linear by default, hertz, anything else an error naming the key", "[unit]") {
  CHECK(io::parse_scene("", "empty").contact.law == ContactLawKind::linear);
  CHECK(io::parse_scene("[contact]\nlaw = \"hertz\"\n", "t").contact.law == ContactLawKind::hertz);
  CHECK(io::parse_scene("", "t", {"contact.law=hertz"}).contact.law == ContactLawKind::hertz);
  std::string msg;
  try {
    io::parse_scene("[contact]\nlaw = \"hooke\"\n", "t");
  } catch (const gouge::ConfigError& e) {
    msg = e.what();
  }
  CHECK(msg.find("contact.law") != std::string::npos);
  CHECK(msg.find("\"linear\" \"hertz\"") != std::string::npos);
}

namespace {
// The dense sheared gas of dem_helpers.hpp (onsets and fast pairs every step) under the Hertz
// law with friction and damping, dt = t_c/50 of the run's definition.
using HertzGasSim = Simulation<HertzFrictionalDamped, LeesEdwards>;
HertzGasSim hertz_gas_sim(RunState& s, int threads) {
  const double delta = 1e-3, m = std::numbers::pi * std::pow(0.5 / 1.2, 2);
  const auto hp = hertz_contact_parameters(delta, 0.5, m, m);
  HertzFrictionalDamped law;
  law.k_h = hp.k_h;
  law.kt_over_kn = 0.5;
  law.mu_p = 0.3;
  law.dt = hp.t_c / 50;
  return HertzGasSim(s, law, fixed_box(), hp.zeta, 0.3, threads);
}
}  // namespace

TEST_CASE("Hertz law: plain (vector), sampled (scalar) and threaded steps give the same bits", "[unit][dem]") {
  // The vector pair loop evaluates the law with in_contact = 1 and hands onset pairs to the
  // scalar form; sample steps take the scalar loop for every pair; threads store and gather.
  RunState s1 = testing::dense_gas(5), s2 = s1, s3 = s1;
  HertzGasSim a = hertz_gas_sim(s1, 1), b = hertz_gas_sim(s2, 1);
#if defined(GOUGE_HAVE_OPENMP)
  HertzGasSim c = hertz_gas_sim(s3, 2);
#else
  HertzGasSim c = hertz_gas_sim(s3, 1);
#endif
  a.initialize();
  b.initialize();
  c.initialize();
  ContactSample cs;
  for (int k = 0; k < 300; ++k) {
    a.step<false>();
    cs.reset();
    b.step<true>(&cs);
  }
  c.advance(300);
  CHECK(cs.n_contacts > 0);
  for (const RunState* t : {&s2, &s3}) {
    CHECK(t->x == s1.x);
    CHECK(t->vx == s1.vx);
    CHECK(t->omega == s1.omega);
    CHECK(t->pairs.xi == s1.pairs.xi);
  }
  bool moved = false;
  for (double xi : s1.pairs.xi) moved = moved || xi != 0;
  CHECK(moved);  // springs were loaded: the frictional path ran
}
