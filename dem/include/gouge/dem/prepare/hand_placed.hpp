#pragma once
// Hand-placed small systems: a few disks at given positions in a fixed periodic box
// (Lees–Edwards with γ̇ = 0), and a contact law set directly from (Δ, μ_p, k_t/k_n, dt).
// Used by the work–precision study (binary collisions, stability probes) and by the tests,
// so both run the same set-up through the library's own Simulation. Units: docs/design.md.
#include <cmath>
#include <numbers>
#include <vector>

#include "gouge/dem/boundary/lees_edwards.hpp"
#include "gouge/dem/prepare/placement.hpp"
#include "gouge/dem/state.hpp"

namespace gouge::dem {

// Disks of radius r[k] at (x[k], y[k]) at rest, in a periodic L×L box; mass ρπr².
// inv_mass 0 for indices listed in `fixed` (immovable disks).
inline RunState make_state(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r,
                           double L, const std::vector<int>& fixed = {}) {
  RunState s;
  const std::size_t n = x.size();
  s.x = x;
  s.y = y;
  s.radius = r;
  assign_disks_at_rest(s, static_cast<int>(n));
  for (int f : fixed) s.inv_mass[f] = s.inv_inertia[f] = 0;
  s.n_free = static_cast<int>(n);
  s.L_x = s.L_y = L;
  return s;
}

template <class Law>
Law make_law(double delta, double mu_p, double kt_over_kn, double dt) {
  Law law;
  law.k_n = 1.0 / delta;
  law.k_t = kt_over_kn / delta;
  law.mu_p = mu_p;
  law.dt = dt;
  return law;
}

inline LeesEdwards fixed_box() {
  LeesEdwards d;
  d.control = LeesEdwards::BoxControl::fixed;
  return d;
}

}  // namespace gouge::dem
