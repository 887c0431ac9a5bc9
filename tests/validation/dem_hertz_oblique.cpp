// Oblique frictional Hertz–Mindlin collisions (contact/hertz_mindlin.hpp) of two equal small
// disks, run by the library's own Simulation (precision::oblique with NormalLaw::hertz), against
// (i) the exact statements of the Coulomb cap (gross sliding transfers μ_p J_n; |J_t| ≤ μ_p J_n
// in every regime) and (ii) an independent high-precision solution of the same contact model,
// written here from the model's definition and not from the force loop:
//
//   relative motion of the centres in polar form, d = r (cos φ, sin φ), r = 2R − h, m = m_red:
//     ḧ = −r φ̇² − f_N/m,   φ̈ = (f_T/m + 2 ḣ φ̇)/r,   ω̇ = −R f_T/I  (both disks: equal torques)
//   f_N = k_h h^{3/2} + η h^{1/4} ḣ  (Tsuji, η = c sqrt(m k_h), c from e), contact over where f_N > 0
//   k_t(h) = κ (3/2) k_h h^{1/2} at the current overlap (κ = kt_over_kn = 0.5)
//   slip rate of the contact points g_t = r φ̇ − 2 R ω  (lever arm R, I = m_disk R²/2)
//   stick: ξ̇ = g_t, f_T = −k_t(h) ξ, while |k_t ξ| < μ_p f_N;
//   slip (s = sign f_T): f_T = s μ_p f_N, ξ = −f_T/k_t(h) (the cap's reset of the spring);
//     slip continues while −s g_t exceeds the rate of the cap displacement d/dt(μ_p f_N/k_t), the
//     continuous limit of "trial ξ + g_t dt beyond the cap at the new overlap".
// Integrated by Dormand–Prince 5(4) with dense output (Boost.Odeint, tolerance 1e-13 in scaled
// variables, as contact/hertz_parameters.cpp integrates the head-on collision), from the series
// start h = v t − (16/45)(η/m) v^{5/4} t^{9/4} (h^{1/4} is not Lipschitz at h = 0), with each
// mode switch and the end of contact located by bisection on the dense output and the
// integration restarted there. What it checks: the DEM's rebound (v_0 − v_1 and the spins after
// the contact) converges to this solution as dt → 0, i.e. the force loop's tangential spring,
// its k_t(h), its cap rule and the torques are the model stated above, at every onset phase.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "gouge/dem/contact/hertz_parameters.hpp"
#include "gouge/dem/precision/work_precision.hpp"

using namespace gouge::dem;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kDelta = 1e-3;
constexpr double kR = 0.5 / 1.2;  // small disk of the default bidisperse mix
constexpr double kVn = 0.01;      // precision::oblique's approach speed
constexpr double kKappa = 0.5;    // precision::oblique's kt_over_kn
const double kMass = std::numbers::pi * kR * kR;
const double kMred = 0.5 * kMass;
const double kInertia = 0.5 * kMass * kR * kR;

struct Rebound {
  double vx = 0, vy = 0, omega = 0;  // v_0 − v_1 (lab frame) and the spin after the contact
  int stick_slip = 0, slip_stick = 0;
  double slip_time = 0, t_c = 0;     // time spent sliding, contact duration
  double g_t() const { return -vy - 2 * kR * omega; }  // contact-point slip along t0 = (0, −1)
};

