// The vibrating bottom wall (forcing.mode = "wall", boundary/wall_vibration.hpp):
//  - the wall's disks are at y_b0 + A sin(ω t_n) at every full step, exactly, with the
//    velocities of their time levels (the step's displacement over dt after the half kick,
//    A ω cos(ω t_{n+1}) in the dashpots and after the step), from the start of shear on;
//  - the imposed rate uses the mean gap, H = y_top − y_b0;
//  - the guard follows the wall where it is;
//  - the work the wall does on the grains is the energy they gain: elastic frictionless disks
//    (no dissipation) between the vibrating wall and the loaded top wall, ΔE = ∫ P dt to
//    velocity Verlet's O(dt²) (the worst error over the run falls ≳ 6× when dt falls 4×);
//  - /info carries A, ω, ω t_c, A ω, E_e = ½ m̄ (A ω)² and 𝒱 = A ω sqrt(m̄ Δ).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "gouge/dem/boundary/drives.hpp"
#include "gouge/dem/contact/contact_parameters.hpp"
#include "gouge/dem/contact/linear_spring_dashpot.hpp"
#include "gouge/dem/integrate/velocity_verlet.hpp"
#include "gouge/dem/prepare/hand_placed.hpp"
#include "gouge/dem/shear.hpp"
#include "gouge/dem/shear_state.hpp"

using namespace gouge::dem;

namespace {

constexpr double A = 0.05, omega = 2.0;

Scene vibrated(double mu_p = 0.3) {
  Scene sc;
  sc.particles.n = 64;
  sc.particles.seed = 5;
  sc.contact.delta = 1e-2;
  sc.contact.mu_p = mu_p;
  sc.drive.mode = DriveMode::walls;
  sc.drive.inertial_number = 0.05;
  sc.run.strain_transient = 0.1;
  sc.run.strain_measure = 0.1;
  sc.run.sample_every = 0.02;
  sc.forcing.mode = ForcingMode::wall;
  sc.forcing.amplitude = A;
  sc.forcing.omega = omega;
  return sc;
}

// the formula, written here again
double wall_y(double y0, std::int64_t n, double dt) { return y0 + A * std::sin(omega * (static_cast<double>(n) * dt)); }
double wall_v(std::int64_t n, double dt) { return A * omega * std::cos(omega * (static_cast<double>(n) * dt)); }

void check_bottom(const RunState& s, double y, double vy) {
  for (int b = s.n_free; b < s.n_free + s.n_bottom; ++b) {
    REQUIRE(s.y[b] == y);
    REQUIRE(s.vy[b] == vy);
  }
}

}  // namespace

TEST_CASE("vibrating wall: the bottom wall is at y_b0 + A sin(omega t) at every full step, at its time levels",
          "[validation][dem]") {
  const Scene sc = vibrated();
  RunState s;
  AnyDrive any;
  const RunOutput out = run_shear(sc, {}, s, any);
  REQUIRE(std::holds_alternative<Vibrated<RoughWalls>>(any));
  auto w = std::get<Vibrated<RoughWalls>>(any);
  const double dt = out.info.dt, y0 = w.bottom_y;
  CHECK(y0 == w.vibration.y0);
  // from the start of shear: one vibration step per shear step
  CHECK(w.vibration.on);
  CHECK(w.vibration.steps == out.info.steps_transient + out.info.steps_measure);
  check_bottom(s, wall_y(y0, w.vibration.steps, dt), wall_v(w.vibration.steps, dt));
  // the preparation was not vibrated: it took the unvibrated run's steps
  Scene plain = sc;
  plain.forcing = ForcingConfig{};
  CHECK(run_shear(plain).info.steps_prepare == out.info.steps_prepare);

  // step on by hand with the run's own law and check every time level
  FrictionalDamped law;
  law.k_n = out.info.k_n;
  law.k_t = out.info.k_t;
  law.mu_p = sc.contact.mu_p;
  law.dt = dt;
  const double m_small = smallest_free_disk_mass(s);
  const auto cp = normal_contact_parameters(sc.contact.delta, sc.contact.restitution, m_small, m_small);
  Simulation<FrictionalDamped, Vibrated<RoughWalls>> sim(s, law, w, cp.zeta, sc.run.skin);
  sim.initialize();
  double lo = 1e9, hi = -1e9;
  const std::int64_t period = std::llround(2 * std::numbers::pi / omega / dt);
  for (std::int64_t k = 0; k < period; ++k) {
    const std::int64_t n = sim.drive().vibration.steps;
    {  // the hooks of one step on a copy: half-step velocity, position after the drift, prediction
      RunState c = s;
      auto d = sim.drive();
      d.begin_step(c, dt);
      CHECK(d.V == d.inertial_number * (d.top_y - y0));  // the mean gap
      d.after_half_kick(c, dt);
      for (int b = c.n_free; b < c.n_free + c.n_bottom; ++b)
        REQUIRE(c.vy[b] == (wall_y(y0, n + 1, dt) - wall_y(y0, n, dt)) / dt);
      d.after_drift(c, dt, sim.r_cut());
      for (int b = c.n_free; b < c.n_free + c.n_bottom; ++b) REQUIRE(c.y[b] == wall_y(y0, n + 1, dt));
      std::vector<double> vpx(c.x.size(), 0), vpy(c.x.size(), 0);
      d.predict(c, dt, vpx, vpy);
      for (int b = c.n_free; b < c.n_free + c.n_bottom; ++b) REQUIRE(vpy[b] == wall_v(n + 1, dt));
    }
    sim.step<false>();
    REQUIRE(sim.drive().vibration.steps == n + 1);
    check_bottom(s, wall_y(y0, n + 1, dt), wall_v(n + 1, dt));
    lo = std::min(lo, s.y[s.n_free] - y0);
    hi = std::max(hi, s.y[s.n_free] - y0);
  }
  // one period swept the whole stroke
  CHECK(hi == Approx(A).epsilon(1e-3));
  CHECK(lo == Approx(-A).epsilon(1e-3));
  sim.check_guard();
  sim.drive().check(s);
}

