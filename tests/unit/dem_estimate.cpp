// Steady-state estimators: the ratio of means recovers a planted ratio where the mean of
// per-sample ratios is measurably biased; its jackknife error is calibrated; plain means and
// the jackknife agree where they must.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "gouge/dem/estimate.hpp"

using namespace gouge::dem;

namespace {

// num_k = ρ + η_k, den_k = 1 + ε_k: ε an AR(1) series (correlation time ≈ 1/(1 − a) samples,
// sd s), η white with sd 0.05. ⟨num⟩/⟨den⟩ → ρ; ⟨num/den⟩ → ρ ⟨1/(1+ε)⟩ ≈ ρ (1 + s²) for small s.
struct Planted {
  std::vector<double> num, den;
};
Planted planted(double rho, double s, double a, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  Planted p;
  double eps = 0;
  const double innov = s * std::sqrt(1 - a * a);  // stationary sd s
  for (std::size_t k = 0; k < n; ++k) {
    eps = a * eps + innov * z(rng);
    p.den.push_back(1 + eps);
    p.num.push_back(rho + 0.05 * z(rng));
  }
  return p;
}

}  // namespace

TEST_CASE("ratio of means recovers a planted ratio; the mean of ratios is biased by ≈ Var(den)", "[unit][dem]") {
  const double rho = 0.3, s = 0.2;
  const Planted p = planted(rho, s, 0.9, 200000, 11);
  const Estimate r = ratio_of_means(p.num, p.den, 20);
  std::vector<double> ratios;
  for (std::size_t k = 0; k < p.num.size(); ++k) ratios.push_back(p.num[k] / p.den[k]);
  const Estimate m = estimate(ratios, 20);
  INFO("ratio of means " << r.mean << " ± " << r.error_blocks << ", mean of ratios " << m.mean << " ± "
                         << m.error_blocks);
  // the planted value within 4 of its own (jackknife) errors
  CHECK(std::abs(r.mean - rho) < 4 * r.error_blocks);
  // the mean of ratios: ρ E[1/(1+ε)] ≈ ρ (1 + s² + 3 s⁴) = 0.3137 for Gaussian ε, s = 0.2;
  // off ρ by > 20 errors (the bias this estimator was replaced for)
  CHECK(m.mean - rho > 20 * m.error_blocks);
  CHECK_THAT(m.mean, Catch::Matchers::WithinAbs(rho * (1 + s * s + 3 * s * s * s * s), 1.5e-3));  // 3 σ of the run
  // halves: each half's own ratio of means
  const std::size_t h = p.num.size() / 2;
  double a1 = 0, b1 = 0;
  for (std::size_t k = 0; k < h; ++k) { a1 += p.num[k]; b1 += p.den[k]; }
  CHECK_THAT(r.half1, Catch::Matchers::WithinRel(a1 / b1, 1e-12));  // round-off of 10⁵ sums
  CHECK(r.error_halves == std::abs(r.half1 - r.half2) / std::sqrt(2.0));
  CHECK(r.blocks == 20);
  CHECK(r.samples == 200000);
}

TEST_CASE("ratio of means: the jackknife block error covers the truth ≈ 68 % of the time", "[unit][dem]") {
  // 400 independent data sets of 2000 correlated samples in 20 blocks (block length 100 ≫ the
  // correlation time 10): a calibrated 1σ interval covers ρ in 68 % of them; binomial sd over
  // 400 sets is 2.3 %, and the jackknife with 20 blocks is t-distributed (19 dof: 67 %),
  // so [0.58, 0.78] is > 4 binomial sd wide on either side
  const double rho = 0.3;
  int covered = 0;
  const int sets = 400;
  for (int q = 0; q < sets; ++q) {
    const Planted p = planted(rho, 0.2, 0.9, 2000, 100 + q);
    const Estimate r = ratio_of_means(p.num, p.den, 20);
    if (std::abs(r.mean - rho) < r.error_blocks) ++covered;
  }
  const double f = double(covered) / sets;
  INFO("coverage " << f);
  CHECK(f > 0.58);
  CHECK(f < 0.78);
}

TEST_CASE("jackknife of a plain mean is the standard error of the block means", "[unit][dem]") {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<double> x(1000), one(1000, 1.0);
  for (double& v : x) v = 2 + z(rng);
  const Estimate plain = estimate(x, 10);
  const Estimate jk = ratio_of_means(x, one, 10);
  CHECK_THAT(jk.mean, Catch::Matchers::WithinRel(plain.mean, 1e-13));
  CHECK_THAT(jk.error_blocks, Catch::Matchers::WithinRel(plain.error_blocks, 1e-10));  // round-off of differences of sums
  CHECK_THAT(jk.half1, Catch::Matchers::WithinRel(plain.half1, 1e-13));
  CHECK_THAT(jk.half2, Catch::Matchers::WithinRel(plain.half2, 1e-13));
  // an exact ratio has no error at all
  std::vector<double> num(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) num[k] = 0.25 * x[k];
  const Estimate exact = ratio_of_means(num, x, 10);
  CHECK_THAT(exact.mean, Catch::Matchers::WithinRel(0.25, 1e-14));
  CHECK(exact.error_blocks < 1e-14);
  CHECK(exact.error_halves < 1e-14);
  // too few samples for blocks: NaN errors, never a silent zero
  const Estimate one_sample = ratio_of_means(std::span(num).first(1), std::span(x).first(1), 10);
  CHECK(std::isnan(one_sample.error_blocks));
  CHECK(std::isnan(one_sample.error_halves));
}
