// Google Benchmark of one DEM step (a command, not a test): particle-steps/s of the force loop
// + integration + neighbour search in steady shear of the bench scene (scenes/bench-le.toml:
// bidisperse 1 : 1.4, φ = 0.82 Lees–Edwards or rough walls, Δ = 1e-3, I = 0.012, dt = t_c/50).
//   build/bench/bench_dem_step --benchmark_counters_tabular=true --benchmark_repetitions=3
//       --benchmark_report_aggregates_only=true   (one command line)
// Families (docs/performance.md has the table and the commands):
//   BM_spec_*    each specialisation against the general instantiation on the SAME physical scene
//                (e.g. a μ_p = 0 scene run by the frictional law with μ_p = 0, and by the
//                frictionless one), so the ratio is the specialisation's own speed-up
//   BM_walls     the walls drive (its own scene)
//   BM_law_*     the linear and the Hertz–Mindlin law (contact.law) on the same prepared state,
//                same dt (the linear law's t_c/50): the law's own cost per step
//   BM_sample    a sample step (all [measure] switches on) against a plain step
//   BM_skin      Verlet skin scan (argument: skin in 1/100 D̄)
//   BM_sort      spatial re-sorting at every rebuild (so also at the start) against none (arguments: N, 1 or 0)
//   BM_threads   OpenMP steps (arguments: N, threads), 100 steps per iteration, wall-clock rate
//   BM_capacity  the machine's two-core capacity at that moment: two independent serial runs of
//                BM_threads/N/1's scene side by side in two threads (argument: N), their summed
//                rate — the ceiling for BM_threads/N/2, measured in the same process
// Prepared states are cached per (N, drive, μ_p, e), so each is sheared once per process.
#include <benchmark/benchmark.h>
#if defined(GOUGE_HAVE_OPENMP)
#include <omp.h>
#endif

#include <map>
#include <numbers>
#include <thread>
#include <tuple>

#include "gouge/dem/boundary/lees_edwards.hpp"
#include "gouge/dem/boundary/rough_walls.hpp"
#include "gouge/dem/contact/contact_parameters.hpp"
#include "gouge/dem/contact/hertz_mindlin.hpp"
#include "gouge/dem/contact/linear_spring_dashpot.hpp"
#include "gouge/dem/integrate/velocity_verlet.hpp"
#include "gouge/dem/shear_state.hpp"

using namespace gouge::dem;

