#pragma once
// Linear spring–dashpot normal force with a Cundall–Strack tangential spring and Coulomb cap
// (docs/dem.md "Contact law"; the paper's model, section "Numerical evidence…").
//   f_N = max(0, k_n h − η_n u_N)                        never attractive
//   ξ  ← ξ + g_t dt,  f_T = −k_t ξ                         tangential spring, scalar along t = ẑ × n
//   if |f_T| > μ_p f_N:  f_T = sign(f_T) μ_p f_N, ξ = −f_T/k_t    Coulomb cap, static = dynamic
// In 2D the tangent plane is the line t = ẑ × n, so storing ξ as its component along t keeps
// the spring in the current tangent plane as the pair rotates (the 2D form of "rotate ξ and
// project it each step"): the spring energy ½ k_t ξ² is unchanged by rigid rotation.
// Time levels (velocity Verlet, see integrate/velocity_verlet.hpp): h at t+dt; u_N from the
// predicted velocity at t+dt; g_t at t+dt/2 in the mid-step frame, so ξ(t+dt) = ξ(t) + ∫g_t is
// a midpoint rule consistent with the positions (second order).
// Contact onset: a contact that begins inside a step gets the spring increment only for the
// part of the step in contact, and its dashpot the weight that makes its impulse exact
// (PairState::in_contact, dashpot_weight). Without this both would be first order in dt (the
// dashpot force jumps from 0 to η_n|u_N| at onset; the spring would start with a full-step ξ).
// `sliding` is the cap's own decision (strict >), never an equality test of |f_T| and μ_p f_N.
// Units: k_n, k_t [p]; h, ξ [D̄]; forces [p D̄]; dt [D̄ sqrt(ρ/p)].
#include <cmath>

#include "gouge/dem/contact/contact_law.hpp"
#include "gouge/dem/contact/contact_parameters.hpp"

namespace gouge::dem {

template <bool Frictional, bool Damped>
struct LinearSpringDashpot {
  static constexpr bool has_tangential_history = Frictional;  // μ_p > 0
  static constexpr bool has_damping = Damped;                 // e < 1
  double k_n = 0;   // [p]
  double k_t = 0;   // [p]
  double mu_p = 0;  // Coulomb coefficient
  double dt = 0;    // [D̄ sqrt(ρ/p)]

  // The pair's η_n = 2ζ sqrt(m k_n) from the damping ratio ζ and the reduced mass m (stored per
  // pair by the list builder).
  double pair_eta(double zeta, double reduced_mass) const { return eta_n_of(zeta, k_n, reduced_mass); }

  ContactForce operator()(const PairState& s, double& xi) const noexcept {
    // Selects instead of branches, so a loop over pairs can be vectorised (integrate/).
    ContactForce f;
    double fn = k_n * s.h;
    if constexpr (Damped) fn -= s.dashpot_weight * s.eta_n * s.u_n;
    f.f_n = fn < 0 ? 0.0 : fn;
    if constexpr (Frictional) {
      coulomb_capped_spring(f, xi, s, k_t, mu_p, dt);
    } else {
      (void)xi;
      f.sliding = true;  // frictionless: |f_T| = 0 = μ_p f_N, every contact slips freely
    }
    return f;
  }
};

using FrictionalDamped = LinearSpringDashpot<true, true>;
using FrictionalElastic = LinearSpringDashpot<true, false>;
using FrictionlessDamped = LinearSpringDashpot<false, true>;
using FrictionlessElastic = LinearSpringDashpot<false, false>;

static_assert(ContactLaw<FrictionalDamped> && ContactLaw<FrictionlessElastic>);

}  // namespace gouge::dem
