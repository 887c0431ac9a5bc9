#pragma once
// Eq. 7 on a measured P(x):  χ − χ_c = ½ ∫₀^{δf} P(x) dx,  x = (f_N − |f_T|/μ_p)/(p D̄) the
// distance to the Coulomb cone (Fig. 4), P its pdf over the non-sliding contacts sampled,
// tabulated as a histogram (bin edges, density = counts/(total·width)) as in a run file's
// `/pdf` group (docs/schema.md), with the mass below the first edge, `below/total`.
// The cumulative C(x) = ∫₀^x P is exact at the edges (the histogram's masses); inside a bin
// ln C is interpolated linearly in ln x, and below the first edge C is extended as the power
// law through C(e₀) and C(e₁), so a tabulated pure power law P = A_P x^{θ_s} gives
// C = A_P x^{1+θ_s}/(1+θ_s) exactly, and Eq. 7 is then Eq. 8 with C_χ = A_P/(1+θ_s).
// The closure with it: R = C_R Q L_T² s² (Eq. 4), L_T = C_L/χ (Eq. 5), δf = R^{1/2} (Eq. 6),
// χ − χ_c = ½ C(δf) (Eq. 7). θ_s and C_χ do not enter. Dimensionless (x in p D̄).
#include <vector>

#include "gouge/theory/closure.hpp"
#include "gouge/theory/solver.hpp"

namespace gouge::theory {

struct TabulatedPdf {
  std::vector<double> edges;    // bins + 1, strictly increasing, edges[0] > 0
  std::vector<double> density;  // per bin, >= 0, finite
  double below_mass = 0;        // ∫₀^{edges[0]} P (= below/total of a run file), >= 0
  void validate() const;        // ConfigError naming "pdf.edges", "pdf.density", "pdf.below"
  // C(x) = ∫₀^x P for 0 <= x <= edges.back(); ConfigError("delta_f") beyond the table.
  double cumulative(double x) const;
  double x_max() const { return edges.back(); }
};

// ½ ∫₀^{δf} P(x) dx, the right side of Eq. 7.
double eq7_sliding_excess(const TabulatedPdf& P, double delta_f);

struct TabulatedClosureSolution {
  double s = 0, chi = 0, L_T = 0, R = 0, delta_f = 0;
  bool delta_f_below_table = false;  // δf < edges[0]: C from the power-law extension
  int iterations = 0;
  bool converged = false;
  double residual = 0;  // |(χ − χ_c) − ½ C(δf)| / (χ − χ_c)
};

// Solves the closure with Eq. 7 at I > 0 (Brent in ln χ on an exact bracket). Throws
// ConfigError for bad input, NumericalError naming the point when the root would need δf
// beyond the table's last edge (more P(x) than was measured) or C(δf) = 0 (no contact near
// the cone). `p.theta_s` and `p.C_chi` are not used.
TabulatedClosureSolution solve_tabulated_closure(double I, const ClosureParams& p, const TabulatedPdf& P,
                                                 const SolverOptions& opts = {});

}  // namespace gouge::theory
