#pragma once
// Noise needed to make a static packing at μ = μ_c − δμ flow (paper, end of "External
// noise"): yielding occurs once the noise-reduced static friction μ_c g(χ(0⁺)) drops to
// μ_c − δμ, with χ(0⁺) = χ_c + ½ C_χ R_ext^{(1+θ_s)/2} (Eq. 8) and R_ext = C_ext V²/Δ².
// For g = 1 − bχ and χ_c = 0 this is V > C Δ δμ^{1/(1+θ_s)} with
// C = (2/(b μ_c C_χ))^{1/(1+θ_s)} C_ext^{−1/2}.  V, δμ dimensionless.
#include "gouge/theory/external_noise.hpp"
#include "gouge/theory/weakening.hpp"

namespace gouge::theory {

struct YieldThreshold {
  bool flows_without_noise = false;  // μ_c g(χ_c) <= μ_c − δμ already: no noise needed
  double V = 0;      // threshold amplitude (0 iff flows_without_noise)
  double log10_V = 0;  // log10 of it (0 iff flows_without_noise)
  double chi = 0;    // sliding fraction at yield, g(χ) = 1 − δμ/μ_c, <= 1
};

// δμ in (0, μ_c); `noise.V` is ignored. Closed form, no iteration. Throws ConfigError("delta_mu")
// when the yield would need χ > 1 (δμ > b μ_c for g = 1 − bχ: more weakening than sliding
// every contact gives), and NumericalError when V is not a normal double (θ_s close to −1
// raises ln V to the power 1/(1+θ_s): V overflows or underflows), naming θ_s and log10 V.
YieldThreshold yield_threshold(double delta_mu, double mu_c, const Weakening& g, const NoiseParams& noise);

}  // namespace gouge::theory
