#include "gouge/theory/finite_size.hpp"

#include <cmath>

#include <fmt/format.h>

#include "checks.hpp"
#include "gouge/theory/closure.hpp"

namespace gouge::theory {

void FiniteSizeParams::validate() const {
  check::positive("Delta", Delta);
  check::positive("Q", Q);
  check::theta_s(theta_s);
  check::chi_c(chi_c);
  check::positive("C", C);
}

FiniteSizeSolution solve_finite_size(double I, const FiniteSizeParams& p, const SolverOptions& opts) {
  check::positive("I", I);
  p.validate();
  opts.validate();
  const double nu = sliding_exponent(p.theta_s, p.law);
  const double ln_s = std::log(I) - 0.25 * std::log(p.Delta);
  const double ln_rhs = std::log(p.C) + std::log(p.Q) + 2.0 * ln_s;
  // Multiplying ln(Eq. A.2) by ν: y + 2ν ln χ = ν ln(C Q s²), y = ln(χ − χ_c).
  const Where where = [&] {
    return fmt::format("finite-size at I={:.17g} Delta={:.17g} Q={:.17g} theta_s={:.17g} chi_c={:.17g} C={:g}", I,
                       p.Delta, p.Q, p.theta_s, p.chi_c, p.C);
  };
  const RootResult root = detail::solve_sliding_fraction(nu * ln_rhs, nu, p.chi_c, opts, where);
  FiniteSizeSolution out;
  out.s = std::exp(ln_s);
  const double ln_chi = detail::log_chi(root.value, p.chi_c);
  out.chi = std::exp(ln_chi);
  out.iterations = root.iterations;
  out.converged = root.converged;
  out.residual = std::abs(2.0 * ln_chi + root.value / nu - ln_rhs);
  if (!(std::isfinite(out.chi) && out.chi > 0.0))
    throw NumericalError(where() + ": chi outside the double range");
  return out;
}

}  // namespace gouge::theory
