#pragma once
// The hysteresis loop of Fig. 1a as dynamics. The applied friction μ_app(t) (shear stress /
// pressure) is ramped linearly from μ_min up to μ_max and back, `cycles` times, at |dμ_app/dt|
// = rate. The inertial number relaxes as
//     τ dI/dt = μ_app(t) − μ(I)            (μ(I): Eq. 2, a FrictionLaw),
// a layer's momentum balance with τ ~ H² for a layer H grains thick (units of docs/design.md:
// time in D̄ sqrt(ρ/p), so I = γ̇). At rest (I = 0) the packing stays static until μ_app
// exceeds μ(0⁺) ("start" event); flowing, it stops when I returns to 0 with μ_app below
// μ(0⁺) ("stop" event). When the flow curve has a creep branch (regime creep of
// flow_curve.hpp: a creep maximum at I_barrier before the minimum at I*), the jumps between
// the creep branch and the fast branch are events too: "jump_up" / "jump_down" when I
// crosses I_u = sqrt(I_barrier I*), the middle of the unstable branch, upwards / downwards.
// μ_start is μ_app where the flow reaches the fast branch (jump_up, or start without a creep
// branch), μ_stop where it leaves it (jump_down, or stop); width = μ_start − μ_stop. For a slow
// ramp they approach FlowCurveFeatures::mu_start and ::mu_stop in every regime: no noise
// (μ(0⁺), μ(I*)), noise with a creep branch (μ(I_barrier), μ(I*)), and noise strong enough
// that μ(I) is monotonic (Fig. 6b: both μ(0⁺), the loop closes). Integrated with
// Boost.Odeint's dense-output Dormand–Prince 5(4) stepper; events are located on the dense
// output with GSL's Brent root finder.
#include <vector>

#include "gouge/theory/flow_curve.hpp"
#include "gouge/theory/friction_law.hpp"

namespace gouge::theory {

struct LoopParams {
  double mu_min = 0.0;    // ramp start/end, >= 0
  double mu_max = 0.3;    // ramp top, > mu_min
  double rate = 1e-5;     // |dμ_app/dt| [1/time], > 0
  double tau = 1.0;       // relaxation time of I [time], > 0
  int cycles = 1;         // up-down ramps, >= 1
  double abs_tol = 1e-12; // Odeint error control on I (absolute)
  double rel_tol = 1e-9;  //   … and relative
  long max_steps = 10000000;  // guard: NumericalError beyond this many accepted steps
  void validate() const;
};

struct LoopSample {
  double t = 0, mu_app = 0, I = 0;
  bool flowing = false;
  bool g_negative = false;  // g(χ(I)) < 0 here (χ > 1/b: outside the model; solved as written)
};

enum class LoopEventKind { start, stop, jump_up, jump_down };
const char* event_name(LoopEventKind k);  // "start", "stop", "jump_up", "jump_down"

struct LoopEvent {
  LoopEventKind kind = LoopEventKind::start;
  int cycle = 0;
  double t = 0, mu_app = 0;
};

struct LoopResult {
  std::vector<LoopSample> samples;  // every accepted step, plus events and ramp corners
  std::vector<LoopEvent> events;    // in time order
  FlowRegime regime = FlowRegime::monotonic;  // of the law's flow curve
  double I_u = 0;                   // jump threshold (0 without a creep branch)
  // In the first cycle:
  bool started = false, stopped = false;  // left rest / came back to rest
  double mu_flow = 0, mu_rest = 0;        // μ_app at those events (0 if not; see the flags)
  bool reached_fast = false, left_fast = false;  // reached / left the fast branch
  double mu_start = 0, mu_stop = 0;       // μ_app at those events (0 if not; see the flags)
  double width = 0;                       // mu_start − mu_stop if both happened, else 0
  double I_peak = 0;                      // largest I reached
  bool g_negative = false;                // g < 0 at some sample of any cycle (LoopSample::g_negative)
  double mu_static = 0;                   // μ(0⁺) of the law
  long steps = 0, rhs_evaluations = 0;
};

LoopResult run_hysteresis_loop(const FrictionLaw& law, const LoopParams& params);

}  // namespace gouge::theory
