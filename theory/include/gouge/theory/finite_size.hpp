#pragma once
// Finite-size equation for the sliding fraction (SI, Eq. A.2):
//   χ² (χ − χ_c)^{2/(1+θ_s)} = C Q s²,   s = I/Δ^{1/4}.
// It is the closure (Eqs. 4, 5, 8 with χ_c > 0) with R eliminated: C equals
// (½C_χ)^{2/(1+θ_s)} C_R C_L² there. χ saturates at χ_c for s → 0 and follows
// Eq. 9 (χ ~ s^α) once χ ≫ χ_c. Dimensionless; units as in docs/design.md.
#include "gouge/theory/exponents.hpp"
#include "gouge/theory/solver.hpp"

namespace gouge::theory {

struct FiniteSizeParams {
  double Delta = 1e-4;          // Δ = p/k_n
  double Q = 1.0;               // quality factor
  double theta_s = -1.0 / 3.0;  // θ_s ∈ (−1, 0)
  double chi_c = 0.0;           // plateau χ(I → 0) at finite N, [0, 1)
  double C = 1.0;               // prefactor hidden by "∝" in Eq. A.2 (> 0)
  ContactLaw law = ContactLaw::linear;  // 2/(1+θ_s) is 1/ν; Hertz: ν = 3(1+θ_s)/5 (exponents.hpp)
  void validate() const;
};

struct FiniteSizeSolution {
  double s = 0, chi = 0;
  int iterations = 0;
  bool converged = false;
  double residual = 0;  // |ln(χ²(χ−χ_c)^{2/(1+θ_s)}) − ln(C Q s²)|
};

// χ at inertial number I > 0 (Brent in y = ln(χ − χ_c)); ConfigError / NumericalError.
FiniteSizeSolution solve_finite_size(double I, const FiniteSizeParams& p, const SolverOptions& opts = {});

}  // namespace gouge::theory
