#pragma once
// The state of the particles and the box, in one plain struct of arrays (SoA), so a checkpoint
// can write it and restore a run bit-identically: particles, box, the pair list with its
// tangential-spring history, the neighbour-list reference and counters. The only other state
// that carries across steps is the drive's (boundary/: walls, Lees–Edwards offset, barostat),
// the protocol's and the observers' (run/checkpoint.hpp lists them all); the RNG is used at
// placement only. (Not state: scratch arrays of one step; timers.)
//
// Units (docs/design.md): lengths D̄, masses ρ D̄², time D̄ sqrt(ρ/p), forces p D̄ (2D: force per
// length), velocities sqrt(p/ρ).
//
// Layout: indices [0, n_free) are free disks; [n_free, n_free + n_bottom) the bottom wall's
// glued disks, then n_top top-wall disks (walls mode only). Wall disks have inv_mass = 0 and
// inv_inertia = 0; their velocities are set by the drive, never by forces.
#include <algorithm>
#include <cstdint>
#include <numbers>
#include <vector>

#include "gouge/dem/neighbors/verlet_list.hpp"

namespace gouge::dem {

struct RunState {
  // --- particles (size n_free + n_bottom + n_top) ---
  std::vector<double> x, y;            // centre [D̄]; between rebuilds not wrapped into the box
  std::vector<double> vx, vy, omega;   // lab-frame velocity [sqrt(p/ρ)], spin [sqrt(p/ρ)/D̄]
  std::vector<double> fx, fy, torque;  // forces [p D̄] and torque [p D̄²] of the last evaluation
  std::vector<double> radius;          // [D̄]
  std::vector<double> mass;            // ρ π d²/4 [ρ D̄²] (wall disks: their own disk mass)
  std::vector<double> inv_mass;        // 1/m, 0 for wall disks (immovable by forces)
  std::vector<double> inv_inertia;     // 1/(m d²/8), 0 for wall disks
  std::vector<double> fx_ext, fy_ext;  // optional constant body forces (empty: none) [p D̄]
  int n_free = 0, n_bottom = 0, n_top = 0;
  // Original index of the disk now stored at each index (empty: identity). The simulator may
  // re-sort free disks into spatial (cell) order for memory locality (Simulation::set_sort_every);
  // run_shear restores the original order before it returns, so indices keep their meaning.
  std::vector<int> id;

  // --- box ---
  double L_x = 0, L_y = 0;     // [D̄]; walls: L_y unused (y is not periodic)
  double gammadot = 0;         // imposed shear rate γ̇ [sqrt(p/ρ)/D̄] (walls: V/H of this step)
  // (The drives' own state — the walls' positions and velocities, the Lees–Edwards offset —
  // lives in the drive, boundary/: a new drive brings its state with it.)

  // --- Lees–Edwards barostat (pressure control) ---
  double sigma_yy_last = 0;    // σ_yy (contact + kinetic) of the last step that summed it: every
                               // step under box control (barostat, compression), else sample steps
  double sigma_xx_last = 0;

  // --- contacts and neighbour list ---
  VerletList pairs;                      // i < j, image, η_n, ξ (tangential spring)
  std::vector<double> disp_x, disp_y;    // non-affine displacement since the last rebuild [D̄]
  double affine_budget = 0;              // bound on affine change of pair distances since rebuild [D̄]
  bool rebuild_requested = true;

  // --- counters ---
  std::int64_t step = 0;       // steps since the start of the run (preparation included)
  double time = 0;             // [D̄ sqrt(ρ/p)]
  double strain = 0;           // shear strain ∫ γ̇ dt since the start of shear
  std::int64_t rebuilds = 0;

  int n_total() const { return n_free + n_bottom + n_top; }
};

// Mass of the smallest free disk [ρ D̄²]: a pair of two of them is the reference of dt
// (run.dt_over_tc, t_c) and of Q.
inline double smallest_free_disk_mass(const RunState& s) {
  if (s.n_free == 0) return 0.0;
  const double d_small = 2 * *std::min_element(s.radius.begin(), s.radius.begin() + s.n_free);
  return std::numbers::pi * d_small * d_small / 4;
}

// Mean mass of the free disks m̄ [ρ D̄²].
inline double mean_free_disk_mass(const RunState& s) {
  double m = 0;
  for (int a = 0; a < s.n_free; ++a) m += s.mass[a];
  return s.n_free > 0 ? m / s.n_free : 0.0;
}

}  // namespace gouge::dem
