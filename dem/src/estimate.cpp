// Steady-state means with the SI's strain-halves error and block-averaging error.
#include "gouge/dem/estimate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace gouge::dem {

namespace {
double mean_of(std::span<const double> x) {
  if (x.empty()) return std::nan("");
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}
}  // namespace

Estimate estimate(std::span<const double> samples, int blocks) {
  Estimate e;
  e.samples = static_cast<std::int64_t>(samples.size());
  e.mean = mean_of(samples);
  const std::size_t n = samples.size();
  if (n >= 2) {
    e.half1 = mean_of(samples.first(n / 2));
    e.half2 = mean_of(samples.last(n - n / 2));
    e.error_halves = std::abs(e.half1 - e.half2) / std::sqrt(2.0);
  } else {
    e.half1 = e.half2 = e.mean;
    e.error_halves = std::nan("");
  }
  const int b = std::min<int>(blocks, static_cast<int>(n));
  if (b >= 2) {
    const std::size_t per = n / static_cast<std::size_t>(b);
    std::vector<double> means(static_cast<std::size_t>(b));
    for (int k = 0; k < b; ++k) means[k] = mean_of(samples.subspan(k * per, per));
    const double m = mean_of(means);
    double ss = 0;
    for (double v : means) ss += (v - m) * (v - m);
    e.error_blocks = std::sqrt(ss / (b - 1) / b);  // standard error of the mean of b blocks
    e.blocks = b;
  } else {
    e.error_blocks = std::nan("");
    e.blocks = 0;
  }
  return e;
}

Estimate function_of_means(std::span<const double> a, std::span<const double> b, int blocks,
                           const std::function<double(double, double)>& g) {
  Estimate e;
  const std::size_t n = std::min(a.size(), b.size());
  e.samples = static_cast<std::int64_t>(n);
  const double A = std::accumulate(a.begin(), a.begin() + n, 0.0), B = std::accumulate(b.begin(), b.begin() + n, 0.0);
  e.mean = n > 0 ? g(A / n, B / n) : std::nan("");
  if (n >= 2) {
    const std::size_t h = n / 2;
    e.half1 = g(mean_of(a.first(h)), mean_of(b.first(h)));
    e.half2 = g(mean_of(a.subspan(h, n - h)), mean_of(b.subspan(h, n - h)));
    e.error_halves = std::abs(e.half1 - e.half2) / std::sqrt(2.0);
  } else {
    e.half1 = e.half2 = e.mean;
    e.error_halves = std::nan("");
  }
  const int nb = std::min<int>(blocks, static_cast<int>(n));
  if (nb >= 2) {
    std::vector<double> theta(static_cast<std::size_t>(nb));
    for (int k = 0; k < nb; ++k) {
      const std::size_t k0 = n * k / nb, k1 = n * (k + 1) / nb;
      const double Ak = std::accumulate(a.begin() + k0, a.begin() + k1, 0.0);
      const double Bk = std::accumulate(b.begin() + k0, b.begin() + k1, 0.0);
      const double rest = static_cast<double>(n - (k1 - k0));
      theta[k] = g((A - Ak) / rest, (B - Bk) / rest);
    }
    const double m = mean_of(theta);
    double ss = 0;
    for (double v : theta) ss += (v - m) * (v - m);
    e.error_blocks = std::sqrt(ss * (nb - 1) / nb);
    e.blocks = nb;
  } else {
    e.error_blocks = std::nan("");
    e.blocks = 0;
  }
  return e;
}

Estimate ratio_of_means(std::span<const double> num, std::span<const double> den, int blocks) {
  return function_of_means(num, den, blocks, [](double x, double y) { return x / y; });
}

}  // namespace gouge::dem
