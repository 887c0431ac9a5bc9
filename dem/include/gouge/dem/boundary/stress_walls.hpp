#pragma once
// Stress-controlled rough walls (issue 13; drive.mode = "stress-walls"): the rough walls of
// rough_walls.hpp, placed and prepared the same way (compression at p = 1 with the drag), whose
// top wall is then a rigid body free in x as well as in y, the bottom wall fixed:
//   M dV_x/dt = F_x(grains → top wall) + μ_app(t) p L_x
//   M dV_y/dt = F_y(grains → top wall) − p L_x
// (M as in rough_walls.hpp), integrated by velocity Verlet with the disks, μ_app at the time
// level of each half kick. The shear rate is an output: I = V_x/H with H the gap between the
// walls' disk centres (D̄ = ρ = p = 1 make γ̇ an inertial number). μ_app(t) follows the current
// phase of the schedule (src/shear.cpp, StressPhase): a ramp from mu_from towards mu_to at
// |dμ_app/dt| = mu_rate, clamped at mu_to, or a hold (mu_from = mu_to). Everything the schedule
// and the samples carry — its position, the wall's x velocity and travel, the wall loads summed
// since the last sample — is a member, so the drive is saved with its bytes and a resumed run
// is bit-identical (tests/system/dem_checkpoint.cpp).
// Units: forces [p D̄], M [ρ D̄²], velocities [sqrt(p/ρ)], times [D̄ sqrt(ρ/p)], mu_rate [1/time].
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gouge/dem/boundary/rough_walls.hpp"
#include "gouge/dem/observe/wall_stress.hpp"

namespace gouge::dem {

// A sample interval's means (StressWalls::take_interval).
struct StressInterval {
  double I = 0;          // wall travel over the interval / (H · its duration): the mean V_x/H
  double sigma_xy = 0;   // mean σ_xy_wall over its steps (observe/wall_stress.hpp) [p]
  double sigma_yy = 0;   // mean σ_yy_wall [p]
  double mu_wall() const { return sigma_xy / sigma_yy; }  // ratio of the means
};

// RoughWalls supplies the placement, the preparation, the top wall's y motion and the guard;
// the members hidden here are those where the top wall is free in x and the bottom one fixed.
struct StressWalls : RoughWalls {
  // --- state of the stress-controlled part (all trivially copyable: saved as the drive's bytes) ---
  bool x_free = false;          // false during preparation (walls at rest in x)
  double top_vx = 0;            // x velocity of the top wall [sqrt(p/ρ)]
  double top_fx = 0;            // x force of the free disks on the top wall, last evaluation [p D̄]
  double mu_from = 0, mu_to = 0, mu_rate = 0;  // the schedule phase: ramp mu_from → mu_to at mu_rate
  std::int64_t phase_steps = 0; // steps taken in the schedule phase (μ_app's time level)
  double t_start = 0;           // time the schedule started (begin_stress) [D̄ sqrt(ρ/p)]
  double travel = 0;            // x distance the top wall moved since begin_stress [D̄]
  // since the last take_interval
  double travel_mark = 0, time_mark = 0;
  double sum_xy = 0, sum_yy = 0;
  std::int64_t sum_steps = 0;
  bool runaway = false;         // the runaway guard ended the ramp up or the hold (src/shear.cpp)

  static StressWalls for_scene(const Scene& sc, const RunState& s, const Placement& p) {
    StressWalls w;
    static_cast<RoughWalls&>(w) = RoughWalls::for_scene(sc, s, p);
    return w;
  }

  // μ_app at step n of the schedule phase (dt: the run's step).
  double mu_at(std::int64_t n, double dt) const {
    if (mu_to >= mu_from) return std::min(mu_to, mu_from + mu_rate * dt * static_cast<double>(n));
    return std::max(mu_to, mu_from - mu_rate * dt * static_cast<double>(n));
  }
  double mu_app(double dt) const { return mu_at(phase_steps, dt); }
  // Steps of a ramp from `from` to `to` at `rate` (its last step reaches `to`).
  static std::int64_t ramp_steps(double from, double to, double rate, double dt) {
    return static_cast<std::int64_t>(std::ceil(std::abs(to - from) / (rate * dt)));
  }
  void set_schedule(double from, double to, double rate) {
    mu_from = from;
    mu_to = to;
    mu_rate = rate;
    phase_steps = 0;
  }
  double inertial_number_now() const { return top_vx / gap(); }  // V_x/H at the last step

