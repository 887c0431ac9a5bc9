#pragma once
// Eq. 8 with its exponent free: χ − χ_c = ½ C_χ R^ν fitted to the runs of one family (each run
// one point: its χ and R proxy with their errors), to measure ν and compare it with the
// closure's b(1+θ_s), b = 1/2 for the linear law and 3/5 for the Hertz law
// (theory/exponents.hpp). The exponent fit is the power-law fitter's (power_law.hpp,
// fit_power_law_fixed on (R, χ − χ_c), effective variance σ_χ² + (ν (χ − χ_c) σ_R/R)², iterated);
// χ_c is profiled: the fit is repeated on a grid of χ_c over [0, 0.98 min χ] and refined by
// golden section around the smallest χ², and ν, C_χ are those of that χ_c. Intervals (at
// `confidence`): `ci_conditional`, the fit's own interval at the best χ_c (covariance scaled by
// χ²/dof when above 1); `ci_profile`, that widened over every χ_c whose χ² lies within
// q²·max(1, χ²/dof) of the minimum (q the normal quantile); `ci_bootstrap`, percentiles over
// resamples of whole groups (the caller's `group` per point, e.g. the seed: the seed spread),
// each resample profiled again. `ci` is the union of the profile and bootstrap intervals.
// Dimensionless.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gouge/fits/closure_calibration.hpp"
#include "gouge/fits/points.hpp"

namespace gouge::fits {

struct ChiVsROptions {
  double confidence = 0.95;
  int bootstrap = 1000;           // resamples of the groups; 0 turns it off
  std::uint64_t seed = 20170105;  // GSL mt19937
  int grid = 200;                 // χ_c grid points before the golden-section refinement
  std::optional<double> chi_c;    // fixed χ_c instead of the profile
};

struct ChiVsRFit {
  double nu = 0, nu_error = 0;    // ν and its 1σ at the best χ_c (conditional)
  double chi_c = 0;               // the profiled (or given) χ_c
  double C_chi = 0;               // ½ C_χ = the power law's prefactor
  double chi2 = 0;
  std::size_t n_points = 0, dof = 0;  // dof = points − 3 (− 2 with χ_c fixed)
  Interval ci_conditional, ci_profile, ci;
  std::optional<Interval> ci_bootstrap;
  int bootstrap_used = 0;
  std::size_t groups = 0;
  Interval chi_c_range;           // the χ_c accepted by the profile criterion
  double chi2_per_dof() const { return dof > 0 ? chi2 / static_cast<double>(dof) : 0.0; }
};

// `group[i]` labels point i's resampling group (empty: every run its own group). Throws
// gouge::ConfigError for fewer than 4 runs, non-positive χ or R, or a group vector of another size.
ChiVsRFit fit_chi_vs_R(const std::vector<ClosurePoint>& runs, const std::vector<double>& group = {},
                       const ChiVsROptions& options = {});

}  // namespace gouge::fits