// The reference solution of the model in the header comment.
Rebound reference(double e, double mu, double vt_over_vn) {
  const double k_h = std::pow(kDelta, -1.5);
  const double c = hertz_damping_of_restitution(e);
  const double eta = c * std::sqrt(kMred * k_h);
  const double T = hertz_contact_time(hertz_collision(c).tau_c, k_h, kMred, kVn);  // time unit
  const double L = kVn * T;                                                          // length unit
  using State = std::array<double, 6>;  // h/L, ḣ/v, φ − π, φ̇ T, ω T, ξ/L
  int mode = 0;                         // 0 stick, ±1 slip with f_T = mode·μ f_N
  struct Phys {
    double h, hd, phi, phid, om, xi, r, fn, kt, ft, hdd, gt;
  };
  auto phys = [&](const State& y) {
    Phys p{};
    p.h = std::max(y[0], 0.0) * L;
    p.hd = y[1] * kVn;
    p.phi = std::numbers::pi + y[2];
    p.phid = y[3] / T;
    p.om = y[4] / T;
    p.xi = y[5] * L;
    p.r = 2 * kR - p.h;
    const double sh = std::sqrt(p.h);
    p.fn = k_h * p.h * sh + eta * std::sqrt(sh) * p.hd;
    p.kt = kKappa * 1.5 * k_h * sh;
    p.ft = mode == 0 ? -p.kt * p.xi : mode * mu * p.fn;
    p.hdd = -p.r * p.phid * p.phid - p.fn / kMred;
    p.gt = p.r * p.phid - 2 * kR * p.om;
    return p;
  };
  auto rhs = [&](const State& y, State& dy, double) {
    const Phys p = phys(y);
    dy[0] = y[1];
    dy[1] = T * p.hdd / kVn;
    dy[2] = y[3];
    dy[3] = T * T * (p.ft / kMred + 2 * p.hd * p.phid) / p.r;
    dy[4] = T * T * (-kR * p.ft / kInertia);
    dy[5] = p.gt / kVn;  // used in stick only; reset at every slip → stick switch
  };
  // event functions: > 0 while the current mode (and the contact) lasts
  auto end_g = [&](const State& y) {  // f_N / h^{1/4}: the contact ends at its zero
    const Phys p = phys(y);
    return c > 0 ? k_h * std::pow(p.h, 1.25) + eta * p.hd : y[0];
  };
  auto mode_g = [&](const State& y) {
    const Phys p = phys(y);
    if (mode == 0) return mu * p.fn - std::abs(p.kt * p.xi);
    // slip: −s g_t − d/dt(μ f_N/k_t)
    const double q = std::sqrt(std::sqrt(p.h));
    const double fn_dot = 1.5 * k_h * std::sqrt(p.h) * p.hd + eta * (0.25 * p.hd * p.hd / (q * q * q) + q * p.hdd);
    const double kt_dot = kKappa * 0.75 * k_h * p.hd / std::sqrt(p.h);
    return -mode * p.gt - mu * (fn_dot * p.kt - p.fn * kt_dot) / (p.kt * p.kt);
  };
  // series start at t0 = 1e-8 T: h = v t − (16/45)(η/m) v^{5/4} t^{9/4}, centripetal term
  // −r φ̇² to first order; the tangential force is O(t^{3/2}) and omitted (O(t0^{5/2})).
  const double vt = vt_over_vn * kVn;
  const double t0 = 1e-8 * T;
  const double phid0 = -vt / (2 * kR);  // w·t/r at touch, t = (0, −1)
  const double a = eta / kMred * std::pow(kVn, 1.25);
  const double cen = 2 * kR * phid0 * phid0;
  State y{(kVn * t0 - (16.0 / 45.0) * a * std::pow(t0, 2.25) - 0.5 * cen * t0 * t0) / L,
          (kVn - 0.8 * a * std::pow(t0, 1.25) - cen * t0) / kVn,
          phid0 * t0,
          phid0 * T,
          0.0,
          -vt * t0 / L};
  namespace ode = boost::numeric::odeint;
  auto stepper = ode::make_dense_output(1e-13, 1e-13, ode::runge_kutta_dopri5<State>());
  Rebound out;
  double tau = t0 / T;
  stepper.initialize(y, tau, 1e-6);
  auto locate = [&](auto&& g) {  // the zero of g on the last step (g > 0 before it)
    double lo = stepper.previous_time(), hi = stepper.current_time();
    State s;
    for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
      const double mid = 0.5 * (lo + hi);
      stepper.calc_state(mid, s);
      (g(s) > 0 ? lo : hi) = mid;
    }
    stepper.calc_state(hi, s);
    return std::pair{hi, s};
  };
  double slip_start = 0;
  if (mode_g(y) <= 0) {  // already beyond the cone at onset (elastic, (3/2)κ v_t/(μ_p v_n) > 1)
    mode = phys(y).ft > 0 ? 1 : -1;
    slip_start = 0;
  }
  for (int steps = 0; steps < 1000000; ++steps) {
    stepper.do_step(rhs);
    const State& cur = stepper.current_state();
    if (end_g(cur) <= 0) {
      auto [t_end, s] = locate(end_g);
      const Phys p = phys(s);
      if (mode != 0) out.slip_time += (t_end - slip_start) * T;
      out.t_c = t_end * T;
      out.vx = -p.hd * std::cos(p.phi) - p.r * p.phid * std::sin(p.phi);
      out.vy = -p.hd * std::sin(p.phi) + p.r * p.phid * std::cos(p.phi);
      out.omega = p.om;
      return out;
    }
    if (mode_g(cur) <= 0) {
      auto [t_sw, s] = locate(mode_g);
      const Phys p = phys(s);
      if (mode == 0) {
        mode = p.ft > 0 ? 1 : -1;  // f_T = −k_t ξ reached the cone
        ++out.stick_slip;
        slip_start = t_sw;
      } else {
        s[5] = -mode * mu * p.fn / p.kt / L;  // the spring as the cap left it
        out.slip_time += (t_sw - slip_start) * T;
        mode = 0;
        ++out.slip_stick;
      }
      stepper.initialize(s, t_sw, 1e-6);
    }
  }
  FAIL("reference: no end of contact");
  return out;
}

