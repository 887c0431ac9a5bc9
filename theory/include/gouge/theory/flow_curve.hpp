#pragma once
// Derived features of a flow curve μ(I) (Eq. 2; Fig. 1a, 1d, 6b and SI Fig. A.1), as a slow
// stress ramp (the loop of hysteresis_loop.hpp) sees them. μ_static = μ(0⁺) is where a
// packing at rest starts to move. Every interior local extremum of μ(I) is found: the
// slope's sign changes on a log grid, each refined by GSL's Brent minimiser in ln I (the
// scan window is widened by decades when μ still falls at an end, so an extremum just
// outside it is not lost). The regime follows from the first two extrema:
//   monotonic  no extremum: μ rises from μ(0⁺); the loop closes (μ_start = μ_stop = μ_static);
//   weakening  μ falls from μ(0⁺) to a minimum at I* (Fig. 1a, no noise): a ramp up jumps from
//              rest to the fast branch at μ_start = μ_static, a ramp down drops off it at
//              μ_stop = μ(I*), straight to rest;
//   creep      external noise (Fig. 6b) or the fit form's dip: μ rises from μ(0⁺) along a creep
//              branch to a maximum at I_barrier, falls to the minimum at I*, then rises. A ramp
//              up creeps from μ_static and jumps to the fast branch at μ_start = μ(I_barrier); a
//              ramp down drops off it at μ_stop = μ(I*), onto the creep branch if
//              μ(I*) > μ_static (then it creeps back to rest at μ_static) or straight to rest.
// The loop's width is μ_start − μ_stop in every regime (0 when monotonic). μ_rest is where a
// ramp down comes back to rest: min(μ_stop, μ_static). I_start is where the jump up lands on
// the fast branch (μ(I_start) = μ_start, I_start > I*), I_drop where the drop lands on the
// creep branch (μ(I_drop) = μ_stop, I_drop < I_barrier; creep regime with μ_stop > μ_static).
// Δμ_hyst = μ(I₀) − μ(I*) is the paper's depth measure (I₀ = 2·10⁻⁵ its smallest simulated I);
// it is defined only when I₀ < I* (flag Delta_mu_hyst_defined), and it is negative when I₀ lies
// on a creep branch below μ(I*): a simulation measuring μ(I₀) − μ(I*) would see that too.
// A curve with more than one minimum is reported (all extrema) but the loop features use the
// first maximum/minimum pair. Dimensionless.
#include <vector>

#include "gouge/theory/friction_law.hpp"

namespace gouge::theory {

struct FlowCurveOptions {
  double I0 = 2e-5;      // reference for Δμ_hyst (> 0)
  double I_min = 1e-10;  // scan window for the extrema, 0 < I_min < I_max (widened if needed,
  double I_max = 1e-1;   //   down to 1e-30 and up to 1; NumericalError if μ still falls at I = 1)
  int n_scan = 161;      // log-spaced scan points (>= 8)
  void validate() const;
};

enum class ExtremumKind { maximum, minimum };
struct Extremum {
  ExtremumKind kind = ExtremumKind::minimum;
  double I = 0, mu = 0;
  int iterations = 0;
};

enum class FlowRegime { monotonic, weakening, creep };
const char* regime_name(FlowRegime r);  // "monotonic", "weakening", "creep"

struct FlowCurveFeatures {
  std::vector<Extremum> extrema;  // all interior local extrema, increasing I
  FlowRegime regime = FlowRegime::monotonic;
  bool has_minimum = false;       // the loop's minimum I* exists (regimes weakening, creep)
  double I_star = 0, mu_star = 0;
  bool has_creep_maximum = false;  // regime creep
  double I_barrier = 0, mu_barrier = 0;  // the creep maximum
  double mu_I0 = 0;
  bool Delta_mu_hyst_defined = false;  // has_minimum and I0 < I*
  double Delta_mu_hyst = 0;            // μ(I₀) − μ(I*) if defined, else 0
  double mu_static = 0, mu_start = 0, mu_stop = 0, mu_rest = 0;
  double hysteresis_width = 0;  // μ_start − μ_stop (>= 0)
  bool has_start_jump = false;  // the jump up lands on the fast branch (found I_start)
  double I_start = 0;
  bool drops_to_creep = false;  // creep regime with μ(I*) > μ_static
  double I_drop = 0;
  // g(χ) < 0 (χ > 1/b for g = 1 − bχ: a negative static friction, outside the model's
  // meaning) at some point the analysis evaluated: the scan grid, the extrema, I₀, I_start,
  // I_drop. I_g_negative is the smallest such I (0 if none). Solved as written and flagged.
  bool g_negative = false;
  double I_g_negative = 0;
  int iterations = 0;  // minimiser + root finder iterations
};

FlowCurveFeatures analyze_flow_curve(const FrictionLaw& law, const FlowCurveOptions& opts = {});

}  // namespace gouge::theory
