#pragma once
// A vibrating bottom wall (docs/dem.md, "External noise", forcing.mode = "wall"): a decorator
// over the rough-walls drives, Vibrated<RoughWalls> and Vibrated<StressWalls> (there the
// vibration starts with the stress schedule, begin_stress). Lees–Edwards has no wall: refused
// by the scene's validation.
//
// From the start of shear the bottom wall's disks move rigidly in y,
//   y_b(t) = y_b0 + A sin(ω t),   dy_b/dt = A ω cos(ω t),
// t counted from the start of shear (t_n = n·dt after n steps), y_b0 the wall's position at
// placement (preparation is not vibrated). Time levels within the velocity-Verlet step
// t_n → t_{n+1} (integrate/velocity_verlet.hpp):
//   after the first half kick  v_y = (y_b(t_{n+1}) − y_b(t_n))/dt   (the drift then moves the
//                              wall disks by the exact displacement of the step, and the
//                              tangential springs see that motion: A ω cos(ω t_{n+½}) up to
//                              O((ω dt)²));
//   after the drift            y = y_b(t_{n+1}) exactly (the drift's rounding undone);
//   predict (dashpots)         v_y(t_{n+1}) = A ω cos(ω t_{n+1});
//   end of step                v_y = A ω cos(ω t_{n+1}), the full-step velocity.
// The step count n is the drive's state (saved with its bytes in a checkpoint), so a resumed
// run computes the same sines: bit-identical.
//
// The base drive keeps y_b0 as its bottom_y: the gap H = y_top − y_b0 of V = I·H, of the
// imposed affine flow and of the measured region (H, I_wall, the profiles) is the gap to the
// wall's mean position, so the imposed shear rate does not oscillate with the wall. The guard
// (check) uses the wall's actual position y_b(t_n).
//
// Energy per grain: the kinetic energy of a free disk of the mean mass m̄ moving with the
// wall's velocity amplitude v_e = A ω, E_e = ½ m̄ (A ω)², and the paper's
// 𝒱 = sqrt(E_e/(½ k_n D̄²)) = A ω sqrt(m̄ Δ) (k_n = 1/Δ). The Lastakowski argument the paper
// cites says that only A ω matters (tested in docs/dem.md).
// Units: A [D̄], ω [sqrt(p/ρ)/D̄] (the inverse of the time unit D̄ sqrt(ρ/p)), A ω [sqrt(p/ρ)],
// E_e [p D̄²].
#include <cmath>
#include <cstdint>
#include <vector>

#include "gouge/dem/boundary/rough_walls.hpp"
#include "gouge/dem/divergence.hpp"
#include "gouge/dem/scene.hpp"

namespace gouge::dem {

struct WallVibration {
  double amplitude = 0;   // A [D̄]
  double omega = 0;       // ω [sqrt(p/ρ)/D̄]
  double y0 = 0;          // mean position y_b0 of the bottom wall's disk centres [D̄]
  std::int64_t steps = 0; // steps since the start of the vibration: t_n = steps·dt
  bool on = false;        // from the start of shear

  double position(std::int64_t n, double dt) const {
    return y0 + amplitude * std::sin(omega * (static_cast<double>(n) * dt));
  }
  double velocity(std::int64_t n, double dt) const {
    return amplitude * omega * std::cos(omega * (static_cast<double>(n) * dt));
  }
  // The wall's velocity over the step n → n + 1: its displacement over dt.
  double step_velocity(std::int64_t n, double dt) const { return (position(n + 1, dt) - position(n, dt)) / dt; }

  // v_e = A ω [sqrt(p/ρ)], E_e = ½ m̄ v_e² [p D̄²], 𝒱 = v_e sqrt(m̄ Δ).
  double velocity_amplitude() const { return amplitude * omega; }
  double energy_per_grain(double m_mean) const {
    const double v = velocity_amplitude();
    return 0.5 * m_mean * v * v;
  }
  double V(double m_mean, double delta) const { return velocity_amplitude() * std::sqrt(m_mean * delta); }
};

// A rough-walls drive whose bottom wall vibrates vertically: the base drive's protocol and
// state, plus the vibration.
template <class Base>
struct Vibrated : Base {
  WallVibration vibration;

  static Vibrated for_scene(const Scene& sc, const RunState& s, const Placement& p) {
    Vibrated v;
    static_cast<Base&>(v) = Base::for_scene(sc, s, p);
    v.vibration.amplitude = sc.forcing.amplitude;
    v.vibration.omega = sc.forcing.omega;
    return v;
  }

  int bottom_begin(const RunState& s) const { return s.n_free; }
  int bottom_end(const RunState& s) const { return s.n_free + s.n_bottom; }
  void set_bottom_vy(RunState& s, double v) const {
    for (int a = bottom_begin(s); a < bottom_end(s); ++a) s.vy[a] = v;
  }
  // The vibration's state is set here, when it starts, from the base drive's (which a resumed
  // run has read back from its checkpoint, the vibration's bytes with it).
  void start(RunState& s) {
    vibration.on = true;
    vibration.steps = 0;
    vibration.y0 = Base::bottom_y;
    // y_b(0) = y_b0: the disks are there already; their velocity at t = 0 is A ω
    set_bottom_vy(s, vibration.velocity(0, 0.0));
  }
  void begin_shear(RunState& s, double I) {
    Base::begin_shear(s, I);
    start(s);
  }
  // stress-controlled walls: the vibration starts with the stress schedule
  void begin_stress(RunState& s)
    requires requires(Base b) { b.begin_stress(s); }
  {
    Base::begin_stress(s);
    start(s);
  }
  void after_half_kick(RunState& s, double dt) {
    Base::after_half_kick(s, dt);
    if (vibration.on) set_bottom_vy(s, vibration.step_velocity(vibration.steps, dt));
  }
  void after_drift(RunState& s, double dt, double r_cut) {
    Base::after_drift(s, dt, r_cut);
    if (!vibration.on) return;
    const double y = vibration.position(vibration.steps + 1, dt);
    for (int a = bottom_begin(s); a < bottom_end(s); ++a) s.y[a] = y;
  }
  void predict(const RunState& s, double dt, std::vector<double>& vpx, std::vector<double>& vpy) const {
    Base::predict(s, dt, vpx, vpy);
    if (!vibration.on) return;
    const double v = vibration.velocity(vibration.steps + 1, dt);
    for (int a = bottom_begin(s); a < bottom_end(s); ++a) vpy[a] = v;
  }
  void end_step(RunState& s, double dt) {
    Base::end_step(s, dt);
    if (!vibration.on) return;
    ++vibration.steps;
    set_bottom_vy(s, vibration.velocity(vibration.steps, dt));
  }
  // The guard (divergence.hpp) with the bottom wall where it is now, y_b(t_n): every free disk
  // strictly between the walls' disk centres, the gap to it at most max_gap.
  void check(const RunState& s) const {
    const double y_now = s.n_bottom > 0 ? s.y[bottom_begin(s)] : Base::bottom_y;
    check_walls(s, y_now, Base::top_y, Base::top_vy, Base::max_gap);
  }
};

static_assert(Drive<Vibrated<RoughWalls>>);

}  // namespace gouge::dem
