#pragma once
// One velocity-Verlet step of the disks, with the force loop written once for every contact
// law × drive (both template parameters, so the step has no branch for absent features and no
// virtual call or allocation). Time levels, for step t → t + dt:
//   1. v(t+dt/2) = v(t) + dt/2 F(t)/m,  ω likewise              (free disks; drive: walls)
//   2. r(t+dt)   = r(t) + dt v(t+dt/2)                          (all disks; drive moves the box)
//   3. rebuild the Verlet list if the displacement criterion fails
//   4. F(t+dt) from r(t+dt); dashpots use the predicted v(t+dt) ≈ v(t+dt/2) + dt/2 F(t)/m (error
//      O(dt²), so damping stays second order); the tangential spring increment uses the
//      half-step velocities in the mid-step frame (midpoint rule, exactly the relative motion
//      of the contact points that step 2 produced)
//   5. v(t+dt) = v(t+dt/2) + dt/2 F(t+dt)/m
// A sample step runs the same arithmetic plus accumulation into a ContactSample.
// Units: docs/design.md (D̄ = ρ = p = 1).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#if defined(GOUGE_HAVE_OPENMP)
#include <omp.h>
#endif

#include "gouge/dem/boundary/drive.hpp"
#include "gouge/dem/contact/contact_law.hpp"
#include "gouge/dem/contact/contact_parameters.hpp"
#include "gouge/dem/integrate/spin_barrier.hpp"
#include "gouge/dem/neighbors/verlet_list.hpp"
#include "gouge/dem/observe/contact_sample.hpp"
#include "gouge/dem/state.hpp"
#include "gouge/support/error.hpp"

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

struct StepTimers {
  double force = 0, neighbors = 0, integrate = 0;
};

template <ContactLaw Contact, Drive DriveT>
class Simulation {
 public:
  static constexpr bool frictional = Contact::has_tangential_history;
  static constexpr bool damped = Contact::has_damping;

  // zeta: damping ratio from contact.restitution (η_n per pair from it and the reduced mass).
  // threads > 1 needs a build with OpenMP (GOUGE_HAVE_OPENMP); the results are bit-identical
  // for every thread count (steps_threaded).
  Simulation(RunState& state, Contact law, DriveT drive, double zeta, double skin, int threads = 1)
      : s_(state), law_(law), drive_(drive), zeta_(zeta), skin_(skin), threads_(threads) {
#if !defined(GOUGE_HAVE_OPENMP)
    threads_ = 1;
#endif
    const double r_max = s_.radius.empty() ? 0.5 : *std::max_element(s_.radius.begin(), s_.radius.end());
    r_cut_ = 2 * r_max + skin_;
    const auto n = static_cast<std::size_t>(s_.n_total());
    if (s_.fx.size() != n) { s_.fx.assign(n, 0); s_.fy.assign(n, 0); s_.torque.assign(n, 0); }
    if (s_.disp_x.size() != n) { s_.disp_x.assign(n, 0); s_.disp_y.assign(n, 0); }
    const auto kin_blocks = static_cast<std::size_t>((s_.n_free + disk_block - 1) / disk_block);
    kin_x_.assign(kin_blocks, 0);
    kin_y_.assign(kin_blocks, 0);
    vpx_.assign(n, 0);
    vpy_.assign(n, 0);
    wr_.assign(n, 0);
  }

  RunState& state() { return s_; }
  const RunState& state() const { return s_; }
  DriveT& drive() { return drive_; }
  const Contact& law() const { return law_; }
  double dt() const { return law_.dt; }
  double r_cut() const { return r_cut_; }
  const StepTimers& timers() const { return timers_; }

  // Forces at the current positions (start of a run): list built, no time advance.
  void initialize() {
    rebuild();
    vpx_ = s_.vx;
    vpy_ = s_.vy;
    surface_speeds(0, s_.n_total());
    compute_forces<false>(nullptr);
    finish_virial();
  }

  template <bool Sample>
  void step(ContactSample* sample = nullptr) {
#if defined(GOUGE_HAVE_OPENMP)
    if (threads_ > 1) {
      steps_threaded<Sample>(1, sample, [] {});
      return;
    }
#endif
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    RunState& s = s_;
    const double dt = law_.dt;
    const int n_free = s.n_free, n = s.n_total();
    drive_.begin_step(s, dt);
    half_kick_range(0, n_free);
    drive_.after_half_kick(s, dt);
    const double max_d2 = drift_range(0, n, drive_.flow(s));
    drive_.after_drift(s, dt, r_cut_);
    const auto t1 = clock::now();
    if (s.rebuild_requested || 2 * std::sqrt(max_d2) + s.affine_budget >= skin_) rebuild();
    const auto t2 = clock::now();
    if constexpr (damped || Sample) {
      predict_range(0, n);
      drive_.predict(s, dt, vpy_);
    }
    surface_speeds(0, n);
    compute_forces<Sample>(sample);
    const auto t3 = clock::now();
    const AffineFlow u1 = drive_.flow(s);
    half_kick_range(0, n_free);
    double kxx = 0, kyy = 0;
    const bool stress = stress_wanted<Sample>();
    if (stress) {
      kinetic_blocks(0, n_free, u1);
      sum_in_order(kin_x_, kin_y_, kxx, kyy);
    }
    finish_step(stress, kxx, kyy);
    const auto t4 = clock::now();
    timers_.integrate += std::chrono::duration<double>((t1 - t0) + (t4 - t3)).count();
    timers_.neighbors += std::chrono::duration<double>(t2 - t1).count();
    timers_.force += std::chrono::duration<double>(t3 - t2).count();
  }