namespace {

Scene bench_scene(int n, DriveMode mode, double mu_p, double e) {
  Scene sc;
  sc.particles.n = n;
  sc.particles.seed = 4928;
  sc.drive.mode = mode;
  sc.drive.control = Control::volume;
  sc.drive.phi = 0.82;
  sc.drive.inertial_number = 0.012;
  sc.contact.mu_p = mu_p;
  sc.contact.restitution = e;
  sc.run.strain_transient = 0.05;
  sc.run.strain_measure = 0.01;
  sc.run.sample_every = 0.01;
  return sc;
}

// A sheared state of the scene (short transient after preparation), cached.
const RunState& prepared(int n, DriveMode mode, double mu_p, double e) {
  static std::map<std::tuple<int, int, double, double>, RunState> cache;
  const auto key = std::make_tuple(n, static_cast<int>(mode), mu_p, e);
  auto it = cache.find(key);
  if (it == cache.end()) {
    RunState s;
    run_shear(bench_scene(n, mode, mu_p, e), {}, s);
    it = cache.emplace(key, std::move(s)).first;
  }
  return it->second;
}

struct Setup {
  int n = 1000;
  DriveMode mode = DriveMode::lees_edwards;
  double mu_p = 0.3, e = 0.5;  // the scene
  double skin = 0.3;
  int sort_every = 0;
  int threads = 1;
  bool sample = false;
  int batch = 1;  // plain steps per benchmark iteration, one Simulation::advance call
};

// Simulation<Law, DriveT> of the scene in `u` on `s` (a copy of its prepared state), with its
// initial forces.
template <class Law, class DriveT>
Simulation<Law, DriveT> make_simulation(RunState& s, const Setup& u) {
  const double d_small = 2.0 / (1.0 + 1.4);
  const double m = std::numbers::pi * d_small * d_small / 4;
  const auto cp = normal_contact_parameters(1e-3, u.e, m, m);
  Law law;
  double zeta = cp.zeta;
  if constexpr (requires { law.k_h; }) {
    const auto hp = hertz_contact_parameters(1e-3, u.e, m, m);
    law.k_h = hp.k_h;
    law.kt_over_kn = 0.5;
    zeta = hp.zeta;
  } else {
    law.k_n = cp.k_n;
    law.k_t = 0.5 * cp.k_n;
  }
  law.mu_p = u.mu_p;
  law.dt = 0.02 * cp.t_c;
  DriveT drive;
  if constexpr (std::is_same_v<DriveT, RoughWalls>) drive.inertial_number = 0.012;
  else drive.control = LeesEdwards::BoxControl::fixed;
  Simulation<Law, DriveT> sim(s, law, drive, zeta, u.skin, u.threads);
  sim.set_sort_every(u.sort_every > 0 ? 1 : 0);  // re-sorting runs start in cell order (as run_shear)
  sim.initialize();
  sim.set_sort_every(u.sort_every);
  return sim;
}

// Times steps of Simulation<Law, DriveT> on the prepared state of the scene in `u`.
template <class Law, class DriveT>
void time_steps(benchmark::State& st, const Setup& u) {
  RunState s = prepared(u.n, u.mode, u.mu_p, u.e);
  Simulation<Law, DriveT> sim = make_simulation<Law, DriveT>(s, u);
  ContactSample cs;
  LogHistogram pdf(48, 1e-6, 10);
  cs.want_sliding_velocity = cs.want_noise = true;
  cs.want_pdf = Law::has_tangential_history;
  cs.mu_p = u.mu_p;
  cs.pdf = &pdf;
  const std::int64_t r0 = s.rebuilds;
  for (auto _ : st) {
    if (u.sample) {
      cs.reset();
      sim.template step<true>(&cs);
    } else if (u.batch > 1) {
      sim.advance(u.batch);
    } else {
      sim.template step<false>();
    }
  }
  const double steps = double(st.iterations()) * (u.sample ? 1 : u.batch);
  st.counters["particle_steps_per_s"] = benchmark::Counter(double(s.n_free) * steps, benchmark::Counter::kIsRate);
  st.counters["pairs"] = double(s.pairs.size());
  st.counters["steps_per_rebuild"] = steps / double(std::max<std::int64_t>(1, s.rebuilds - r0));
}

// --- specialisations, same physical scene, general vs specialised instantiation ---
void BM_spec_general(benchmark::State& st) {  // the bench scene itself: μ_p = 0.3, e = 0.5
  time_steps<FrictionalDamped, LeesEdwards>(st, {});
}
void BM_spec_mu0_general(benchmark::State& st) {
  time_steps<FrictionalDamped, LeesEdwards>(st, {.mu_p = 0.0});
}
void BM_spec_mu0_frictionless(benchmark::State& st) {
  time_steps<FrictionlessDamped, LeesEdwards>(st, {.mu_p = 0.0});
}
void BM_spec_e1_general(benchmark::State& st) {  // ζ = 0: the dashpot terms run with η_n = 0
  time_steps<FrictionalDamped, LeesEdwards>(st, {.e = 1.0});
}
void BM_spec_e1_elastic(benchmark::State& st) {
  time_steps<FrictionalElastic, LeesEdwards>(st, {.e = 1.0});
}
void BM_spec_mu0e1_general(benchmark::State& st) {
  time_steps<FrictionalDamped, LeesEdwards>(st, {.mu_p = 0.0, .e = 1.0});
}
void BM_spec_mu0e1_frictionless_elastic(benchmark::State& st) {
  time_steps<FrictionlessElastic, LeesEdwards>(st, {.mu_p = 0.0, .e = 1.0});
}
void BM_walls(benchmark::State& st) {
  time_steps<FrictionalDamped, RoughWalls>(st, {.mode = DriveMode::walls});
}
void BM_law_linear(benchmark::State& st) { time_steps<FrictionalDamped, LeesEdwards>(st, {}); }
void BM_law_hertz(benchmark::State& st) { time_steps<HertzFrictionalDamped, LeesEdwards>(st, {}); }
void BM_sample_off(benchmark::State& st) { time_steps<FrictionalDamped, LeesEdwards>(st, {}); }
void BM_sample_on(benchmark::State& st) { time_steps<FrictionalDamped, LeesEdwards>(st, {.sample = true}); }
void BM_skin(benchmark::State& st) {
  time_steps<FrictionalDamped, LeesEdwards>(st, {.n = static_cast<int>(st.range(0)), .skin = 0.01 * double(st.range(1))});
}
void BM_sort(benchmark::State& st) {
  time_steps<FrictionalDamped, LeesEdwards>(st, {.n = static_cast<int>(st.range(0)), .sort_every = static_cast<int>(st.range(1))});
}
void BM_threads(benchmark::State& st) {  // as run_shear steps: runs of 100 steps, re-sort every 10th rebuild
  time_steps<FrictionalDamped, LeesEdwards>(
      st, {.n = static_cast<int>(st.range(0)), .sort_every = 10, .threads = static_cast<int>(st.range(1)), .batch = 100});
}
void BM_capacity(benchmark::State& st) {  // BM_threads/N/1 twice at once, each on its own state
  const Setup u{.n = static_cast<int>(st.range(0)), .sort_every = 10, .threads = 1, .batch = 100};
  RunState s0 = prepared(u.n, u.mode, u.mu_p, u.e), s1 = s0;
  auto sim0 = make_simulation<FrictionalDamped, LeesEdwards>(s0, u);
  auto sim1 = make_simulation<FrictionalDamped, LeesEdwards>(s1, u);
  for (auto _ : st) {
#if defined(GOUGE_HAVE_OPENMP)
    // a bound team, as the threaded step's (a thread started per batch would begin on the
    // first one's core and take milliseconds to move)
#pragma omp parallel num_threads(2) proc_bind(spread)
    (omp_get_thread_num() == 0 ? sim0 : sim1).advance(u.batch);
#else
    std::thread other([&] { sim1.advance(u.batch); });
    sim0.advance(u.batch);
    other.join();
#endif
  }
  const double steps = double(st.iterations()) * u.batch;
  st.counters["particle_steps_per_s"] = benchmark::Counter(2.0 * double(s0.n_free) * steps, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_spec_general)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_spec_mu0_general)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_spec_mu0_frictionless)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_spec_e1_general)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_spec_e1_elastic)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_spec_mu0e1_general)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_spec_mu0e1_frictionless_elastic)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_walls)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_law_linear)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_law_hertz)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_sample_off)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_sample_on)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_skin)->ArgsProduct({{1000}, {10, 15, 20, 30, 40}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_sort)->ArgsProduct({{1000, 10000}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_threads)->ArgsProduct({{1000, 4000, 10000}, {1, 2}})->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_capacity)->Arg(4000)->Arg(10000)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
