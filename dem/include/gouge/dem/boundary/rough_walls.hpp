#pragma once
// Rough walls (the paper's geometry): periodic in x; bottom and top walls are rows of glued
// disks (inv_mass = 0). The bottom wall is fixed in y; the top wall is a rigid body free in y,
// pushed down by the constant force p·L_x, of mass M = drive.wall_mass × Σ (masses of its disks):
//   M dV_y/dt = F_y(grains → top wall) − p L_x − c V_y          (c = wall_drag, preparation only)
// integrated by velocity Verlet with the disks. Each step the walls move in x at ∓V/2 with
// V = I·H(t), H = y_top − y_bottom the gap between the walls' disk centres, so V/H = I at all
// times. Top–bottom and wall–wall pairs never interact. No y images.
// Units: forces [p D̄], M [ρ D̄²], velocities [sqrt(p/ρ)].
#include <cmath>
#include <vector>

#include "gouge/dem/boundary/drive.hpp"
#include "gouge/dem/divergence.hpp"
#include "gouge/dem/scene.hpp"

namespace gouge::dem {

struct RoughWalls {
  static constexpr bool periodic_y = false;
  static constexpr bool needs_virial = false;

  // --- settings of the current phase ---
  double inertial_number = 0;  // target I = V/H (0 during preparation)
  double p_target = 1.0;       // [p]
  // --- state: the walls (the drive's part of a checkpoint, saved with its bytes) ---
  double bottom_y = 0;         // y of the bottom wall's disk centres (fixed) [D̄]
  double top_y = 0;            // y of the top wall's disk centres [D̄]
  double top_vy = 0;           // vertical velocity of the rigid top wall [sqrt(p/ρ)]
  double top_mass = 0;         // drive.wall_mass × Σ (mass of its disks) [ρ D̄²]
  double V = 0;                // relative wall speed V = γ̇ H; walls move at ∓V/2 [sqrt(p/ρ)]
  double top_fy = 0;           // y force of the free disks on the top wall, last evaluation [p D̄]
  double drag = 0;             // preparation only: viscous drag c on the top wall [sqrt(ρ p)]
  double max_gap = 0;          // the guard's bound on H: twice the gap at placement [D̄]

  int top_begin(const RunState& s) const { return s.n_free + s.n_bottom; }
  double gap() const { return top_y - bottom_y; }

  double wall_accel(const RunState& s) const { return (top_fy - p_target * s.L_x - drag * top_vy) / top_mass; }

  void set_wall_velocities(RunState& s) const {
    const int b0 = s.n_free, t0 = top_begin(s), t1 = s.n_total();
    for (int a = b0; a < t0; ++a) { s.vx[a] = -0.5 * V; s.vy[a] = 0; }
    for (int a = t0; a < t1; ++a) { s.vx[a] = 0.5 * V; s.vy[a] = top_vy; }
  }

  // The drive of a scene whose walls were placed as `p` says: compression at p = 1 with a drag.
  static RoughWalls for_scene(const Scene& sc, const RunState& s, const Placement& p) {
    RoughWalls w;
    w.inertial_number = 0;
    w.p_target = 1.0;
    w.bottom_y = p.wall_bottom_y;
    w.top_y = p.wall_top_y;
    w.top_mass = sc.drive.wall_mass * p.wall_top_disk_mass;
    w.drag = 1.0 * s.L_x / 0.2;  // terminal speed 0.2 sqrt(p/ρ) under p·L_x (preparation only)
    // a gap beyond twice the placement's, the loosest state of a run, is a wall flown off
    w.max_gap = 2 * (p.wall_top_y - p.wall_bottom_y);
    return w;
  }

  // Preparation: after every step, the window's sums of the forces on the top and the bottom
  // wall over p L_x; prepared when both window means are within `tol` of 1.
  void preparation_sample(const RunState& s, double& a, double& b) const {
    double fb = 0;
    for (int k = s.n_free; k < s.n_free + s.n_bottom; ++k) fb -= s.fy[k];
    a += top_fy / s.L_x;
    b += fb / s.L_x;
  }
  bool prepared(const RunState&, double a_mean, double b_mean, double tol) const {
    return std::abs(a_mean - 1) < tol && std::abs(b_mean - 1) < tol;
  }
  const char* preparation_target() const { return "wall force p L_x"; }
  double preparation_reached(const RunState&, double a_mean) const { return a_mean; }

  // The start of shear at inertial number I: no more drag, the walls at ∓V/2 with V = I H, the
  // free disks given the affine profile between them.
  void begin_shear(RunState& s, double I) {
    drag = 0;
    inertial_number = I;
    const double H = top_y - bottom_y;
    V = I * H;
    s.gammadot = I;
    for (int a = 0; a < s.n_free; ++a) s.vx[a] += -0.5 * V + V * (s.y[a] - bottom_y) / H;
  }

  void begin_step(RunState& s, double) {
    const double H = top_y - bottom_y;
    V = inertial_number * H;
    s.gammadot = inertial_number;
  }
  void after_half_kick(RunState& s, double dt) {
    top_vy += 0.5 * dt * wall_accel(s);
    set_wall_velocities(s);
  }
  void after_drift(RunState& s, double dt, double r_cut) {
    top_y += top_vy * dt;
    s.affine_budget += std::abs(s.gammadot) * dt * r_cut;
  }
  // Predicted V_y(t+dt) of the top wall for the dashpots (velocity Verlet with the old force).
  void predict(const RunState& s, double dt, std::vector<double>&, std::vector<double>& vpy) const {
    const double v = top_vy + 0.5 * dt * wall_accel(s);
    for (int a = top_begin(s); a < s.n_total(); ++a) vpy[a] = v;
  }
  void end_step(RunState& s, double dt) {
    double F = 0;
    for (int a = top_begin(s); a < s.n_total(); ++a) F += s.fy[a];
    top_fy = F;
    top_vy += 0.5 * dt * wall_accel(s);
    set_wall_velocities(s);
  }
  void wrap(RunState& s) const {
    for (int a = 0; a < s.n_total(); ++a) {
      s.x[a] -= s.L_x * std::floor(s.x[a] / s.L_x);
      if (s.x[a] >= s.L_x) s.x[a] -= s.L_x;
    }
  }
  // The guard's part of the drive: every free disk strictly between the walls' disk centres,
  // the gap at most max_gap (divergence.hpp). Throws DivergenceError.
  void check(const RunState& s) const { check_walls(s, bottom_y, top_y, top_vy, max_gap); }
  AffineFlow flow(const RunState&) const {
    const double H = top_y - bottom_y;
    const double b = V / H;
    return {-0.5 * V - b * bottom_y, b};
  }
  ImageGeometry geometry(const RunState& s) const { return {s.L_x, 0.0, 0.0, false}; }
  Region region(const RunState& s) const {
    const double H = top_y - bottom_y;
    return {s.L_x * H, flow(s), bottom_y, H};
  }
};

static_assert(Drive<RoughWalls>);

}  // namespace gouge::dem
