#pragma once
// Lees–Edwards boundaries: periodic in x and y; the image at y + L_y is shifted in x by
// offset and moves at +γ̇ L_y (lab-frame velocities, plain Newton equations: the shear enters
// through the images only, like LAMMPS `fix deform … remap v`). The offset, the drive's state,
// advances by γ̇ L_y dt.
//
// Box control (runtime, once per step, never per contact):
//  - fixed:        L_x, L_y constant (control = volume, after compression to φ).
//  - barostat_y:   control = pressure. Berendsen-type relaxation of L_y,
//                    d ln L_y/dt = Δ (σ_yy − p) / (p τ_b),
//                  σ_yy the contact + kinetic stress of the previous step, τ_b = drive.barostat_tau.
//                  The factor Δ = p/k_n makes τ_b the pressure relaxation time of a packing whose
//                  modulus is k_n (real packings are softer by a factor ~0.3–1, so a little slower),
//                  and keeps the loop stable for any Δ while dt ≪ τ_b. y positions are rescaled
//                  affinely; |d ln L_y/dt| is capped at rate_max.
//  - compress_iso: preparation. Both sides rescaled with
//                    d ln L/dt = −rate_max · max(0, 1 − 2P/p) + Δ (P − p)/(p τ_b),
//                  P = (σ_xx + σ_yy)/2: fast while unjammed, then the slow relaxation term alone
//                  near the target pressure; or at −rate_max until the target φ is reached
//                  exactly (control = volume).
// Units: lengths D̄, γ̇ [sqrt(p/ρ)/D̄], τ_b [D̄ sqrt(ρ/p)], stresses [p].
#include <algorithm>
#include <cmath>
#include <vector>

#include "gouge/dem/boundary/drive.hpp"
#include "gouge/dem/scene.hpp"

namespace gouge::dem {

struct LeesEdwards {
  static constexpr bool periodic_y = true;
  static constexpr bool needs_virial = true;  // σ of a step: barostat, compression, samples
  enum class BoxControl { fixed, barostat_y, compress_iso };

  BoxControl control = BoxControl::fixed;
  double p_target = 1.0;       // [p]
  double phi_target = 0;       // compress_iso to φ (volume control) when > 0
  double tau_b = 1.0;          // [D̄ sqrt(ρ/p)]
  double delta = 1e-3;         // Δ = p/k_n
  double rate_max = 0.02;      // cap on |d ln L/dt| [sqrt(p/ρ)/D̄]
  double disk_area = 0;        // Σ π r² of the disks (for φ)
  // --- state (the drive's part of a checkpoint, saved with its bytes) ---
  double offset = 0;           // x shift of the image above (the box strain γ L_y mod L_x), in [0, L_x) [D̄]

  BoxControl shear_control = BoxControl::fixed;  // the control from the start of shear on

  // The drive of a scene: compression to p = 1 or to drive.phi, then shear at fixed volume or
  // under the barostat.
  static LeesEdwards for_scene(const Scene& sc, const RunState&, const Placement& p) {
    LeesEdwards le;
    le.control = BoxControl::compress_iso;
    le.shear_control = sc.drive.control == Control::volume ? BoxControl::fixed : BoxControl::barostat_y;
    le.p_target = 1.0;
    le.phi_target = sc.drive.control == Control::volume ? sc.drive.phi : 0.0;
    le.tau_b = sc.drive.barostat_tau;
    le.delta = sc.contact.delta;
    le.disk_area = p.free_area;
    return le;
  }

  // Preparation: after every step, the window's sum of the pressure (σ_xx + σ_yy)/2; prepared
  // at the target φ exactly (volume control), or with the window mean within `tol` of p.
  void preparation_sample(const RunState& s, double& a, double&) const { a += 0.5 * (s.sigma_xx_last + s.sigma_yy_last); }
  bool prepared(const RunState& s, double a_mean, double, double tol) const {
    if (phi_target > 0) return std::abs(disk_area / (s.L_x * s.L_y) / phi_target - 1) < 1e-12;
    return std::abs(a_mean - 1) < tol;
  }
  const char* preparation_target() const { return phi_target > 0 ? "packing fraction" : "pressure"; }
  double preparation_reached(const RunState& s, double a_mean) const {
    return phi_target > 0 ? disk_area / (s.L_x * s.L_y) : a_mean;
  }

