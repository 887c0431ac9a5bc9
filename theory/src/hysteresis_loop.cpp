#include "gouge/theory/hysteresis_loop.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include "checks.hpp"

namespace gouge::theory {

void LoopParams::validate() const {
  check::non_negative("mu_min", mu_min);
  check::positive("mu_max", mu_max);
  if (!(mu_max > mu_min)) throw ConfigError("mu_max", mu_max, fmt::format("> mu_min = {:g}", mu_min));
  check::positive("rate", rate);
  check::positive("tau", tau);
  if (cycles < 1 || cycles > 1000) throw ConfigError("cycles", static_cast<double>(cycles), "[1, 1000]");
  check::positive("abs_tol", abs_tol);
  if (!(rel_tol >= 1e-14 && rel_tol <= 1e-2)) throw ConfigError("rel_tol", rel_tol, "[1e-14, 1e-2]");
  if (max_steps < 1) throw ConfigError("max_steps", static_cast<double>(max_steps), ">= 1");
}

const char* event_name(LoopEventKind k) {
  switch (k) {
    case LoopEventKind::start: return "start";
    case LoopEventKind::stop: return "stop";
    case LoopEventKind::jump_up: return "jump_up";
    case LoopEventKind::jump_down: return "jump_down";
  }
  return "?";
}

namespace {

using State = std::array<double, 1>;
namespace odeint = boost::numeric::odeint;

struct Segment {
  double t0, t1, mu0, slope;  // μ_app(t) = mu0 + slope (t − t0) on [t0, t1]
  double mu_app(double t) const { return mu0 + slope * (t - t0); }
};

}  // namespace

LoopResult run_hysteresis_loop(const FrictionLaw& law, const LoopParams& lp) {
  lp.validate();
  LoopResult out;
  out.mu_static = law.mu_at_rest();
  const double mu_s = out.mu_static;
  const FlowCurveFeatures fc = analyze_flow_curve(law);
  out.regime = fc.regime;
  const bool creep = fc.has_creep_maximum;
  out.I_u = creep ? std::sqrt(fc.I_barrier * fc.I_star) : 0.0;
  const SolverOptions& sopts = law.solver_options();
  const std::string where = fmt::format("hysteresis loop (Delta={:.6g}, rate={:.6g}, tau={:.6g})", law.Delta(),
                                        lp.rate, lp.tau);

  std::vector<Segment> segments;
  const double T = (lp.mu_max - lp.mu_min) / lp.rate;
  for (int c = 0; c < lp.cycles; ++c) {
    const double t0 = 2.0 * T * c;
    segments.push_back({t0, t0 + T, lp.mu_min, lp.rate});
    segments.push_back({t0 + T, t0 + 2.0 * T, lp.mu_max, -lp.rate});
  }

  bool flowing = false;
  double I = 0.0;
  auto record = [&](double t, double mu_app) {
    const bool g_neg = law.evaluate(std::max(I, 0.0)).g < 0;  // flagged, never passed on silently
    out.samples.push_back({t, mu_app, I, flowing, g_neg});
    out.g_negative = out.g_negative || g_neg;
    out.I_peak = std::max(out.I_peak, I);
  };
  auto add_event = [&](LoopEventKind kind, int cycle, double t, double mu_app) {
    out.events.push_back({kind, cycle, t, mu_app});
    if (cycle != 0) return;
    if (kind == LoopEventKind::start && !out.started) {
      out.started = true;
      out.mu_flow = mu_app;
    }
    if (kind == LoopEventKind::stop && !out.stopped) {
      out.stopped = true;
      out.mu_rest = mu_app;
    }
    // The fast branch: reached by the jump up (creep branch) or straight from rest.
    const LoopEventKind onto = creep ? LoopEventKind::jump_up : LoopEventKind::start;
    const LoopEventKind off = creep ? LoopEventKind::jump_down : LoopEventKind::stop;
    if (kind == onto && !out.reached_fast) {
      out.reached_fast = true;
      out.mu_start = mu_app;
    }
    if (kind == off && out.reached_fast && !out.left_fast) {
      out.left_fast = true;
      out.mu_stop = mu_app;
      out.width = out.mu_start - out.mu_stop;
    }
  };
  record(0.0, segments.front().mu_app(0.0));

  for (std::size_t k = 0; k < segments.size(); ++k) {
    const Segment& seg = segments[k];
    const int cycle = static_cast<int>(k / 2);
    double t = seg.t0;
    while (t < seg.t1) {
      if (!flowing) {
        // Static: the only way out is μ_app rising through μ(0⁺).
        if (seg.mu_app(seg.t1) > mu_s || seg.mu_app(t) > mu_s) {
          if (seg.mu_app(t) <= mu_s) {
            auto g = [&](double tt) { return seg.mu_app(tt) - mu_s; };
            const RootResult r = find_root(g, t, seg.t1, sopts, where + ": start event");
            if (!r.converged) throw NumericalError(where + ": start event did not converge");
            t = std::clamp(r.value, t, seg.t1);
          }
          flowing = true;
          I = 0.0;
          add_event(LoopEventKind::start, cycle, t, seg.mu_app(t));
          record(t, seg.mu_app(t));
          continue;
        }
        t = seg.t1;
        record(t, seg.mu_app(t));
        break;
      }
      // Flowing: integrate τ dI/dt = μ_app − μ(max(I, 0)) to the end of the segment or a stop.
      auto rhs = [&](const State& x, State& dxdt, double tt) {
        ++out.rhs_evaluations;
        dxdt[0] = (seg.mu_app(tt) - law.mu(std::max(x[0], 0.0))) / lp.tau;
      };
      auto stepper = odeint::make_dense_output(lp.abs_tol, lp.rel_tol, odeint::runge_kutta_dopri5<State>());
      const double dt0 = std::min(1e-3 * lp.tau, 1e-3 * (seg.t1 - t));
      stepper.initialize(State{I}, t, dt0);
      bool restart = false;
      while (!restart) {
        if (++out.steps > lp.max_steps)
          throw NumericalError(fmt::format("{}: more than {} steps", where, lp.max_steps));
        const auto [ta, tb] = stepper.do_step(rhs);
        const double I_b = stepper.current_state()[0];
        if (!std::isfinite(I_b)) throw NumericalError(fmt::format("{}: I is not finite at t={:.6g}", where, tb));
        const double t_end = std::min(tb, seg.t1);
        State x;
        stepper.calc_state(t_end, x);
        if (creep && (I > out.I_u) != (std::max(x[0], 0.0) > out.I_u)) {
          // I crossed the middle of the unstable branch: a jump between creep and fast branch.
          auto dI = [&](double tt) {
            State y;
            stepper.calc_state(tt, y);
            return y[0] - out.I_u;
          };
          const RootResult r = find_root(dI, ta, t_end, sopts, where + ": jump event");
          if (!r.converged) throw NumericalError(where + ": jump event did not converge");
          const double tj = std::clamp(r.value, ta, t_end);
          add_event(I < out.I_u ? LoopEventKind::jump_up : LoopEventKind::jump_down, cycle, tj, seg.mu_app(tj));
        }
        if (x[0] < 0.0 || (tb >= seg.t1 && x[0] <= 0.0)) {
          // I crossed 0 inside [ta, t_end]: locate it on the dense output.
          auto Ioft = [&](double tt) {
            State y;
            stepper.calc_state(tt, y);
            return y[0];
          };
          double t_star = t_end;
          if (Ioft(ta) > 0.0) {
            const RootResult r = find_root(Ioft, ta, t_end, sopts, where + ": stop event");
            if (!r.converged) throw NumericalError(where + ": stop event did not converge");
            t_star = std::clamp(r.value, ta, t_end);
          }
          I = 0.0;
          if (seg.mu_app(t_star) <= mu_s) {
            flowing = false;
            add_event(LoopEventKind::stop, cycle, t_star, seg.mu_app(t_star));
          }
          // Otherwise μ_app > μ(0⁺) at I = 0: the packing cannot rest; restart from I = 0.
          t = t_star;
          record(t, seg.mu_app(t));
          restart = true;
          break;
        }
        I = x[0];
        t = t_end;
        record(t, seg.mu_app(t));
        if (tb >= seg.t1) restart = true;  // segment done (the ramp's corner is a kink in μ_app)
      }
    }
  }
  return out;
}

}  // namespace gouge::theory