  double accel_x(const RunState& s, double mu) const { return (top_fx + mu * p_target * s.L_x) / top_mass; }

  void set_wall_velocities(RunState& s) const {
    const int b0 = s.n_free, t0 = top_begin(s), t1 = s.n_total();
    for (int a = b0; a < t0; ++a) { s.vx[a] = 0; s.vy[a] = 0; }
    for (int a = t0; a < t1; ++a) { s.vx[a] = top_vx; s.vy[a] = top_vy; }
  }

  // The start of the schedule: no more drag, the top wall free in x from rest, μ_app = mu_from.
  void begin_stress(RunState& s) {
    drag = 0;
    x_free = true;
    top_vx = 0;
    V = 0;
    inertial_number = 0;
    s.gammadot = 0;
    t_start = s.time;
    travel = travel_mark = 0;
    time_mark = s.time;
    sum_xy = sum_yy = 0;
    sum_steps = 0;
  }

  // The interval since the last call: mean I from the wall's travel, mean wall stresses; then a
  // new interval starts.
  StressInterval take_interval(const RunState& s) {
    StressInterval r;
    const double dt_int = s.time - time_mark;
    r.I = dt_int > 0 ? (travel - travel_mark) / (gap() * dt_int) : 0.0;
    const double n = sum_steps > 0 ? static_cast<double>(sum_steps) : 1.0;
    r.sigma_xy = sum_xy / n;
    r.sigma_yy = sum_yy / n;
    travel_mark = travel;
    time_mark = s.time;
    sum_xy = sum_yy = 0;
    sum_steps = 0;
    return r;
  }

  void begin_step(RunState&, double) {}
  void after_half_kick(RunState& s, double dt) {
    top_vy += 0.5 * dt * wall_accel(s);
    if (x_free) top_vx += 0.5 * dt * accel_x(s, mu_at(phase_steps, dt));
    V = top_vx;  // relative wall speed (bottom at rest), at t + dt/2: what the wall disks drift with
    s.gammadot = top_vx / gap();
    set_wall_velocities(s);
  }
  void after_drift(RunState& s, double dt, double r_cut) {
    RoughWalls::after_drift(s, dt, r_cut);
    travel += top_vx * dt;
  }
  // Predicted V(t+dt) of the top wall for the dashpots (velocity Verlet with the old force).
  void predict(const RunState& s, double dt, std::vector<double>& vpx, std::vector<double>& vpy) const {
    const double vy = top_vy + 0.5 * dt * wall_accel(s);
    const double vx = x_free ? top_vx + 0.5 * dt * accel_x(s, mu_at(phase_steps, dt)) : top_vx;
    for (int a = top_begin(s); a < s.n_total(); ++a) {
      vpx[a] = vx;
      vpy[a] = vy;
    }
  }
  void end_step(RunState& s, double dt) {
    double Fx = 0, Fy = 0;
    for (int a = top_begin(s); a < s.n_total(); ++a) {
      Fx += s.fx[a];
      Fy += s.fy[a];
    }
    top_fx = Fx;
    top_fy = Fy;
    top_vy += 0.5 * dt * wall_accel(s);
    if (x_free) {
      ++phase_steps;
      top_vx += 0.5 * dt * accel_x(s, mu_at(phase_steps, dt));
      const WallLoad w = wall_stress(s);
      sum_xy += w.xy;
      sum_yy += w.yy;
      ++sum_steps;
    }
    set_wall_velocities(s);
  }
  // u_x(y) = V_x (y − y_bottom)/H: the bottom wall at rest, the top one at V_x.
  AffineFlow flow(const RunState&) const {
    const double b = top_vx / gap();
    return {-b * bottom_y, b};
  }
  Region region(const RunState& s) const {
    const double H = gap();
    return {s.L_x * H, flow(s), bottom_y, H};
  }
};

static_assert(Drive<StressWalls>);

}  // namespace gouge::dem
