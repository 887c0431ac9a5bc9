#pragma once
// Data collapse: the exponent λ for which curves y_c(x) collapse onto one master curve when
// plotted against u = x / b_c^λ, b_c the curve's scale (e.g. Δ for χ vs I/Δ^λ, the paper's
// claim λ = 1/4, Fig. 2; or s for P(x) vs x/s^β, Fig. 4b). Measure of quality (after
// Houdayer & Hartmann, PRB 70, 014418, 2004, pairwise form): for every point of curve c and
// every other curve k whose u-range contains it, the residual of ln y against k's quadratic
// (3-point) interpolation in (ln u, ln y), normalised by the two errors; S(λ) = mean squared residual.
// λ minimises S on a grid refined by golden-section search; uncertainty from a bootstrap
// over points within each curve, and the Houdayer–Hartmann width S(λ±δ) = S_min + 1 (an
// ad-hoc scale, reported beside it). Dimensionless.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gouge/fits/points.hpp"

namespace gouge::fits {

struct Curve {
  std::string label;     // e.g. "Delta=1e-4"
  double scale = 1;      // b_c > 0: u = x / b_c^λ
  Points points;         // x > 0, y > 0, σ_y > 0
  // Optional: one scale per point, overriding `scale` (the effective Δ = ⟨p⟩/k_n of each run,
  // which moves with I under fixed volume). The curve is then re-sorted in u at every λ.
  std::vector<double> scales;
};

struct CollapseOptions {
  double lambda_min = 0.0, lambda_max = 1.0;
  double grid_step = 0.005;
  std::size_t min_overlaps = 3;  // λ is admissible only if at least this many comparisons exist
  double confidence = 0.95;
  int bootstrap = 200;           // 0 turns it off
  std::uint64_t seed = 20170102;
};

struct CollapseFit {
  double lambda = 0;
  double quality = 0;            // S(λ̂): ≈ 1 for a collapse within the errors
  std::size_t overlaps = 0;      // comparisons at λ̂
  std::optional<Interval> ci_bootstrap;
  double error_bootstrap = 0;    // standard deviation of the bootstrap λ's
  std::optional<Interval> hh_interval;  // S ≤ S_min + 1
  int bootstrap_used = 0;
  std::vector<double> scan_lambda, scan_quality;  // the grid scan (for plots)
  std::string note;
};

// S(λ) and the number of comparisons; S = +inf when fewer than min_overlaps.
double collapse_quality(const std::vector<Curve>& curves, double lambda, std::size_t min_overlaps,
                        std::size_t* overlaps = nullptr);

// Throws gouge::ConfigError for fewer than 2 curves, a curve with < 2 points, invalid points
// or scales, or no admissible λ in [lambda_min, lambda_max].
CollapseFit fit_collapse(const std::vector<Curve>& curves, const CollapseOptions& options = {});

}  // namespace gouge::fits