precision::Oblique dem(double e, double mu, double ratio, double f, double phase) {
  // t_c(v_n) of the damped law differs from the elastic one; the onset phase is set through the
  // initial gap g0 = v_n dt (2 + phase), dt = f t_c(v_n) of this e
  const double k_h = std::pow(kDelta, -1.5);
  const double t_c = hertz_contact_time(hertz_collision(hertz_damping_of_restitution(e)).tau_c, k_h, kMred, kVn);
  return precision::oblique(e, mu, ratio, f, kVn * f * t_c * (2 + phase), kDelta, precision::NormalLaw::hertz);
}

const std::vector<double> kPhases{0.0, 0.27, 0.55, 0.83};

}  // namespace

TEST_CASE("Hertz oblique collision: gross sliding transfers exactly mu_p times the normal impulse",
          "[validation][dem]") {
  // e = 1 and v_t/v_n = 4: at onset |k_t ξ|/(μ_p f_N) → (3/2)κ g_t/(μ_p v_n) = 10 > 1, and the
  // slip rate stays above the cap's rate μ_p ḣ/((3/2)κ) ≤ 0.4 v_n, so the contact slides from
  // its first step to its last (the reference confirms: no stick phase).
  const double mu = 0.3;
  const Rebound ref = reference(1.0, mu, 4.0);
  CHECK(ref.slip_stick == 0);
  CHECK(ref.stick_slip == 0);
  CHECK_THAT(ref.slip_time / ref.t_c, WithinAbs(1.0, 1e-12));
  for (double f : {1.0 / 20, 1.0 / 50, 1.0 / 100, 1.0 / 200}) {
    const precision::Oblique o = dem(1.0, mu, 4.0, f, 0.27);
    INFO("dt/t_c = " << f << " J_t/(mu J_n) - 1 = " << std::abs(o.J_t) / (mu * o.J_n) - 1);
    CHECK(o.sliding_steps == o.contact_steps);
    CHECK_THAT(std::abs(o.J_t) / (mu * o.J_n), WithinAbs(1.0, 1e-12));  // round-off
    CHECK(o.max_ratio <= 1.0 + 1e-12);
    // and the rebound against the reference (second order: measured constant ≤ 0.1)
    const double err = std::abs((-o.vy_after - 2 * kR * o.omega0_after) - ref.g_t()) / (4.0 * kVn);
    CHECK(err <= 0.5 * f * f);
  }
}

