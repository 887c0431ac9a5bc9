// (Δ, e, masses) → (k_h, c, t_c) of the Hertz law: see contact/hertz_parameters.hpp for the equations.
#include "gouge/dem/contact/hertz_parameters.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <boost/math/tools/roots.hpp>
#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include "gouge/support/error.hpp"

namespace gouge::dem {

double hertz_elastic_tau_c() {
  // 2 (5/4)^{2/5} (2/5) Γ(2/5) Γ(1/2) / Γ(9/10)
  return 2.0 * std::pow(1.25, 0.4) * 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
}

HertzCollision hertz_collision(double c) {
  if (!(c >= 0) || !std::isfinite(c)) throw ConfigError("hertz damping constant c", c, ">= 0, finite");
  HertzCollision out;
  if (c == 0) {
    out.tau_c = hertz_elastic_tau_c();
    out.restitution = 1.0;
    return out;
  }
  using State = std::array<double, 2>;  // x, x'
  auto rhs = [c](const State& y, State& dy, double) {
    const double x = y[0] > 0 ? y[0] : 0.0;
    const double q = std::sqrt(std::sqrt(x));
    dy[0] = y[1];
    dy[1] = -x * std::sqrt(x) - c * q * y[1];
  };
  // The start: x^{1/4} is not Lipschitz at x = 0, so begin at τ0 from the series
  // x = τ − (16c/45) τ^{9/4} + O(τ^{7/2}), x' = 1 − (4c/5) τ^{5/4} + O(τ^{5/2}) (error < 1e-17 here).
  const double tau0 = 1e-5;
  State y{tau0 - (16.0 * c / 45.0) * std::pow(tau0, 2.25), 1.0 - 0.8 * c * std::pow(tau0, 1.25)};
  // the force over x^{1/4}: positive in contact, zero at its end (x > 0 for c > 0)
  auto g = [c](const State& s) { return std::pow(s[0] > 0 ? s[0] : 0.0, 1.25) + c * s[1]; };
  namespace ode = boost::numeric::odeint;
  auto stepper = ode::make_dense_output(1e-14, 1e-13, ode::runge_kutta_dopri5<State>());
  stepper.initialize(y, tau0, 1e-4);
  const double tau_max = 4 * hertz_elastic_tau_c();  // damping only shortens the contact
  while (stepper.current_time() < tau_max) {
    stepper.do_step(rhs);
    ++out.steps;
    if (g(stepper.current_state()) > 0) continue;
    // the zero of g on the last step, by bisection on the dense output (4th-order interpolant)
    double a = stepper.previous_time(), b = stepper.current_time();
    State s;
    for (int k = 0; k < 200 && b - a > 1e-15 * b; ++k) {
      const double m = 0.5 * (a + b);
      stepper.calc_state(m, s);
      (g(s) > 0 ? a : b) = m;
    }
    stepper.calc_state(b, s);
    out.tau_c = b;
    out.restitution = -s[1];
    return out;
  }
  throw NumericalError(fmt::format("hertz_collision: no end of contact by tau = {:g} at c = {:g}", tau_max, c));
}

double hertz_min_restitution() {
  static const double e_min = hertz_collision(hertz_c_max).restitution;
  return e_min;
}

double hertz_damping_of_restitution(double e) {
  if (!(e <= 1.0) || !(e >= hertz_min_restitution()))
    throw ConfigError("contact.restitution", e,
                      fmt::format("[{:.4f}, 1] (Hertz law with Tsuji damping, c <= {:g})", hertz_min_restitution(),
                                  hertz_c_max));
  if (e == 1.0) return 0.0;
  // e(c) is smooth and strictly decreasing: bracketed TOMS 748; the ODE's own tolerance (1e-13)
  // bounds what more digits would mean.
  auto f = [e](double c) { return hertz_collision(c).restitution - e; };
  if (f(hertz_c_max) >= 0) return hertz_c_max;
  std::uintmax_t it = 100;
  auto r = boost::math::tools::toms748_solve(f, 0.0, hertz_c_max, 1.0 - e, f(hertz_c_max),
                                             boost::math::tools::eps_tolerance<double>(40), it);
  return 0.5 * (r.first + r.second);
}

double hertz_contact_time(double tau_c, double k_h, double reduced_mass, double v) {
  return tau_c * std::pow(reduced_mass * reduced_mass / (k_h * k_h * v), 0.2);
}

HertzContactParameters hertz_contact_parameters(double delta, double restitution, double m_i, double m_j) {
  if (!(delta > 0) || !std::isfinite(delta)) throw ConfigError("contact.delta", delta, "> 0");
  if (!(m_i > 0)) throw ConfigError("mass", m_i, "> 0");
  HertzContactParameters p;
  p.k_h = std::pow(delta, -1.5);  // k_h h*^{3/2} = p D̄ at h* = Δ D̄, p = D̄ = 1
  const double m = std::isinf(m_j) ? m_i : m_i * m_j / (m_i + m_j);
  p.c = hertz_damping_of_restitution(restitution);
  p.zeta = 0.5 * p.c;
  p.eta = p.c * std::sqrt(m * p.k_h);
  // ½ m v*² = (2/5) k_h h*^{5/2}
  p.v_ref = std::sqrt(0.8 * p.k_h * std::pow(delta, 2.5) / m);
  p.tau_c = hertz_collision(p.c).tau_c;
  p.t_c = hertz_contact_time(p.tau_c, p.k_h, m, p.v_ref);
  return p;
}

double hurwitz_zeta_minus_quarter(double a) noexcept {
  // ζ(s, a) = Σ_{n<N} (n+a)^{−s} + X^{1−s}/(s−1) + X^{−s}/2 + Σ_{k=1}^{4} B_2k/(2k)! (s)_{2k−1} X^{1−s−2k},
  // X = N + a, s = −1/4; with N = 12 the first omitted term (k = 5) is < 2e-14 for a ≥ 1.
  constexpr int N = 12;
  double sum = 0;
  for (int n = 0; n < N; ++n) sum += std::sqrt(std::sqrt(n + a));
  const double X = N + a;
  const double X14 = std::sqrt(std::sqrt(X));
  sum += -0.8 * X * X14 + 0.5 * X14;
  // rising products s(s+1)…(s+2k−2) at s = −1/4
  constexpr double s = -0.25;
  constexpr double p1 = s;
  constexpr double p3 = p1 * (s + 1) * (s + 2);
  constexpr double p5 = p3 * (s + 3) * (s + 4);
  constexpr double p7 = p5 * (s + 5) * (s + 6);
  const double X2 = X * X;
  const double Xm = X14 / X;  // X^{−3/4}
  // B2/2! = 1/12, B4/4! = −1/720, B6/6! = 1/30240, B8/8! = −1/1209600
  sum += Xm * ((1.0 / 12.0) * p1 + ((-1.0 / 720.0) * p3 + ((1.0 / 30240.0) * p5 + (-1.0 / 1209600.0) * p7 / X2) / X2) / X2);
  return sum;
}

double hertz_onset_quarter_power(double h, double in_contact) noexcept {
  const double theta = 1.0 - in_contact;
  return -hurwitz_zeta_minus_quarter(2.0 - theta) * std::sqrt(std::sqrt(h / in_contact));
}

}  // namespace gouge::dem
