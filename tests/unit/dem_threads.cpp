// OpenMP steps: bit-identical to the serial step for any thread count (forces, springs,
// stresses, samples), with and without sampling, rebuilds, Lees–Edwards wraps and a barostat.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#if defined(GOUGE_HAVE_OPENMP)
#include <omp.h>
#endif

#include "dem_helpers.hpp"
#include "gouge/dem/prepare/placement.hpp"
#include "skip.hpp"

using namespace gouge::dem;
using namespace gouge::dem::testing;

#if defined(GOUGE_HAVE_OPENMP)

TEST_CASE("threads: bit-identical to the serial step for 2 and 3 threads, sampled rarely or at every step",
          "[unit][dem]") {
  // Same trajectory, springs, stresses and samples whatever the thread count: the forces are
  // gathered in the serial loop's pair order, the virial and kinetic sums are block sums in
  // block order, sample steps run the serial sampling loop.
  RunState s1 = dense_gas(3), s2 = s1, s3 = s1, s4 = s1;
  GasSim a = gas_sim(s1, 1), b = gas_sim(s2, 2), c = gas_sim(s3, 3), d = gas_sim(s4, 2);
  a.initialize();
  b.initialize();
  c.initialize();
  d.initialize();
  ContactSample cs[4];
  LogHistogram h[4] = {LogHistogram(16, 1e-6, 10), LogHistogram(16, 1e-6, 10), LogHistogram(16, 1e-6, 10),
                       LogHistogram(16, 1e-6, 10)};
  for (int q = 0; q < 4; ++q) {
    cs[q].want_pdf = cs[q].want_noise = cs[q].want_sliding_velocity = true;
    cs[q].mu_p = 0.3;
    cs[q].pdf = &h[q];
  }
  const std::int64_t r0 = s1.rebuilds;
  for (int round = 0; round < 12; ++round) {
    a.advance(25);  // long enough to adapt the threads' shares (adapt_split)
    b.advance(25);
    c.advance(25);
    for (int q = 0; q < 26; ++q) d.step<true>(&cs[3]);  // sampled at every step: same trajectory
    for (int q = 0; q < 3; ++q) cs[q].reset();
    a.step<true>(&cs[0]);
    b.step<true>(&cs[1]);
    c.step<true>(&cs[2]);
    for (int q = 1; q < 3; ++q) {
      CHECK(cs[q].n_contacts == cs[0].n_contacts);
      CHECK(cs[q].w_xy == cs[0].w_xy);
      CHECK(cs[q].w_yy == cs[0].w_yy);
      CHECK(cs[q].slip_sum == cs[0].slip_sum);
      CHECK(cs[q].m_un2_sum == cs[0].m_un2_sum);
    }
  }
  CHECK(s1.rebuilds - r0 >= 2);
  CHECK(cs[0].n_contacts > 0);  // the gas collides
  CHECK(h[0].total > 0);
  CHECK(h[1].counts == h[0].counts);
  CHECK(h[2].counts == h[0].counts);
  for (const RunState* t : {&s2, &s3, &s4}) {
    CHECK(t->step == s1.step);
    CHECK(t->rebuilds == s1.rebuilds);
    CHECK(t->x == s1.x);
    CHECK(t->vx == s1.vx);
    CHECK(t->omega == s1.omega);
    CHECK(t->fx == s1.fx);
    CHECK(t->torque == s1.torque);
    CHECK(t->pairs.xi == s1.pairs.xi);
    CHECK(t->sigma_xx_last == s1.sigma_xx_last);
    CHECK(t->sigma_yy_last == s1.sigma_yy_last);
  }
}

TEST_CASE("threads: a barostat run (stress fed back into the box) is bit-identical to the serial one",
          "[unit][dem]") {
  RunState s1 = dense_gas(7), s2 = s1;
  GasSim a = gas_sim(s1, 1), b = gas_sim(s2, 2);
  for (GasSim* g : {&a, &b}) {
    g->drive().control = LeesEdwards::BoxControl::barostat_y;
    g->drive().p_target = 0.5;
    g->drive().tau_b = 0.1;
    g->drive().delta = 1e-3;
    g->initialize();
  }
  const double L0 = s1.L_y;
  a.advance(400);
  b.advance(400);
  CHECK(s1.L_y != L0);  // the barostat moved the box
  CHECK(s2.L_y == s1.L_y);
  CHECK(s2.y == s1.y);
  CHECK(s2.vx == s1.vx);
  CHECK(s2.sigma_yy_last == s1.sigma_yy_last);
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
  CHECK(fmax > 0);
  CHECK(worst == 0);  // bit-identical (a missed γ̇ L_y shift would be ~fmax)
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
  }
}
TEST_CASE("threads: a run given fewer threads than it asks for (nested region) steps serially, same bits",
          "[unit][dem]") {
  // Inside an active parallel region with one active level allowed, OpenMP gives the run's own
  // region a single thread; the spin barrier must not wait for the second one.
  RunState s1 = dense_gas(5), s2 = s1;
  s1.gammadot = s2.gammadot = 1.0;
  GasSim a = gas_sim(s1, 1), b = gas_sim(s2, 2);
  a.initialize();
  b.initialize();
  a.advance(200);
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);
#pragma omp parallel num_threads(2)
  {
    if (omp_get_thread_num() == 0) b.advance(200);
  }
  omp_set_max_active_levels(levels);
  CHECK(s2.step == s1.step);
  CHECK(s2.x == s1.x);
  CHECK(s2.vx == s1.vx);
  CHECK(s2.pairs.xi == s1.pairs.xi);
  b.advance(50);  // and two threads again afterwards
  a.advance(50);
  CHECK(s2.x == s1.x);
}
#else
TEST_CASE("threads: bit-identical to the serial step (needs OpenMP)", "[unit][dem]") {
  gouge::testing::skip_test("this build has no OpenMP: the threaded step is not built");
}
#endif
