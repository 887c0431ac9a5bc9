// Random bulk forcing (boundary/bulk_forcing.hpp) against the Ornstein–Uhlenbeck process it
// is meant to be: N free disks far apart (no contact ever), forced from rest by an OU force of
// variance F0² and correlation time τ per component, stepped by the library's Simulation.
//   ⟨F_x(t) F_x(t+s)⟩ = F0² (1 − 1/N) e^{−s/τ}                  (the mean over disks removed)
//   ⟨v_x²(t)⟩ = 2 (F0 τ/m)² (1 − 1/N) [t/τ − 1 + e^{−t/τ}]       (v(0) = 0, F stationary)
// ballistic (F0 t/m)² for t ≪ τ, diffusive 2 (F0/m)² τ t for t ≫ τ.
// Tolerances: each ⟨v_x²⟩, ⟨F²⟩ and ⟨F F_τ⟩ is a mean over 2N = 8000 samples of a variable
// whose relative standard deviation is ≤ sqrt(2), so its relative standard error is
// ≤ 1/sqrt(N) = 1.6 %; we allow 6 % (3.8σ). Velocity Verlet integrates ∫F dt by the trapezoidal
// rule at dt = τ/50: a relative error ~ (dt/τ)²/12 ≈ 3·10⁻⁵, far below that.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "../unit/dem_helpers.hpp"
#include "gouge/dem/boundary/bulk_forcing.hpp"
#include "gouge/dem/io/run_writer.hpp"
#include "gouge/dem/shear.hpp"
#include "gouge/support/h5.hpp"

#include <filesystem>
#include <string>
#include <unistd.h>

using namespace gouge::dem;
using namespace gouge::dem::testing;
using Catch::Matchers::WithinRel;

namespace {

constexpr int side = 64;  // N = 4096 disks on a square grid of spacing 4 D̄ (r = 0.5)
// F0 small enough that no two disks come within a neighbour cut-off by t = 16 τ: ⟨x²⟩ ≈
// (2/3)(F0/m)² τ t³ = 0.07 D̄² there, the gaps are 3 D̄.
constexpr double F0 = 0.02, tau = 0.5, r = 0.5;

RunState spread_disks() {
  std::vector<double> x, y, rad;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      x.push_back(4.0 * i + 2);
      y.push_back(4.0 * j + 2);
      rad.push_back(r);
    }
  return make_state(x, y, rad, 4.0 * side);
}

using ForcedGas = Simulation<FrictionlessElastic, Forced<LeesEdwards>>;

ForcedGas forced_sim(RunState& s, double dt) {
  Forced<LeesEdwards> d;
  static_cast<LeesEdwards&>(d) = fixed_box();
  d.forcing.amplitude = F0;
  d.forcing.correlation_time = tau;
  d.forcing.rng.seed(12345);
  d.forcing.start(s);  // stationary forces at t = 0, disks at rest
  return ForcedGas(s, make_law<FrictionlessElastic>(1e-3, 0.0, 0.5, dt), d, 0.0, 0.3);
}

double mean_sq(const std::vector<double>& a, int n) {
  double m = 0;
  for (int k = 0; k < n; ++k) m += a[k] * a[k];
  return m / n;
}

}  // namespace

