// The contact scales of a run (contact/scene_contact.hpp).
#include "gouge/dem/contact/scene_contact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gouge/dem/contact/contact_parameters.hpp"
#include "gouge/dem/contact/hertz_parameters.hpp"

namespace gouge::dem {

SceneContact scene_contact(const ContactConfig& c, double m_small) {
  SceneContact out;
  if (c.law == ContactLawKind::linear) {
    const NormalContactParameters small = normal_contact_parameters(c.delta, c.restitution, m_small, m_small);
    out.t_c = small.t_c;
    out.zeta = small.zeta;
    out.k_n = small.k_n;
    out.k_t = c.kt_over_kn * small.k_n;
    out.eta_n_small = small.eta_n;
    return out;
  }
  const HertzContactParameters small = hertz_contact_parameters(c.delta, c.restitution, m_small, m_small);
  out.t_c = small.t_c;
  out.zeta = small.zeta;
  out.k_h = small.k_h;
  out.k_n = 1.0 / c.delta;                                    // F(h*)/h* = p D̄/(Δ D̄)
  out.k_t = c.kt_over_kn * 1.5 * small.k_h * std::sqrt(c.delta);  // κ dF/dh at h*
  out.eta_n_small = small.eta * std::sqrt(std::sqrt(c.delta));    // η h*^{1/4}
  out.delta_exponent = 2.0 / 3.0;
  return out;
}

double max_dt_over_tc(const ContactConfig& c) {
  // The tangential stick mode is stiffer than the normal one when k_t/k_n > 1/2: its blow-up
  // dt scales as sqrt(k_n/k_t) (docs/work_precision.md, stability limits), so the limit 0.2,
  // set with a margin ≥ 2 for k_t/k_n = 1/2, shrinks with it.
  const double linear = 0.2 * std::min(1.0, std::sqrt(0.5 / c.kt_over_kn));
  if (c.law == ContactLawKind::linear) return linear;
  // Hertz: at h* the stiffness dF/dh is 1.5/Δ (linear: 1/Δ) and t_c is τ_c(0)(5/4)^{1/10}/π =
  // 1.047 times the linear one (elastic), so ω dt at equal dt/t_c is sqrt(1.5)·1.047 = 1.28 times
  // larger: the limit is divided by that (elastic ratio; damping shortens the Hertz t_c).
  const double ratio = std::sqrt(1.5) * hertz_elastic_tau_c() * std::pow(1.25, 0.1) / std::numbers::pi;
  return linear / ratio;
}

}  // namespace gouge::dem
