#pragma once
// The paper's predicted exponents as functions of θ_s (Eqs. 9–12), dimensionless:
//   χ ~ s^α, L_T ~ s^{−α}, R ~ s^γ, δf ~ s^β,  s = I/Δ^{1/4},
//   α = (1+θ_s)/(2+θ_s), γ = 2/(2+θ_s), β = 1/(2+θ_s).
// Valid for θ_s in (−1, 0); the paper's measured θ_s ≈ −1/3 gives α = 2/5, γ = 6/5, β = 3/5.
//
// The contact law enters through the force scale of the noise, δf ∝ R^b (docs/theory.md,
// "Hertzian contacts"): b = 1/2 for harmonic contacts (Eq. 6, δf = R^{1/2}), b = 3/5 for
// Hertzian ones (the paper's outlook, δf ∝ E_noise^{3/5}; in gouge's units δf = (5R/4)^{3/5}).
// Then Eq. 8 reads χ − χ_c ∝ ½ R^ν with ν = b(1+θ_s), Eqs. 4–5 give R^{1+2ν} ∝ s², and
//   γ = 2/(1+2ν), α = νγ = 2ν/(1+2ν), β = bγ = 2b/(1+2ν)
// (the linear law's (1+θ_s)/2 and 2+θ_s are ν and 1+2ν). Hertz at θ_s = −1/3: ν = 2/5,
// α = 4/9, γ = 10/9, β = 2/3. Eq. 4 (R ∝ Q L² s², s = I/Δ^{1/4}) is taken unchanged:
// with Δ the overlap at the force p D̄ and Q = sqrt(m k_n)/η at that overlap it holds for
// both laws (the derivation uses only k ~ p/Δ and η at the typical contact).
namespace gouge::theory {

enum class ContactLaw { linear, hertz };

// "linear" or "hertz"; parse_contact_law throws ConfigError(key, …) for anything else.
const char* contact_law_name(ContactLaw law);
ContactLaw parse_contact_law(const char* key, const char* text);

// b of δf ∝ R^b: 1/2 (linear), 3/5 (Hertz).
double noise_force_exponent(ContactLaw law);
// ν = b(1+θ_s) of χ − χ_c ∝ R^ν (Eq. 8); linear: 0.5·(1+θ_s), exactly as before the law existed.
double sliding_exponent(double theta_s, ContactLaw law = ContactLaw::linear);
// 1 + 2ν, the power of R in R^{1+2ν} ∝ s² (linear: 2+θ_s, evaluated as such).
double closure_degree(double theta_s, ContactLaw law = ContactLaw::linear);
// ln δf from ln R: linear ½ ln R (Eq. 6); Hertz (3/5) ln(5R/4), the force of a Hertz contact
// whose elastic energy (2/5) k_h h^{5/2} is R times the energy unit ½ p Δ D̄².
double ln_noise_force(double ln_R, ContactLaw law = ContactLaw::linear);

struct Exponents {
  double alpha;  // χ ~ s^alpha (Eq. 9); L_T ~ s^{-alpha} (Eq. 10)
  double gamma;  // R ~ s^gamma (Eq. 11)
  double beta;   // δf ~ s^beta (Eq. 12)
};

// Throws gouge::ConfigError("theta_s", …) outside (−1, 0). The linear law's values are
// computed by the formulas above as written (bit for bit those of the law-free version).
Exponents exponents(double theta_s, ContactLaw law = ContactLaw::linear);

}  // namespace gouge::theory
