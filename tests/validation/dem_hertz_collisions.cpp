// Hertz–Mindlin head-on collisions (contact/hertz_mindlin.hpp) against the analytic Hertz
// collision: t_c = τ_c (m²/(k_h² v))^{1/5} with τ_c(0) = 2(5/4)^{2/5}(2/5)B(2/5, 1/2) = 3.2181…
// (Eq. H2 of contact/hertz_parameters.hpp; Landau & Lifshitz, Theory of Elasticity §9; Johnson,
// Contact Mechanics §11.4), so t_c ∝ v^{−1/5}; the Tsuji dashpot's e independent of v; both
// converging at second order in dt. dt is a fixed fraction of each collision's own t_c(v): the
// discrete problem is then the same at every speed up to h/R (< 0.025 here) and round-off, so
// the measured e equals the set e at every v exactly when the Tsuji scaling (Eq. H1) holds in
// the force loop; a dashpot without h^{1/4} would give e falling with v.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "gouge/dem/contact/hertz_parameters.hpp"
#include "gouge/dem/precision/work_precision.hpp"

using namespace gouge::dem;

namespace {

constexpr double kDelta = 1e-3;  // k_h = Δ^{−3/2} ≈ 3.2·10⁴, the paper's mid-range Δ
// impact speeds over two decades: at v = 1 the peak overlap is 1.0·10⁻² D̄ (h/R = 0.025), at
// 0.01 it is 2.6·10⁻⁴ D̄; v* of the run's t_c is 0.054
const std::vector<double> kSpeeds{0.01, 0.03, 0.1, 0.3, 1.0};
// four onset phases inside a step: the onset correction must hold for all
const std::vector<double> kPhases{0.0, 0.27, 0.55, 0.83};

struct Worst {
  double e = 0, t = 0;  // max |e − e_set| and |t_c/t_c_exact − 1| over the onset phases
  double t_c = 0;       // t_c of the first phase
};

Worst worst_over_phases(double e, double f, double v) {
  Worst w;
  for (double ph : kPhases) {
    const precision::HeadOn r = precision::hertz_head_on(e, f, ph, v, kDelta);
    w.e = std::max(w.e, std::abs(r.e - e));
    w.t = std::max(w.t, std::abs(r.t_c / r.t_c_exact - 1));
    if (w.t_c == 0) w.t_c = r.t_c;
  }
  return w;
}

}  // namespace

TEST_CASE("Hertz elastic collision: t_c = 3.2181 (m^2/(k_h^2 v))^(1/5) over two decades of speed", "[validation][dem]") {
  CHECK_THAT(hertz_elastic_tau_c(), Catch::Matchers::WithinRel(3.2180654597, 1e-10));  // quadrature of (H2), 11 digits
  std::vector<double> log_v, log_t;
  for (double v : kSpeeds) {
    const Worst w = worst_over_phases(1.0, 1.0 / 200, v);
    INFO("v = " << v << ": |dt_c/t_c| = " << w.t << ", |1 - e| = " << w.e);
    // dt = t_c/200: measured 1.29e-5 (t_c, constant 0.52) and 1.2e-6 (1 − e); 3× margin
    CHECK(w.t <= 4e-5);
    CHECK(w.e <= 4e-6);
    log_v.push_back(std::log(v));
    log_t.push_back(std::log(w.t_c));
  }
  // the exponent by least squares over the five speeds: −1/5 to 1e-4 (t_c errors ≤ 4e-5)
  const double n = static_cast<double>(log_v.size());
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < log_v.size(); ++k) { mx += log_v[k] / n; my += log_t[k] / n; }
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < log_v.size(); ++k) {
    sxy += (log_v[k] - mx) * (log_t[k] - my);
    sxx += (log_v[k] - mx) * (log_v[k] - mx);
  }
  INFO("slope d ln t_c / d ln v = " << sxy / sxx);
  CHECK(std::abs(sxy / sxx + 0.2) <= 1e-4);
}

