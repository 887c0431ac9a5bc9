#pragma once
// Random bulk forcing: external vibration applied to every free disk (docs/dem.md, "External
// noise"), a decorator over any drive: Forced<RoughWalls>, Forced<LeesEdwards>, Forced<StressWalls>
// (there the forcing starts with the stress schedule, begin_stress).
//
// Each free disk a carries a body force F_a = (F_x, F_y) (RunState::fx_ext, fy_ext, which the
// force loop adds to the contact forces), each component an Ornstein–Uhlenbeck process of
// variance F0² and correlation time τ_f,
//   ⟨F_x(t) F_x(t + s)⟩ = F0² e^{−|s|/τ_f},
// advanced exactly once per step (F ← a F + F0 sqrt(1 − a²) N(0,1), a = e^{−dt/τ_f}) before the
// force evaluation at t + dt, so both half kicks of velocity Verlet see the force of their time
// level (the trapezoidal rule for ∫F dt: second order in dt). The mean over the free disks is
// subtracted after each update, so the forcing adds no net momentum (each component's variance
// is F0² (1 − 1/N)). Wall disks get no forcing.
//
// Its energy per grain: the kinetic energy a free disk of the mean mass m̄ gains over one
// correlation time, E_e = ½ m̄ v_e², v_e = F0 τ_f / m̄, and the paper's dimensionless amplitude
// 𝒱 = sqrt(E_e / (½ k_n D̄²)) = v_e sqrt(m̄ Δ) (k_n = 1/Δ). A scene gives 𝒱 and τ_f/t_c
// (forcing.V, forcing.correlation_time_over_tc); F0 = m̄ v_e / τ_f follows. E_e is the nominal
// scale of the forcing; the noise it makes in the packing is measured by R (observe/noise.hpp),
// which under forcing is the paper's R_tot = R + R_ext.
//
// The forcing starts with the shear (begin_shear), drawn from its stationary distribution;
// preparation is unforced. Its random numbers come from its own std::mt19937_64, seeded from
// particles.seed, drawn in disk-index order on one thread (the same bits for any thread count);
// the generator is part of the drive's bytes and so of the checkpoint, and the forces are part
// of RunState. The normal deviates come from Boost.Random's normal_distribution (a ziggurat
// sampler) rather than std::normal_distribution: libstdc++'s polar method costs about 2.4 times
// as much per draw, and the draws, not the force loop, set the cost of a forced step (docs/dem.md,
// "External noise"). A fresh distribution per step leaves no cached state between steps, so the
// generator alone is the forcing's random state.
// Units: F0 [p D̄], τ_f [D̄ sqrt(ρ/p)], v_e [sqrt(p/ρ)], E_e [p D̄²].
#include <cmath>
#include <cstdint>
#include <random>

#include <boost/random/normal_distribution.hpp>

#include "gouge/dem/boundary/drive.hpp"
#include "gouge/dem/contact/scene_contact.hpp"
#include "gouge/dem/scene.hpp"

namespace gouge::dem {

struct BulkForcing {
  double amplitude = 0;         // F0, rms of each component [p D̄]
  double correlation_time = 1;  // τ_f [D̄ sqrt(ρ/p)]
  bool on = false;              // from the start of shear
  std::mt19937_64 rng{0};

  // F0 for a dimensionless amplitude V at correlation time tau, mean disk mass m_mean, Δ.
  static double amplitude_for(double V, double tau, double m_mean, double delta) {
    const double v_e = V / std::sqrt(m_mean * delta);
    return m_mean * v_e / tau;
  }
  // v_e = F0 τ_f/m̄ [sqrt(p/ρ)], E_e = ½ m̄ v_e² [p D̄²] and 𝒱 = sqrt(E_e/(½ k_n D̄²)) = v_e sqrt(m̄ Δ).
  double velocity_scale(double m_mean) const { return amplitude * correlation_time / m_mean; }
  double energy_per_grain(double m_mean) const {
    const double v_e = velocity_scale(m_mean);
    return 0.5 * m_mean * v_e * v_e;
  }
  double V(double m_mean, double delta) const { return velocity_scale(m_mean) * std::sqrt(m_mean * delta); }

  // Switch on: stationary draws F0 N(0,1) for every free disk, mean removed.
  void start(RunState& s) {
    const auto n = static_cast<std::size_t>(s.n_total());
    s.fx_ext.assign(n, 0.0);
    s.fy_ext.assign(n, 0.0);
    on = true;
    boost::random::normal_distribution<double> normal;
    for (int a = 0; a < s.n_free; ++a) {
      s.fx_ext[a] = amplitude * normal(rng);
      s.fy_ext[a] = amplitude * normal(rng);
    }
    remove_mean(s);
  }

  // One step of the exact OU update, before the force evaluation at t + dt.
  void advance(RunState& s, double dt) {
    if (!on) return;
    const double a = std::exp(-dt / correlation_time);
    const double c = amplitude * std::sqrt(-std::expm1(-2 * dt / correlation_time));  // F0 sqrt(1 − a²)
    boost::random::normal_distribution<double> normal;
    for (int k = 0; k < s.n_free; ++k) {
      s.fx_ext[k] = a * s.fx_ext[k] + c * normal(rng);
      s.fy_ext[k] = a * s.fy_ext[k] + c * normal(rng);
    }
    remove_mean(s);
  }

 private:
  static void remove_mean(RunState& s) {
    if (s.n_free == 0) return;
    double mx = 0, my = 0;
    for (int k = 0; k < s.n_free; ++k) { mx += s.fx_ext[k]; my += s.fy_ext[k]; }
    mx /= s.n_free;
    my /= s.n_free;
    for (int k = 0; k < s.n_free; ++k) { s.fx_ext[k] -= mx; s.fy_ext[k] -= my; }
  }
};

// A drive with random bulk forcing: the base drive's protocol and state, plus the forcing.
template <class Base>
struct Forced : Base {
  BulkForcing forcing;

  static Forced for_scene(const Scene& sc, const RunState& s, const Placement& p) {
    Forced f;
    static_cast<Base&>(f) = Base::for_scene(sc, s, p);
    const double m_small = smallest_free_disk_mass(s);
    const double t_c = scene_contact(sc.contact, m_small).t_c;  // the run's t_c, either contact law
    f.forcing.correlation_time = sc.forcing.correlation_time_over_tc * t_c;
    f.forcing.amplitude =
        BulkForcing::amplitude_for(sc.forcing.V, f.forcing.correlation_time, mean_free_disk_mass(s), sc.contact.delta);
    // its own stream: the placement's seed, mixed so that it is not the placement's sequence
    f.forcing.rng.seed(sc.particles.seed ^ 0x9E3779B97F4A7C15ULL);
    return f;
  }
  void begin_shear(RunState& s, double I) {
    Base::begin_shear(s, I);
    forcing.start(s);
  }
  // stress-controlled walls: the forcing starts with the stress schedule
  void begin_stress(RunState& s)
    requires requires(Base b) { b.begin_stress(s); }
  {
    Base::begin_stress(s);
    forcing.start(s);
  }
  void begin_step(RunState& s, double dt) {
    Base::begin_step(s, dt);
    forcing.advance(s, dt);
  }
};

}  // namespace gouge::dem
