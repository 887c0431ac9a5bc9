#pragma once
// The arithmetic of one listed pair (branch vector across the images, overlap, normal and
// mid-step tangent, relative velocities, contact onset inside the step), written once for every
// back-end of the force loop (force/force_loop.hpp) and handed to the contact law (a HOOMD-style
// evaluator, contact/contact_law.hpp). Time levels of velocity Verlet: integrate/velocity_verlet.hpp.
// Units: D̄ = ρ = p = 1 (docs/units.md).
#include <cmath>
#include <cstddef>

#include "gouge/dem/boundary/drive.hpp"
#include "gouge/dem/contact/contact_law.hpp"

namespace gouge::dem {
// (1 + ε)^(−1/2) by its binomial series to ε³ (the mid-step tangent's norm, where ε ~ dt|g|/r
// is ~10⁻⁶ in dense flow): its coefficients decrease, so for |ε| ≤ inv_sqrt1p_series_max the
// remainder is below 35/128 ε⁴/(1 − |ε|) < 0.28 ε⁴ ≤ 2.8·10⁻¹³; the force loop takes the exact
// square root beyond (tests/unit/dem_pair_kernel.cpp).
inline constexpr double inv_sqrt1p_series_max = 1e-3;
inline double inv_sqrt1p_series(double eps) { return 1.0 + eps * (-0.5 + eps * (0.375 - 0.3125 * eps)); }

// nearbyint(t) for |t| < 2^51 in the default rounding mode, inline (std::nearbyint is a libm
// call without SSE4.1, and the call made the pair loop spill its registers). Exact: adding and
// subtracting 1.5·2^52 rounds t to an integer in round-to-nearest-even, like nearbyint; the
// library is built without -ffast-math, so the compiler keeps both operations.
inline double round_to_integer(double t) {
  constexpr double magic = 6755399441055744.0;  // 1.5 · 2^52
  return (t + magic) - magic;
}

// What the pair arithmetic reads, as raw pointers taken once per evaluation.
struct PairInputs {
  const double* __restrict x;
  const double* __restrict y;
  const double* __restrict vx;
  const double* __restrict vy;
  const double* __restrict om;
  const double* __restrict wr;  // ω r of each disk at t + dt/2 (frictional laws)
  const double* __restrict rad;
  const double* __restrict vpx;
  const double* __restrict vpy;
  const signed char* __restrict img;
  const double* __restrict eta;
  double* __restrict xi;  // tangential springs (frictional laws), updated in place
  double L_x, inv_L_x, L_y, off, shear_v, dt, hdt;
};

// One listed pair's arithmetic, written once for the vectorised loop and the sampling loop.
// Branch-free: a pair that does not touch gets touching = false, zero force and a released
// spring; every quantity of a touching pair is computed by exactly the operations of the
// scalar form (the selects only discard lanes), so the result does not depend on the SIMD
// width.
struct PairResult {
  bool touching, sliding;
  bool rare;  // Vector form only: a touching pair it did not finish (onset, fast pair)
  double dx, dy, nx, ny, gx, gy, Fx, Fy, f_n, f_t, g_t, u_n;
};

template <ContactLaw Contact, Drive DriveT>
struct PairKernel {
  static constexpr bool frictional = Contact::has_tangential_history;
  static constexpr bool damped = Contact::has_damping;

  Contact law;

