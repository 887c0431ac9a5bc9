#pragma once
// Exponent of a quantity on its measured collapse: y = A u^e with u = I/Δ^λ̂, λ̂ the collapse
// exponent measured for the same quantity (collapse.hpp), rather than the theory's
// s = I/Δ^{1/4} (Eq. 4). When the data collapse with λ̂ ≠ 1/4, a fit against s mixes the
// curves of different Δ and its exponent is biased; on u it is not. λ̂'s uncertainty enters
// by a bootstrap over runs that repeats the collapse: each resample draws the runs (points of
// all curves together, with replacement, each keeping its curve), finds λ_b by the collapse
// (no inner bootstrap, 5× coarser grid before the golden-section refinement, as the collapse's
// own bootstrap), and fits e_b against I/Δ^{λ_b} over the resampled runs that lie in the
// window. The window is chosen once at λ̂ (automatic, power_law.hpp, or given in u) and then
// held fixed as a set of runs. Beside the bootstrap: first-order propagation
// σ_e² = σ_fit² + (∂e/∂λ σ_λ)², ∂e/∂λ by a central difference (±0.01) over the same runs.
// The error reported is the larger of the two. Dimensionless.
#include <optional>
#include <string>
#include <vector>

#include "gouge/fits/collapse.hpp"
#include "gouge/fits/power_law.hpp"

namespace gouge::fits {

struct CollapsePowerLaw {
  double lambda = 0;                  // λ̂ the fit is made at
  PowerLawFit fit;                    // at λ̂: exponent, fit error, window in u
  double de_dlambda = 0;              // ∂e/∂λ at λ̂, same runs
  double sigma_lambda = 0;            // σ of λ̂ used in the propagation
  double error_propagated = 0;        // sqrt(σ_fit² + (∂e/∂λ σ_λ)²)
  int bootstrap_used = 0;             // resamples with a collapse and a fit
  double error_bootstrap = 0;         // standard deviation of the e_b
  std::optional<Interval> ci_bootstrap;
  // The larger of the two (a bootstrap over ~10–30 runs can fall below the fit's own error
  // by chance; the propagation alone misses the scatter the collapse does not explain).
  double error() const { return bootstrap_used >= 20 && error_bootstrap > error_propagated ? error_bootstrap : error_propagated; }
  std::string note;
};

// `curves` as given to fit_collapse (points x = I, per-point or per-curve scales Δ), `lambda`
// its result; `collapse` the options it was found with (its `bootstrap` is the number of
// resamples here; 0: propagation only); `power_law` the window rules (its `window`, if set, is
// in u = I/Δ^λ̂; its bootstrap count is not used). Throws gouge::ConfigError when the points
// cannot be fitted (power_law.hpp) or the collapse is not valid input (collapse.hpp).
CollapsePowerLaw fit_power_law_on_collapse(const std::vector<Curve>& curves, const CollapseFit& lambda,
                                           const CollapseOptions& collapse, const PowerLawOptions& power_law);

}  // namespace gouge::fits
