#pragma once
// The threads of one run (threads > 1, OpenMP builds): one parallel region per call of the
// threaded step serves many steps (run()), the SpinBarrier between their phases, each thread's
// range of disks and of pairs, and the ranges' adaptation to the threads' measured speeds, so
// that a core slowed by the host does not hold the other one back. The results never depend on
// the ranges (integrate/velocity_verlet.hpp, steps_threaded; tests/unit/dem_threads.cpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(GOUGE_HAVE_OPENMP)
#include <omp.h>
#endif

#include "gouge/dem/integrate/spin_barrier.hpp"
#include "gouge/dem/neighbors/verlet_list.hpp"

namespace gouge::dem {

class ThreadTeam {
 public:
  static constexpr int disk_block = 64;           // disk ranges start at multiples of it (kinetic sums)
  static constexpr std::size_t pair_block = 64;   // pair ranges start at multiples of it (virial sums)
  static constexpr std::int64_t adapt_min_steps = 20;  // calls this long adapt the shares

  // What one thread writes during a step, on cache lines of its own: a line shared by two
  // threads' writes moves between the cores at each write (≈ 240 ns here).
  struct alignas(64) Slot {
    double max_d2 = 0;            // largest squared displacement since the rebuild, of its disks
    double busy = 0;              // seconds of work in the current call (adapt)
    std::vector<Candidate> cand;  // its rows' candidates in a rebuild
  };

  explicit ThreadTeam(int threads) : threads_(threads) {}
  int size() const { return threads_; }
  void set_size(int threads) { threads_ = threads; }
  Slot& slot(int t) { return slots_[static_cast<std::size_t>(t)]; }

  // Before a call: at the first call, the slots and equal shares of the n disks.
  void setup(int n, const VerletList& pairs) {
    const auto T = static_cast<std::size_t>(threads_);
    if (slots_.size() == T) return;
    slots_.assign(T, Slot{});
    share_.assign(T, 1.0 / static_cast<double>(T));
    split_.assign(T + 1, 0);
    set_split(n, pairs);
  }

  // Thread t's disks [disk_begin(t), disk_end(t)) and pairs [pair_begin(t), pair_end(t)).
  int disk_begin(int t) const { return split_[static_cast<std::size_t>(t)]; }
  int disk_end(int t) const { return split_[static_cast<std::size_t>(t) + 1]; }
  std::size_t pair_begin(int t) const { return pair_split_[static_cast<std::size_t>(t)]; }
  std::size_t pair_end(int t) const { return pair_split_[static_cast<std::size_t>(t) + 1]; }

  // Pair ranges: the pairs of each thread's disks (pairs are sorted by i), boundaries rounded
  // down to multiples of pair_block (the virial's blocks).
  void set_pair_split(const VerletList& pairs) {
    const int T = threads_;
    const std::size_t np = pairs.size();
    pair_split_.assign(static_cast<std::size_t>(T) + 1, 0);
    for (int t = 1; t < T; ++t) {
      const auto k = static_cast<std::size_t>(pairs.first[static_cast<std::size_t>(split_[t])]);
      pair_split_[t] = std::max(pair_split_[t - 1], std::min(np, k / pair_block * pair_block));
    }
    pair_split_[T] = np;
  }

  // Shares of the next call from this call's busy time of each thread (work ∝ share): half-way
  // to the shares that would have made them equal, each kept ≥ 0.2/T.
  void adapt(int n, const VerletList& pairs) {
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
    set_split(n, pairs);
  }

#if defined(GOUGE_HAVE_OPENMP)
  // body(t, slot, barrier) on each of the team's threads in one parallel region. OpenMP may give
  // fewer threads than asked (a nested region, a thread limit): the spin barrier would then wait
  // for ever, so body is not run and run() returns false (the caller steps serially instead).
  template <class Body>
  bool run(Body&& body) {
    const int T = threads_;
    SpinBarrier barrier(T);
    bool short_team = false;
#pragma omp parallel num_threads(T) proc_bind(spread)
    {
      const int t = omp_get_thread_num();
      if (omp_get_num_threads() != T) {
        if (t == 0) short_team = true;
      } else {
        Slot& mine = slots_[t];
        mine.busy = 0;
        body(t, mine, barrier);
      }
    }
    return !short_team;
  }
#endif

 private:
  // Disk ranges from the threads' shares: boundaries at multiples of disk_block (the kinetic
  // sums' blocks), so every block lies in one thread's range.
  void set_split(int n, const VerletList& pairs) {
    const int T = threads_;
    double cum = 0;
    split_[0] = 0;
    for (int t = 1; t < T; ++t) {
      cum += share_[t - 1];
      const int m = static_cast<int>(std::lround(cum * n / disk_block)) * disk_block;
      split_[t] = std::clamp(m, split_[t - 1], n);
    }
    split_[T] = n;
    set_pair_split(pairs);
  }

  int threads_;
  std::vector<Slot> slots_;              // one per thread
  std::vector<double> share_, speed_;    // fraction of the disks of each thread; scratch
  std::vector<int> split_;               // thread t's disks: [split_[t], split_[t+1])
  std::vector<std::size_t> pair_split_;  // thread t's pairs: [pair_split_[t], pair_split_[t+1])
};

}  // namespace gouge::dem