  // `count` plain steps: the same as calling step<false>() `count` times (bit-identical), but
  // with threads one parallel region serves all of them (docs/performance.md, "Threads").
  // on_step() runs after each step, on one thread, while the others wait: it may read the
  // state, not change it.
  template <class OnStep>
  void advance(std::int64_t count, OnStep&& on_step) {
#if defined(GOUGE_HAVE_OPENMP)
    if (threads_ > 1) {
      steps_threaded<false>(count, nullptr, on_step);
      return;
    }
#endif
    for (std::int64_t q = 0; q < count; ++q) {
      step<false>();
      on_step();
    }
  }
  void advance(std::int64_t count) {
    advance(count, [] {});
  }

#if defined(GOUGE_HAVE_OPENMP)
  // `count` steps with threads_ threads in one parallel region (a sample step: count = 1),
  // bit-identical to the serial step for any thread count (tests/unit/dem_threads.cpp):
  //  - element-wise phases on the thread's range of disks [split_[t], split_[t+1]) (exact in any
  //    split), the drive, the serial part of a list rebuild and the end of a step on thread 0;
  //  - the pairs of [pair_split_[t], pair_split_[t+1]) store their forces per pair; each disk
  //    then gathers its pairs' forces in pair order — the order in which the serial loop adds
  //    them (gather_range) — so no force is summed in another order;
  //  - the contact virial and the kinetic sums are sums of fixed blocks of pairs and of disks
  //    added in block order, in the serial step too;
  //  - a sample step's pairs run on thread 0 alone, by the serial sampling loop (rare steps).
  // The ranges follow the threads' measured speeds (adapt_split, after each call), so that a
  // core slowed by the host does not hold the other one back; the results do not depend on it.
  // Five SpinBarrier waits per step (two more in a rebuilding one). Timers: "force" also holds
  // the force gather and the second kick.
  template <bool Sample, class OnStep>
  void steps_threaded(std::int64_t count, ContactSample* sample, OnStep&& on_step) {
    using clock = std::chrono::steady_clock;
    RunState& s = s_;
    const double dt = law_.dt;
    const int n_free = s.n_free, T = threads_;
    threads_setup();
    SpinBarrier barrier(T);
    clock::time_point t0, t1, t2;  // thread 0's
    AffineFlow u, u1;              // written by thread 0, read by all after a barrier
    auto list_ready = [&] {        // thread 0, once the list is valid for this step
      t2 = clock::now();
      if constexpr (damped || Sample) drive_.predict(s, dt, vpy_);
      u1 = drive_.flow(s);
    };
    bool short_team = false;
#pragma omp parallel num_threads(T) proc_bind(spread)
    {
      const int t = omp_get_thread_num();
      // OpenMP may give fewer threads than asked (a nested region, a thread limit): the spin
      // barrier would wait for ever, so the steps run serially instead (the same bits)
      if (omp_get_num_threads() != T) {
        if (t == 0) short_team = true;
      } else {
        ThreadSlot& mine = slots_[t];
        mine.busy = 0;
        for (std::int64_t q = 0; q < count; ++q) {
          if (t == 0) {
            t0 = clock::now();
            drive_.begin_step(s, dt);
            drive_.after_half_kick(s, dt);  // drive-controlled disks only: independent of the free disks' kick
            u = drive_.flow(s);
          }
          barrier.arrive_and_wait();
          const int a0 = split_[t], a1 = split_[t + 1], f1 = std::min(a1, n_free);
          auto b0 = clock::now();
          half_kick_range(a0, f1);
          mine.max_d2 = drift_range(a0, a1, u);
          if constexpr (damped || Sample) predict_range(a0, a1);
          surface_speeds(a0, a1);  // ω(t+dt/2) is final (a re-sort in the rebuild permutes wr_ too)
          // F(t) stays until the pair phase: a rebuild's wrap may have to predict again
          auto b1 = clock::now();
          mine.busy += std::chrono::duration<double>(b1 - b0).count();
          barrier.arrive_and_wait();
          if (t == 0) {
            drive_.after_drift(s, dt, r_cut_);
            t1 = clock::now();
            double max_d2 = 0;
            for (int q2 = 0; q2 < T; ++q2) max_d2 = std::max(max_d2, slots_[q2].max_d2);
            need_rebuild_ = s.rebuild_requested || 2 * std::sqrt(max_d2) + s.affine_budget >= skin_;
            if (need_rebuild_) rebuild_begin(damped || Sample);
            else list_ready();
          }
          barrier.arrive_and_wait();
          if (need_rebuild_) {
            // candidate search split over the threads; concatenated in thread order it is the
            // serial search's output, so the list does not depend on the thread count
            candidates_of_rows(mine.cand, grid_, s.x, s.y, s.radius, drive_.geometry(s), skin_, s.n_free, a0, a1);
            barrier.arrive_and_wait();
            if (t == 0) {
              cand_.clear();
              for (int q2 = 0; q2 < T; ++q2) cand_.insert(cand_.end(), slots_[q2].cand.begin(), slots_[q2].cand.end());
              rebuild_end(cand_);
              threads_pairs_changed();
              list_ready();
            }
            barrier.arrive_and_wait();
          }
          b0 = clock::now();
          if constexpr (Sample) {
            if (t == 0) compute_forces<true>(sample);  // the serial sampling loop
          } else {
            store_pair_forces(pair_split_[t], pair_split_[t + 1]);
          }
          b1 = clock::now();
          mine.busy += std::chrono::duration<double>(b1 - b0).count();
          barrier.arrive_and_wait();
          b0 = clock::now();
          if constexpr (!Sample) gather_range(a0, a1);
          half_kick_range(a0, f1);
          if (stress_wanted<Sample>()) kinetic_blocks(a0, f1, u1);
          b1 = clock::now();
          mine.busy += std::chrono::duration<double>(b1 - b0).count();
          barrier.arrive_and_wait();
          if (t == 0) {
            const bool stress = stress_wanted<Sample>();
            double kxx = 0, kyy = 0;
            if (stress) {
              // the serial loop's block sums, in its order (a sample step has its own w_xx_, w_yy_)
              if constexpr (!Sample) sum_in_order(block_wx_, block_wy_, w_xx_, w_yy_);
              sum_in_order(kin_x_, kin_y_, kxx, kyy);
            }
            const auto t3 = clock::now();
            finish_step(stress, kxx, kyy);
            const auto t4 = clock::now();
            timers_.integrate += std::chrono::duration<double>((t1 - t0) + (t4 - t3)).count();
            timers_.neighbors += std::chrono::duration<double>(t2 - t1).count();
            timers_.force += std::chrono::duration<double>(t3 - t2).count();
            on_step();
          }
        }
      }
    }
    if (short_team) {
      threads_ = 1;
      for (std::int64_t q = 0; q < count; ++q) {
        step<Sample>(sample);
        on_step();
      }
      threads_ = T;
      return;
    }
    if (count >= adapt_min_steps) adapt_split();
  }
#endif

