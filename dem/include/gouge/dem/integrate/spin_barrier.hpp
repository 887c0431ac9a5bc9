#pragma once
// A barrier for the threads of one run's parallel region, by spinning on one shared counter.
// Hand-written on purpose: on this project's 2-vCPU machines a cache line takes ≈ 240 ns from
// one core to the other, and one `#pragma omp barrier` (libgomp) costs 1.6 µs, std::barrier
// (libstdc++ 12) 1.8 µs and a fork/join of a parallel region 3.1 µs, against 0.3 µs for this
// one (docs/performance.md, "Threads"); a threaded step of N = 4000 disks lasts ≈ 90 µs and
// needs five of them. Spinning is right only while every thread has its own core: after
// `spins_before_yield` polls a waiting thread yields its core, so an oversubscribed machine
// slows down instead of stalling.
#include <atomic>
#include <cstdint>
#include <thread>

namespace gouge::dem {

class SpinBarrier {
 public:
  explicit SpinBarrier(int threads) : threads_(threads) {}

  // Returns when all `threads` threads have called it; everything a thread wrote before its call
  // is visible to every thread after the return (acquire/release on the two atomics).
  void arrive_and_wait() {
    const std::uint32_t generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
      arrived_.store(0, std::memory_order_relaxed);  // before the release below: next round sees 0
      generation_.store(generation + 1, std::memory_order_release);
      return;
    }
    for (int polls = 0; generation_.load(std::memory_order_acquire) == generation; ++polls) {
      if (polls < spins_before_yield) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();  // lets the core's other work and the coherence traffic through
#endif
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  static constexpr int spins_before_yield = 1 << 16;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
  int threads_;
};

}  // namespace gouge::dem
