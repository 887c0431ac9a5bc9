#include "gouge/theory/external_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "checks.hpp"

namespace gouge::theory {

void NoiseParams::validate() const {
  closure.validate();
  check::non_negative("V", V);
  check::positive("C_ext", C_ext);
}

double NoiseParams::R_ext() const { return C_ext * V * V / (closure.Delta * closure.Delta); }

namespace {
// ln(e^a + e^b) for a, b possibly −∞.
double log_add(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == -std::numeric_limits<double>::infinity()) return a;
  return a + std::log1p(std::exp(b - a));
}
}  // namespace

NoiseSolution solve_external_noise(double I, const NoiseParams& p, const SolverOptions& opts) {
  p.validate();
  const ClosureParams& c = p.closure;
  const ClosureSolution quiet = solve_closure(I, c, opts);
  const double nu = c.nu();
  const double ln_R_ext = p.V > 0.0 ? std::log(p.C_ext) + 2.0 * (std::log(p.V) - std::log(c.Delta))
                                    : -std::numeric_limits<double>::infinity();
  const double ln_Ks2 = std::log(c.C_R) + 2.0 * std::log(c.C_L) + std::log(c.Q) + 2.0 * std::log(quiet.s);
  const double ln_half_Cchi = std::log(0.5 * c.C_chi);
  // ln χ(R_tot) = ln(χ_c + ½C_χ R_tot^ν) written with y = ln(½C_χ) + ν r.
  auto ln_chi = [&](double r) { return detail::log_chi(ln_half_Cchi + nu * r, c.chi_c); };
  auto ln_R_of = [&](double r) { return ln_Ks2 - 2.0 * ln_chi(r); };
  // F is increasing: R(R_tot) decreases with R_tot. F(ln max(R0,R_ext)) <= 0 <= F(ln(R0+R_ext)).
  auto F = [&](double r) { return r - log_add(ln_R_of(r), ln_R_ext); };
  const double ln_R0 = std::log(quiet.R);
  const double lo = std::max(ln_R0, ln_R_ext), hi = log_add(ln_R0, ln_R_ext);

  NoiseSolution out;
  out.s = quiet.s;
  if (p.V == 0.0) {  // no external noise: exactly the closure
    out.R_tot = out.R = quiet.R;
    out.chi = quiet.chi;
    out.L_T = quiet.L_T;
    out.delta_f = quiet.delta_f;
    out.iterations = quiet.iterations;
    out.converged = quiet.converged;
    out.residual = quiet.residual;
    return out;
  }
  auto where = [&] {
    return fmt::format("external noise at {} V={:.17g} C_ext={:.17g}", detail::point(I, c), p.V, p.C_ext);
  };
  const RootResult root = find_root(F, lo, hi, opts, where);
  const double r = root.value;
  out.R_tot = std::exp(r);
  out.R_ext = std::exp(ln_R_ext);
  out.R = std::exp(ln_R_of(r));
  out.chi = std::exp(ln_chi(r));
  out.L_T = c.C_L / out.chi;
  out.delta_f = std::exp(ln_noise_force(r, c.law));
  out.iterations = quiet.iterations + root.iterations;
  out.converged = quiet.converged && root.converged;
  out.residual = std::max(quiet.residual, std::abs(r - log_add(std::log(out.R), ln_R_ext)));
  if (!(std::isfinite(out.R_tot) && std::isfinite(out.chi) && out.R_tot > 0.0 && out.chi > 0.0))
    throw NumericalError(where() + ": R_tot or chi outside the double range");
  return out;
}

double noise_chi_at_rest(const NoiseParams& p) {
  p.validate();
  const double nu = p.closure.nu();
  return p.closure.chi_c + 0.5 * p.closure.C_chi * std::pow(p.R_ext(), nu);
}

double crossover_inertial_number(const NoiseParams& p) {
  p.validate();
  if (p.V == 0.0) return 0.0;
  const ClosureParams& c = p.closure;
  const double ln_C = std::log(4.0 * c.C_R * c.C_L * c.C_L / (c.C_chi * c.C_chi));
  const double ln_R_ext = std::log(p.C_ext) + 2.0 * (std::log(p.V) - std::log(c.Delta));
  const double ln_s = 0.5 * (closure_degree(c.theta_s, c.law) * ln_R_ext - ln_C - std::log(c.Q));
  return std::exp(0.25 * std::log(c.Delta) + ln_s);
}

}  // namespace gouge::theory