  // Spatial re-sorting: every `every`-th list rebuild (0: never, the default) the free disks are
  // permuted into cell order (rows of cells of side ≈ r_cut, row-major), so the disks a pair
  // loop touches lie close in memory. Deterministic (a stable counting sort of the state).
  // RunState::id records the original index; restore_order() undoes the permutation.
  void set_sort_every(int every) { sort_every_ = every; }
  std::int64_t sorts() const { return sorts_; }

  void rebuild() {
    rebuild_begin();
    candidates_of_rows(cand_, grid_, s_.x, s_.y, s_.radius, drive_.geometry(s_), skin_, s_.n_free, 0,
                       s_.n_total());
    rebuild_end(cand_);
  }

  // A rebuild in three parts, so that threads can share the candidate search (the middle):
  // wrap, re-sort when due and the cell list; then candidates_of_rows over ranges of disks;
  // then the list with its history from the candidates in (i, j) order.
  // `predicted`: the predicted velocities of this step exist already (threaded step); wrapping
  // a disk across the Lees–Edwards boundary shifts its v_x by γ̇ L_y, so its prediction is made
  // again from the shifted v_x and F(t), as the serial step (which wraps before it predicts)
  // makes it (tests/unit/dem_threads.cpp).
  void rebuild_begin(bool predicted = false) {
    const bool repredict = DriveT::periodic_y && predicted;
    if (repredict) wrap_vx_ = s_.vx;
    drive_.wrap(s_);
    if (repredict) {  // predict_range's arithmetic again, from the shifted v_x and F(t)
      const double hdt = 0.5 * law_.dt;
      for (int a = 0; a < s_.n_total(); ++a)
        if (s_.vx[a] != wrap_vx_[a]) vpx_[a] = s_.vx[a] + hdt * s_.fx[a] * s_.inv_mass[a];
    }
    if (sort_every_ > 0 && s_.rebuilds % sort_every_ == 0) sort_spatially();
    build_cells(grid_, s_.x, s_.y, s_.radius, drive_.geometry(s_), skin_);
  }

  void rebuild_end(const std::vector<Candidate>& cand) {
    const RunState& s = s_;
    auto eta_of = [this, &s](int i, int j) {
      if constexpr (!damped) return 0.0;
      const double m = 1.0 / (s.inv_mass[i] + s.inv_mass[j]);
      return eta_n_of(zeta_, law_.k_n, m);
    };
    BuildOptions opt;
    opt.skin = skin_;
    opt.frictional = frictional;
    opt.n_free = s_.n_free;
    attach_history(s_.pairs, cand, s_.n_total(), opt, eta_of);
    pairs_ready_ = false;
    std::fill(s_.disp_x.begin(), s_.disp_x.end(), 0.0);
    std::fill(s_.disp_y.begin(), s_.disp_y.end(), 0.0);
    s_.affine_budget = 0;
    s_.rebuild_requested = false;
    ++s_.rebuilds;
  }