TEST_CASE("bulk forcing: free disks follow the Ornstein-Uhlenbeck velocity variance, ballistic to diffusive",
          "[validation]") {
  RunState s = spread_disks();
  const int n = s.n_free;
  const double m = std::numbers::pi * r * r, dt = tau / 50;
  ForcedGas sim = forced_sim(s, dt);
  sim.initialize();
  const double shrink = 1.0 - 1.0 / n;
  // the forces: zero net force, stationary variance F0² (1 − 1/N)
  double fx_sum = 0;
  for (int a = 0; a < n; ++a) fx_sum += s.fx_ext[a];
  CHECK(std::abs(fx_sum) < 1e-12 * F0 * n);
  CHECK_THAT(0.5 * (mean_sq(s.fx_ext, n) + mean_sq(s.fy_ext, n)), WithinRel(F0 * F0 * shrink, 0.06));
  const std::vector<double> fx0 = s.fx_ext, fy0 = s.fy_ext;
  std::int64_t step = 0;
  for (const double t_over_tau : {0.25, 1.0, 4.0, 16.0}) {
    const auto target = static_cast<std::int64_t>(std::llround(t_over_tau * tau / dt));
    for (; step < target; ++step) {
      sim.step<false>();
      if (step + 1 == 50) {  // t = τ: the force's autocorrelation e^{−1}
        double c = 0;
        for (int a = 0; a < n; ++a) c += fx0[a] * s.fx_ext[a] + fy0[a] * s.fy_ext[a];
        c /= 2.0 * n;
        CHECK_THAT(c, WithinRel(F0 * F0 * shrink * std::exp(-1.0), 0.06));
      }
    }
    REQUIRE(s.pairs.size() == 0);  // never a contact: the forcing alone moves them
    const double T = static_cast<double>(step) * dt / tau;  // the time reached (whole steps)
    const double expect = 2 * std::pow(F0 * tau / m, 2) * shrink * (T - 1 + std::exp(-T));
    INFO("t/tau = " << T);
    CHECK_THAT(0.5 * (mean_sq(s.vx, n) + mean_sq(s.vy, n)), WithinRel(expect, 0.06));
  }
  // still stationary at the end
  CHECK_THAT(0.5 * (mean_sq(s.fx_ext, n) + mean_sq(s.fy_ext, n)), WithinRel(F0 * F0 * shrink, 0.06));
}

TEST_CASE("bulk forcing: the scene's V and tau/t_c give F0 = m v_e/tau_f with V = v_e sqrt(m Delta)", "[validation]") {
  const double m = 0.8, delta = 1e-3, V = 2e-4, tau_f = 0.05;
  BulkForcing f;
  f.correlation_time = tau_f;
  f.amplitude = BulkForcing::amplitude_for(V, tau_f, m, delta);
  // E_e = ½ m v_e² and V = sqrt(E_e/(½ k_n)), k_n = 1/Δ, D̄ = 1
  const double E_e = f.energy_per_grain(m);
  CHECK_THAT(std::sqrt(E_e / (0.5 / delta)), WithinRel(V, 1e-14));
  CHECK_THAT(f.amplitude * tau_f / m, WithinRel(V / std::sqrt(m * delta), 1e-14));
}

TEST_CASE("bulk forcing: /info has F0, tau_f, E_e and the scene's V = sqrt(E_e/(1/2 k_n D^2)), in the run file too",
          "[validation][dem]") {
  Scene sc;
  sc.particles.n = 32;
  sc.particles.seed = 3;
  sc.contact.delta = 1e-2;
  sc.drive.mode = DriveMode::walls;
  sc.drive.inertial_number = 0.05;
  sc.run.strain_transient = 0.02;
  sc.run.strain_measure = 0.05;
  sc.run.sample_every = 0.01;
  sc.forcing.mode = ForcingMode::bulk;
  sc.forcing.V = 3e-3;
  sc.forcing.correlation_time_over_tc = 2;
  const RunOutput out = run_shear(sc);
  const RunInfo& i = out.info;
  CHECK(i.forced);
  CHECK_FALSE(i.vibrated);
  CHECK(i.forcing_correlation_time == Approx(2 * i.t_c));
  CHECK_THAT(i.forcing_V, WithinRel(sc.forcing.V, 1e-12));
  // 𝒱 = sqrt(E_e/(½ k_n D̄²)), k_n = 1/Δ
  CHECK_THAT(i.forcing_V, WithinRel(std::sqrt(i.forcing_energy_per_grain / (0.5 / sc.contact.delta)), 1e-12));

  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("gouge-bulk-info-" + std::to_string(::getpid()) + ".h5");
  gouge::dem::io::write_run(file.string(), sc, out);
  {
    H5::H5File h(file.string(), H5F_ACC_RDONLY);
    const H5::Group g = h.openGroup("/info");
    CHECK(gouge::h5::get_attr_double(g, "forcing_V") == i.forcing_V);
    CHECK(gouge::h5::get_attr_double(g, "forcing_energy_per_grain") == i.forcing_energy_per_grain);
    CHECK_FALSE(g.attrExists("forcing_wall_omega"));
  }
  std::filesystem::remove(file);
}
