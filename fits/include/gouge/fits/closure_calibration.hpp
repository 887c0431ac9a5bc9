#pragma once
// The closure's prefactors (theory/closure.hpp) calibrated from the runs of a sweep, each run
// one point (its effective I, Δ, its /info/Q and its measured χ, L_T, R proxy):
//   C_R:  R = C_R Q L_T² s²               (Eq. 4 with L = L_T, s = I/Δ^{1/4})
//   C_L:  L_T = C_L / χ                   (Eq. 5)
//   C_χ:  χ = χ_c + ½ C_χ R^{(1+θ_s)/2}   (Eq. 8 in the SI's form; χ_c fitted with C_χ)
// C_R, C_L: ln C is the weighted mean over the runs of ln(y/model) (σ of each term by
// first-order propagation of the run's errors, taken independent), the mean's error scaled by
// sqrt(χ²/dof) when above 1, so the scatter between runs (seeds, and how far the relation is
// from holding) widens it. C_χ, χ_c: a weighted straight line of χ against R^ν, ν = (1+θ_s)/2,
// with effective-variance weights σ_χ² + (½ C_χ ν R^{ν−1} σ_R)² (iterated), covariance scaled
// the same way; χ_c < 0 is refitted with χ_c = 0. Each interval is the union of that
// (log-normal) interval and a percentile bootstrap over runs (resampling runs with
// replacement, so seed spread enters twice over). χ²/dof says how well each relation holds.
// Dimensionless. One run's errors on χ, L_T, R are treated as independent.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gouge/fits/points.hpp"
#include "gouge/fits/sweep.hpp"
#include "gouge/theory/exponents.hpp"

namespace gouge::fits {

struct ClosurePoint {
  std::string label;          // run file
  double s = 0, s_error = 0;  // s = I/Δ^{1/4} (effective I and Δ) and its 1σ
  double Q = 0;               // the run's quality factor (/info/Q), finite and > 0 for C_R
  double chi = 0, chi_error = 0, L_T = 0, L_T_error = 0, R = 0, R_error = 0;
};

struct ClosureCalibrationOptions {
  double confidence = 0.95;
  int bootstrap = 1000;          // resamples over runs; 0 turns the bootstrap off
  std::uint64_t seed = 20170104; // GSL mt19937 seed
  // ν of Eq. 8: (1+θ_s)/2 (linear), 3(1+θ_s)/5 (Hertz; theory/exponents.hpp)
  theory::ContactLaw law = theory::ContactLaw::linear;
};

struct ClosurePrefactor {
  double value = 0;         // C
  double log_error = 0;     // 1σ of ln C from the fit (scaled when χ²/dof > 1)
  Interval ci;              // at `confidence`: union of ci_fit and ci_bootstrap
  Interval ci_fit;          // C·exp(±q·log_error)
  std::optional<Interval> ci_bootstrap;
  double chi2_per_dof = 0;
  bool scaled = false;
  std::size_t n_points = 0;
  int bootstrap_used = 0;
};

struct ChiCalibration {
  ClosurePrefactor C_chi;
  double chi_c = 0, chi_c_error = 0;   // fitted plateau χ_c and its 1σ (0, 0 when fixed)
  std::optional<Interval> chi_c_ci;    // union of fit and bootstrap intervals, clipped at 0
  bool chi_c_fitted = false;           // false: fixed at 0 (fitted < 0, or fewer than 3 runs)
  double theta_s = 0;
  std::string note;
};

// Each throws gouge::ConfigError naming the run (its label) when a value it needs is not
// finite and > 0 (errors finite and >= 0), and when fewer than 2 runs are given.
ClosurePrefactor calibrate_C_R(const std::vector<ClosurePoint>& runs, const ClosureCalibrationOptions& o = {});
ClosurePrefactor calibrate_C_L(const std::vector<ClosurePoint>& runs, const ClosureCalibrationOptions& o = {});
// θ_s ∈ (−1, 0) (ConfigError otherwise). A fitted χ_c >= 1 is a ConfigError (not a plateau).
ChiCalibration calibrate_C_chi(const std::vector<ClosurePoint>& runs, double theta_s, const ClosureCalibrationOptions& o = {});

// The paper's C₀ (τ = C₀ m/η_N, above Eq. 3; "C₀ ~ 10²", its footnote) from C_R, with every
// "∼" of Eqs. 3–4 taken as an equality: E_noise = τ D_coll, D_coll = L² γ̇³ m D̄²/ε_v with
// ε_v = I, E_p = ½ k_n Δ² D̄², Q = sqrt(m k_n)/η_N and k_n = p/(Δ D̄) give
// R = 2 C₀ m^{3/2} Q L² s², so C₀ = C_R/(2 m^{3/2}), m = πD̄²ρ/4 (a disk of the mean
// diameter). An order-of-magnitude estimate: the O(1) factors the paper drops are not in it,
// the R proxy is a lower bound on E_noise/E_p (footnote to Fig. 5), and /info/Q and the R
// proxy use the small–small and the pair's reduced mass (docs/schema.md).
inline constexpr double paper_C0 = 100.0;
double C0_from_C_R(double C_R);

// C_χ predicted from the measured P(x): P ≈ A_P x^{θ_s} in Eq. 7 gives C_χ = A_P/(1+θ_s).
// From the histogram itself, not from densities at bin centres (which are biased by the bin
// width: −0.3 % for θ_s = −1/3 and 48 bins over 7 decades): a power law puts the mass
// C_χ (e_{b+1}^{1+θ_s} − e_b^{1+θ_s}) in bin b, so per bin inside the run's θ_s window (and with
// ≥ 10 counts) c_b = (counts_b/total)/(e_{b+1}^{1+θ_s} − e_b^{1+θ_s}), σ_b = c_b/sqrt(counts_b);
// ln C_χ per run is the weighted mean of ln c_b, the runs are combined by their weights (error
// scaled by the scatter between runs when larger), and θ_s's error enters through
// ∂ln C_χ/∂θ_s (by central differences of the whole estimate).
struct PdfWindow {
  std::string label;
  PdfData pdf;     // the run's /pdf
  Window window;   // its θ_s window (bin centres sqrt(e_b e_{b+1}) inside are used)
};
struct PdfChiPrefactor {
  double A_P = 0;                    // C_χ (1+θ_s)
  double C_chi = 0, log_error = 0;   // and the 1σ of ln C_χ, θ_s's error included
  double log_error_stat = 0;         // without θ_s's error
  Interval ci;
  std::size_t n_runs = 0, n_bins = 0;
};
// ConfigError for θ_s outside (−1, 0), a negative or non-finite θ_s error, no run, or a run
// with fewer than 2 usable bins in its window (named).
PdfChiPrefactor C_chi_from_pdf(const std::vector<PdfWindow>& runs, double theta_s, double theta_s_error, double confidence = 0.95);

// (ln a − ln b)/sqrt(σ_a² + σ_b²): how many σ two log-normal estimates are apart.
double log_distance(double a, double log_error_a, double b, double log_error_b);

}  // namespace gouge::fits
