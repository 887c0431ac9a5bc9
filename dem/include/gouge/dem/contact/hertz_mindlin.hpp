#pragma once
// Hertz–Mindlin contact: Hertz normal force with Tsuji damping, a Mindlin-type tangential
// stiffness from the normal one, Cundall–Strack spring and Coulomb cap (docs/dem.md
// "Hertz–Mindlin contacts"; the paper's outlook: "real grains in three dimensions are
// Hertzian", V(h) ∝ h^{5/2}, where it predicts δf ∝ E_noise^{3/5}).
//   f_N = max(0, k_h h^{3/2} − η h^{1/4} u_N)        never attractive; η = c sqrt(m k_h) per pair
//   k_t(h) = κ dF_el/dh = κ (3/2) k_h h^{1/2}         κ = contact.kt_over_kn
//   ξ  ← ξ + g_t dt,  f_T = −k_t(h) ξ                tangential spring, scalar along t = ẑ × n
//   if |f_T| > μ_p f_N:  f_T = sign(f_T) μ_p f_N, ξ = −f_T/k_t(h)   Coulomb cap, static = dynamic
// The Tsuji dashpot η h^{1/4} makes the binary collision's restitution independent of the
// impact speed (contact/hertz_parameters.hpp, Eq. H1), as the linear dashpot does for the
// linear spring, so e is a material constant for both laws.
// Tangential convention: κ multiplies the *incremental* normal stiffness dF_el/dh, as in
// Mindlin's no-slip result k_t/k_n = 2(1−ν)/(2−ν) with k_n = dF_n/dh = 2E*a, and as the linear
// law's k_t = κ k_n (there dF/dh = k_n): the same κ gives both laws the same tangential to
// normal stiffness ratio at every overlap. (κ times the secant stiffness F/h = k_h h^{1/2} would
// be 2/3 of this.) ξ is a displacement, as in the linear law (and LAMMPS's "mindlin" without
// rescaling): at fixed ξ, f_T follows k_t(h), so it vanishes with h at the end of a contact.
// Time levels and the onset of a contact inside a step: as the linear law (linear_spring_dashpot.hpp)
// for the spring; the dashpot at onset takes the factor of hertz_onset_quarter_power, which
// makes its impulse exact to leading order (its force starts as (t − t_on)^{1/4}).
// Branch-free where it matters: the onset branch depends on in_contact, which the vector form
// of the pair kernel never sets (it is the constant 1 there and the branch folds away; onset
// pairs are redone by the scalar form).
// Units: k_h [p D̄^{−1/2}]; h, ξ [D̄]; η [sqrt(ρ p) D̄^{3/4}]; forces [p D̄]; dt [D̄ sqrt(ρ/p)].
#include <cmath>

#include "gouge/dem/contact/contact_law.hpp"
#include "gouge/dem/contact/contact_parameters.hpp"
#include "gouge/dem/contact/hertz_parameters.hpp"

namespace gouge::dem {

template <bool Frictional, bool Damped>
struct HertzMindlin {
  static constexpr bool has_tangential_history = Frictional;  // μ_p > 0
  static constexpr bool has_damping = Damped;                 // e < 1
  double k_h = 0;         // [p D̄^{−1/2}]
  double kt_over_kn = 0;  // κ
  double mu_p = 0;        // Coulomb coefficient
  double dt = 0;          // [D̄ sqrt(ρ/p)]

  // The pair's dashpot constant η = c sqrt(m k_h), from ζ = c/2 (HertzContactParameters::zeta)
  // and the pair's reduced mass m: stored per pair by the list builder.
  double pair_eta(double zeta, double reduced_mass) const { return eta_n_of(zeta, k_h, reduced_mass); }

  [[gnu::always_inline]] ContactForce operator()(const PairState& s, double& xi) const noexcept {
    ContactForce f;
    const double sh = std::sqrt(s.h);  // h = 0 exactly for a lane that does not touch
    double fn = k_h * s.h * sh;
    if constexpr (Damped) {
      double q = std::sqrt(sh);  // h^{1/4}
      if (s.in_contact < 1.0) q = hertz_onset_quarter_power(s.h, s.in_contact);
      fn -= s.eta_n * q * s.u_n;
    }
    f.f_n = fn < 0 ? 0.0 : fn;
    if constexpr (Frictional) {
      const double k_t = (1.5 * kt_over_kn * k_h) * sh;
      coulomb_capped_spring(f, xi, s, k_t, mu_p, dt);
    } else {
      (void)xi;
      f.sliding = true;  // frictionless: |f_T| = 0 = μ_p f_N, every contact slips freely
    }
    return f;
  }
};

using HertzFrictionalDamped = HertzMindlin<true, true>;
using HertzFrictionalElastic = HertzMindlin<true, false>;
using HertzFrictionlessDamped = HertzMindlin<false, true>;
using HertzFrictionlessElastic = HertzMindlin<false, false>;

static_assert(ContactLaw<HertzFrictionalDamped> && ContactLaw<HertzFrictionlessElastic>);

}  // namespace gouge::dem