TEST_CASE("vibrating wall: the guard follows the bottom wall where it is", "[validation][dem]") {
  RunState s;
  AnyDrive any;
  run_shear(vibrated(), {}, s, any);
  auto w = std::get<Vibrated<RoughWalls>>(any);
  const double y0 = w.bottom_y;
  // the wall half a stroke down, a free disk between it and the wall's mean position
  for (int b = s.n_free; b < s.n_free + s.n_bottom; ++b) s.y[b] = y0 - 0.5 * A;
  s.y[0] = y0 - 0.25 * A;
  CHECK_NOTHROW(w.check(s));
  CHECK_THROWS_AS(static_cast<const RoughWalls&>(w).check(s), DivergenceError);  // the fixed wall's guard would fire
  // below the wall: left the gap
  s.y[0] = y0 - 0.75 * A;
  CHECK_THROWS_AS(w.check(s), DivergenceError);
}

TEST_CASE("vibrating wall: its work is the energy elastic frictionless disks gain, to O(dt^2)", "[validation][dem]") {
  // a packing prepared and sheared under vibration (damped, frictionless), then no shear
  // (inertial_number = 0, the walls at rest in x) and elastic contacts: nothing dissipates
  const Scene sc = vibrated(0.0);
  RunState s0;
  AnyDrive any;
  run_shear(sc, {}, s0, any);
  const auto w0 = std::get<Vibrated<RoughWalls>>(any);
  const double k_n = 1 / sc.contact.delta;
  const double m_small = smallest_free_disk_mass(s0);
  const double t_c = normal_contact_parameters(sc.contact.delta, 1.0, m_small, m_small).t_c;
  const double T = 2 * 2 * std::numbers::pi / omega;  // two periods
  auto energy = [&](const RunState& s, const Vibrated<RoughWalls>& d) {
    double e = 0;
    for (int a = 0; a < s.n_free; ++a) e += 0.5 * s.mass[a] * (s.vx[a] * s.vx[a] + s.vy[a] * s.vy[a]);
    e += 0.5 * d.top_mass * d.top_vy * d.top_vy + d.p_target * s.L_x * d.top_y;
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      const int i = s.pairs.i[k], j = s.pairs.j[k];
      double dx = s.x[i] - s.x[j];
      dx -= s.L_x * std::nearbyint(dx / s.L_x);
      const double dy = s.y[i] - s.y[j];
      const double h = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy);
      if (h > 0) e += 0.5 * k_n * h * h;
    }
    return e;
  };
  auto power = [](const RunState& s) {  // of the bottom wall on the grains
    double p = 0;
    for (int b = s.n_free; b < s.n_free + s.n_bottom; ++b) p -= s.fy[b] * s.vy[b] + s.fx[b] * s.vx[b];
    return p;
  };
  std::vector<double> errors;
  for (double dt_over_tc : {0.04, 0.01}) {
    RunState s = s0;
    auto w = w0;
    w.inertial_number = 0;
    w.V = 0;
    for (int a = s.n_free; a < s.n_total(); ++a) s.vx[a] = 0;
    // the vibration from t = 0 at this dt: the wall at y_b0, moving at A ω
    w.vibration.steps = 0;
    for (int b = s.n_free; b < s.n_free + s.n_bottom; ++b) {
      s.y[b] = w.vibration.y0;
      s.vy[b] = A * omega;
    }
    const double dt = dt_over_tc * t_c;
    Simulation<FrictionlessElastic, Vibrated<RoughWalls>> sim(s, make_law<FrictionlessElastic>(sc.contact.delta, 0, 0.5, dt),
                                                              w, 0.0, sc.run.skin);
    sim.initialize();
    const double e0 = energy(s, sim.drive());
    double p0 = power(s), work = 0, work_abs = 0, worst = 0;
    const auto steps = std::llround(T / dt);
    for (std::int64_t k = 0; k < steps; ++k) {
      sim.step<false>();
      const double p1 = power(s);
      work += 0.5 * dt * (p0 + p1);
      work_abs += 0.5 * dt * (std::abs(p0) + std::abs(p1));
      p0 = p1;
      worst = std::max(worst, std::abs(energy(s, sim.drive()) - e0 - work));
      if (k % 100 == 0) sim.check_guard();
    }
    sim.drive().check(s);
    const double gained = energy(s, sim.drive()) - e0;
    INFO("dt/t_c " << dt_over_tc << ": work " << work << ", |work| " << work_abs << ", energy gained " << gained
                   << ", worst |dE - W| " << worst);
    CHECK(work_abs > 0.1);  // the wall did work
    errors.push_back(worst / work_abs);
  }
  // measured: 1.1e-3 and 1.1e-4 (the worst |ΔE − W| over the run, 4.0e-3 and 4.0e-4 of
  // ∫|P| dt = 3.6; at dt/t_c = 0.02 and 0.005 in between, 9.3e-4 and 5.6e-5): second order
  // with the scatter of a chaotic trajectory. A wall velocity one step off in time would
  // leave an error ∝ dt of order F A ω² T dt ~ 10⁻²
  INFO("relative balance errors " << errors[0] << ", " << errors[1]);
  CHECK(errors[0] < 3e-3);
  CHECK(errors[1] < errors[0] / 6);  // dt/4: 16× in theory, 4× at first order
}

