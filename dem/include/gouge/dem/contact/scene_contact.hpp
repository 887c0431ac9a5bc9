#pragma once
// The contact scales of a run, from the scene's [contact] keys and the small disk's mass: what
// dt is a fraction of, the damping ratio the pair list builds η from, and the stiffnesses the
// run file reports. One place for both laws (docs/dem.md "Contact law", "Hertz–Mindlin contacts").
//   linear: k_n = p/Δ, k_t = κ k_n, t_c, ζ, η_n of two small disks (contact_parameters.hpp);
//   hertz:  k_h = Δ^{−3/2}; reported at the typical overlap h* = Δ D̄: k_n = F(h*)/h* = p/Δ
//           (so Δ = p/k_n still holds), k_t = κ (3/2) k_h h*^{1/2} = 1.5 κ/Δ, η_n = c sqrt(m k_h) h*^{1/4};
//           t_c at the reference speed v* (hertz_parameters.hpp).
// Units: [p], [sqrt(ρ p) D̄], [D̄ sqrt(ρ/p)].
#include "gouge/dem/scene.hpp"

namespace gouge::dem {

struct SceneContact {
  double t_c = 0;          // binary contact time of two small disks: dt = run.dt_over_tc·t_c
  double zeta = 0;         // damping ratio handed to Contact::pair_eta (Hertz: c/2)
  double k_n = 0;          // normal stiffness (Hertz: secant at h*) [p]
  double k_t = 0;          // tangential stiffness (Hertz: at h*) [p]
  double eta_n_small = 0;  // dashpot of a small–small pair (Hertz: at h*) [sqrt(ρ p) D̄]
  double k_h = 0;          // Hertz constant [p D̄^{−1/2}] (0 for the linear law)
  // The effective Δ at a measured pressure ⟨p⟩ is Δ (⟨p⟩/p)^delta_exponent: 1 linear, 2/3 Hertz.
  double delta_exponent = 1;
};

SceneContact scene_contact(const ContactConfig& contact, double m_small);

// The largest run.dt_over_tc accepted for the law: 0.2·min(1, sqrt(0.5/κ)) for the linear law,
// divided for Hertz by its stiffness ratio sqrt(1.5)·t_c^H/t_c^lin at h* (docs/dem.md).
double max_dt_over_tc(const ContactConfig& contact);

}  // namespace gouge::dem