  // NaN / runaway-overlap guard (outside the force loop, every few steps). Throws
  // NumericalError naming the step and the particle(s).
  void check_guard(double max_overlap_ratio = 0.2) const {
    const RunState& s = s_;
    for (int a = 0; a < s.n_total(); ++a)
      if (!std::isfinite(s.x[a]) || !std::isfinite(s.y[a]) || !std::isfinite(s.vx[a]) || !std::isfinite(s.vy[a]) ||
          !std::isfinite(s.omega[a]))
        throw NumericalError(fmt::format("step {}: particle {} has a non-finite position or velocity "
                                         "(x={}, y={}, vx={}, vy={}); dt too large or unstable drive?",
                                         s.step, s.id.empty() ? a : s.id[a], s.x[a], s.y[a], s.vx[a], s.vy[a]));
    const ImageGeometry g = drive_.geometry(s);
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      const int i = s.pairs.i[k], j = s.pairs.j[k];
      const auto [dx, dy] = branch_vector(s.pairs, k, s.x, s.y, g);
      const double R = s.radius[i] + s.radius[j];
      const double h = R - std::sqrt(dx * dx + dy * dy);
      if (h > max_overlap_ratio * R)
        throw NumericalError(fmt::format("step {}: runaway overlap h/(r_i+r_j) = {:.3g} > {} between particles "
                                         "{} and {}; dt too large, Δ too large, or the drive blew up",
                                         s.step, h / R, max_overlap_ratio, s.id.empty() ? i : s.id[i],
                                         s.id.empty() ? j : s.id[j]));
    }
  }

  // Contact virial Σ F_x d_x, Σ F_y d_y of the last evaluation (Lees–Edwards barostat).
  double virial_xx() const { return w_xx_; }
  double virial_yy() const { return w_yy_; }

  // Puts every disk back at its original index (RunState::id), with the pair list and its
  // springs re-indexed: the state then means what it would without re-sorting.
  void restore_order() {
    if (s_.id.empty()) return;
    std::vector<int> order(static_cast<std::size_t>(s_.n_total()));
    for (int a = 0; a < s_.n_total(); ++a) order[static_cast<std::size_t>(s_.id[a])] = a;
    permute(order);
    s_.id.clear();  // identity again
  }

 private:
  // ---- element-wise phases of a step on disks [a0, a1) (vectorisable, exact in any order) ----
  // v += dt/2 F/m, ω += dt/2 τ/I (free disks).
  void half_kick_range(int a0, int a1) {
    const double hdt = 0.5 * law_.dt;
    double* __restrict vx = s_.vx.data();
    double* __restrict vy = s_.vy.data();
    const double* __restrict fx = s_.fx.data();
    const double* __restrict fy = s_.fy.data();
    const double* __restrict im = s_.inv_mass.data();
    for (int a = a0; a < a1; ++a) {
      vx[a] += hdt * fx[a] * im[a];
      vy[a] += hdt * fy[a] * im[a];
    }
    if constexpr (frictional) {
      double* __restrict om = s_.omega.data();
      const double* __restrict tq = s_.torque.data();
      const double* __restrict ii = s_.inv_inertia.data();
      for (int a = a0; a < a1; ++a) om[a] += hdt * tq[a] * ii[a];
    }
  }

  // r += dt v; the non-affine displacement since the last rebuild; returns its largest square.
  double drift_range(int a0, int a1, const AffineFlow& u) {
    const double dt = law_.dt, hdt = 0.5 * dt;
    double* __restrict x = s_.x.data();
    double* __restrict y = s_.y.data();
    const double* __restrict vx = s_.vx.data();
    const double* __restrict vy = s_.vy.data();
    double* __restrict ddx = s_.disp_x.data();
    double* __restrict ddy = s_.disp_y.data();
    const double ua = u.a, ub = u.b;
    double max_d2 = 0;
#pragma omp simd reduction(max : max_d2)
    for (int a = a0; a < a1; ++a) {
      const double y_mid = y[a] + hdt * vy[a];
      x[a] += dt * vx[a];
      y[a] += dt * vy[a];
      ddx[a] += dt * (vx[a] - (ua + ub * y_mid));
      ddy[a] += dt * vy[a];
      const double d2 = ddx[a] * ddx[a] + ddy[a] * ddy[a];
      max_d2 = max_d2 < d2 ? d2 : max_d2;
    }
    return max_d2;
  }

  // predicted v(t+dt) ≈ v(t+dt/2) + dt/2 F(t)/m for the dashpots and the sampled u_N
  void predict_range(int a0, int a1) {
    const double hdt = 0.5 * law_.dt;
    const double* __restrict vx = s_.vx.data();
    const double* __restrict vy = s_.vy.data();
    const double* __restrict fx = s_.fx.data();
    const double* __restrict fy = s_.fy.data();
    const double* __restrict im = s_.inv_mass.data();
    double* __restrict px = vpx_.data();
    double* __restrict py = vpy_.data();
    for (int a = a0; a < a1; ++a) {
      px[a] = vx[a] + hdt * fx[a] * im[a];
      py[a] = vy[a] + hdt * fy[a] * im[a];
    }
  }

  // F = the constant body force (or 0), τ = 0 on disks [a0, a1): the start of the pair sums
  void clear_forces_range(int a0, int a1) {
    RunState& s = s_;
    for (int a = a0; a < a1; ++a) {  // + 0.0: a body force of −0 starts the sums at +0 (gather_range)
      s.fx[a] = s.fx_ext.empty() ? 0.0 : s.fx_ext[a] + 0.0;
      s.fy[a] = s.fy_ext.empty() ? 0.0 : s.fy_ext[a] + 0.0;
    }
    if constexpr (frictional) std::fill(s.torque.begin() + a0, s.torque.begin() + a1, 0.0);
  }

  // surface speeds ω r, once per disk instead of once per pair side (frictional laws)
  void surface_speeds(int a0, int a1) {
    if constexpr (frictional)
      for (int a = a0; a < a1; ++a) wr_[a] = s_.omega[a] * s_.radius[a];
  }

  // Kinetic stress sums Σ m (v_x − u(y))², Σ m v_y² of free disks [a0, a1), a0 a multiple of
  // disk_block: one partial sum per block of disk_block disks (kin_x_[b], kin_y_[b]); the total
  // is their sum in block order (sum_in_order), whichever thread computed each block.
  void kinetic_blocks(int a0, int a1, const AffineFlow& u1) {
    const double* __restrict vx = s_.vx.data();
    const double* __restrict vy = s_.vy.data();
    const double* __restrict y = s_.y.data();
    const double* __restrict m = s_.mass.data();
    for (int b0 = a0; b0 < a1; b0 += disk_block) {
      const int b1 = std::min(a1, b0 + disk_block);
      double sx = 0, sy = 0;
      for (int a = b0; a < b1; ++a) {
        const double wx = vx[a] - u1(y[a]);
        sx += m[a] * wx * wx;
        sy += m[a] * vy[a] * vy[a];
      }
      kin_x_[static_cast<std::size_t>(b0 / disk_block)] = sx;
      kin_y_[static_cast<std::size_t>(b0 / disk_block)] = sy;
    }
  }

  // sx = Σ x[b], sy = Σ y[b] in index order, from 0 (two chains in one loop: half the latency)
  static void sum_in_order(const std::vector<double>& x, const std::vector<double>& y, double& sx, double& sy) {
    double a = 0, b = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      a += x[k];
      b += y[k];
    }
    sx = a;
    sy = b;
  }

  // The stress of the step (sigma_*_last) is summed only where something reads it: the box
  // control (barostat, compression) on every step, else sample steps only.
  template <bool Sample>
  bool stress_wanted() const {
    if constexpr (!DriveT::needs_virial) return false;
    else return Sample || drive_.stress_feedback();
  }

  void finish_step(bool stress, double kxx, double kyy) {
    RunState& s = s_;
    const double dt = law_.dt;
    drive_.end_step(s, dt);
    if (stress) {
      const double A = drive_.area(s);
      s.sigma_xx_last = (w_xx_ + kxx) / A;
      s.sigma_yy_last = (w_yy_ + kyy) / A;
    }
    ++s.step;
    s.time += dt;
    s.strain += s.gammadot * dt;
  }

  // Cell order of the free disks (walls keep their indices at the end).
  void sort_spatially() {
    const int n = s_.n_free;
    if (n < 2) return;
    const ImageGeometry g = drive_.geometry(s_);
    double y0 = 0, y1 = g.L_y;
    if (!g.periodic_y) {
      const auto [mn, mx] = std::minmax_element(s_.y.begin(), s_.y.begin() + n);
      y0 = *mn;
      y1 = *mx + 1e-9 * (1.0 + std::abs(*mx));
    }
    const int ncx = std::max(1, static_cast<int>(g.L_x / r_cut_));
    const int ncy = std::max(1, static_cast<int>((y1 - y0) / r_cut_));
    const double wx = g.L_x / ncx, wy = (y1 - y0) / ncy;
    sort_key_.resize(static_cast<std::size_t>(n));
    sort_count_.assign(static_cast<std::size_t>(ncx) * ncy + 1, 0);
    for (int a = 0; a < n; ++a) {
      const int cx = std::clamp(static_cast<int>(s_.x[a] / wx), 0, ncx - 1);
      const int cy = std::clamp(static_cast<int>((s_.y[a] - y0) / wy), 0, ncy - 1);
      sort_key_[a] = cy * ncx + cx;
      ++sort_count_[static_cast<std::size_t>(sort_key_[a]) + 1];
    }
    for (std::size_t c = 1; c < sort_count_.size(); ++c) sort_count_[c] += sort_count_[c - 1];
    std::vector<int> order(static_cast<std::size_t>(s_.n_total()));
    for (int a = 0; a < n; ++a) order[static_cast<std::size_t>(sort_count_[sort_key_[a]]++)] = a;
    for (int a = n; a < s_.n_total(); ++a) order[a] = a;
    permute(order);
    ++sorts_;
  }

  // Disk order[k] moves to index k; the pair list (with ξ) is re-indexed and re-sorted by
  // (i, j), so the next build carries the springs as usual.
  void permute(const std::vector<int>& order) {
    RunState& s = s_;
    const int N = s.n_total();
    if (s.id.empty()) {
      s.id.resize(static_cast<std::size_t>(N));
      for (int a = 0; a < N; ++a) s.id[a] = a;
    }
    auto apply = [&](auto& v) {
      if (v.size() != static_cast<std::size_t>(N)) return;
      using T = typename std::decay_t<decltype(v)>::value_type;
      auto& tmp = [&]() -> std::vector<T>& {
        if constexpr (std::is_same_v<T, int>) return perm_int_; else return perm_tmp_;
      }();
      tmp.resize(v.size());
      for (int k = 0; k < N; ++k) tmp[k] = v[order[k]];
      v.swap(tmp);
    };
    apply(s.x); apply(s.y); apply(s.vx); apply(s.vy); apply(s.omega);
    apply(s.fx); apply(s.fy); apply(s.torque); apply(s.radius); apply(s.mass);
    apply(s.inv_mass); apply(s.inv_inertia); apply(s.fx_ext); apply(s.fy_ext);
    apply(s.disp_x); apply(s.disp_y); apply(vpx_); apply(vpy_); apply(wr_); apply(s.id);
    // re-index the pairs: inv[old] = new
    std::vector<int>& inv = perm_inv_;
    inv.resize(static_cast<std::size_t>(N));
    for (int k = 0; k < N; ++k) inv[order[k]] = k;
    VerletList& L = s.pairs;
    const std::size_t np = L.size();
    const bool fr = L.xi.size() == np;
    struct Old { int i, j; signed char img; double eta, xi; };
    std::vector<Old> tmp(np);
    for (std::size_t k = 0; k < np; ++k) {
      int a = inv[L.i[k]], b = inv[L.j[k]];
      signed char img = L.image[k];
      if (a > b) { std::swap(a, b); img = static_cast<signed char>(-img); }
      tmp[k] = {a, b, img, L.eta_n.empty() ? 0.0 : L.eta_n[k], fr ? L.xi[k] : 0.0};
    }
    std::sort(tmp.begin(), tmp.end(), [](const Old& p, const Old& q) { return p.i != q.i ? p.i < q.i : p.j < q.j; });
    L.first.assign(static_cast<std::size_t>(N) + 1, 0);
    for (std::size_t k = 0; k < np; ++k) {
      L.i[k] = tmp[k].i;
      L.j[k] = tmp[k].j;
      L.image[k] = tmp[k].img;
      if (!L.eta_n.empty()) L.eta_n[k] = tmp[k].eta;
      if (fr) L.xi[k] = tmp[k].xi;
      ++L.first[static_cast<std::size_t>(tmp[k].i) + 1];
    }
    for (int a = 0; a < N; ++a) L.first[a + 1] += L.first[a];
    pairs_ready_ = false;
  }

  void finish_virial() {
    if constexpr (DriveT::needs_virial) {
      const double A = drive_.area(s_);
      double kxx = 0, kyy = 0;
      const AffineFlow u = drive_.flow(s_);
      for (int a = 0; a < s_.n_free; ++a) {
        const double wx = s_.vx[a] - u(s_.y[a]);
        kxx += s_.mass[a] * wx * wx;
        kyy += s_.mass[a] * s_.vy[a] * s_.vy[a];
      }
      s_.sigma_xx_last = (w_xx_ + kxx) / A;
      s_.sigma_yy_last = (w_yy_ + kyy) / A;
    }
  }

  // Forces at the current positions by the serial loop (the start of a run; the threaded step
  // gives the same bits).
  template <bool Sample>
  void compute_forces(ContactSample* cs) {
    RunState& s = s_;
    double wxx = 0, wyy = 0;
    clear_forces_range(0, s.n_total());
    accumulate_range<Sample>(0, s.pairs.size(), s.fx.data(), s.fy.data(), s.torque.data(), wxx, wyy, cs);
    w_xx_ = wxx;
    w_yy_ = wyy;
    if constexpr (Sample) {
      cs->w_xx = wxx;
      cs->w_yy = wyy;
    }
  }

