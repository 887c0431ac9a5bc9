#include "gouge/theory/tabulated_pdf.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "checks.hpp"

namespace gouge::theory {

void TabulatedPdf::validate() const {
  if (edges.size() < 2) throw ConfigError("pdf.edges", "needs at least 2 edges (one bin)");
  if (density.size() + 1 != edges.size())
    throw ConfigError("pdf.density", fmt::format("has {} bins, edges say {}", density.size(), edges.size() - 1));
  if (!(std::isfinite(edges[0]) && edges[0] > 0.0)) throw ConfigError("pdf.edges", edges[0], "first edge > 0 (finite)");
  for (std::size_t k = 1; k < edges.size(); ++k)
    if (!(std::isfinite(edges[k]) && edges[k] > edges[k - 1]))
      throw ConfigError("pdf.edges", fmt::format("edge {} = {:g} is not above edge {} = {:g}", k, edges[k], k - 1,
                                                 edges[k - 1]));
  for (std::size_t k = 0; k < density.size(); ++k)
    if (!(std::isfinite(density[k]) && density[k] >= 0.0))
      throw ConfigError("pdf.density", fmt::format("bin {} = {:g}: allowed >= 0 (finite)", k, density[k]));
  check::non_negative("pdf.below", below_mass);
}

double TabulatedPdf::cumulative(double x) const {
  if (!(x >= 0.0 && x <= edges.back()))
    throw ConfigError("delta_f", x, fmt::format("[0, {:g}] (the tabulated P(x)'s last edge)", edges.back()));
  if (x == 0.0) return 0.0;
  // C at the edges: exact masses of the histogram.
  double c_lo = below_mass;
  if (x < edges[0]) {
    if (below_mass == 0.0) return 0.0;
    // Power law through C(e₀) and the first edge above it with more mass (C → 0 as x → 0).
    double c = below_mass;
    for (std::size_t k = 0; k < density.size(); ++k) {
      c += density[k] * (edges[k + 1] - edges[k]);
      if (c > below_mass) {
        const double q = std::log(c / below_mass) / std::log(edges[k + 1] / edges[0]);
        return below_mass * std::exp(q * std::log(x / edges[0]));
      }
    }
    throw NumericalError("tabulated P(x): all mass lies below the first edge; C(x) cannot be extended below it");
  }
  const std::size_t k =
      std::min<std::size_t>(std::upper_bound(edges.begin(), edges.end(), x) - edges.begin() - 1, density.size() - 1);
  for (std::size_t j = 0; j < k; ++j) c_lo += density[j] * (edges[j + 1] - edges[j]);
  const double c_hi = c_lo + density[k] * (edges[k + 1] - edges[k]);
  if (c_lo > 0.0 && c_hi > c_lo) {  // ln C linear in ln x inside the bin: exact for a power law from 0
    const double t = std::log(x / edges[k]) / std::log(edges[k + 1] / edges[k]);
    return c_lo * std::exp(t * std::log(c_hi / c_lo));
  }
  return c_lo + density[k] * (x - edges[k]);  // no mass below: the histogram's constant density
}

double eq7_sliding_excess(const TabulatedPdf& P, double delta_f) {
  P.validate();
  return 0.5 * P.cumulative(delta_f);
}

TabulatedClosureSolution solve_tabulated_closure(double I, const ClosureParams& p, const TabulatedPdf& P,
                                                 const SolverOptions& opts) {
  check::positive("I", I);
  p.validate();
  opts.validate();
  P.validate();
  TabulatedClosureSolution out;
  out.s = scaling_variable(I, p.Delta);
  // δf = R^{1/2} = sqrt(C_R Q) C_L s / χ  (Eqs. 4–6); Hertz: δf = (5R/4)^{3/5} = k χ^{−6/5}.
  const bool linear = p.law == ContactLaw::linear;
  const double two_b = 2.0 * noise_force_exponent(p.law);
  const double k = linear ? std::sqrt(p.C_R * p.Q) * p.C_L * out.s
                          : std::exp(ln_noise_force(std::log(p.C_R * p.Q * p.C_L * p.C_L) + 2.0 * std::log(out.s), p.law));
  auto delta_f = [&](double chi) { return linear ? k / chi : k * std::pow(chi, -two_b); };
  auto half_C = [&](double df) { return 0.5 * P.cumulative(std::min(df, P.x_max())); };
  auto where = [&] { return "Eq. 7 closure at " + detail::point(I, p); };
  // F(u) = u − ln(½ C(δf(χ_c + e^u))), increasing in u = ln(χ − χ_c).
  auto F = [&](double u) {
    const double hc = half_C(delta_f(p.chi_c + std::exp(u)));
    if (!(hc > 0.0)) return u + 1e300;  // C = 0: handled by the bracket checks below
    return u - std::log(hc);
  };
  // χ at which δf reaches the table's last edge
  const double chi_top = linear ? k / P.x_max() : std::pow(k / P.x_max(), 1.0 / two_b);
  const double half_C_max = 0.5 * P.cumulative(P.x_max());
  if (!(half_C_max > 0.0)) throw NumericalError(where() + ": the tabulated P(x) has no mass");
  double u_lo, u_hi;
  if (chi_top > p.chi_c) {
    u_lo = std::log(chi_top - p.chi_c);
    if (F(u_lo) > 0.0)
      throw NumericalError(fmt::format("{}: the root needs delta_f > {:g}, beyond the tabulated P(x) "
                                       "(chi - chi_c = {:g} exceeds half its mass {:g})",
                                       where(), P.x_max(), chi_top - p.chi_c, half_C_max));
    u_hi = std::log(chi_top - p.chi_c + half_C_max);
  } else {
    const double hc0 = half_C(delta_f(p.chi_c));
    if (!(hc0 > 0.0)) throw NumericalError(where() + ": no tabulated contact within delta_f of the cone");
    u_hi = std::log(hc0);
    const double hc1 = half_C(delta_f(p.chi_c + hc0));
    if (!(hc1 > 0.0)) throw NumericalError(where() + ": no tabulated contact within delta_f of the cone");
    u_lo = std::log(hc1);
  }
  RootResult r;
  if (u_lo == u_hi || F(u_lo) == 0.0) {
    r = {u_lo, 0, true, 0.0};
  } else {
    r = find_root(F, u_lo, u_hi, opts, where);
  }
  out.chi = p.chi_c + std::exp(r.value);
  out.L_T = p.C_L / out.chi;
  out.R = p.C_R * p.Q * out.L_T * out.L_T * out.s * out.s;
  out.delta_f = linear ? std::sqrt(out.R) : std::exp(ln_noise_force(std::log(out.R), p.law));
  out.delta_f_below_table = out.delta_f < P.edges.front();
  out.iterations = r.iterations;
  out.converged = r.converged;
  out.residual = std::abs(F(r.value));
  return out;
}

}  // namespace gouge::theory