  // The start of shear at γ̇ = I: the box control of the scene (fixed volume or the
  // barostat), the free disks given the affine profile across the box.
  void begin_shear(RunState& s, double I) {
    control = shear_control;
    s.gammadot = I;
    for (int a = 0; a < s.n_free; ++a) s.vx[a] += I * (s.y[a] - 0.5 * s.L_y);
  }

  void begin_step(RunState&, double) const {}
  void after_half_kick(RunState&, double) const {}
  void predict(const RunState&, double, std::vector<double>&, std::vector<double>&) const {}
  void end_step(RunState&, double) const {}
  void check(const RunState&) const {}  // the guard's part of the drive: nothing beyond the step's

  void after_drift(RunState& s, double dt, double r_cut) {
    offset += s.gammadot * s.L_y * dt;
    if (offset >= s.L_x) offset -= s.L_x;
    if (offset < 0) offset += s.L_x;
    s.affine_budget += std::abs(s.gammadot) * dt * r_cut;
    double rate_x = 0, rate_y = 0;  // d ln L/dt
    if (control == BoxControl::barostat_y) {
      rate_y = std::clamp(delta * (s.sigma_yy_last - p_target) / (p_target * tau_b), -rate_max, rate_max);
    } else if (control == BoxControl::compress_iso) {
      if (phi_target > 0) {
        const double phi = disk_area / (s.L_x * s.L_y);
        if (phi < phi_target) {
          // last step lands exactly on φ_target
          rate_x = rate_y = std::max(-rate_max, 0.5 * std::log(phi / phi_target) / dt);
        }
      } else {
        // Unjammed (P < p/2): compress at up to rate_max; near the target only the slow
        // relaxation term Δ(P − p)/(p τ_b) acts, so P settles in ~τ_b without overshoot.
        const double P = 0.5 * (s.sigma_xx_last + s.sigma_yy_last);
        const double fast = -rate_max * std::max(0.0, 1.0 - 2.0 * P / p_target);
        rate_x = rate_y = std::clamp(fast + delta * (P - p_target) / (p_target * tau_b), -rate_max, rate_max);
      }
    }
    if (rate_x != 0) scale(s, std::exp(rate_x * dt), true);
    if (rate_y != 0) scale(s, std::exp(rate_y * dt), false);
    s.affine_budget += (std::abs(rate_x) + std::abs(rate_y)) * dt * r_cut;
  }

  void scale(RunState& s, double f, bool along_x) {
    const int n = s.n_total();
    if (along_x) {
      for (int a = 0; a < n; ++a) s.x[a] *= f;
      s.L_x *= f;
      offset *= f;
    } else {
      for (int a = 0; a < n; ++a) s.y[a] *= f;
      s.L_y *= f;
    }
  }

  // Into [0, L_x) × [0, L_y); crossing y carries the image shift and velocity jump.
  void wrap(RunState& s) const {
    const int n = s.n_total();
    for (int a = 0; a < n; ++a) {
      const double k = std::floor(s.y[a] / s.L_y);
      if (k != 0) {
        s.y[a] -= k * s.L_y;
        s.x[a] -= k * offset;
        s.vx[a] -= k * s.gammadot * s.L_y;
      }
      s.x[a] -= s.L_x * std::floor(s.x[a] / s.L_x);
      if (s.x[a] >= s.L_x) s.x[a] -= s.L_x;  // round-off of a tiny negative x
      if (s.y[a] >= s.L_y) s.y[a] -= s.L_y;
    }
  }

  // the box control reads σ of every step (sigma_*_last); fixed boxes need it at samples only
  bool stress_feedback() const { return control != BoxControl::fixed; }

  AffineFlow flow(const RunState& s) const { return {-s.gammadot * 0.5 * s.L_y, s.gammadot}; }
  ImageGeometry geometry(const RunState& s) const { return {s.L_x, s.L_y, offset, true}; }
  Region region(const RunState& s) const { return {s.L_x * s.L_y, flow(s), 0.0, s.L_y}; }
};

static_assert(Drive<LeesEdwards>);

}  // namespace gouge::dem