#if defined(GOUGE_HAVE_OPENMP)
  // ---- threads (threads_ > 1): the ranges, the per-pair forces and their gather ----
  void threads_setup() {
    const auto T = static_cast<std::size_t>(threads_);
    if (slots_.size() != T) {
      slots_.assign(T, ThreadSlot{});
      share_.assign(T, 1.0 / static_cast<double>(T));
      split_.assign(T + 1, 0);
      set_split();
    }
    if (!pairs_ready_) threads_pairs_changed();
  }

  // Disk ranges from the threads' shares: boundaries at multiples of disk_block (the kinetic
  // sums' blocks), so every block lies in one thread's range.
  void set_split() {
    const int T = threads_, n = s_.n_total();
    double cum = 0;
    split_[0] = 0;
    for (int t = 1; t < T; ++t) {
      cum += share_[t - 1];
      const int m = static_cast<int>(std::lround(cum * n / disk_block)) * disk_block;
      split_[t] = std::clamp(m, split_[t - 1], n);
    }
    split_[T] = n;
    set_pair_split();
  }

  // Pair ranges: the pairs of each thread's disks (pairs are sorted by i), boundaries rounded
  // down to multiples of pair_block (the virial's blocks).
  void set_pair_split() {
    const int T = threads_;
    const std::size_t np = s_.pairs.size();
    pair_split_.assign(static_cast<std::size_t>(T) + 1, 0);
    for (int t = 1; t < T; ++t) {
      const auto k = static_cast<std::size_t>(s_.pairs.first[static_cast<std::size_t>(split_[t])]);
      pair_split_[t] = std::max(pair_split_[t - 1], std::min(np, k / pair_block * pair_block));
    }
    pair_split_[T] = np;
  }

  // After the pair list changed (rebuild, re-sort): sizes of the per-pair arrays, the pair ranges
  // and each disk's incidence list (its pairs in ascending order with the sign of its role, by a
  // counting sort) for gather_range.
  void threads_pairs_changed() {
    const VerletList& L = s_.pairs;
    const std::size_t np = L.size(), n = static_cast<std::size_t>(s_.n_total());
    pf_x_.resize(np);
    pf_y_.resize(np);
    pf_t_.resize(np);
    block_wx_.resize((np + pair_block - 1) / pair_block);
    block_wy_.resize(block_wx_.size());
    // each disk's pairs in ascending order: those where it is j (all before its own), then its own
    inc_first_.assign(n + 1, 0);
    for (std::size_t k = 0; k < np; ++k) ++inc_first_[static_cast<std::size_t>(L.j[k]) + 1];
    for (std::size_t a = 0; a < n; ++a)
      inc_first_[a + 1] += inc_first_[a] + (L.first[a + 1] - L.first[a]);
    inc_pair_.resize(2 * np);
    inc_sign_.resize(2 * np);
    inc_fill_.assign(inc_first_.begin(), inc_first_.end() - 1);
    for (std::size_t k = 0; k < np; ++k) {  // ascending k: the j entries of a disk in order,
      const auto i = static_cast<std::size_t>(L.i[k]), j = static_cast<std::size_t>(L.j[k]);
      const int mj = inc_fill_[j]++;      // and all of them before its own (k ≥ first[j])
      inc_pair_[mj] = static_cast<int>(k);
      inc_sign_[mj] = -1.0;
      const int mi = inc_first_[i + 1] - (L.first[i + 1] - static_cast<int>(k));
      inc_pair_[mi] = static_cast<int>(k);
      inc_sign_[mi] = 1.0;
    }
    set_pair_split();
    pairs_ready_ = true;
  }

  // Pairs [k0, k1) (k0 a multiple of pair_block): force and f_t per pair into pf_* (+0 for a pair
  // that does not touch), the virial's block sums into block_w*_ — the values the serial loop
  // adds, in its order, nothing added to the disks yet.
  void store_pair_forces(std::size_t k0, std::size_t k1) {
    const PairInputs in = pair_inputs();
    const int* __restrict pi = s_.pairs.i.data();
    const int* __restrict pj = s_.pairs.j.data();
    alignas(64) double bWx[pair_block], bWy[pair_block];
    alignas(64) int bTouch[pair_block];
    for (std::size_t kb = k0; kb < k1; kb += pair_block) {
      const std::size_t nb = std::min(pair_block, k1 - kb);
      double* __restrict bFx = pf_x_.data() + kb;
      double* __restrict bFy = pf_y_.data() + kb;
      double* __restrict bFt = pf_t_.data() + kb;
      block_forces(in, pi, pj, kb, nb, bFx, bFy, bFt, bWx, bWy, bTouch);
      if constexpr (DriveT::needs_virial) {
        double bwx = 0, bwy = 0;  // non-touching pairs add ±0: the serial block sums' bits
        for (std::size_t q = 0; q < nb; ++q) {
          bwx += bWx[q];
          bwy += bWy[q];
        }
        block_wx_[kb / pair_block] = bwx;
        block_wy_[kb / pair_block] = bwy;
      }
    }
  }

  // F, τ of disks [a0, a1) += their pairs' forces in ascending pair order: first the pairs where
  // the disk is j (all have i < a, so they come first in the (i, j)-sorted list), then its own
  // pairs (as i). That is the order, and these are the operations, of the serial loop, so the
  // sums are bit-identical to it. The serial loop skips pairs that do not touch; here they add
  // their stored +0, which changes no sum: x + (±0) = x for x ≠ 0, and a sum that starts at a
  // cleared +0 (clear_forces_range) is never −0. Branch-free (a branch on touching mispredicts).
  void gather_range(int a0, int a1) {
    RunState& s = s_;
    const int* __restrict inc = inc_first_.data();
    const int* __restrict pk = inc_pair_.data();
    const double* __restrict sg = inc_sign_.data();
    const double* __restrict Fx = pf_x_.data();
    const double* __restrict Fy = pf_y_.data();
    const double* __restrict Ft = pf_t_.data();
    const double* __restrict rad = s.radius.data();
    double* __restrict fx = s.fx.data();
    double* __restrict fy = s.fy.data();
    double* __restrict tq = s.torque.data();
    const double* ext_x = s.fx_ext.empty() ? nullptr : s.fx_ext.data();
    const double* ext_y = s.fy_ext.empty() ? nullptr : s.fy_ext.data();
    for (int a = a0; a < a1; ++a) {
      double sx = ext_x ? ext_x[a] + 0.0 : 0.0, sy = ext_y ? ext_y[a] + 0.0 : 0.0, st = 0;  // as clear_forces_range
      const double ra = rad[a];
      for (int m = inc[a]; m < inc[a + 1]; ++m) {
        const int k = pk[m];
        sx += sg[m] * Fx[k];  // (−1)·F is exact: sx + (−F) is sx − F, bit for bit
        sy += sg[m] * Fy[k];
        if constexpr (frictional) st -= ra * Ft[k];
      }
      fx[a] = sx;
      fy[a] = sy;
      if constexpr (frictional) tq[a] = st;
    }
  }

  // Shares of the next call from this call's busy time of each thread (work ∝ share): half-way
  // to the shares that would have made them equal, each kept ≥ 0.2/T.
  void adapt_split() {
    const int T = threads_;
    double sum = 0;
    std::vector<double>& speed = speed_;
    speed.assign(static_cast<std::size_t>(T), 0.0);
    for (int t = 0; t < T; ++t) {
      if (!(slots_[t].busy > 0)) return;
      speed[t] = share_[t] / slots_[t].busy;
      sum += speed[t];
    }
    double total = 0;
    for (int t = 0; t < T; ++t) {
      share_[t] = std::max(0.2 / T, 0.5 * share_[t] + 0.5 * speed[t] / sum);
      total += share_[t];
    }
    for (int t = 0; t < T; ++t) share_[t] /= total;
    set_split();
  }