TEST_CASE("Hertz oblique collision: any regime obeys |J_t| <= mu_p J_n", "[validation][dem]") {
  for (double e : {0.3, 0.7, 1.0})
    for (double ratio : {0.05, 0.3, 0.6, 1.0, 2.0, 8.0})
      for (double f : {1.0 / 20, 1.0 / 100}) {
        const precision::Oblique o = dem(e, 0.3, ratio, f, 0.55);
        INFO("e " << e << " vt/vn " << ratio << " dt/tc " << f);
        CHECK(std::abs(o.J_t) <= 0.3 * o.J_n * (1 + 1e-12));
        CHECK(o.max_ratio <= 1.0 + 1e-12);
      }
}

TEST_CASE("Hertz oblique collision: sticking and partial slip converge to the ODE reference at second order",
          "[validation][dem]") {
  // Regimes (from the reference: stick → slip → stick switches, fraction of t_c sliding):
  //   e = 0.5, v_t/v_n = 0.1: sticks, slides only near the end where f_N → 0, g_t reversed;
  //   e = 0.5, v_t/v_n = 1.0 and e = 1, v_t/v_n = 0.3: partial slip (stick, slip, re-stick …).
  // Errors: |Δg_t'|/v_t (contact-point slip after, touch frame) and |Δω| R/v_t against the
  // reference, worst over four onset phases; measured order between dt = t_c/50 and t_c/400.
  const double mu = 0.3;
  struct Case {
    double e, ratio;
  };
  for (const Case& cs : {Case{0.5, 0.1}, Case{0.5, 1.0}, Case{1.0, 0.3}}) {
    const Rebound ref = reference(cs.e, mu, cs.ratio);
    const double vt = cs.ratio * kVn;
    INFO("e " << cs.e << " vt/vn " << cs.ratio << ": reference g_t'/g_t = " << ref.g_t() / (-vt) << ", omega R/vt = "
              << ref.omega * kR / vt << ", stick->slip " << ref.stick_slip << ", slip->stick " << ref.slip_stick
              << ", sliding " << ref.slip_time / ref.t_c << " of t_c");
    CHECK(ref.stick_slip >= 1);
    std::vector<double> err_g, err_w;
    for (double f : {1.0 / 50, 1.0 / 100, 1.0 / 200, 1.0 / 400}) {
      double wg = 0, ww = 0;
      for (double ph : kPhases) {
        const precision::Oblique o = dem(cs.e, mu, cs.ratio, f, ph);
        wg = std::max(wg, std::abs((-o.vy_after - 2 * kR * o.omega0_after) - ref.g_t()) / vt);
        ww = std::max(ww, std::abs(o.omega0_after - ref.omega) * kR / vt);
        CHECK_THAT(o.omega1_after, WithinRel(o.omega0_after, 1e-9));  // equal torques
      }
      INFO("dt/t_c = " << f << ": |dg_t'|/v_t = " << wg << ", |domega| R/v_t = " << ww);
      CHECK(wg <= 10 * f * f);
      CHECK(ww <= 10 * f * f);
      err_g.push_back(wg);
      err_w.push_back(ww);
    }
    const double order_g = std::log(err_g[0] / err_g[3]) / std::log(8.0);
    const double order_w = std::log(err_w[0] / err_w[3]) / std::log(8.0);
    INFO("order (1/50 -> 1/400): g_t " << order_g << ", omega " << order_w);
    CHECK(order_g >= 1.6);  // measured 1.76, 2.14, 2.00 for the three cases
    CHECK(order_w >= 1.6);
  }
}
