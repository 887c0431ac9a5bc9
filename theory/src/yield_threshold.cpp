#include "gouge/theory/yield_threshold.hpp"

#include <cmath>

#include <fmt/format.h>

#include "checks.hpp"

namespace gouge::theory {

YieldThreshold yield_threshold(double delta_mu, double mu_c, const Weakening& g, const NoiseParams& noise) {
  check::positive("mu_c", mu_c);
  if (!(delta_mu > 0.0 && delta_mu < mu_c))
    throw ConfigError("delta_mu", delta_mu, fmt::format("(0, mu_c = {:g})", mu_c));
  validate(g);
  noise.validate();
  const ClosureParams& c = noise.closure;
  YieldThreshold y;
  y.chi = weakening_inverse(g, 1.0 - delta_mu / mu_c);
  if (!std::isfinite(y.chi)) throw NumericalError("yield threshold: g cannot be inverted at delta_mu");
  if (y.chi > 1.0)
    throw ConfigError("delta_mu", delta_mu,
                      fmt::format("below the weakening of chi = 1 (yield would need chi = {:.6g} > 1)", y.chi));
  if (y.chi <= c.chi_c) {  // noise-free static friction μ_c g(χ_c) is already below μ
    y.flows_without_noise = true;
    return y;
  }
  const double nu = c.nu();
  const double ln_R_ext = (std::log(y.chi - c.chi_c) - std::log(0.5 * c.C_chi)) / nu;
  const double ln_V = std::log(c.Delta) + 0.5 * (ln_R_ext - std::log(noise.C_ext));
  y.log10_V = ln_V / std::log(10.0);
  y.V = std::exp(ln_V);
  if (!(std::isnormal(y.V)))
    throw NumericalError(fmt::format("yield threshold: V = 10^{:.6g} is not representable as a double at "
                                     "theta_s = {:.17g} (delta_mu = {:g}); 1/(1+theta_s) = {:.6g} amplifies ln V",
                                     y.log10_V, c.theta_s, delta_mu, 1.0 / (1.0 + c.theta_s)));
  return y;
}

}  // namespace gouge::theory
