#include "gouge/theory/closure.hpp"

#include <cmath>

#include <fmt/format.h>

#include "checks.hpp"

namespace gouge::theory {

double scaling_variable(double I, double Delta) {
  check::non_negative("I", I);
  check::positive("Delta", Delta);
  return I / std::pow(Delta, 0.25);
}

void ClosureParams::validate() const {
  check::positive("Delta", Delta);
  check::positive("Q", Q);
  check::theta_s(theta_s);
  check::chi_c(chi_c);
  check::positive("C_R", C_R);
  check::positive("C_L", C_L);
  check::positive("C_chi", C_chi);
}

namespace detail {

double log_chi(double y, double chi_c) {
  if (chi_c <= 0.0) return y;
  const double ln_c = std::log(chi_c);
  return y > ln_c ? y + std::log1p(chi_c * std::exp(-y)) : ln_c + std::log1p(std::exp(y - ln_c));
}

RootResult solve_sliding_fraction(double ln_A, double nu, double chi_c, const SolverOptions& opts,
                                  const Where& where) {
  auto G = [=](double y) { return y + 2.0 * nu * log_chi(y, chi_c) - ln_A; };
  // G(y) >= (1+2ν) y − ln_A, so G(y_hi) >= 0 at the χ_c = 0 root; G is increasing and
  // ln(χ_c + e^y) <= ln(χ_c + e^{y_hi}) below y_hi, so G(y_lo) <= 0.
  const double y_hi = ln_A / (1.0 + 2.0 * nu);
  const double y_lo = ln_A - 2.0 * nu * log_chi(y_hi, chi_c);
  if (chi_c == 0.0) {
    // Exact power law (Eqs. 9–12): the bracket is a point; report it as a converged solve.
    return {y_hi, 0, true, std::abs(G(y_hi))};
  }
  return find_root(G, y_lo, y_hi, opts, where);
}

std::string point(double I, const ClosureParams& p) {
  return fmt::format("I={:.17g} Delta={:.17g} Q={:.17g} theta_s={:.17g} chi_c={:.17g} C_R={:g} "
                     "C_L={:g} C_chi={:g}{}",
                     I, p.Delta, p.Q, p.theta_s, p.chi_c, p.C_R, p.C_L, p.C_chi,
                     p.law == ContactLaw::linear ? "" : " law=hertz");
}

}  // namespace detail

ClosureSolution solve_closure(double I, const ClosureParams& p, const SolverOptions& opts) {
  check::positive("I", I);
  p.validate();
  opts.validate();
  const double nu = p.nu();
  const double ln_s = std::log(I) - 0.25 * std::log(p.Delta);
  // ln(K s²), K = C_R C_L² Q: R = K s² / χ² from Eqs. 4–5 with L = L_T.
  const double ln_Ks2 = std::log(p.C_R) + 2.0 * std::log(p.C_L) + std::log(p.Q) + 2.0 * ln_s;
  // (χ − χ_c) χ^{2ν} = ½ C_χ (K s²)^ν  after eliminating R.
  const double ln_A = std::log(0.5 * p.C_chi) + nu * ln_Ks2;
  const Where where = [&] { return "closure at " + detail::point(I, p); };
  const RootResult root = detail::solve_sliding_fraction(ln_A, nu, p.chi_c, opts, where);
  ClosureSolution out;
  out.s = std::exp(ln_s);
  const double ln_chi = detail::log_chi(root.value, p.chi_c);
  out.chi = std::exp(ln_chi);
  out.L_T = p.C_L / out.chi;
  const double ln_R = ln_Ks2 - 2.0 * ln_chi;
  out.R = std::exp(ln_R);
  out.delta_f = std::exp(ln_noise_force(ln_R, p.law));
  out.iterations = root.iterations;
  out.converged = root.converged;
  // Residual of Eq. 8 re-evaluated from the returned χ and R (not the solver's form).
  out.residual = std::abs(root.value - (std::log(0.5 * p.C_chi) + nu * ln_R));
  if (!(std::isfinite(out.chi) && std::isfinite(out.R) && out.chi > 0.0 && out.R > 0.0))
    throw NumericalError(where() + ": chi or R outside the double range");
  return out;
}

}  // namespace gouge::theory
