#pragma once
// Normal contact parameters of the linear spring–dashpot law, f_N = k_n h + η_n ḣ (never
// attractive), from the scene's Δ and e and the pair's masses.
//   k_n = p/Δ (= 1/Δ in gouge units, docs/design.md);
//   m   = reduced mass m_i m_j/(m_i + m_j) (a wall disk counts as infinitely heavy);
//   η_n = 2 ζ sqrt(m k_n), the damping ratio ζ solving e(ζ) = e below;
//   t_c = binary contact time.
// The damped oscillator m ḧ = −k_n h − η_n ḣ, h(0) = 0, ḣ(0) = v0, has
//   h = (v0/ω) e^{−ζω0 t} sin ωt,  ω0 = sqrt(k_n/m),  ω = ω0 sqrt(1 − ζ²).
// Because the force is never attractive, the contact ends where k_n h + η_n ḣ = 0, not where
// h = 0 (Schwager & Pöschel, PRE 75, 051304, 2007):
//   ω t_c = π − atan2(2ζ sqrt(1−ζ²), 1 − 2ζ²),
//   e     = −ḣ(t_c)/v0 = e^{−ζω0 t_c} [ζ/sqrt(1−ζ²) sin ωt_c − cos ωt_c].
// The textbook e = exp(−πζ/sqrt(1−ζ²)) assumes an attractive end of contact; with it the
// measured restitution of this force law would not be the scene's e. e(ζ) decreases from 1
// at ζ = 0 to ≈ 0.1355 as ζ → 1 (critical damping), so e must lie in [e_min, 1].
// Units: masses in ρ D̄², k_n in p, η_n in sqrt(ρ p) D̄, t_c in D̄ sqrt(ρ/p).

namespace gouge::dem {

struct NormalContactParameters {
  double k_n = 0;    // [p]
  double eta_n = 0;  // [sqrt(ρ p) D̄]
  double t_c = 0;    // [D̄ sqrt(ρ/p)] binary contact time (start to zero force)
  double zeta = 0;   // damping ratio η_n / (2 sqrt(m k_n))
};

// Smallest restitution the non-attractive linear dashpot can reach while underdamped (ζ → 1).
double min_restitution();

// Restitution and ω0 t_c of the non-attractive damped oscillator at damping ratio ζ ∈ [0, 1).
double restitution_of_damping_ratio(double zeta);
double omega0_tc_of_damping_ratio(double zeta);

// Inverse of restitution_of_damping_ratio; throws ConfigError("contact.restitution", …)
// outside [min_restitution(), 1].
double damping_ratio_of_restitution(double e);

// The one tested map (Δ, e, m_i, m_j) → (k_n, η_n, t_c). m_j = +inf for a wall disk.
NormalContactParameters normal_contact_parameters(double delta, double restitution, double m_i, double m_j);

// η_n for reduced mass m, from the damping ratio (fast path used when building pair lists).
double eta_n_of(double zeta, double k_n, double reduced_mass);

}  // namespace gouge::dem