  // Vector = false (the scalar loop): a pair that does not touch returns at once, and the two
  // rare cases are evaluated in place — contact onset inside the step, and a fast pair whose
  // mid-step norm needs the exact square root. Vector = true: no branches; it evaluates every
  // pair as if neither rare case applied and flags those where one does (`rare`), for the
  // caller to redo with the scalar form, so both forms give the same bits for every pair.
  template <bool Vector>
  [[gnu::always_inline]] PairResult evaluate(const PairInputs& in, std::size_t k, int i, int j,
                                             bool need_un) const {
    PairResult p{};
    double sg = 0;
    if constexpr (DriveT::periodic_y) sg = in.img[k];
    double dx = in.x[i] - in.x[j] - sg * in.off;
    dx -= in.L_x * round_to_integer(dx * in.inv_L_x);
    const double dy = in.y[i] - in.y[j] - sg * in.L_y;
    const double r2 = dx * dx + dy * dy;
    const double R = in.rad[i] + in.rad[j];
    p.touching = r2 < R * R;
    if constexpr (!Vector) {
      if (!p.touching) {
        if constexpr (frictional) in.xi[k] = 0;  // contact lost: the spring is released
        return p;
      }
    }
    const double r = std::sqrt(p.touching ? r2 : R * R);
    const double inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r;
    PairState ps;
    ps.h = R - r;
    if (damped || need_un) ps.u_n = (in.vpx[i] - in.vpx[j] - sg * in.shear_v) * nx + (in.vpy[i] - in.vpy[j]) * ny;
    if constexpr (damped) ps.eta_n = in.eta[k];
    const double gx = in.vx[i] - in.vx[j] - sg * in.shear_v, gy = in.vy[i] - in.vy[j];
    [[maybe_unused]] bool rare = false;
    if constexpr (frictional || damped) {
      // branch vector at t: r(t+dt) − dt·v(t+dt/2), exactly what the drift produced
      const double px = dx - in.dt * gx, py = dy - in.dt * gy;
      const double rp2 = px * px + py * py;
      if constexpr (Vector) {
        rare = rp2 >= R * R;  // the surfaces touched during this step
      } else if (rp2 >= R * R) {
        const double rp = std::sqrt(rp2);
        const double theta = (rp - R) / (rp - r);
        ps.in_contact = 1.0 - theta;
        ps.dashpot_weight = 1.5 - theta;
      }
    }
    if constexpr (frictional) {
      // unit tangent at t + dt/2 from the branch vector m = d − (dt/2) g there; g × m = g × d,
      // and |m|⁻¹ = r⁻¹ (1 + ε)^(−1/2), ε = (dt/2)((dt/2)|g|² − 2 d·g)/r² (inv_sqrt1p_series)
      const double dg = dx * gx + dy * gy, g2 = gx * gx + gy * gy;
      const double eps = in.hdt * (in.hdt * g2 - 2 * dg) * (inv_r * inv_r);
      double inv_m = inv_r * inv_sqrt1p_series(eps);
      if constexpr (Vector) {
        rare = rare | (std::abs(eps) > inv_sqrt1p_series_max);
      } else if (std::abs(eps) > inv_sqrt1p_series_max) {
        const double mx = dx - in.hdt * gx, my = dy - in.hdt * gy;
        inv_m = 1.0 / std::sqrt(mx * mx + my * my);
      }
      ps.g_t = (gy * dx - gx * dy) * inv_m - (in.wr[i] + in.wr[j]);
    }
    if constexpr (Vector) p.rare = p.touching & rare;
    double xi_k = 0;
    if constexpr (frictional) xi_k = in.xi[k];
    [[maybe_unused]] const double xi_before = xi_k;
    const ContactForce cf = law(ps, xi_k);
    if constexpr (frictional) {
      // contact lost: the spring is released; a rare pair keeps the spring before the step for
      // the scalar redo
      if constexpr (Vector) in.xi[k] = p.rare ? xi_before : p.touching ? xi_k : 0.0;
      else in.xi[k] = p.touching ? xi_k : 0.0;
    }
    p.sliding = cf.sliding;
    p.f_n = cf.f_n;
    p.f_t = cf.f_t;
    p.g_t = ps.g_t;
    p.u_n = ps.u_n;
    p.Fx = p.touching ? cf.f_n * nx - cf.f_t * ny : 0.0;
    p.Fy = p.touching ? cf.f_n * ny + cf.f_t * nx : 0.0;
    p.dx = dx;
    p.dy = dy;
    p.nx = nx;
    p.ny = ny;
    p.gx = gx;
    p.gy = gy;
    return p;
  }
};

}  // namespace gouge::dem
