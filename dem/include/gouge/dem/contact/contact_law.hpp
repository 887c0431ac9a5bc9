#pragma once
// What the force loop needs from a contact law (HOOMD-style evaluator): the pair's overlap and
// relative velocities in, the normal and tangential force and the Coulomb-cap flag out. Static
// traits say which features exist, so absent ones compile away (no tangential history when
// μ_p = 0, no dashpot when e = 1). The laws: contact/linear_spring_dashpot.hpp, contact/hertz_mindlin.hpp.
#include <cmath>
#include <concepts>

namespace gouge::dem {

// The pair seen by a law, at one evaluation (time level t + dt of velocity Verlet).
struct PairState {
  double h = 0;      // overlap r_i + r_j − |r_ij| > 0 [D̄]
  double u_n = 0;    // normal relative velocity (v_i − v_j)·n at t + dt (predicted), < 0 approaching [sqrt(p/ρ)]
  double g_t = 0;    // tangential slip rate of the contact points at t + dt/2, along t = ẑ × n [sqrt(p/ρ)]
  double eta_n = 0;  // the pair's normal damping [sqrt(ρ p) D̄]
  // Contact onset inside this step (1 otherwise): the part of the step spent in contact,
  // 1 − θ, and the dashpot weight 3/2 − θ that gives velocity Verlet the exact dashpot
  // impulse over [t_on, t + 3dt/2] (the interval this force is applied over). θ ∈ [0, 1) is
  // the fraction of the step before the surfaces touched, interpolated linearly.
  double in_contact = 1;
  double dashpot_weight = 1;
};

struct ContactForce {
  double f_n = 0;        // normal force on i, along n = (r_i − r_j)/|r_ij|, ≥ 0 [p D̄]
  double f_t = 0;        // tangential force on i along t [p D̄]
  bool sliding = false;  // the Coulomb cap was applied in this evaluation (frictionless: always)
};

// The Cundall–Strack tangential spring with the Coulomb cap, shared by every law (static =
// dynamic): ξ ← ξ + g_t dt (the part of the step in contact), f_T = −k_t ξ; if |f_T| > μ_p f_N
// the force is capped and ξ = −f_T/k_t. Sets f.f_t and f.sliding (the cap's own decision, strict
// >) from f.f_n; selects, not branches, so the pair loop vectorises. k_t is the law's stiffness
// at this overlap (constant for the linear law, ∝ h^{1/2} for Hertz–Mindlin).
[[gnu::always_inline]] inline void coulomb_capped_spring(ContactForce& f, double& xi, const PairState& s, double k_t,
                                                         double mu_p, double dt) noexcept {
  const double xi_trial = xi + s.g_t * (s.in_contact * dt);
  const double ft = -k_t * xi_trial;
  const double cap = mu_p * f.f_n;
  const double ft_cap = std::copysign(cap, ft);
  f.sliding = std::abs(ft) > cap;  // false when k_t = 0 and f_n = 0: a 0/0 below is then discarded
  f.f_t = f.sliding ? ft_cap : ft;
  xi = f.sliding ? -ft_cap / k_t : xi_trial;
}

template <class C>
concept ContactLaw = requires(const C law, const PairState& s, double& xi) {
  { C::has_tangential_history } -> std::convertible_to<bool>;
  { C::has_damping } -> std::convertible_to<bool>;
  { law(s, xi) } noexcept -> std::same_as<ContactForce>;
  { law.mu_p } -> std::convertible_to<double>;
  { law.pair_eta(0.0, 1.0) } -> std::convertible_to<double>;  // the pair's damping from ζ and its reduced mass
};

}  // namespace gouge::dem