TEST_CASE("vibrating wall: /info has A, omega, omega t_c, A omega, E_e and V = A omega sqrt(m Delta)",
          "[validation][dem]") {
  Scene sc = vibrated();
  sc.drive.mode = DriveMode::stress_walls;  // the stress walls vibrate too, from the start of the schedule
  sc.stress.mu_max = 0.2;
  sc.stress.rate_up = 0.05;
  sc.stress.hold = 2;
  sc.stress.rate_down = 0.05;
  sc.stress.mu_final = 0.1;
  sc.stress.sample_every = 0.5;
  RunState s;
  AnyDrive any;
  const RunOutput out = run_shear(sc, {}, s, any);
  REQUIRE(std::holds_alternative<Vibrated<StressWalls>>(any));
  const auto& w = std::get<Vibrated<StressWalls>>(any);
  CHECK(w.vibration.steps == out.info.steps_measure);  // the schedule's steps
  check_bottom(s, wall_y(w.vibration.y0, w.vibration.steps, out.info.dt), wall_v(w.vibration.steps, out.info.dt));
  const RunInfo& i = out.info;
  const double m = mean_free_disk_mass(s);
  CHECK(i.vibrated);
  CHECK_FALSE(i.forced);
  CHECK(i.wall_amplitude == A);
  CHECK(i.wall_omega == omega);
  CHECK(i.wall_omega_tc == Approx(omega * i.t_c));
  CHECK(i.wall_velocity_amplitude == Approx(A * omega));
  CHECK(i.forcing_energy_per_grain == Approx(0.5 * m * A * omega * A * omega));
  CHECK(i.forcing_V == Approx(A * omega * std::sqrt(m * sc.contact.delta)));
  // 𝒱 = sqrt(E_e/(½ k_n D̄²)), k_n = 1/Δ
  CHECK(i.forcing_V == Approx(std::sqrt(i.forcing_energy_per_grain / (0.5 / sc.contact.delta))));
}