TEST_CASE("Hertz damped collision: e is the requested one at every impact speed (Tsuji form)", "[validation][dem]") {
  for (double e : {0.5, 0.9}) {
    const HertzCollision hc = hertz_collision(hertz_damping_of_restitution(e));
    for (double v : kSpeeds) {
      const Worst w = worst_over_phases(e, 1.0 / 200, v);
      INFO("e = " << e << ", v = " << v << ": |de| = " << w.e << ", |dt_c/t_c| = " << w.t << " (tau_c = " << hc.tau_c
                  << ")");
      // dt = t_c/200: measured |de| 3.7e-5 (e = 0.5, constant 1.5), 1.8e-5 (e = 0.9); |dt_c/t_c|
      // 1.7e-5, 1.1e-5; the bounds are the convergence test's 2 (dt/t_c)² and 1 (dt/t_c)²
      CHECK(w.e <= 5e-5);
      CHECK(w.t <= 2.5e-5);
    }
  }
}

TEST_CASE("Hertz damped collision at a run's fixed dt = t_c/50: e within the second-order error at every speed",
          "[validation][dem]") {
  // A run's dt is a fraction of t_c at the reference speed v* (hertz_parameters.hpp); a
  // collision at v is resolved by dt/t_c(v) = (1/50)(v/v*)^{1/5}: 0.014 at v = 0.01, 0.036 at v = 1.
  const double m = std::numbers::pi * std::pow(0.5 / 1.2, 2);
  const double e = 0.5;
  const auto hp = hertz_contact_parameters(kDelta, e, m, m);
  const double dt = hp.t_c / 50;
  for (double v : kSpeeds) {
    const double f = dt / hertz_contact_time(hp.tau_c, hp.k_h, 0.5 * m, v);
    const Worst w = worst_over_phases(e, f, v);
    INFO("v = " << v << ": dt/t_c(v) = " << f << ", |de| = " << w.e << ", |dt_c/t_c| = " << w.t);
    CHECK(w.e <= 2.0 * f * f);  // the convergence test's measured constant 1.5
    CHECK(w.t <= 1.0 * f * f);  // measured 0.69
  }
}

TEST_CASE("Hertz collision: e and t_c converge at second order in dt", "[validation][dem]") {
  for (double e : {0.5, 1.0}) {
    std::vector<double> errs_e, errs_t;
    const std::vector<double> fs{1.0 / 25, 1.0 / 50, 1.0 / 100, 1.0 / 200, 1.0 / 400};
    for (double f : fs) {
      const Worst w = worst_over_phases(e, f, 0.1);
      INFO("e = " << e << ", dt/t_c = " << f << ": |de| = " << w.e << ", |dt_c/t_c| = " << w.t);
      // measured constants: e 1.5 (e = 0.5), 0.1 (e = 1); t_c 0.69, 0.53; 2 and 1 leave margin
      CHECK(w.e <= 2.0 * f * f);
      CHECK(w.t <= 1.0 * f * f);
      errs_e.push_back(w.e);
      errs_t.push_back(w.t);
    }
    const double order_e = std::log(errs_e[1] / errs_e[4]) / std::log(8.0);
    const double order_t = std::log(errs_t[1] / errs_t[4]) / std::log(8.0);
    INFO("e = " << e << ": observed orders (dt/t_c 1/50 → 1/400) e " << order_e << ", t_c " << order_t);
    // measured: 2.01 (e), 2.00 (t_c) at e = 0.5; 2.5 (1 − e), 2.01 at e = 1. Without the onset
    // factor of the Tsuji dashpot (hertz_onset_quarter_power) e and t_c converge at order 1.15
    // (≈ 5/4, the (t − t_on)^{1/4} onset): 1.8 tells the two apart.
    CHECK(order_e >= 1.8);
    CHECK(order_t >= 1.8);
  }
}
