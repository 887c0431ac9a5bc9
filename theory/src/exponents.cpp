#include "gouge/theory/exponents.hpp"

#include <cmath>
#include <string>

#include "gouge/support/error.hpp"

namespace gouge::theory {

const char* contact_law_name(ContactLaw law) { return law == ContactLaw::hertz ? "hertz" : "linear"; }

ContactLaw parse_contact_law(const char* key, const char* text) {
  const std::string t = text;
  if (t == "linear") return ContactLaw::linear;
  if (t == "hertz") return ContactLaw::hertz;
  throw ConfigError(key, t, "linear or hertz");
}

double noise_force_exponent(ContactLaw law) { return law == ContactLaw::hertz ? 0.6 : 0.5; }

double sliding_exponent(double theta_s, ContactLaw law) { return noise_force_exponent(law) * (1.0 + theta_s); }

double closure_degree(double theta_s, ContactLaw law) {
  return law == ContactLaw::hertz ? 1.0 + 2.0 * sliding_exponent(theta_s, law) : 2.0 + theta_s;
}

double ln_noise_force(double ln_R, ContactLaw law) {
  return noise_force_exponent(law) * (law == ContactLaw::hertz ? ln_R + std::log(1.25) : ln_R);
}

Exponents exponents(double theta_s, ContactLaw law) {
  if (!(theta_s > -1.0 && theta_s < 0.0)) throw ConfigError("theta_s", theta_s, "(-1, 0)");
  if (law == ContactLaw::linear) {
    const double d = 2.0 + theta_s;
    return {(1.0 + theta_s) / d, 2.0 / d, 1.0 / d};
  }
  const double nu = sliding_exponent(theta_s, law);
  const double d = closure_degree(theta_s, law);
  return {2.0 * nu / d, 2.0 / d, 2.0 * noise_force_exponent(law) / d};
}

}  // namespace gouge::theory
