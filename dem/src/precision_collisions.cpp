// Binary collisions and pressed-pair stability probes of the work–precision study
// (precision/work_precision.hpp), run by the library's own Simulation in a fixed periodic box.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "gouge/dem/boundary/lees_edwards.hpp"
#include "gouge/dem/contact/contact_parameters.hpp"
#include "gouge/dem/contact/hertz_mindlin.hpp"
#include "gouge/dem/contact/linear_spring_dashpot.hpp"
#include "gouge/dem/integrate/velocity_verlet.hpp"
#include "gouge/dem/precision/work_precision.hpp"
#include "gouge/dem/prepare/hand_placed.hpp"
#include "gouge/support/error.hpp"

namespace gouge::dem::precision {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 0.5 / 1.2;  // small disk of the default bidisperse mix (d = 1/1.2)

template <class Law>
HeadOn head_on_impl(double restitution, double dt_over_tc, double g0, double delta) {
  constexpr double v0 = 0.1;
  const double m = kPi * kR * kR;
  const auto cp = normal_contact_parameters(delta, restitution, m, m);
  const double dt = dt_over_tc * cp.t_c;
  RunState s = make_state({5.0, 5.0 + 2 * kR + g0}, {5.0, 5.0}, {kR, kR}, 20.0);
  s.vx = {0.5 * v0, -0.5 * v0};
  Simulation<Law, LeesEdwards> sim(s, make_law<Law>(delta, 0.0, 0.5, dt), fixed_box(), cp.zeta, 0.3);
  sim.initialize();
  auto force = [&] {
    const double h = 2 * kR - (s.x[1] - s.x[0]);
    const double hdot = s.vx[0] - s.vx[1];
    return h > 0 ? cp.k_n * h + (Law::has_damping ? cp.eta_n * hdot : 0.0) : -1.0;
  };
  double t_on = -1, t_off = -1;
  double h_prev = 2 * kR - (s.x[1] - s.x[0]), f_prev = -1, t_prev = 0;
  const double t_end = g0 / v0 + 3 * cp.t_c;
  HeadOn out;
  while (s.time < t_end) {
    sim.template step<false>();
    ++out.steps;
    const double h = 2 * kR - (s.x[1] - s.x[0]);
    const double f = force();
    if (t_on < 0 && h > 0) t_on = t_prev + dt * (-h_prev) / (h - h_prev);
    if (t_on > 0 && t_off < 0 && f_prev > 0 && f <= 0) {
      const double fa = f_prev, fb = h > 0 ? f : cp.k_n * h;
      t_off = t_prev + dt * fa / (fa - fb);
    }
    h_prev = h;
    f_prev = f;
    t_prev = s.time;
  }
  out.e = (s.vx[1] - s.vx[0]) / v0;
  out.t_c = t_off - t_on;
  out.t_c_exact = cp.t_c;
  return out;
}

template <class Law>
HeadOn hertz_head_on_impl(double restitution, double dt_over_tc, double onset_phase, double v0, double delta) {
  const double m = kPi * kR * kR;
  const auto hp = hertz_contact_parameters(delta, restitution, m, m);
  const double m_red = 0.5 * m;
  const double t_c = hertz_contact_time(hp.tau_c, hp.k_h, m_red, v0);
  const double dt = dt_over_tc * t_c;
  const double g0 = v0 * dt * (2 + onset_phase);  // touching after 2 + onset_phase steps
  RunState s = make_state({5.0, 5.0 + 2 * kR + g0}, {5.0, 5.0}, {kR, kR}, 20.0);
  s.vx = {0.5 * v0, -0.5 * v0};
  Law law;
  law.k_h = hp.k_h;
  law.kt_over_kn = 0.5;
  law.mu_p = 0;
  law.dt = dt;
  Simulation<Law, LeesEdwards> sim(s, law, fixed_box(), hp.zeta, 0.3);
  sim.initialize();
  // The end of contact is the zero of the force k_h h^{3/2} + η h^{1/4} ḣ (full-step
  // velocities), found as the zero of g = k_h h^{5/4} + η ḣ (damped) or of g = h (elastic), each
  // crossing zero linearly, so linear interpolation is second order (the force itself vanishes
  // as a power and would not be).
  auto g_end = [&] {
    const double h = 2 * kR - (s.x[1] - s.x[0]);
    const double hdot = s.vx[0] - s.vx[1];
    if constexpr (!Law::has_damping) return h;
    return std::copysign(hp.k_h * std::pow(std::abs(h), 1.25), h) + hp.eta * hdot;
  };
  double t_on = -1, t_off = -1;
  double h_prev = 2 * kR - (s.x[1] - s.x[0]), g_prev = -1, t_prev = 0;
  const double t_end = g0 / v0 + 3 * t_c;
  HeadOn out;
  while (s.time < t_end) {
    sim.template step<false>();
    ++out.steps;
    const double h = 2 * kR - (s.x[1] - s.x[0]);
    const double g = g_end();
    if (t_on < 0 && h > 0) t_on = t_prev + dt * (-h_prev) / (h - h_prev);
    if (t_on > 0 && t_off < 0 && g_prev > 0 && g <= 0) t_off = t_prev + dt * g_prev / (g_prev - g);
    h_prev = h;
    g_prev = t_on > 0 ? g : -1;
    t_prev = s.time;
  }
  out.e = (s.vx[1] - s.vx[0]) / v0;
  out.t_c = t_off - t_on;
  out.t_c_exact = t_c;
  return out;
}

// make_law(dt) builds the law at time step dt; t_c is the collision time dt is a fraction of,
// zeta the pair damping the list builder turns into η (both laws' HertzContactParameters /
// NormalContactParameters::zeta).
template <class Law, class MakeLaw>
Oblique oblique_impl(const MakeLaw& make_law_at, double t_c, double zeta, double mu, double vt_over_vn,
                     double dt_over_tc, double g0) {
  const double dt = dt_over_tc * t_c;
  const double vn = 0.01, vt = vt_over_vn * vn;
  const double t_on = g0 / vn;
  RunState s = make_state({5.0, 5.0 + 2 * kR + g0}, {5.0 - 0.5 * vt * t_on, 5.0 + 0.5 * vt * t_on}, {kR, kR}, 20.0);
  s.vx = {0.5 * vn, -0.5 * vn};
  s.vy = {0.5 * vt, -0.5 * vt};
  Simulation<Law, LeesEdwards> sim(s, make_law_at(dt), fixed_box(), zeta, 0.3);
  sim.initialize();
  auto g_t = [&] {
    const double dx = s.x[0] - s.x[1], dy = s.y[0] - s.y[1];
    const double r = std::hypot(dx, dy);
    return (s.vx[0] - s.vx[1]) * (-dy / r) + (s.vy[0] - s.vy[1]) * (dx / r) - (s.omega[0] + s.omega[1]) * kR;
  };
  // g_t just before the first and just after the last step in contact (free flight, where the
  // frame of the pair is the contact's own to O(v dt/R))
  Oblique o;
  o.t_c = t_c;
  o.dt = dt;
  bool touched = false, released = false;
  ContactSample cs;
  const double t_end = g0 / vn + 3 * t_c;
  while (s.time < t_end) {
    if (!touched) o.g_t_before = g_t();
    cs.reset();
    sim.template step<true>(&cs);
    ++o.steps;
    touched = touched || cs.n_contacts > 0;
    if (touched && !released && cs.n_contacts == 0) {
      released = true;
      o.g_t_after = g_t();
      o.vx_after = s.vx[0] - s.vx[1];
      o.vy_after = s.vy[0] - s.vy[1];
      o.omega0_after = s.omega[0];
      o.omega1_after = s.omega[1];
    }
    const double dx = s.x[0] - s.x[1], dy = s.y[0] - s.y[1];
    const double r = std::hypot(dx, dy);
    const double nx = dx / r, ny = dy / r;
    const double fn = s.fx[0] * nx + s.fy[0] * ny, ft = -s.fx[0] * ny + s.fy[0] * nx;
    o.J_n += dt * fn;
    o.J_t += dt * ft;
    if (fn > 0) o.max_ratio = std::max(o.max_ratio, std::abs(ft) / (mu * fn));
    if (cs.n_sliding > 0 && o.first_sliding_step < 0) o.first_sliding_step = o.contact_steps;
    o.contact_steps += static_cast<int>(cs.n_contacts);
    o.sliding_steps += static_cast<int>(cs.n_sliding);
  }
  if (!released) throw NumericalError("precision::oblique: the disks did not separate");
  o.beta = o.g_t_after / o.g_t_before;
  return o;
}

}  // namespace