#endif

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

  PairInputs pair_inputs() {
    RunState& s = s_;
    PairInputs in{s.x.data(), s.y.data(), s.vx.data(), s.vy.data(), s.omega.data(), wr_.data(), s.radius.data(),
                  vpx_.data(), vpy_.data(), s.pairs.image.data(), s.pairs.eta_n.data(),
                  frictional ? s.pairs.xi.data() : nullptr,
                  s.L_x, 1.0 / s.L_x, 0, 0, 0, law_.dt, 0.5 * law_.dt};
    if constexpr (DriveT::periodic_y) {
      in.L_y = s.L_y;
      in.off = s.le_offset;
      in.shear_v = s.gammadot * s.L_y;
    }
    return in;
  }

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

  // Vector = false (the scalar loop): a pair that does not touch returns at once, and the two
  // rare cases are evaluated in place — contact onset inside the step, and a fast pair whose
  // mid-step norm needs the exact square root. Vector = true: no branches; it evaluates every
  // pair as if neither rare case applied and flags those where one does (`rare`), for the
  // caller to redo with the scalar form, so both forms give the same bits for every pair.
  template <bool Vector>
  [[gnu::always_inline]] PairResult pair_force(const PairInputs& in, std::size_t k, int i, int j,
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
    const ContactForce cf = law_(ps, xi_k);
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

  // The force loop over pairs [k0, k1), accumulating into fx, fy, tq (the state's arrays, or a
  // thread's buffer).
  // Plain steps on targets with vector gathers (AVX2, AVX-512: GOUGE_NATIVE builds on such
  // CPUs): blocks of pairs, the arithmetic vectorised over a block (gathers of the disk data,
  // branch-free), the per-pair forces then added to the disks in pair order by a scalar loop —
  // the same sums in the same order as the scalar loop, so the trajectory is bit-identical
  // (docs/performance.md). Otherwise, and on sample steps, one scalar loop (sample steps also
  // accumulate the observables there).
  static constexpr std::size_t pair_block = 64;  // pairs per block (vector loop, virial sums)
  static constexpr int disk_block = 64;          // disks per block of the kinetic sums
#if defined(__AVX2__)
  static constexpr bool vector_pair_loop = true;
#else
  static constexpr bool vector_pair_loop = false;  // SSE2 has no gathers: the blocked loop is slower
#endif
  template <bool Sample>
  void accumulate_range(std::size_t k0, std::size_t k1, double* __restrict fx, double* __restrict fy,
                        double* __restrict tq, double& wxx, double& wyy, ContactSample* cs) {
    RunState& s = s_;
    const PairInputs in = pair_inputs();
    const int* __restrict pi = s.pairs.i.data();
    const int* __restrict pj = s.pairs.j.data();
    const double* __restrict rad = s.radius.data();
    double lwxx = 0, lwyy = 0;  // local: kept in registers
    if constexpr (!Sample && vector_pair_loop) {
      alignas(64) double bFx[pair_block], bFy[pair_block], bFt[pair_block], bWx[pair_block], bWy[pair_block];
      alignas(64) int bTouch[pair_block], touching[pair_block];
      for (std::size_t kb = k0; kb < k1; kb += pair_block) {
        const std::size_t nb = std::min(pair_block, k1 - kb);
        block_forces(in, pi, pj, kb, nb, bFx, bFy, bFt, bWx, bWy, bTouch);
        // the touching pairs of the block, in order (branch-free compaction), then their sums
        int n_touch = 0;
        for (std::size_t q = 0; q < nb; ++q) {
          touching[n_touch] = static_cast<int>(q);
          n_touch += bTouch[q];
        }
        double bwx = 0, bwy = 0;  // the virial: block sums, added in block order
        for (int t = 0; t < n_touch; ++t) {
          const std::size_t q = static_cast<std::size_t>(touching[t]);
          const int i = pi[kb + q], j = pj[kb + q];
          fx[i] += bFx[q];
          fy[i] += bFy[q];
          fx[j] -= bFx[q];
          fy[j] -= bFy[q];
          if constexpr (frictional) {
            tq[i] -= rad[i] * bFt[q];
            tq[j] -= rad[j] * bFt[q];
          }
          if constexpr (DriveT::needs_virial) {
            bwx += bWx[q];
            bwy += bWy[q];
          }
        }
        lwxx += bwx;
        lwyy += bwy;
      }
    } else {
      [[maybe_unused]] const int n_free = s.n_free;
      double bwx = 0, bwy = 0;  // the virial's block sums, as in the vector loop
      for (std::size_t k = k0; k < k1; ++k) {
        if (k % pair_block == 0 && k != k0) {
          lwxx += bwx;
          lwyy += bwy;
          bwx = bwy = 0;
        }
        const int i = pi[k], j = pj[k];
        const PairResult p = pair_force<false>(in, k, i, j, Sample);
        if (!p.touching) continue;
        fx[i] += p.Fx;
        fy[i] += p.Fy;
        fx[j] -= p.Fx;
        fy[j] -= p.Fy;
        if constexpr (frictional) {
          tq[i] -= rad[i] * p.f_t;
          tq[j] -= rad[j] * p.f_t;
        }
        if constexpr (DriveT::needs_virial || Sample) {
          bwx += p.Fx * p.dx;
          bwy += p.Fy * p.dy;
        }
        if constexpr (Sample) {
        ContactSample& c = *cs;
        c.w_xy += p.Fx * p.dy;
        c.w_yx += p.Fy * p.dx;
        // a contact carries a force, f_N > 0; an overlap whose f_N the dashpot clipped to 0
        // is not one (observe/contact_sample.hpp, docs/dem.md)
        if (!(p.f_n > 0)) {
          ++c.n_clipped;
          continue;
        }
        ++c.n_contacts;
        if (p.sliding) ++c.n_sliding;
        if (j >= n_free) continue;  // free–wall: counted in the _all conventions only
        ++c.n_free_free;
        if (p.sliding) ++c.n_sliding_free_free;
        if (c.want_sliding_velocity && p.sliding) {
          double gt = p.g_t;
          if constexpr (!frictional) gt = (-p.gx * p.ny + p.gy * p.nx) - (in.om[i] * rad[i] + in.om[j] * rad[j]);
          c.slip_sum += std::abs(gt);
          c.slip2_sum += gt * gt;
          ++c.n_slip;
        }
        if (c.want_noise) c.m_un2_sum += p.u_n * p.u_n / (s.inv_mass[i] + s.inv_mass[j]);
        if constexpr (frictional)
          if (c.want_pdf && !p.sliding) c.pdf->add(p.f_n - std::abs(p.f_t) / c.mu_p);  // p D̄ = 1
        }
      }
      lwxx += bwx;
      lwyy += bwy;
    }
    wxx += lwxx;
    wyy += lwyy;
  }

  // The pairs [kb, kb + nb) of one block: each pair's force, f_t (0 unless touching), virial
  // terms F_x d_x, F_y d_y and touching flag. With vector gathers: the kernel vectorised over the
  // block, the rare pairs (contact onset, fast pairs) redone by the scalar form from the spring
  // before the step; otherwise the scalar form pair by pair. Same values either way.
  [[gnu::always_inline]] void block_forces(const PairInputs& in, const int* __restrict pi, const int* __restrict pj,
                                           std::size_t kb, std::size_t nb, double* __restrict bFx,
                                           double* __restrict bFy, double* __restrict bFt, double* __restrict bWx,
                                           double* __restrict bWy, int* __restrict bTouch) {
    auto scalar = [&](std::size_t q) {  // the scalar form of pair kb + q (not used in the simd loop)
      const std::size_t k = kb + q;
      const PairResult p = pair_force<false>(in, k, pi[k], pj[k], false);
      bFx[q] = p.Fx;
      bFy[q] = p.Fy;
      bFt[q] = p.touching ? p.f_t : 0.0;
      bWx[q] = p.Fx * p.dx;
      bWy[q] = p.Fy * p.dy;
      bTouch[q] = p.touching;
    };
    if constexpr (vector_pair_loop) {
      alignas(64) int bRare[pair_block];
      int n_rare = 0;
      // the stores are written out here and again in `scalar` on purpose: with a lambda shared
      // with this loop g++ 12 no longer vectorises it (13.5 against 25–32·10⁶ p-steps/s)
#pragma omp simd reduction(+ : n_rare)
      for (std::size_t q = 0; q < nb; ++q) {
        const std::size_t k = kb + q;
        const PairResult p = pair_force<true>(in, k, pi[k], pj[k], false);
        bFx[q] = p.Fx;
        bFy[q] = p.Fy;
        bFt[q] = p.touching ? p.f_t : 0.0;
        bWx[q] = p.Fx * p.dx;
        bWy[q] = p.Fy * p.dy;
        bRare[q] = p.rare;
        bTouch[q] = p.touching;
        n_rare += p.rare;
      }
      if (n_rare == 0) return;
      for (std::size_t q = 0; q < nb; ++q)
        if (bRare[q]) scalar(q);  // a rare pair touches: its flag stays
    } else {
      for (std::size_t q = 0; q < nb; ++q) scalar(q);
    }
  }

  RunState& s_;
  Contact law_;
  DriveT drive_;
  double zeta_, skin_, r_cut_ = 0;
  std::vector<double> vpx_, vpy_;  // predicted v(t+dt) (dashpots, sampled u_N): scratch of one step
  std::vector<double> wr_;         // ω r per disk (frictional laws): scratch of one evaluation
  double w_xx_ = 0, w_yy_ = 0;     // scratch of one evaluation
  StepTimers timers_;
  int sort_every_ = 0;             // spatial re-sort every this many rebuilds (0: never)
  std::int64_t sorts_ = 0;
  std::vector<int> sort_key_, sort_count_, perm_int_, perm_inv_;
  std::vector<double> perm_tmp_;
  int threads_ = 1;                // OpenMP threads of the force loop (1: serial)
  std::vector<double> kin_x_, kin_y_;  // kinetic sums per block of disk_block free disks: scratch
  // What one thread writes during a step, on cache lines of its own: a line shared by two
  // threads' writes moves between the cores at each write (≈ 240 ns here).
  struct alignas(64) ThreadSlot {
    double max_d2 = 0;            // largest squared displacement since the rebuild, of its disks
    double busy = 0;              // seconds of work in the current call (adapt_split)
    std::vector<Candidate> cand;  // its rows' candidates in a rebuild
  };
  std::vector<ThreadSlot> slots_;              // one per thread (threads > 1)
  std::vector<double> share_, speed_;          // fraction of the disks of each thread; scratch
  std::vector<int> split_;                     // thread t's disks: [split_[t], split_[t+1])
  std::vector<std::size_t> pair_split_;        // thread t's pairs: [pair_split_[t], pair_split_[t+1])
  static constexpr std::int64_t adapt_min_steps = 20;  // calls this long adapt the shares
  bool pairs_ready_ = false;                   // per-pair arrays and incidence match the list
  std::vector<double> pf_x_, pf_y_, pf_t_;     // per-pair F_x, F_y, f_t of the current evaluation
  std::vector<double> block_wx_, block_wy_;    // virial sums per block of pair_block pairs
  std::vector<int> inc_first_, inc_pair_, inc_fill_;  // each disk's pairs, ascending (CSR)
  std::vector<double> inc_sign_;                      // +1 where the disk is i, −1 where j
  CellGrid grid_;                              // cell list of the current rebuild: scratch
  std::vector<Candidate> cand_;                // candidates of the current rebuild: scratch
  bool need_rebuild_ = false;                  // decided by one thread, read by all
  std::vector<double> wrap_vx_;                // v_x before a wrap (threaded rebuilds): scratch
};

}  // namespace gouge::dem
