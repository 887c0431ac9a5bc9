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
// Units: DESIGN.md (D̄ = ρ = p = 1).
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
  // threads > 1 needs a build with OpenMP (GOUGE_HAVE_OPENMP); results are deterministic for a
  // given thread count, not identical across counts (summation order of the pair forces).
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
      steps_threaded<Sample>(1, sample);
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
    if constexpr (DriveT::needs_virial) kinetic_range(0, n_free, u1, kxx, kyy);
    finish_step(kxx, kyy);
    const auto t4 = clock::now();
    timers_.integrate += std::chrono::duration<double>((t1 - t0) + (t4 - t3)).count();
    timers_.neighbors += std::chrono::duration<double>(t2 - t1).count();
    timers_.force += std::chrono::duration<double>(t3 - t2).count();
  }

  // `count` plain steps: the same as calling step<false>() `count` times (bit-identical), but
  // with threads one parallel region serves all of them (docs/performance.md, "Threads").
  void advance(std::int64_t count) {
#if defined(GOUGE_HAVE_OPENMP)
    if (threads_ > 1) {
      steps_threaded<false>(count, nullptr);
      return;
    }
#endif
    for (std::int64_t q = 0; q < count; ++q) step<false>();
  }

#if defined(GOUGE_HAVE_OPENMP)
  // `count` steps with threads_ threads in one parallel region (a sample step: count = 1).
  // Every element-wise phase runs on the thread's fixed range of disks (the kick, drift and
  // predictor of a disk need only its own data, so they run without a barrier in between); the
  // drive, the serial part of a list rebuild and the end of a step on thread 0; the pair list
  // split as in compute_forces. Five SpinBarrier waits per step (six more in a rebuilding one).
  // Deterministic for a given thread count. Timers: "force" also holds the force reduction and
  // the second kick.
  template <bool Sample>
  void steps_threaded(std::int64_t count, ContactSample* sample) {
    using clock = std::chrono::steady_clock;
    RunState& s = s_;
    const double dt = law_.dt;
    const int n_free = s.n_free, n = s.n_total(), T = threads_;
    threads_begin<Sample>(sample);
    SpinBarrier barrier(T);
    clock::time_point t0, t1, t2;  // thread 0's
    AffineFlow u, u1;              // written by thread 0, read by all after a barrier
#pragma omp parallel num_threads(T) proc_bind(spread)
    {
      const int t = omp_get_thread_num();
      ThreadSlot& mine = slots_[t];
      const auto [a0, a1] = thread_rows(t, n);
      const int f1 = std::min(a1, n_free);
      for (std::int64_t q = 0; q < count; ++q) {
        if (t == 0) {
          t0 = clock::now();
          drive_.begin_step(s, dt);
          drive_.after_half_kick(s, dt);  // drive-controlled disks only: independent of the free disks' kick
          u = drive_.flow(s);
        }
        barrier.arrive_and_wait();
        half_kick_range(a0, f1);
        mine.max_d2 = drift_range(a0, a1, u);
        if constexpr (damped || Sample) predict_range(a0, a1);
        clear_forces_range(a0, a1);  // F(t) of these disks is no longer needed
        surface_speeds(a0, a1);      // ω(t+dt/2) is final (a re-sort in the rebuild permutes wr_ too)
        barrier.arrive_and_wait();
        if (t == 0) {
          drive_.after_drift(s, dt, r_cut_);
          t1 = clock::now();
          double max_d2 = 0;
          for (int q2 = 0; q2 < T; ++q2) max_d2 = std::max(max_d2, slots_[q2].max_d2);
          need_rebuild_ = s.rebuild_requested || 2 * std::sqrt(max_d2) + s.affine_budget >= skin_;
          if (need_rebuild_) {
            rebuild_begin(damped || Sample);
          } else {
            t2 = clock::now();
            if constexpr (damped || Sample) drive_.predict(s, dt, vpy_);
            u1 = drive_.flow(s);
          }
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
            t2 = clock::now();
            if constexpr (damped || Sample) drive_.predict(s, dt, vpy_);
            u1 = drive_.flow(s);
          }
          barrier.arrive_and_wait();
        }
        thread_forces<Sample>(t);
        barrier.arrive_and_wait();
        thread_reduce(a0, a1);
        half_kick_range(a0, f1);
        if constexpr (DriveT::needs_virial) {
          double kx = 0, ky = 0;
          kinetic_range(a0, f1, u1, kx, ky);
          mine.kxx = kx;
          mine.kyy = ky;
        }
        barrier.arrive_and_wait();
        if (t == 0) {
          double wxx = 0, wyy = 0;
          threads_end<Sample>(sample, wxx, wyy);
          w_xx_ = wxx;
          w_yy_ = wyy;
          if constexpr (Sample) {
            sample->w_xx = wxx;
            sample->w_yy = wyy;
          }
          double kxx = 0, kyy = 0;
          for (int q2 = 0; q2 < T; ++q2) {
            kxx += slots_[q2].kxx;
            kyy += slots_[q2].kyy;
          }
          const auto t3 = clock::now();
          finish_step(kxx, kyy);
          const auto t4 = clock::now();
          timers_.integrate += std::chrono::duration<double>((t1 - t0) + (t4 - t3)).count();
          timers_.neighbors += std::chrono::duration<double>(t2 - t1).count();
          timers_.force += std::chrono::duration<double>(t3 - t2).count();
        }
      }
    }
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
  // a disk across the Lees–Edwards boundary shifts its v_x by γ̇ L_y, and its prediction by the
  // same (tests/unit/dem_threads.cpp).
  void rebuild_begin(bool predicted = false) {
    const bool shift_prediction = DriveT::periodic_y && predicted;
    if (shift_prediction) wrap_vx_ = s_.vx;
    drive_.wrap(s_);
    if (shift_prediction)
      for (int a = 0; a < s_.n_total(); ++a) vpx_[a] += s_.vx[a] - wrap_vx_[a];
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
    for (int a = a0; a < a1; ++a) {
      s.fx[a] = s.fx_ext.empty() ? 0.0 : s.fx_ext[a];
      s.fy[a] = s.fy_ext.empty() ? 0.0 : s.fy_ext[a];
    }
    if constexpr (frictional) std::fill(s.torque.begin() + a0, s.torque.begin() + a1, 0.0);
  }

  // surface speeds ω r, once per disk instead of once per pair side (frictional laws)
  void surface_speeds(int a0, int a1) {
    if constexpr (frictional)
      for (int a = a0; a < a1; ++a) wr_[a] = s_.omega[a] * s_.radius[a];
  }

  // kinetic stress sums Σ m (v_x − u(y))², Σ m v_y² of free disks [a0, a1)
  void kinetic_range(int a0, int a1, const AffineFlow& u1, double& kxx, double& kyy) const {
    const double* __restrict vx = s_.vx.data();
    const double* __restrict vy = s_.vy.data();
    const double* __restrict y = s_.y.data();
    const double* __restrict m = s_.mass.data();
    double sx = kxx, sy = kyy;
    for (int a = a0; a < a1; ++a) {
      const double wx = vx[a] - u1(y[a]);
      sx += m[a] * wx * wx;
      sy += m[a] * vy[a] * vy[a];
    }
    kxx = sx;
    kyy = sy;
  }

  void finish_step(double kxx, double kyy) {
    RunState& s = s_;
    const double dt = law_.dt;
    drive_.end_step(s, dt);
    if constexpr (DriveT::needs_virial) {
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

  template <bool Sample>
  void compute_forces(ContactSample* cs) {
    RunState& s = s_;
    const std::size_t np = s.pairs.size();
    const std::size_t n = static_cast<std::size_t>(s.n_total());
    double wxx = 0, wyy = 0;
    clear_forces_range(0, static_cast<int>(n));
    if (threads_ <= 1) {
      accumulate_range<Sample>(0, np, s.fx.data(), s.fy.data(), s.torque.data(), wxx, wyy, cs);
    } else {
#if defined(GOUGE_HAVE_OPENMP)
      threads_begin<Sample>(cs);
#pragma omp parallel num_threads(threads_) proc_bind(spread)
      {
        const int t = omp_get_thread_num();
        thread_forces<Sample>(t);
#pragma omp barrier
        const auto [a0, a1] = thread_rows(t, static_cast<int>(n));
        thread_reduce(a0, a1);
      }
      threads_end<Sample>(cs, wxx, wyy);
#endif
    }
    w_xx_ = wxx;
    w_yy_ = wyy;
    if constexpr (Sample) {
      cs->w_xx = wxx;
      cs->w_yy = wyy;
    }
  }

  // ---- threads (threads_ > 1): deterministic for a given thread count: a fixed static split
  // of the pair list, a force buffer for each thread but the first and a sample accumulator per
  // thread, reduced in thread order; element-wise loops split into fixed contiguous ranges.
  std::pair<int, int> thread_rows(int t, int n) const {
    const auto T = static_cast<std::int64_t>(threads_);
    return {static_cast<int>(n * t / T), static_cast<int>(n * (t + 1) / T)};
  }

  template <bool Sample>
  void threads_begin(ContactSample* cs) {
    const int T = threads_;
    const std::size_t n = static_cast<std::size_t>(s_.n_total());
    if (buf_.size() != static_cast<std::size_t>(T) * 3 * n) buf_.assign(static_cast<std::size_t>(T) * 3 * n, 0.0);
    slots_.resize(static_cast<std::size_t>(T));
    for (ThreadSlot& slot : slots_) slot.max_d2 = slot.kxx = slot.kyy = slot.wxx = slot.wyy = 0, slot.lo = 0;
    if constexpr (Sample) {
      for (ThreadSlot& slot : slots_) {
        slot.cs = *cs;
        slot.cs.reset();
        slot.pdf = cs->pdf ? *cs->pdf : LogHistogram{};
        slot.pdf.counts.assign(slot.pdf.counts.size(), 0);
        slot.pdf.below = slot.pdf.above = slot.pdf.total = 0;
        slot.cs.pdf = cs->pdf ? &slot.pdf : nullptr;
      }
    }
  }

  // Thread t's share of the pair list (inside a parallel region): thread 0 adds straight into
  // the state's force arrays (cleared before), thread t ≥ 1 into its own buffer. Pairs are
  // (i, j > i) sorted by i, so thread t writes only to disks ≥ the first i of its share
  // (ThreadSlot::lo); thread_reduce adds only that part of each buffer.
  template <bool Sample>
  void thread_forces(int t) {
    const int T = threads_;
    const std::size_t n = static_cast<std::size_t>(s_.n_total()), np = s_.pairs.size();
    const std::size_t k0 = np * static_cast<std::size_t>(t) / T, k1 = np * static_cast<std::size_t>(t + 1) / T;
    ThreadSlot& mine = slots_[t];
    mine.lo = k0 < np ? s_.pairs.i[k0] : static_cast<int>(n);
    double* bx = t == 0 ? s_.fx.data() : buf_.data() + static_cast<std::size_t>(t) * 3 * n;  // buffers: cleared by thread_reduce
    double* by = t == 0 ? s_.fy.data() : bx + n;
    double* bt = t == 0 ? s_.torque.data() : by + n;
    double twxx = 0, twyy = 0;
    accumulate_range<Sample>(k0, k1, bx, by, bt, twxx, twyy, Sample ? &mine.cs : nullptr);
    mine.wxx = twxx;
    mine.wyy = twyy;
  }

  // F of disks [a0, a1) += the buffers of threads 1, 2, … in thread order, over the part each
  // thread wrote; the entries read are cleared for the next evaluation.
  void thread_reduce(int a0, int a1) {
    RunState& s = s_;
    const int T = threads_;
    const std::size_t n = static_cast<std::size_t>(s.n_total());
    double* __restrict fx = s.fx.data();
    double* __restrict fy = s.fy.data();
    double* __restrict tq = s.torque.data();
    for (int q = 1; q < T; ++q) {
      double* __restrict b = buf_.data() + static_cast<std::size_t>(q) * 3 * n;
      for (int a = std::max(a0, slots_[q].lo); a < a1; ++a) {
        fx[a] += b[a];
        fy[a] += b[n + a];
        if constexpr (frictional) tq[a] += b[2 * n + a];
        b[a] = b[n + a] = b[2 * n + a] = 0;
      }
    }
  }

  template <bool Sample>
  void threads_end(ContactSample* cs, double& wxx, double& wyy) {
    const int T = threads_;
    for (int t = 0; t < T; ++t) {
      wxx += slots_[t].wxx;
      wyy += slots_[t].wyy;
    }
    if constexpr (Sample) {
      for (int t = 0; t < T; ++t) {
        const ContactSample& c = slots_[t].cs;
        const LogHistogram& h = slots_[t].pdf;
        cs->w_xy += c.w_xy;
        cs->w_yx += c.w_yx;
        cs->n_contacts += c.n_contacts;
        cs->n_sliding += c.n_sliding;
        cs->z_sum += c.z_sum;
        cs->slip_sum += c.slip_sum;
        cs->slip2_sum += c.slip2_sum;
        cs->n_slip += c.n_slip;
        cs->m_un2_sum += c.m_un2_sum;
        if (cs->pdf) {
          for (std::size_t b = 0; b < cs->pdf->counts.size(); ++b) cs->pdf->counts[b] += h.counts[b];
          cs->pdf->below += h.below;
          cs->pdf->above += h.above;
          cs->pdf->total += h.total;
        }
      }
    }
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
      constexpr std::size_t B = 64;
      alignas(64) double bFx[B], bFy[B], bFt[B], bWx[B], bWy[B];
      alignas(64) int bRare[B], bTouch[B], touching[B];
      for (std::size_t kb = k0; kb < k1; kb += B) {
        const std::size_t nb = std::min(B, k1 - kb);
        int n_rare = 0;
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
        if (n_rare > 0) {  // onsets and fast pairs: the scalar form, from the spring before the step
          for (std::size_t q = 0; q < nb; ++q) {
            if (!bRare[q]) continue;
            const std::size_t k = kb + q;
            const PairResult p = pair_force<false>(in, k, pi[k], pj[k], false);
            bFx[q] = p.Fx;
            bFy[q] = p.Fy;
            bFt[q] = p.f_t;
            bWx[q] = p.Fx * p.dx;
            bWy[q] = p.Fy * p.dy;
          }
        }
        // the touching pairs of the block, in order (branch-free compaction), then their sums
        int n_touch = 0;
        for (std::size_t q = 0; q < nb; ++q) {
          touching[n_touch] = static_cast<int>(q);
          n_touch += bTouch[q];
        }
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
            lwxx += bWx[q];
            lwyy += bWy[q];
          }
        }
      }
    } else {
      [[maybe_unused]] const int n_free = s.n_free;
      for (std::size_t k = k0; k < k1; ++k) {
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
          lwxx += p.Fx * p.dx;
          lwyy += p.Fy * p.dy;
        }
        if constexpr (Sample) {
        ContactSample& c = *cs;
        c.w_xy += p.Fx * p.dy;
        c.w_yx += p.Fy * p.dx;
        ++c.n_contacts;
        c.z_sum += j < n_free ? 2.0 : 1.0;
        if (p.sliding) ++c.n_sliding;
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
    }
    wxx += lwxx;
    wyy += lwyy;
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
  std::vector<double> buf_;        // per-thread force buffers (threads > 1): scratch
  // What one thread writes during a step, on cache lines of its own: a line shared by two
  // threads' writes moves between the cores at each write (≈ 240 ns here).
  struct alignas(64) ThreadSlot {
    double max_d2 = 0;          // largest squared displacement since the rebuild, of its disks
    double kxx = 0, kyy = 0;    // kinetic stress sums of its disks
    double wxx = 0, wyy = 0;    // contact virial of its pairs
    int lo = 0;                 // lowest disk index its pairs write
    std::vector<Candidate> cand;  // its rows' candidates in a rebuild
    ContactSample cs;           // its pairs' sample (sample steps)
    LogHistogram pdf;
  };
  std::vector<ThreadSlot> slots_;              // one per thread (threads > 1)
  CellGrid grid_;                              // cell list of the current rebuild: scratch
  std::vector<Candidate> cand_;                // candidates of the current rebuild: scratch
  bool need_rebuild_ = false;                  // decided by one thread, read by all
  std::vector<double> wrap_vx_;                // v_x before a wrap (threaded rebuilds): scratch
};

}  // namespace gouge::dem