HeadOn head_on(double restitution, double dt_over_tc, double g0, double delta) {
  if (restitution < 1) return head_on_impl<FrictionalDamped>(restitution, dt_over_tc, g0, delta);
  return head_on_impl<FrictionlessElastic>(restitution, dt_over_tc, g0, delta);
}

HeadOn hertz_head_on(double restitution, double dt_over_tc, double onset_phase, double v0, double delta) {
  if (restitution < 1) return hertz_head_on_impl<HertzFrictionlessDamped>(restitution, dt_over_tc, onset_phase, v0, delta);
  return hertz_head_on_impl<HertzFrictionlessElastic>(restitution, dt_over_tc, onset_phase, v0, delta);
}

Oblique oblique(double restitution, double mu_p, double vt_over_vn, double dt_over_tc, double g0, double delta,
                NormalLaw law) {
  const double m = kPi * kR * kR;
  if (law == NormalLaw::linear) {
    const auto cp = normal_contact_parameters(delta, restitution, m, m);
    auto run = [&]<class Law>() {
      return oblique_impl<Law>([&](double dt) { return make_law<Law>(delta, mu_p, 0.5, dt); }, cp.t_c, cp.zeta, mu_p,
                               vt_over_vn, dt_over_tc, g0);
    };
    if (restitution < 1) return run.template operator()<FrictionalDamped>();
    return run.template operator()<FrictionalElastic>();
  }
  const auto hp = hertz_contact_parameters(delta, restitution, m, m);
  const double t_c = hertz_contact_time(hp.tau_c, hp.k_h, 0.5 * m, 0.01);  // at the approach speed
  auto run = [&]<class Law>() {
    auto make = [&](double dt) {
      Law l;
      l.k_h = hp.k_h;
      l.kt_over_kn = 0.5;
      l.mu_p = mu_p;
      l.dt = dt;
      return l;
    };
    return oblique_impl<Law>(make, t_c, hp.zeta, mu_p, vt_over_vn, dt_over_tc, g0);
  };
  if (restitution < 1) return run.template operator()<HertzFrictionalDamped>();
  return run.template operator()<HertzFrictionalElastic>();
}

