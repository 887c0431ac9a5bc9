#include "gouge/fits/calibration.hpp"

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "gouge/fits/power_law.hpp"
#include "gouge/support/error.hpp"

namespace gouge::fits {

double Prefactor::predict(double s) const { return value * std::pow(s, exponent); }

namespace {

// ln C as the weighted mean of z_i = ln y_i − (model's s-dependence) with weights w_i = 1/σ_z²;
// its error from the weights, scaled by sqrt(χ²/dof) when that exceeds 1.
Prefactor weighted_log_prefactor(const std::vector<double>& z, const std::vector<double>& w, double exponent,
                                 double confidence) {
  double sw = 0, swz = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    sw += w[i];
    swz += w[i] * z[i];
  }
  const double lnC = swz / sw;
  double chi2 = 0;
  for (std::size_t i = 0; i < z.size(); ++i) chi2 += w[i] * (z[i] - lnC) * (z[i] - lnC);
  Prefactor c;
  c.exponent = exponent;
  c.n_points = z.size();
  const std::size_t dof = z.size() - 1;
  c.chi2_per_dof = dof > 0 ? chi2 / static_cast<double>(dof) : 0.0;
  c.log_error = std::sqrt(1.0 / sw);
  if (dof > 0 && c.chi2_per_dof > 1) {
    c.log_error *= std::sqrt(c.chi2_per_dof);
    c.scaled = true;
  }
  c.value = std::exp(lnC);
  const double q = interval_quantile(confidence, dof, c.scaled);
  c.ci = {std::exp(lnC - q * c.log_error), std::exp(lnC + q * c.log_error)};
  return c;
}

}  // namespace

Prefactor calibrate_prefactor(const Points& in, double exponent, const std::optional<Window>& window, double confidence) {
  validate_points(in, "prefactor calibration", true);
  if (!std::isfinite(exponent)) throw ConfigError("exponent", "is not a finite number");
  const Points p = window ? select_window(in, *window) : in;
  if (p.size() == 0) throw ConfigError("window", "holds no points for the prefactor calibration");
  std::vector<double> z, w;
  for (std::size_t i = 0; i < p.size(); ++i) {
    z.push_back(std::log(p.y[i]) - exponent * std::log(p.x[i]));  // ln y = ln C + exponent ln s
    w.push_back(std::pow(p.y[i] / p.sigma[i], 2));                 // σ_z = σ_y / y
  }
  return weighted_log_prefactor(z, w, exponent, confidence);
}

Prefactor calibrate_finite_size(const Points& p, double theta_s, double chi_c, double confidence, theory::ContactLaw law) {
  validate_points(p, "finite-size calibration (Eq. A.2)", true);
  if (!(theta_s > -1 && theta_s < 0)) throw ConfigError("theta_s", theta_s, "(-1, 0)");
  if (!(chi_c >= 0 && chi_c < 1)) throw ConfigError("chi_c", chi_c, "[0, 1)");
  const double q = law == theory::ContactLaw::linear ? 2.0 / (1.0 + theta_s) : 1.0 / theory::sliding_exponent(theta_s, law);
  std::vector<double> z, w;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double chi = p.y[i], d = chi - chi_c;
    if (!(d > 2 * p.sigma[i])) continue;
    z.push_back(2 * std::log(chi) + q * std::log(d) - 2 * std::log(p.x[i]));
    const double sz = (2 / chi + q / d) * p.sigma[i];
    w.push_back(1 / (sz * sz));
  }
  if (z.empty()) throw ConfigError("finite-size calibration (Eq. A.2)", fmt::format("no point lies 2σ above chi_c = {:g}", chi_c));
  return weighted_log_prefactor(z, w, 2.0, confidence);
}

}  // namespace gouge::fits
