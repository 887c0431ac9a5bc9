#pragma once
// Normal contact parameters of the Hertz law with Tsuji damping (contact/hertz_mindlin.hpp),
//   f_N = max(0, k_h h^{3/2} − c sqrt(m k_h) h^{1/4} u_N),
// from the scene's Δ and e and the pair's masses (docs/dem.md "Hertz–Mindlin contacts").
//   k_h = p D̄ / (Δ D̄)^{3/2} = Δ^{−3/2}: the overlap at force p D̄ is h* = Δ D̄, so "equal Δ"
//         means the same typical deflection as the linear law (k_n h* = p D̄);
//   m   = reduced mass m_i m_j/(m_i + m_j) (a wall disk counts as infinitely heavy);
//   c   = the damping constant solving e(c) = e below (Tsuji, Tanaka & Ishida, Powder Technol.
//         71, 239, 1992): velocity-independent restitution.
// The binary collision m ḧ = −k_h h^{3/2} − c sqrt(m k_h) h^{1/4} ḣ, h(0) = 0, ḣ(0) = v, scaled
// by H = (m v²/k_h)^{2/5} and T = H/v, x = h/H, τ = t/T, is parameter-free but for c:
//   x'' = −x^{3/2} − c x^{1/4} x',  x(0) = 0, x'(0) = 1,                                (H1)
// so e = −x'(τ_c) and t_c = τ_c(c) (m²/(k_h² v))^{1/5} with τ_c where the force
// x^{1/4}(x^{5/4} + c x') first vanishes (non-attractive end, before x = 0 when c > 0; as for
// the linear law, Schwager & Pöschel, PRE 75, 051304, 2007). Elastic (c = 0), by energy
// conservation ½x'² + (2/5)x^{5/2} = ½:
//   τ_c(0) = 2 (5/4)^{2/5} ∫₀¹ du/sqrt(1 − u^{5/2}) = 2 (5/4)^{2/5} (2/5) B(2/5, 1/2) = 3.2181…   (H2)
// (Landau & Lifshitz, Theory of Elasticity, §9 problem; Johnson, Contact Mechanics, 1985, §11.4,
// where k_h = (4/3)E* sqrt(R*) turns it into 2.868 (m²/(R* E*² v))^{1/5}).
// (H1) is solved by Dormand–Prince (Boost.Odeint) from a series start, e(c) inverted by TOMS 748
// (Boost.Math, as the linear law's e(ζ)), once per run, never in the force loop.
// t_c of a run (the unit of run.dt_over_tc) is the collision time of two small disks at the
// reference speed v* whose elastic collision reaches exactly h* (½ m v*² = (2/5) k_h h*^{5/2},
// i.e. the collision that peaks at the force p D̄): t_c = τ_c(c)(m²/(k_h² v*))^{1/5} =
// τ_c(c) (5/4)^{1/10} sqrt(m Δ) — 1.047 times the linear law's elastic t_c at equal Δ.
// Units: masses in ρ D̄², k_h in p D̄^{−1/2}, velocities in sqrt(p/ρ), t_c in D̄ sqrt(ρ/p).

namespace gouge::dem {

// The dimensionless collision (H1) at damping constant c ≥ 0.
struct HertzCollision {
  double tau_c = 0;        // contact time (start to zero force) in units of T
  double restitution = 0;  // −x'(τ_c)
  int steps = 0;           // accepted Dormand–Prince steps
};
HertzCollision hertz_collision(double c);

// (H2): the elastic τ_c from Gamma functions.
double hertz_elastic_tau_c();

// Largest damping constant accepted, and the restitution it gives (≈ 0.0115): the range of e
// the law can restitute with c ≤ hertz_c_max.
inline constexpr double hertz_c_max = 10.0;
double hertz_min_restitution();

// Inverse of e(c); throws ConfigError("contact.restitution", …) outside [hertz_min_restitution(), 1].
double hertz_damping_of_restitution(double e);

struct HertzContactParameters {
  double k_h = 0;    // [p D̄^{−1/2}]
  double c = 0;      // damping constant of (H1)
  double zeta = 0;   // c/2: the pair damping is η = 2ζ sqrt(m k_h) (the form the pair list builds)
  double eta = 0;    // c sqrt(m k_h) [sqrt(ρ p) D̄^{3/4}]: the dashpot is η h^{1/4} u_N
  double v_ref = 0;  // v*: the elastic collision at v* peaks at h* = Δ D̄ [sqrt(p/ρ)]
  double t_c = 0;    // collision time at v* with damping c [D̄ sqrt(ρ/p)]
  double tau_c = 0;  // τ_c(c)
};

// The one map (Δ, e, m_i, m_j) → (k_h, c, t_c) of the Hertz law. m_j = +inf for a wall disk.
HertzContactParameters hertz_contact_parameters(double delta, double restitution, double m_i, double m_j);

// The Hertz collision time at impact speed v for Hertz constant k_h, reduced mass m and τ_c.
double hertz_contact_time(double tau_c, double k_h, double reduced_mass, double v);

// The dashpot's factor at contact onset (the scalar path of the force loop only). The dashpot
// force η h^{1/4}|u_N| grows from 0 as (t − t_on)^{1/4}, so velocity Verlet's sampled impulse
// dt Σ_k F(t_k) misses O(dt^{5/4}) of it near onset (the linear law's jump misses O(dt)). With
// the onset at t_on = t + θ dt and the force of the onset evaluation (t + dt) applied over
// [t_on, t + 3dt/2], the later ones over [t_k − dt/2, t_k + dt/2], the whole missed part is
// −ζ(−1/4, 1 − θ)(|u_N| dt)^{5/4} (Euler–Maclaurin; ζ the Hurwitz zeta function), so the onset
// evaluation takes h^{1/4} → −ζ(−1/4, 2 − θ)·(h/(1 − θ))^{1/4}, h/(1 − θ) = |u_N| dt to O(dt²),
// which makes the dashpot impulse exact to leading order. in_contact = 1 − θ ∈ (0, 1].
double hertz_onset_quarter_power(double h, double in_contact) noexcept;

// The Hurwitz zeta function ζ(−1/4, a) for a ≥ 1 (Euler–Maclaurin, relative error < 1e-13).
double hurwitz_zeta_minus_quarter(double a) noexcept;

}  // namespace gouge::dem
