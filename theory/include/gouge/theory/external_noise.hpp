#pragma once
// External noise (paper, "External noise in granular flows"): R_tot = R + R_ext with
// R_ext = C_ext V²/Δ², R from Eqs. 4–5 and χ from Eq. 8 with R_tot in place of R:
//   χ = χ_c + ½ C_χ R_tot^{(1+θ_s)/2},  R = C_R Q C_L² s²/χ²,  R_tot = R + R_ext.
// For χ_c = 0 this is Eq. 13, R_tot = C Q R_tot^{−1−θ_s} s² + C_ext V²/Δ², C = 4 C_R C_L²/C_χ².
// V = sqrt(E_e/(½ k_n D̄²)) is the dimensionless vibration amplitude (a length / D̄).
// The crossover I† ~ V^{2+θ_s} Δ^{−7/4−θ_s} Q^{−1/2} is where the noiseless R (χ_c = 0)
// equals R_ext.  Dimensionless; units as in docs/design.md.
#include "gouge/theory/closure.hpp"
#include "gouge/theory/solver.hpp"

namespace gouge::theory {

struct NoiseParams {
  ClosureParams closure;  // Δ, Q, θ_s, χ_c, C_R, C_L, C_χ
  double V = 0.0;         // external noise amplitude, >= 0
  double C_ext = 1.0;     // R_ext = C_ext V²/Δ² (> 0)
  void validate() const;
  double R_ext() const;   // C_ext V²/Δ²
};

struct NoiseSolution {
  double s = 0, R_tot = 0, R = 0, R_ext = 0, chi = 0, L_T = 0, delta_f = 0;
  int iterations = 0;     // closure iterations + noise iterations
  bool converged = false;
  double residual = 0;    // |ln R_tot − ln(R + R_ext)|, max with the closure's residual
};

// Solves at inertial number I > 0: first the noiseless closure R0, then one Brent solve in
// ln R_tot on the bracket [ln max(R0, R_ext), ln(R0 + R_ext)] (exact, width <= ln 2).
NoiseSolution solve_external_noise(double I, const NoiseParams& p, const SolverOptions& opts = {});

// χ at I = 0⁺: χ_c + ½ C_χ R_ext^{(1+θ_s)/2}.
double noise_chi_at_rest(const NoiseParams& p);

// I† from R_noiseless(I†) = R_ext with the χ_c = 0 closure:
//   I† = Δ^{1/4} [R_ext^{2+θ_s} / (C Q)]^{1/2},  C = 4 C_R C_L²/C_χ²,
// i.e. C_ext^{(2+θ_s)/2} C^{−1/2} V^{2+θ_s} Δ^{−7/4−θ_s} Q^{−1/2}. Zero when V = 0.
double crossover_inertial_number(const NoiseParams& p);

}  // namespace gouge::theory
