// Stress-controlled walls (boundary/stress_walls.hpp) in the limits where the answer is known:
// held far below yield a frictional packing comes to rest (I → 0, no flow start) with the wall
// force balancing μ_app; a frictionless packing (μ_c ≈ 0.1) held at μ_app = 0.2 flows, and in
// steady flow the grains resist the top wall with μ_wall = μ_app on average; the bottom wall
// never moves. Checkpoint / resume: tests/system/dem_checkpoint.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "gouge/dem/shear.hpp"
#include "gouge/dem/shear_state.hpp"
#include "gouge/support/error.hpp"

using namespace gouge::dem;

namespace {

// N = 64, Δ = 1e-2 (a step of 3e-3 t_0: each run below takes well under a second): a ramp to
// mu_hold in 10 t_0, a hold of `hold` t_0, the ramp down to 0 at the same rate.
Scene held(double mu_p, double mu_hold, double hold) {
  Scene sc;
  sc.particles.n = 64;
  sc.particles.seed = 7;
  sc.contact.delta = 1e-2;
  sc.contact.mu_p = mu_p;
  sc.drive.mode = DriveMode::stress_walls;
  sc.stress.mu_initial = 0;
  sc.stress.mu_max = mu_hold;
  sc.stress.rate_up = mu_hold / 10;
  sc.stress.hold = hold;
  sc.stress.mu_final = 0;
  sc.stress.rate_down = mu_hold / 10;
  sc.stress.sample_every = 1;
  return sc;
}

const std::vector<double>& series(const RunOutput& out, const char* name) {
  const Series* s = out.find(name);
  REQUIRE(s);
  return s->values;
}

bool has_summary(const RunOutput& out, const char* name) {
  for (const auto& e : out.summary)
    if (e.name == name) return true;
  return false;
}

// Means of `v` over the samples of the hold (stress_phase 1) from time t_from on.
double hold_mean(const RunOutput& out, const char* name, double t_from) {
  const auto& ph = series(out, "stress_phase");
  const auto& t = series(out, "time");
  const auto& v = series(out, name);
  double s = 0;
  int n = 0;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (ph[k] == 1 && t[k] >= t_from) { s += v[k]; ++n; }
  REQUIRE(n > 10);
  return s / n;
}

}  // namespace

TEST_CASE("stress walls: held far below yield, a frictional packing comes to rest", "[system]") {
  // μ_app = 0.1 against μ_c ≈ 0.25 of μ_p = 0.3 disks
  const Scene sc = held(0.3, 0.1, 150);
  RunState st;
  AnyDrive drive;
  const RunOutput out = run_shear(sc, {}, st, drive);
  const auto& ph = series(out, "stress_phase");
  const auto& I = series(out, "I");
  const auto& mu_wall = series(out, "mu_wall");
  const auto& mu_app = series(out, "mu_app");
  // the last 50 t_0 of the hold: at rest to creep well below the flow threshold 1e-3 (the
  // elastic creep of a static packing under a constant load decays; measured |I| ~ 1e-6)
  std::size_t checked = 0;
  for (std::size_t k = 0; k < I.size(); ++k) {
    if (ph[k] != 1 || series(out, "time")[k] < 110) continue;
    ++checked;
    CHECK(std::abs(I[k]) < 1e-4);
    // at rest the top wall's balance is static: the grains hold it with μ_wall = μ_app, up to
    // the wall's acceleration (M dV/dt ~ 1e-4 p L_x at |I| < 1e-4) and the bottom wall's share
    CHECK(mu_wall[k] == Approx(mu_app[k]).margin(2e-3));
  }
  CHECK(checked >= 40);
  CHECK_FALSE(has_summary(out, "mu_start"));
  // the bottom wall's disks never moved in x
  for (int a = st.n_free; a < st.n_free + st.n_bottom; ++a) CHECK(st.vx[a] == 0.0);
  REQUIRE(std::holds_alternative<StressWalls>(drive));
  CHECK(std::get<StressWalls>(drive).mu_app(out.info.dt) == 0.0);  // the ramp down ended at mu_final
}

TEST_CASE("stress walls: a frictionless packing held above its mu_c flows, mu_wall = mu_app", "[system]") {
  const Scene sc = held(0.0, 0.2, 300);
  const RunOutput out = run_shear(sc);
  // flowing at a finite I through the second half of the hold (frictionless disks at μ = 0.2:
  // I ≈ 0.1–0.2 in this layer; 0.02 is far below that and far above the threshold 1e-3)
  CHECK(hold_mean(out, "I", 160) > 0.02);
  REQUIRE(has_summary(out, "mu_start"));
  // steady flow: the walls' force balance, time averaged, is μ_app (the layer's and the wall's
  // momentum change over 150 t_0 is a small share). Tolerance 0.03: the standard error of the
  // mean of μ_wall over 150 samples of a 64-disk layer, whose single samples scatter by ≈ 0.1
  // and are correlated over a few t_0, is ≈ 0.01–0.02
  const double sxy = hold_mean(out, "sigma_xy_wall", 160), syy = hold_mean(out, "sigma_yy_wall", 160);
  CHECK(sxy / syy == Approx(0.2).margin(0.03));
  // the pressure on the walls is the imposed p = 1 on average (the top wall's y balance)
  CHECK(syy == Approx(1.0).margin(0.05));
}

TEST_CASE("stress walls: bad schedules are refused with the key and its range", "[system]") {
  Scene sc = held(0.3, 0.3, 0);
  sc.stress.mu_initial = 0.4;  // above mu_max
  CHECK_THROWS_WITH(run_shear(sc), Catch::Contains("stress.mu_max"));
  sc = held(0.3, 0.3, 0);
  sc.stress.mu_final = 0.35;
  CHECK_THROWS_WITH(run_shear(sc), Catch::Contains("stress.mu_final"));
  sc = held(0.3, 0.3, 0);
  sc.stress.rate_up = 0;
  CHECK_THROWS_WITH(run_shear(sc), Catch::Contains("stress.rate_up"));
  sc = held(0.3, 0.3, 0);
  sc.stress.sample_every = 1e-5;  // shorter than a step
  CHECK_THROWS_WITH(run_shear(sc), Catch::Contains("stress.sample_every"));
}

TEST_CASE("stress walls: a wall that runs away ends the ramp up, and the ramp down slows it", "[system]") {
  // frictionless disks ramped at 0.005 per t_0 towards μ_app = 0.5, far above μ(I) at any I the
  // layer reaches before I = 0.3 (it is ≈ 0.2 at I ≈ 0.13): the guard stress.I_max = 0.3 ends
  // the ramp up, the hold is skipped, and the ramp down from the μ_app reached slows the layer
  Scene sc = held(0.0, 0.5, 50);
  sc.stress.rate_up = 0.005;
  sc.stress.I_max = 0.3;
  sc.stress.rate_down = 0.01;
  const RunOutput out = run_shear(sc);
  const Table* ev = out.table("flow_events");
  REQUIRE(ev);
  CHECK(ev->integer_attribute("runaway_cycles") == 1);
  double mu_top = 0;
  for (const auto& e : out.summary)
    if (e.name == "mu_app_max") mu_top = e.value.mean;
  CHECK(mu_top < 0.5);
  const auto& ph = series(out, "stress_phase");
  CHECK(std::count(ph.begin(), ph.end(), 1.0) == 0);  // no hold
  const auto& I_now = series(out, "I_now");
  CHECK(*std::max_element(I_now.begin(), I_now.end()) > 0.3);  // the sample that ended the ramp up
  CHECK(I_now.back() < 0.3);  // slower at the end (μ_app = 0: coasting against the grains' friction)
}
