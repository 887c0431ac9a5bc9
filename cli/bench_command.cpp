// gouge bench [SCENE] [--set k=v ...] [--repeat n] [--threads t]: times the shear of a scene
// (default scenes/bench-le.toml) and prints particle-steps per second (whole shear, and the
// measured part alone, i.e. steady flow), steps per second, wall time per unit strain and the
// split over force loop, neighbour search, integration and measurement, from the simulator's
// own timers (RunInfo), then the measured p, σ_xy, μ (mean ± error) for a physics check.
// Writes no file. `gouge bench precision ...` is the work–precision study
// (cli/bench_precision_command.cpp), a sub-subcommand: CLI11 matches the word "precision" as
// the subcommand before it would fill the SCENE positional, and this callback then does nothing.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "gouge/dem/io/scene_toml.hpp"
#include "gouge/dem/shear.hpp"

namespace gouge::cli {
namespace {

struct BenchArgs {
  std::string scene = "scenes/bench-le.toml";
  std::vector<std::string> set;
  int repeat = 1;
  int threads = 0;  // 0: the scene's run.threads
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void run(const BenchArgs& args) {
  std::vector<std::string> set = args.set;
  if (args.threads > 0) set.push_back(fmt::format("run.threads={}", args.threads));
  const dem::Scene scene = dem::io::load_scene(args.scene, set);
  std::vector<double> rates, steady;
  fmt::print("# gouge bench {}  n = {}  threads = {}\n", args.scene, scene.particles.n, scene.run.threads);
  fmt::print("{:>6} {:>16} {:>16} {:>12} {:>14} {:>7} {:>7} {:>7} {:>7} {:>9}\n", "repeat", "particle-steps/s",
             "steady p-steps/s", "steps/s", "s per strain", "force", "neigh", "integ", "meas", "rebuilds");
  for (int r = 0; r < args.repeat; ++r) {
    const dem::RunOutput out = dem::run_shear(scene);
    const dem::RunInfo& i = out.info;
    const double steps = static_cast<double>(i.steps_transient + i.steps_measure);
    const double strain = scene.run.strain_transient + scene.run.strain_measure;
    const double t = i.wall_time_seconds > 0 ? i.wall_time_seconds : 1e-300;
    const double tm = i.wall_time_measure_seconds > 0 ? i.wall_time_measure_seconds : 1e-300;
    const double steady_rate = double(scene.particles.n) * double(i.steps_measure) / tm;
    auto share = [t](double s) { return fmt::format("{:.0f}%", 100.0 * s / t); };
    fmt::print("{:>6} {:>16.4g} {:>16.4g} {:>12.4g} {:>14.4g} {:>7} {:>7} {:>7} {:>7} {:>9}\n", r + 1,
               i.particle_steps_per_second, steady_rate, steps / t, t / strain, share(i.seconds_force),
               share(i.seconds_neighbors), share(i.seconds_integrate), share(i.seconds_measure),
               i.neighbor_rebuilds);
    rates.push_back(i.particle_steps_per_second);
    steady.push_back(steady_rate);
    if (r == 0) {
      fmt::print("# dt = {:.6g}, t_c = {:.6g}, steps per unit strain = {:.6g}\n", i.dt, i.t_c,
                 1.0 / (scene.drive.inertial_number * i.dt));
      for (const auto& e : out.summary)
        if (e.name == "p_mean_stress" || e.name == "sigma_xy" || e.name == "sigma_yy" || e.name == "mu" || e.name == "Z" ||
            e.name == "chi")
          fmt::print("# {:<9} = {:.5g} ± {:.2g} [{}]\n", e.name, e.value.mean, e.value.error(), e.unit);
    }
  }
  fmt::print("median particle-steps/s: {:.4g}  (steady flow only: {:.4g})\n", median(rates), median(steady));
}

}  // namespace

void register_bench(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  auto* sub = app.add_subcommand("bench", "Time the shear of a scene: particle-steps/s and where the time goes");
  sub->add_option("scene", args->scene, "scene file (default scenes/bench-le.toml)")->check(CLI::ExistingFile);
  sub->add_option("--set", args->set, "override one scene key (repeatable)")->allow_extra_args(false);
  sub->add_option("--repeat", args->repeat, "number of timed runs (median reported)")->check(CLI::Range(1, 1000));
  sub->add_option("--threads", args->threads, "OpenMP threads (sets run.threads)")->check(CLI::Range(1, 256));
  register_bench_precision(*sub);
  CLI::App* precision = sub->get_subcommand("precision");
  sub->callback([args, precision] {
    if (precision->parsed()) return;  // `gouge bench precision`: its own callback ran
    run(*args);
  });
}

}  // namespace gouge::cli