double roll_off_slip_angle_rigid(double mu_p) {
  // f(φ) = sin φ − μ_p (7 cos φ − 4) increases on [0, acos(4/7)]; bisection.
  double lo = 0, hi = std::acos(4.0 / 7.0);
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (std::sin(mid) - mu_p * (7 * std::cos(mid) - 4) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

RollOff roll_off(double r, double R, double mu_p, double dt_over_tc, double restitution, double delta, double g,
                 double phi0) {
  // index 0: the rolling disk (i of the pair), 1: the fixed disk; n = (sin φ, cos φ)
  const double m = kPi * r * r;
  const double L = 8 * (R + r) + 4;
  const auto cp = normal_contact_parameters(delta, restitution, m, std::numeric_limits<double>::infinity());
  const double dt = dt_over_tc * cp.t_c;
  const double N0 = m * g * std::cos(phi0);
  const double dist = R + r - N0 / cp.k_n;
  const double xc = 0.5 * L, yc = 0.5 * L;
  RunState s = make_state({xc + dist * std::sin(phi0), xc}, {yc + dist * std::cos(phi0), yc}, {r, R}, L, {1});
  s.fx_ext = {0.0, 0.0};
  s.fy_ext = {-m * g, 0.0};
  using Law = FrictionalDamped;
  Simulation<Law, LeesEdwards> sim(s, make_law<Law>(delta, mu_p, 0.5, dt), fixed_box(), cp.zeta, 0.3 * r);
  sim.initialize();
  // preload the spring to the rolling friction f_t = (1/3) m g sin φ0 along t = ẑ × n
  for (std::size_t k = 0; k < s.pairs.size(); ++k) s.pairs.xi[k] = -(m * g * std::sin(phi0) / 3) / (0.5 / delta);
  sim.initialize();
  RollOff out;
  ContactSample cs;
  cs.mu_p = mu_p;
  const double t_max = 40 * std::sqrt((R + r) / g);
  while (s.time < t_max) {
    cs.reset();
    sim.template step<true>(&cs);
    ++out.steps;
    const double phi = std::atan2(s.x[0] - s.x[1], s.y[0] - s.y[1]);
    if (cs.n_sliding > 0) {
      out.phi_slip = phi;
      break;
    }
    if (cs.n_contacts == 0) {
      out.phi_lost = phi;
      break;
    }
    if (out.steps % 1000 == 0) sim.check_guard();
  }
  return out;
}

// ------------------------------------------------------------------ stability ----

namespace {

template <class Law>
StabilityProbe pressed_pair_impl(double restitution, double mu_p, double vt, double dt_over_tc, double delta,
                                 double kt_over_kn) {
  const double m = kPi * kR * kR;
  const auto cp = normal_contact_parameters(delta, restitution, m, m);
  const double dt = dt_over_tc * cp.t_c;
  const double F = 0.1 * cp.k_n * delta;  // equilibrium overlap F/k_n = 0.1 Δ D̄
  RunState s = make_state({5.0, 5.0 + 2 * kR}, {5.0, 5.0}, {kR, kR}, 20.0);
  s.fx_ext = {F, -F};
  s.fy_ext = {0.0, 0.0};
  s.vy = {0.5 * vt, -0.5 * vt};
  Simulation<Law, LeesEdwards> sim(s, make_law<Law>(delta, mu_p, kt_over_kn, dt), fixed_box(), cp.zeta, 0.3);
  sim.initialize();
  // reference energy scale: the work of F over the equilibrium overlap plus the initial KE
  const double e_scale = F * F / cp.k_n + 0.25 * m * vt * vt;
  StabilityProbe p;
  p.dt_over_tc = dt_over_tc;
  // 200 t_c; with a tangential velocity only 30 t_c: the pressed pair then turns, and two
  // disks pushed together by fixed forces buckle physically (slowly: 10× energy after ≈ 150 t_c),
  // while the numerical instability grows by orders of magnitude within a few t_c.
  const auto steps = static_cast<std::int64_t>(std::ceil((vt > 0 ? 30.0 : 200.0) / dt_over_tc));
  try {
    for (std::int64_t k = 1; k <= steps; ++k) {
      sim.template step<false>();
      if (k % 100 == 0) sim.check_guard();
      const double h = 2 * kR - std::hypot(s.x[1] - s.x[0], s.y[1] - s.y[0]);
      double ke = 0;
      for (int a = 0; a < 2; ++a)
        ke += 0.5 * s.mass[a] * (s.vx[a] * s.vx[a] + s.vy[a] * s.vy[a]) + 0.5 / s.inv_inertia[a] * s.omega[a] * s.omega[a];
      const double energy = ke + (h > 0 ? 0.5 * cp.k_n * h * h : 0.0);
      if (!(energy < 10 * e_scale) || h < -2 * kR) {
        p.blew_up = true;
        p.message = fmt::format("energy grew to {:.3g}× its initial scale at step {} (t = {:.3g} t_c)",
                                energy / e_scale, k, k * dt_over_tc);
        return p;
      }
    }
  } catch (const NumericalError& e) {
    p.blew_up = true;
    p.message = e.what();
  }
  return p;
}

}  // namespace

StabilityProbe pressed_pair(double restitution, bool tangential, double dt_over_tc, double delta, double kt_over_kn) {
  // tangential: the disks start sliding past each other at 10⁻³ sqrt(p/ρ); μ_p = 10 never caps,
  // so the tangential spring oscillates freely in the stick mode.
  const double mu = tangential ? 10.0 : 0.0, vt = tangential ? 1e-3 : 0.0;
  if (restitution < 1) return pressed_pair_impl<FrictionalDamped>(restitution, mu, vt, dt_over_tc, delta, kt_over_kn);
  return pressed_pair_impl<FrictionalElastic>(restitution, mu, vt, dt_over_tc, delta, kt_over_kn);
}

double pressed_pair_limit(double restitution, bool tangential, double lo, double hi, double tol, double kt_over_kn) {
  // a scan upwards, not a bisection: near the limit the growth is slow and not monotone in dt
  const auto n = static_cast<int>(std::ceil((hi - lo) / tol));
  for (int k = 0; k <= n; ++k) {
    const double f = lo + k * tol;
    if (pressed_pair(restitution, tangential, f, 1e-3, kt_over_kn).blew_up) return f;
  }
  return hi;
}

}  // namespace gouge::dem::precision
