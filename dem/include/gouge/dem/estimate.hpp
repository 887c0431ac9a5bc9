#pragma once
// Mean and error bars of a sampled observable in steady state, by the two protocols of the
// paper's SI: (i) split the measured strain into halves, error = standard deviation of the
// two half means; (ii) block averaging, error = standard error of the block means.
// Samples are assumed equally spaced in strain.
// A quotient of two sampled quantities (μ = ⟨σ_xy⟩/⟨σ_yy⟩) is a ratio of means, never a mean
// of per-sample ratios: the latter is biased by ≈ Var(den)/⟨den⟩², a bias that moves with I.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace gouge::dem {

struct Estimate {
  double mean = 0;
  double error_halves = 0;   // |m1 − m2|/√2: std of the two half means (SI protocol)
  double error_blocks = 0;   // standard error of the mean from block means: sqrt(var_b / b)
  double half1 = 0, half2 = 0;
  std::int64_t samples = 0;
  int blocks = 0;            // blocks actually used (≤ requested, ≥ 2 or 0 if too few samples)
  double error() const { return error_halves > error_blocks ? error_halves : error_blocks; }
};

struct NamedEstimate {
  std::string name;
  std::string unit;
  Estimate value;
};

// NaN samples are not skipped: a NaN anywhere makes the mean NaN, so it cannot hide.
Estimate estimate(std::span<const double> samples, int blocks);

// g(⟨a⟩, ⟨b⟩) of paired samples (a_k, b_k) with the same two errors, in the same sense:
//   mean         = g(ā, b̄) over all samples;
//   half1, half2 = g of each strain half's means, error_halves = |half1 − half2|/√2;
//   error_blocks = jackknife over `blocks` contiguous blocks (near-equal, covering all
//                  samples): θ_k = g of the means without block k,
//                  error² = (b−1)/b Σ_k (θ_k − θ̄)²  (for g(a, b) = a and equal blocks this is
//                  exactly estimate()'s standard error of the block means).
// a and b must have the same length.
Estimate function_of_means(std::span<const double> a, std::span<const double> b, int blocks,
                           const std::function<double(double, double)>& g);

// ⟨num⟩/⟨den⟩ by function_of_means (μ = ⟨σ_xy⟩/⟨σ_yy⟩, μ_wall from the wall forces).
Estimate ratio_of_means(std::span<const double> num, std::span<const double> den, int blocks);

}  // namespace gouge::dem
