#pragma once
// Calibration of the theory's prefactors against measured curves, so theory lines can be
// drawn over data: with the exponent fixed by the theory (exponents(θ_s), Eqs. 9–11),
//   χ = C_χ s^α (Eq. 9),  L_T = C_L s^{−α} (Eq. 10),  R = C_R s^γ (Eq. 11),  s = I/Δ^{1/4},
// ln C is the weighted mean of ln y − e ln s (σ_ln y = σ_y/y) over the window; its error is
// the weighted-mean error, scaled by χ²/dof when above 1. Dimensionless.
#include <cstddef>
#include <optional>

#include "gouge/fits/points.hpp"
#include "gouge/theory/exponents.hpp"

namespace gouge::fits {

struct Prefactor {
  double value = 0;         // C
  double log_error = 0;     // 1σ of ln C
  double exponent = 0;      // the fixed exponent used
  std::size_t n_points = 0;
  double chi2_per_dof = 0;  // of the fixed-exponent line: how well the theory's slope fits
  bool scaled = false;
  Interval ci;              // of C, at `confidence`
  double predict(double s) const;
};

// The prefactor C·Q of the finite-size equation (Eq. A.2), χ²(χ − χ_c)^{2/(1+θ_s)} = C Q s²,
// with θ_s and χ_c given (χ_c from the Eq. A.1 fit): ln(CQ) is the weighted mean over the
// points with χ − χ_c > 2σ_χ of z = ln(χ²(χ − χ_c)^{2/(1+θ_s)}) − 2 ln s, σ_z by first-order
// propagation of σ_χ. `exponent` holds 2 (the power of s). Throws gouge::ConfigError for
// invalid points, θ_s outside (−1, 0), χ_c outside [0, 1), or no point above the plateau.
// law: the exponent 2/(1+θ_s) of Eq. A.2 is 1/ν, ν = 3(1+θ_s)/5 for the Hertz law (theory/exponents.hpp).
Prefactor calibrate_finite_size(const Points& s_chi, double theta_s, double chi_c, double confidence = 0.95,
                                theory::ContactLaw law = theory::ContactLaw::linear);

// Throws gouge::ConfigError for invalid points or an empty window.
Prefactor calibrate_prefactor(const Points& p, double exponent, const std::optional<Window>& window = std::nullopt,
                              double confidence = 0.95);

}  // namespace gouge::fits
