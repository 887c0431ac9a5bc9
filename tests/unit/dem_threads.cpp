// OpenMP force loop: same forces as the serial loop up to summation order, deterministic for a
// given thread count, and sampling still does not perturb.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "dem_helpers.hpp"
#include "gouge/dem/prepare/placement.hpp"

using namespace gouge::dem;
using namespace gouge::dem::testing;

#if defined(GOUGE_HAVE_OPENMP)

TEST_CASE("threads: forces equal the serial ones up to summation order; deterministic per count", "[unit][dem]") {
  RunState s1 = dense_gas(3), s2 = s1, s3 = s1, s4 = s1;
  GasSim a = gas_sim(s1, 1), b = gas_sim(s2, 2), c = gas_sim(s3, 2), d = gas_sim(s4, 2);
  a.initialize();
  b.initialize();
  c.initialize();
  d.initialize();
  ContactSample cs_b, cs_a;
  LogHistogram ha(16, 1e-6, 10), hb(16, 1e-6, 10);
  cs_a.want_pdf = cs_b.want_pdf = cs_a.want_noise = cs_b.want_noise = true;
  cs_a.mu_p = cs_b.mu_p = 0.3;
  cs_a.pdf = &ha;
  cs_b.pdf = &hb;
  double fmax = 0;
  for (int step = 0; step < 300; ++step) {
    cs_a.reset();
    cs_b.reset();
    a.step<true>(&cs_a);
    if (step % 3 == 0) b.step<true>(&cs_b); else b.step<false>();
    c.step<true>(&cs_b);  // sampled every step: must not move off b's trajectory
    d.step<false>();
    if (step < 30) {
      // first steps: trajectories still agree to round-off, so forces must too
      for (int k = 0; k < s1.n_free; ++k) fmax = std::max(fmax, std::abs(s1.fx[k]));
      for (int k = 0; k < s1.n_free; ++k) {
        CHECK(std::abs(s1.fx[k] - s2.fx[k]) <= 1e-12 * fmax);  // reordered sums of O(100) terms
        CHECK(std::abs(s1.fy[k] - s2.fy[k]) <= 1e-12 * fmax);
      }
    }
  }
  CHECK(fmax > 0);
  CHECK(cs_a.n_contacts > 0);  // the gas collides
  CHECK(s2.x == s3.x);  // same thread count, sampled or not: bit-identical
  CHECK(s2.x == s4.x);
  CHECK(s2.vx == s4.vx);
  CHECK(s2.pairs.xi == s4.pairs.xi);
  CHECK(hb.total > 0);
}
TEST_CASE("threads: rebuilds that wrap disks across the sheared boundary keep the forces of the serial step",
          "[unit][dem]") {
  // Lees–Edwards wrapping shifts a disk's v_x by γ̇ L_y; the threaded step predicts the dashpot
  // velocities before it knows whether the list is rebuilt, so the prediction must follow.
  RunState s1 = dense_gas(5), s2 = s1;
  s1.gammadot = s2.gammadot = 1.0;  // shear velocity across the box ≈ 20: a wrong prediction is obvious
  GasSim a = gas_sim(s1, 1), b = gas_sim(s2, 2);
  a.initialize();
  b.initialize();
  double fmax = 0, worst = 0;
  const std::int64_t r0 = s1.rebuilds;
  for (int step = 0; step < 600; ++step) {
    a.step<false>();
    b.step<false>();
    for (int k = 0; k < s1.n_free; ++k) {
      fmax = std::max(fmax, std::abs(s1.fx[k]));
      worst = std::max({worst, std::abs(s1.fx[k] - s2.fx[k]), std::abs(s1.fy[k] - s2.fy[k])});
    }
  }
  CHECK(s1.rebuilds - r0 >= 3);  // several rebuilds, with disks wrapped at them
  CHECK(s1.rebuilds == s2.rebuilds);
  CHECK(worst <= 1e-8 * fmax);  // round-off grown over 600 steps, not a γ̇ L_y velocity error
}
TEST_CASE("threads: advance(k) is k plain steps, bit for bit, in one parallel region", "[unit][dem]") {
  // Sheared and rebuilding (wraps across the sheared boundary included): the persistent region
  // of advance() must do exactly what one region per step does, for 1 and 2 threads.
  for (int threads : {1, 2}) {
    RunState s1 = dense_gas(5), s2 = s1;
    s1.gammadot = s2.gammadot = 1.0;
    GasSim a = gas_sim(s1, threads), b = gas_sim(s2, threads);
    a.initialize();
    b.initialize();
    const std::int64_t r0 = s1.rebuilds;
    for (int q = 0; q < 300; ++q) a.step<false>();
    b.advance(100);
    b.advance(1);
    b.advance(199);
    CHECK(s1.rebuilds - r0 >= 2);
    CHECK(s1.step == s2.step);
    CHECK(s1.rebuilds == s2.rebuilds);
    CHECK(s1.x == s2.x);
    CHECK(s1.vx == s2.vx);
    CHECK(s1.omega == s2.omega);
    CHECK(s1.fx == s2.fx);
    CHECK(s1.pairs.xi == s2.pairs.xi);
    CHECK(s1.sigma_yy_last == s2.sigma_yy_last);
    CHECK(a.timers().force > 0);
    CHECK(b.timers().force > 0);
  }
}
#endif
