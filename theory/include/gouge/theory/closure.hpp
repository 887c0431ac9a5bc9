#pragma once
// Mean-field closure for mechanical noise (paper, "Microscopic description of mechanical
// noise"): Eq. 4  R = C_R Q L² s²,  Eq. 5  L_T = C_L/χ  with L = L_T,  and Eq. 8 in the SI's
// form  χ − χ_c = ½ C_χ R^{(1+θ_s)/2};  δf = R^{1/2} (Eqs. 6, 12).  s = I/Δ^{1/4}.
// With law = hertz, δf = (5R/4)^{3/5} and χ − χ_c = ½ C_χ R^{3(1+θ_s)/5} (exponents.hpp).
// All quantities dimensionless (units of docs/design.md: D̄ = ρ = p = 1, so I = γ̇ and Δ = 1/k_n).
// Q enters only through Q s², i.e. Δ → Δ/Q² (footnote to Eqs. 9–12). For χ_c = 0 the
// solution is the power law of Eqs. 9–12: χ ~ s^α, L_T ~ s^{−α}, R ~ s^γ, δf ~ s^β.
// χ is a fraction of contacts only while χ ≤ 1; the scaling theory is solved as written
// beyond that (large s), and callers decide what is physical.
#include <string>

#include "gouge/theory/exponents.hpp"
#include "gouge/theory/solver.hpp"

namespace gouge::theory {

// s = I/Δ^{1/4}, the scaling variable of Eqs. 4 and 9–12.
double scaling_variable(double I, double Delta);

struct ClosureParams {
  double Delta = 1e-4;              // Δ = p/k_n, typical contact deflection / D̄
  double Q = 1.0;                   // bare quality factor sqrt(m k_n/η_n²)
  double theta_s = -1.0 / 3.0;      // P(x) ~ x^θ_s, θ_s ∈ (−1, 0)
  double chi_c = 0.0;               // sliding fraction without noise (finite N), [0, 1)
  double C_R = 1.0, C_L = 1.0, C_chi = 1.0;  // prefactors of Eqs. 4, 5, 8 (> 0)
  ContactLaw law = ContactLaw::linear;  // δf ∝ R^{1/2} (linear) or R^{3/5} (hertz)
  double nu() const { return sliding_exponent(theta_s, law); }  // χ − χ_c ∝ R^ν
  void validate() const;            // ConfigError naming the key and its allowed range
};

struct ClosureSolution {
  double s = 0, chi = 0, L_T = 0, R = 0, delta_f = 0;
  int iterations = 0;
  bool converged = false;
  double residual = 0;  // |ln(χ − χ_c) − ln(½ C_χ R^ν)| with R from Eqs. 4–5
};

// Solves the closure at inertial number I > 0 (one Brent solve in y = ln(χ − χ_c) on an
// analytic bracket). Throws ConfigError for bad input, NumericalError if GSL fails.
ClosureSolution solve_closure(double I, const ClosureParams& p, const SolverOptions& opts = {});

// Noise-free χ at I = 0⁺: χ_c (the closure's limit).
inline double closure_chi_at_rest(const ClosureParams& p) { return p.chi_c; }

namespace detail {
// Shared by the closure and the finite-size equation: root y = ln(χ − χ_c) of
//   y + 2ν ln(χ_c + e^y) = ln_A,   ν = (1+θ_s)/2,
// i.e. (χ − χ_c) χ^{2ν} = A. Monotone in y; bracket from the χ_c = 0 solution.
RootResult solve_sliding_fraction(double ln_A, double nu, double chi_c, const SolverOptions& opts,
                                  const Where& where);
// ln(χ_c + e^y) without cancellation or overflow.
double log_chi(double y, double chi_c);
std::string point(double I, const ClosureParams& p);
}  // namespace detail

}  // namespace gouge::theory
