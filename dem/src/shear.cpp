// run_shear: preparation (placement, compression), transient shear, sampled measurement.
// The contact law × drive combination is chosen once here; the instantiated combinations are
// the eight listed in dispatch() at the bottom of this file. docs/dem.md describes the protocol.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <fmt/format.h>

#include "gouge/dem/boundary/lees_edwards.hpp"
#include "gouge/dem/boundary/rough_walls.hpp"
#include "gouge/dem/contact/contact_parameters.hpp"
#include "gouge/dem/contact/linear_spring_dashpot.hpp"
#include "gouge/dem/integrate/velocity_verlet.hpp"
#include "gouge/dem/io/scene_toml.hpp"
#include "gouge/dem/observe/contact_sample.hpp"
#include "gouge/dem/prepare/placement.hpp"
#include "gouge/dem/run/checkpoint.hpp"
#include "gouge/dem/run/protocol.hpp"
#include "gouge/dem/run_plan.hpp"
#include "gouge/dem/shear.hpp"
#include "gouge/dem/shear_state.hpp"
#include "gouge/support/error.hpp"

namespace gouge::dem {

void validate_scene(const Scene& sc) {
  // Every key's own range lives once, in the scene key table (io/scene_toml.cpp); here only
  // what a single key's range cannot say.
  io::validate(sc);
  // The tangential stick mode is stiffer than the normal one when k_t/k_n > 1/2: its blow-up
  // dt scales as sqrt(k_n/k_t) (docs/work_precision.md, stability limits), so the limit 0.2,
  // set with a margin ≥ 2 for k_t/k_n = 1/2, shrinks with it.
  const double dt_max = 0.2 * std::min(1.0, std::sqrt(0.5 / sc.contact.kt_over_kn));
  if (sc.run.dt_over_tc > dt_max)
    throw ConfigError("run.dt_over_tc", sc.run.dt_over_tc,
                      fmt::format("(0, {:.3g}]: 0.2·min(1, sqrt(0.5/contact.kt_over_kn)) (tangential-spring "
                                  "stability)", dt_max));
  (void)plan_run(sc);  // step counts that cannot run, samples shorter than a step
#if !defined(GOUGE_HAVE_OPENMP)
  if (sc.run.threads != 1) throw ConfigError("run.threads", sc.run.threads, "1 (this build has no OpenMP)");
#endif
}

namespace {

using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

constexpr double kPi = std::numbers::pi;

// Free disks (and, in walls mode, the glued wall disks) of a scene, placed at phi_init.
void build_particles(const Scene& sc, RunState& s, double& free_area, double& wall_half_area) {
  std::mt19937_64 rng(sc.particles.seed);
  const int n = sc.particles.n;
  const std::vector<double> d = disk_diameters(n, sc.particles.size_ratio, sc.particles.polydispersity);
  std::vector<double> r(d.size());
  for (std::size_t k = 0; k < d.size(); ++k) r[k] = 0.5 * d[k];
  free_area = 0;
  for (double v : r) free_area += kPi * v * v;
  const double r_max = *std::max_element(r.begin(), r.end());
  const double r_cut = 2 * r_max + sc.run.skin;
  const double phi0 = sc.prepare.phi_init;
  std::vector<double> x, y, rr = r;
  int n_bottom = 0, n_top = 0;
  std::vector<double> wx, wy, wr;
  wall_half_area = 0;
  if (sc.drive.mode == DriveMode::lees_edwards) {
    const double L = std::sqrt(free_area / phi0);
    // at the densest state reached (φ ≈ 0.9) the box must still exceed two cut-offs
    if (L * std::sqrt(phi0 / 0.9) <= 2 * r_cut)
      throw ConfigError("particles.n", n, fmt::format(">= a box wider than two neighbour cut-offs ({:.3g} D)", 2 * r_cut));
    s.L_x = s.L_y = L;
    place_random(x, y, r, {L, 0.0, L, true}, rng, phi0);
  } else {
    const double Lx = std::sqrt(free_area / (phi0 * sc.drive.aspect));
    const double H_free = sc.drive.aspect * Lx;
    if (Lx <= 2 * r_cut)
      throw ConfigError("particles.n", n,
                        fmt::format(">= a layer wider than two neighbour cut-offs ({:.3g} D; or lower drive.aspect)", 2 * r_cut));
    s.L_x = Lx;
    // Wall disks: the same size distribution, random order, tiling L_x (small gaps, none a disk can pass).
    const double ds = *std::min_element(d.begin(), d.end()), dl = *std::max_element(d.begin(), d.end());
    const int n_w = std::max(3, static_cast<int>(std::floor(Lx)));
    double rw_max = 0;
    for (int wall = 0; wall < 2; ++wall) {
      std::vector<double> rad(n_w);
      for (int k = 0; k < n_w; ++k) {
        const double u = uniform01(rng);
        rad[k] = 0.5 * (sc.particles.polydispersity == Polydispersity::bidisperse ? (u < 0.5 ? ds : dl)
                                                                                    : ds + (dl - ds) * u);
        rw_max = std::max(rw_max, rad[k]);
      }
      double sum = 0;
      for (int k = 0; k < n_w; ++k) sum += rad[k] + rad[(k + 1) % n_w];
      const double c = Lx / sum;
      double xc = Lx * uniform01(rng);
      for (int k = 0; k < n_w; ++k) {
        wx.push_back(xc - Lx * std::floor(xc / Lx));
        wy.push_back(wall);  // 0 bottom, 1 top: set below
        wr.push_back(rad[k]);
        xc += c * (rad[k] + rad[(k + 1) % n_w]);
      }
    }
    n_bottom = n_top = n_w;
    place_random(x, y, r, {Lx, rw_max, rw_max + H_free, false}, rng, phi0);
    s.wall_bottom_y = 0;
    s.wall_top_y = 2 * rw_max + H_free;
    for (std::size_t k = 0; k < wy.size(); ++k) {
      wy[k] = wy[k] == 0 ? s.wall_bottom_y : s.wall_top_y;
      wall_half_area += 0.5 * kPi * wr[k] * wr[k];
    }
  }
  x.insert(x.end(), wx.begin(), wx.end());
  y.insert(y.end(), wy.begin(), wy.end());
  rr.insert(rr.end(), wr.begin(), wr.end());
  s.n_free = n;
  s.n_bottom = n_bottom;
  s.n_top = n_top;
  const std::size_t N = rr.size();
  s.x = std::move(x);
  s.y = std::move(y);
  s.radius = rr;
  assign_disks_at_rest(s, n);  // wall disks (index ≥ n) are immovable
  double top_mass = 0;
  for (std::size_t a = static_cast<std::size_t>(n + n_bottom); a < N; ++a) top_mass += s.mass[a];
  s.wall_top_mass = sc.drive.wall_mass * top_mass;
}

// Accumulators of one run's measurement phase.
struct Recorder {
  const Scene& sc;
  bool walls, pressure_le, frictional;
  double k_n, delta, free_area, wall_half_area;
  std::vector<Series> series;
  // The pressure of μ, I and Δ at each sample, whatever the [measure] switches: the normal
  // stress on the shear plane, σ_yy (walls: σ_yy_wall, the wall load). docs/schema.md.
  std::vector<double> p_shear;
  LogHistogram pdf;
  // profiles: total and per block
  int bins, blocks;
  std::vector<double> vsum, areasum, Hsum;
  std::vector<std::int64_t> cnt;
  std::vector<std::vector<double>> bvsum;
  std::vector<std::vector<std::int64_t>> bcnt;
  double H_sum = 0;
  std::int64_t profile_samples = 0;

  Recorder(const Scene& scene, bool walls_, bool frictional_, double k_n_, double free_area_, double wall_half_area_)
      : sc(scene), walls(walls_), frictional(frictional_), k_n(k_n_), delta(scene.contact.delta),
        free_area(free_area_), wall_half_area(wall_half_area_) {
    pressure_le = !walls && sc.drive.control == Control::pressure;
    const auto& M = sc.measure;
    add("strain", "1", "strain since start of measurement");
    add("time", "D*sqrt(rho/p)", "time since start of measurement");
    if (M.stress) {
      add("sigma_xx", "p", "contact + kinetic virial stress of the free disks, xx (compression positive)");
      add("sigma_yy", "p", "contact + kinetic virial stress of the free disks, yy (compression positive)");
      add("sigma_xy", "p", "contact + kinetic virial stress of the free disks, xy (sigma_xy > 0 resists the imposed shear)");
      add("p_mean_stress", "p", "(sigma_xx + sigma_yy)/2, the mean normal stress (mu, I and Delta use sigma_yy; docs/schema.md)");
      add("mu", "1", "sigma_xy/sigma_yy of the sample (instantaneous; /summary/mu is the ratio of the means)");
      if (walls) {
        add("sigma_yy_wall", "p", "yy stress from the forces of the disks on the top and bottom walls");
        add("sigma_xy_wall", "p", "xy stress from the forces of the disks on the top and bottom walls");
        add("mu_wall", "1", "sigma_xy_wall/sigma_yy_wall of the sample (instantaneous; /summary/mu_wall is the ratio of the means)");
      }
    }
    if (walls) {
      add("I_wall", "1", "V/H, H the gap between the walls' disk centres");
      add("H", "D", "H, the gap between the walls' disk centres");
    }
    if (pressure_le) add("L_y", "D", "box height under the barostat");
    if (M.structure) {
      add("phi", "1", "packing fraction");
      add("Z", "1", "2 n_free_free / n_free: free-free contacts (f_N > 0) per free disk, rattlers included (the headline convention; = Z_free_free)");
      add("Z_free_free", "1", "2 n_free_free / n_free, as Z");
      add("Z_all", "1", "(2 n_free_free + n_free_wall) / n_free: free-wall contacts counted too");
    }
    if (M.chi) {
      add("chi", "1", "fraction of free-free contacts (f_N > 0) where the Coulomb cap was applied in the force evaluation (the headline convention; = chi_free_free)");
      add("chi_free_free", "1", "as chi");
      add("chi_all", "1", "fraction of all contacts (free-free and free-wall, f_N > 0) where the Coulomb cap was applied");
    }
    if (M.sliding_velocity) {
      add("L_T_rms", "gammadot*D", "rms tangential slip speed at sliding contacts over gammadot D");
      add("L_T_mean", "gammadot*D", "mean tangential slip speed at sliding contacts over gammadot D");
    }
    if (M.noise)
      add("R", "1",
          pressure_fixed_volume()
              ? "(1/2) m <u_N^2> / ((1/2) k_n Delta^2 D^2), Delta = <sigma_yy>/k_n with <sigma_yy> the mean over the measured strain (/info p_ref), u_N normal relative velocity over contacts, m the pair's reduced mass"
              : "(1/2) m <u_N^2> / ((1/2) k_n Delta^2 D^2), Delta = p/k_n at the imposed p = 1 (/info p_ref), u_N normal relative velocity over contacts, m the pair's reduced mass");
    add("n_contacts", "1", "contacts at the sample, free-free and free-wall (overlap h > 0 and f_N > 0)");
    add("n_clipped", "1", "overlapping pairs (h > 0) whose f_N the dashpot clipped to 0: not contacts");
    if (M.pdf_x && frictional) pdf = LogHistogram(M.pdf_bins, M.pdf_x_min, M.pdf_x_max);
    bins = M.profile_bins;
    blocks = M.blocks;
    vsum.assign(bins, 0);
    areasum.assign(bins, 0);
    cnt.assign(bins, 0);
    bvsum.assign(blocks, std::vector<double>(bins, 0));
    bcnt.assign(blocks, std::vector<std::int64_t>(bins, 0));
  }
  // Lees–Edwards at imposed volume: the pressure is measured, not imposed
  bool pressure_fixed_volume() const { return !walls && sc.drive.control == Control::volume; }
  void add(const char* name, const char* unit, const char* desc) { series.push_back({name, unit, desc, {}}); }
  void push(const char* name, double v) {
    for (auto& s : series)
      if (s.name == name) { s.values.push_back(v); return; }
  }
  const std::vector<double>& values(const char* name) const {
    for (auto& s : series) if (s.name == name) return s.values;
    throw std::logic_error(std::string("Recorder: no series ") + name);
  }
  // The accumulators (a checkpoint's part of the observers).
  void serialize(Archive& ar) {
    ar.tag(0x5245434f);  // "RECO"
    std::uint64_t ns = series.size();
    ar.value(ns);
    if (ar.loading() && ns != series.size())
      throw CheckpointError("checkpoint's time series do not match the scene's [measure] keys");
    for (auto& se : series) ar.vector(se.values);
    ar.vector(p_shear);
    ar.vector(pdf.counts);
    ar.value(pdf.below);
    ar.value(pdf.above);
    ar.value(pdf.total);
    ar.vector(vsum);
    ar.vector(areasum);
    ar.vector(cnt);
    for (auto& v : bvsum) ar.vector(v);
    for (auto& v : bcnt) ar.vector(v);
    ar.value(H_sum);
    ar.value(profile_samples);
  }
  bool has(const char* name) const {
    for (auto& s : series) if (s.name == name) return true;
    return false;
  }

  template <class Drive>
  void record(const RunState& s, const Drive& drive, const ContactSample& cs, double strain, double time, int block) {
    const auto& M = sc.measure;
    push("strain", strain);
    push("time", time);
    const double A = drive.area(s);
    const AffineFlow u = drive.flow(s);
    double kxx = 0, kyy = 0, kxy = 0;
    for (int a = 0; a < s.n_free; ++a) {
      const double wx = s.vx[a] - u(s.y[a]), wy = s.vy[a];
      kxx += s.mass[a] * wx * wx;
      kyy += s.mass[a] * wy * wy;
      kxy += s.mass[a] * wx * wy;
    }
    const double sxx = (cs.w_xx + kxx) / A, syy = (cs.w_yy + kyy) / A;
    const double sxy = -(0.5 * (cs.w_xy + cs.w_yx) + kxy) / A;
    double syw = 0, sxyw = 0;
    if (walls) {
      double btx = 0, bty = 0, ttx = 0, tty = 0;
      for (int a = s.n_free; a < s.n_free + s.n_bottom; ++a) { btx += s.fx[a]; bty += s.fy[a]; }
      for (int a = s.n_free + s.n_bottom; a < s.n_total(); ++a) { ttx += s.fx[a]; tty += s.fy[a]; }
      syw = (tty - bty) / (2 * s.L_x);
      sxyw = (btx - ttx) / (2 * s.L_x);
    }
    p_shear.push_back(walls ? syw : syy);
    if (M.stress) {
      push("sigma_xx", sxx);
      push("sigma_yy", syy);
      push("sigma_xy", sxy);
      push("p_mean_stress", 0.5 * (sxx + syy));
      push("mu", sxy / syy);
      if (walls) {
        push("sigma_yy_wall", syw);
        push("sigma_xy_wall", sxyw);
        push("mu_wall", sxyw / syw);
      }
    }
    const double H = s.wall_top_y - s.wall_bottom_y;
    if (walls) {
      push("I_wall", s.wall_V / H);
      push("H", H);
    }
    if (pressure_le) push("L_y", s.L_y);
    if (M.structure) {
      push("phi", (free_area + wall_half_area) / A);
      const double z_ff = 2.0 * double(cs.n_free_free) / s.n_free;
      push("Z", z_ff);
      push("Z_free_free", z_ff);
      push("Z_all", double(cs.n_free_free + cs.n_contacts) / s.n_free);  // 2 n_ff + n_fw
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (M.chi) {
      const double chi_ff = cs.n_free_free > 0 ? double(cs.n_sliding_free_free) / double(cs.n_free_free) : nan;
      push("chi", chi_ff);
      push("chi_free_free", chi_ff);
      push("chi_all", cs.n_contacts > 0 ? double(cs.n_sliding) / double(cs.n_contacts) : nan);
    }
    if (M.sliding_velocity) {
      const double g = s.gammadot;  // D̄ = 1
      push("L_T_rms", cs.n_slip > 0 ? std::sqrt(cs.slip2_sum / cs.n_slip) / g : nan);
      push("L_T_mean", cs.n_slip > 0 ? cs.slip_sum / cs.n_slip / g : nan);
    }
    if (M.noise) push("R", cs.n_free_free > 0 ? cs.m_un2_sum / cs.n_free_free / (k_n * delta * delta) : nan);
    push("n_contacts", double(cs.n_contacts));
    push("n_clipped", double(cs.n_clipped));
    // velocity and density profiles (walls: always, for I_bulk; lees-edwards: when asked)
    if (walls || M.profile) {
      const double y0 = walls ? s.wall_bottom_y : 0.0;
      const double Ly = walls ? H : s.L_y;
      const double bin_area = s.L_x * Ly / bins;
      for (int a = 0; a < s.n_free; ++a) {
        double y = s.y[a] - y0, vx = s.vx[a];
        if (!walls) {
          const double k = std::floor(y / Ly);
          y -= k * Ly;
          vx -= k * s.gammadot * Ly;
        }
        const int b = std::clamp(static_cast<int>(y / Ly * bins), 0, bins - 1);
        vsum[b] += vx;
        ++cnt[b];
        areasum[b] += kPi * s.radius[a] * s.radius[a] / bin_area;
        bvsum[block][b] += vx;
        ++bcnt[block][b];
      }
      H_sum += Ly;
      ++profile_samples;
    }
  }

  // Slope of vx(y) over bins with centres in the central half of the gap.
  double fit_slope(const std::vector<double>& vs, const std::vector<std::int64_t>& c, double Ly) const {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    for (int b = 0; b < bins; ++b) {
      const double f = (b + 0.5) / bins;
      if (f < 0.25 || f > 0.75 || c[b] == 0) continue;
      const double yv = f * Ly, v = vs[b] / c[b];
      sx += yv; sy += v; sxx += yv * yv; sxy += yv * v;
      ++m;
    }
    if (m < 2) return std::numeric_limits<double>::quiet_NaN();
    return (m * sxy - sx * sy) / (m * sxx - sx * sx);
  }
};

// ---- the protocol of a shear run: prepare, transient, measure (run/protocol.hpp) ----

// A wall-clock point in a checkpoint: saved as the seconds since it, restored as now minus
// those (wall times only feed the run's timing attributes, never its results).
void serialize_clock(Archive& ar, clock_type::time_point& t) {
  double since = ar.loading() ? 0.0 : seconds_since(t);
  ar.value(since);
  if (ar.loading())
    t = clock_type::now() - std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(since));
}

// What the phases of one run share: the scene, the run's facts, the observers and the guard.
template <class Law, class DriveT>
struct RunContext {
  static constexpr bool walls = std::is_same_v<DriveT, RoughWalls>;
  RunContext(const Scene& sc_, const ProgressCallback& progress_, RunInfo& info_, Recorder& rec_,
             std::function<void()> guard_)
      : sc(sc_), progress(progress_), info(info_), rec(rec_), guard(std::move(guard_)) {}
  const Scene& sc;
  const ProgressCallback& progress;
  RunInfo& info;
  Recorder& rec;                       // the measure phase's observers
  std::function<void()> guard;         // NaN / overlap / gap check
  double dt = 0, t_c = 0, free_area = 0;
  double mu_p = 0;
  // from the start of shear (TransientPhase::begin), for the run's timings
  StepTimers timers0;
  std::int64_t rebuilds0 = 0;
  clock_type::time_point t_shear;
  double seconds_measure = 0;

  void report(const char* phase, double strain, double target, std::int64_t steps, double secs) const {
    if (progress) progress(Progress{phase, strain, target, steps, secs});
  }
  // What carries over between phases; `timers` are the simulation's (restarted at 0 by a
  // resumed run: timers0 then holds minus the time spent before the checkpoint).
  void serialize(Archive& ar, const StepTimers& timers) {
    ar.tag(0x43545854);  // "CTXT"
    ar.value(info.steps_prepare);
    ar.value(info.steps_transient);
    ar.value(info.steps_measure);
    ar.value(info.L_x);
    ar.value(info.L_y);
    ar.value(rebuilds0);
    StepTimers spent{timers.force - timers0.force, timers.neighbors - timers0.neighbors,
                     timers.integrate - timers0.integrate};
    ar.value(spent);
    if (ar.loading()) timers0 = {timers.force - spent.force, timers.neighbors - spent.neighbors,
                                 timers.integrate - spent.integrate};
    serialize_clock(ar, t_shear);
    ar.value(seconds_measure);
  }
};

// Compression to the target pressure (or φ), checked at the end of windows of steps over which
// the pressure on the walls (or in the box) is averaged.
template <class Law, class DriveT>
class PreparePhase final : public Phase<Simulation<Law, DriveT>> {
  using Sim = Simulation<Law, DriveT>;
  static constexpr bool walls = RunContext<Law, DriveT>::walls;

 public:
  explicit PreparePhase(RunContext<Law, DriveT>& c)
      : c_(c), window_(std::max<std::int64_t>(200, std::llround(20 * c.t_c / c.dt))) {}
  const char* name() const override { return "prepare"; }
  void begin(Sim&) override {
    t0_ = clock_type::now();
    c_.report("prepare", 0, c_.sc.prepare.max_time, 0, 0);
  }
  std::int64_t plain_steps_before_event(std::int64_t steps) const override { return window_ - steps % window_; }
  bool wants_every_step() const override { return true; }
  void on_step(const Sim& sim) override {
    const RunState& s = sim.state();
    if constexpr (walls) {
      double fb = 0;
      for (int a = s.n_free; a < s.n_free + s.n_bottom; ++a) fb -= s.fy[a];
      acc_a_ += s.wall_top_fy / s.L_x;
      acc_b_ += fb / s.L_x;
    } else {
      acc_a_ += 0.5 * (s.sigma_xx_last + s.sigma_yy_last);
    }
  }
  // The end of a window: converged, or go on (or give up past prepare.max_time).
  std::int64_t event(Sim& sim, std::int64_t steps) override {
    const Scene& sc = c_.sc;
    const RunState& s = sim.state();
    const double tol = sc.prepare.tolerance;
    const auto window = static_cast<double>(window_);
    if constexpr (walls) {
      done_ = std::abs(acc_a_ / window - 1) < tol && std::abs(acc_b_ / window - 1) < tol;
    } else if (sc.drive.control == Control::volume) {
      done_ = std::abs(c_.free_area / (s.L_x * s.L_y) / sc.drive.phi - 1) < 1e-12;
    } else {
      done_ = std::abs(acc_a_ / window - 1) < tol;
    }
    const double t = static_cast<double>(steps) * c_.dt;
    c_.report("prepare", t, sc.prepare.max_time, steps, seconds_since(t0_));
    if (!done_ && t > sc.prepare.max_time)
      throw NumericalError(fmt::format(
          "preparation did not reach the target {} within prepare.max_time = {:g} (reached {:.4g}); "
          "raise prepare.max_time or prepare.tolerance",
          walls ? "wall force p L_x" : (sc.drive.control == Control::volume ? "packing fraction" : "pressure"),
          sc.prepare.max_time,
          !walls && sc.drive.control == Control::volume ? c_.free_area / (s.L_x * s.L_y) : acc_a_ / window));
    acc_a_ = acc_b_ = 0;
    return 0;
  }
  bool done() const override { return done_; }
  void end(Sim&, std::int64_t steps) override { c_.info.steps_prepare = steps; }
  void serialize(Archive& ar) override {
    ar.value(acc_a_);
    ar.value(acc_b_);
    ar.value(done_);
    serialize_clock(ar, t0_);
  }

 private:
  RunContext<Law, DriveT>& c_;
  std::int64_t window_;
  double acc_a_ = 0, acc_b_ = 0;  // the window's sums (walls: top, bottom wall force / (p L_x))
  bool done_ = false;
  clock_type::time_point t0_;
};

// Shear from rest to steady flow over run.strain_transient, not measured.
template <class Law, class DriveT>
class TransientPhase final : public Phase<Simulation<Law, DriveT>> {
  using Sim = Simulation<Law, DriveT>;
  static constexpr bool walls = RunContext<Law, DriveT>::walls;

 public:
  explicit TransientPhase(RunContext<Law, DriveT>& c)
      : c_(c),
        steps_(static_cast<std::int64_t>(std::ceil(c.sc.run.strain_transient / (c.sc.drive.inertial_number * c.dt)))) {}
  const char* name() const override { return "transient"; }
  // The start of shear: the drive switches from compression to shear at I, the disks get the
  // affine velocity profile.
  void begin(Sim& sim) override {
    const Scene& sc = c_.sc;
    RunState& s = sim.state();
    const double I = sc.drive.inertial_number;
    if constexpr (walls) {
      s.wall_drag = 0;
      sim.drive().inertial_number = I;
      const double H = s.wall_top_y - s.wall_bottom_y;
      s.wall_V = I * H;
      s.gammadot = I;
      for (int a = 0; a < s.n_free; ++a) s.vx[a] += -0.5 * s.wall_V + s.wall_V * (s.y[a] - s.wall_bottom_y) / H;
      c_.info.L_x = s.L_x;
      c_.info.L_y = H;
    } else {
      sim.drive().control = sc.drive.control == Control::volume ? LeesEdwards::BoxControl::fixed
                                                                : LeesEdwards::BoxControl::barostat_y;
      s.gammadot = I;
      for (int a = 0; a < s.n_free; ++a) s.vx[a] += I * (s.y[a] - 0.5 * s.L_y);
      c_.info.L_x = s.L_x;
      c_.info.L_y = s.L_y;
    }
    s.strain = 0;
    c_.timers0 = sim.timers();
    c_.rebuilds0 = s.rebuilds;
    c_.t_shear = clock_type::now();
    t0_ = clock_type::now();
  }
  std::int64_t plain_steps_before_event(std::int64_t steps) const override { return steps_ - steps; }
  std::int64_t event(Sim&, std::int64_t) override {
    done_ = true;
    return 0;
  }
  bool done() const override { return done_; }
  void after_chunk(const Sim& sim, std::int64_t k) override {
    if (k % 2000 == 0) c_.report("transient", sim.state().strain, c_.sc.run.strain_transient, k, seconds_since(t0_));
  }
  void end(Sim& sim, std::int64_t steps) override {
    c_.report("transient", sim.state().strain, c_.sc.run.strain_transient, steps, seconds_since(t0_));
    c_.info.steps_transient = steps;
  }
  void serialize(Archive& ar) override {
    ar.value(done_);
    serialize_clock(ar, t0_);
  }

 private:
  RunContext<Law, DriveT>& c_;
  std::int64_t steps_ = 0;  // the phase's length
  bool done_ = false;
  clock_type::time_point t0_;
};

// The measured strain: a sample step every run.sample_every of strain, observed by the
// recorder, run.strain_measure / run.sample_every samples.
template <class Law, class DriveT>
class MeasurePhase final : public Phase<Simulation<Law, DriveT>> {
  using Sim = Simulation<Law, DriveT>;

 public:
  explicit MeasurePhase(RunContext<Law, DriveT>& c) : c_(c) {
    const Scene& sc = c_.sc;
    const double I = sc.drive.inertial_number;
    per_ = std::max<std::int64_t>(1, std::llround(sc.run.sample_every / (I * c_.dt)));
    n_samples_ = std::max<std::int64_t>(1, std::llround(sc.run.strain_measure / sc.run.sample_every));
    target_ = static_cast<double>(per_ * n_samples_) * I * c_.dt;
    cs_.want_sliding_velocity = sc.measure.sliding_velocity;
    cs_.want_noise = sc.measure.noise;
    cs_.want_pdf = sc.measure.pdf_x && Law::has_tangential_history;
    cs_.mu_p = c_.mu_p;
    cs_.pdf = &c_.rec.pdf;
  }
  const char* name() const override { return "measure"; }
  void begin(Sim& sim) override {
    const RunState& s = sim.state();
    strain0_ = s.strain;
    time0_ = s.time;
    t0_ = clock_type::now();
  }
  // per − 1 plain steps, then the sample step
  std::int64_t plain_steps_before_event(std::int64_t steps) const override { return (per_ - 1) - steps % per_; }
  std::int64_t event(Sim& sim, std::int64_t steps) override {
    const RunState& s = sim.state();
    cs_.reset();
    sim.template step<true>(&cs_);
    const auto tm = clock_type::now();
    const int block = static_cast<int>(k_ * c_.rec.blocks / n_samples_);
    c_.rec.record(s, sim.drive(), cs_, s.strain - strain0_, s.time - time0_, block);
    c_.seconds_measure += seconds_since(tm);
    ++k_;
    if (k_ % 20 == 0) c_.report("measure", s.strain - strain0_, target_, steps + 1, seconds_since(t0_));
    return 1;
  }
  bool done() const override { return k_ >= n_samples_; }
  void end(Sim& sim, std::int64_t steps) override {
    c_.guard();
    c_.report("measure", sim.state().strain - strain0_, target_, steps, seconds_since(t0_));
    c_.info.steps_measure = steps;
    c_.info.wall_time_measure_seconds = seconds_since(t0_);
  }
  void serialize(Archive& ar) override {
    ar.value(k_);
    ar.value(strain0_);
    ar.value(time0_);
    serialize_clock(ar, t0_);
  }

 private:
  RunContext<Law, DriveT>& c_;
  std::int64_t per_ = 1, n_samples_ = 1;  // steps per sample (the last one sampled), samples
  std::int64_t k_ = 0;                    // samples taken
  ContactSample cs_;
  double strain0_ = 0, time0_ = 0, target_ = 0;
  clock_type::time_point t0_;
};

template <class Law, class DriveT>
RunOutput run_impl(const Scene& sc, const ProgressCallback& progress, const CheckpointControl& ckpt, RunState& s) {
  constexpr bool walls = std::is_same_v<DriveT, RoughWalls>;
  s = RunState{};
  double free_area = 0, wall_half_area = 0;
  build_particles(sc, s, free_area, wall_half_area);

  const double d_small = 2 * *std::min_element(s.radius.begin(), s.radius.begin() + s.n_free);
  const double m_small = kPi * d_small * d_small / 4;
  const NormalContactParameters small =
      normal_contact_parameters(sc.contact.delta, sc.contact.restitution, m_small, m_small);
  const double dt = sc.run.dt_over_tc * small.t_c;
  Law law;
  law.k_n = small.k_n;
  law.k_t = sc.contact.kt_over_kn * small.k_n;
  law.mu_p = sc.contact.mu_p;
  law.dt = dt;

  RunOutput out;
  RunInfo& info = out.info;
  info.dt = dt;
  info.t_c = small.t_c;
  info.k_n = law.k_n;
  info.k_t = law.k_t;
  info.eta_n_small = small.eta_n;
  info.Q = small.eta_n > 0 ? std::sqrt(m_small * small.k_n) / small.eta_n : std::numeric_limits<double>::infinity();
  info.n_wall_disks = s.n_bottom + s.n_top;

  DriveT drive;
  if constexpr (walls) {
    drive.inertial_number = 0;
    drive.p_target = 1.0;
    s.wall_drag = 1.0 * s.L_x / 0.2;  // terminal speed 0.2 sqrt(p/ρ) under p·L_x (preparation only)
  } else {
    drive.control = LeesEdwards::BoxControl::compress_iso;
    drive.p_target = 1.0;
    drive.phi_target = sc.drive.control == Control::volume ? sc.drive.phi : 0.0;
    drive.tau_b = sc.drive.barostat_tau;
    drive.delta = sc.contact.delta;
    drive.disk_area = free_area;
  }
  // Threads pay only when a step is long against an OpenMP fork/join (a few µs, far more on a
  // loaded machine): below 2000 disks the force loop runs serially whatever run.threads says.
  constexpr int min_disks_per_run_for_threads = 2000;
  const int threads = s.n_free >= min_disks_per_run_for_threads ? sc.run.threads : 1;
  Simulation<Law, DriveT> sim(s, law, drive, small.zeta, sc.run.skin, threads);
  // Spatial re-sorting into cell order at every 10th list rebuild (and at the first): with
  // threads each core then touches about its own half of the disks (N = 10⁴, 2 threads: 2.5 →
  // 3.5–4.7·10⁷ particle-steps/s, docs/performance.md); serially it is neutral to +10 %.
  constexpr int sort_every_rebuilds = 10;
  sim.set_sort_every(sort_every_rebuilds);
  const int sim_n_total = s.n_total();

  constexpr int guard_every = 100;
  // NaN / overlap guard of the step, plus (walls) no free disk may leave the gap and the top
  // wall may not fly off (gap beyond twice the placement's, the loosest state of a run).
  const double max_gap = 2 * (s.wall_top_y - s.wall_bottom_y);
  auto guard = [&] {
    if constexpr (walls) check_walls(s, max_gap);  // first: a wall gone NaN makes every disk NaN
    sim.check_guard();
  };

  // ---- the protocol: prepare, transient, measure ----
  const double I = sc.drive.inertial_number;
  Recorder rec(sc, walls, Law::has_tangential_history, law.k_n, free_area, wall_half_area);
  RunContext<Law, DriveT> ctx(sc, progress, info, rec, guard);
  ctx.dt = dt;
  ctx.t_c = small.t_c;
  ctx.free_area = free_area;
  ctx.mu_p = law.mu_p;
  PhaseList<Simulation<Law, DriveT>> phases;
  phases.push_back(std::make_unique<PreparePhase<Law, DriveT>>(ctx));
  phases.push_back(std::make_unique<TransientPhase<Law, DriveT>>(ctx));
  phases.push_back(std::make_unique<MeasurePhase<Law, DriveT>>(ctx));
  Cursor cursor;

  // A checkpoint: exactly {RunState, drive state, protocol cursor, phase members, the run's
  // counters, observer accumulators} (run/checkpoint.hpp), in this order.
  static_assert(std::is_trivially_copyable_v<DriveT>, "a drive's state is saved as its bytes");
  auto serialize_run = [&](Archive& ar) {
    serialize(ar, s);
    ar.tag(0x44524956);  // "DRIV"
    ar.value(sim.drive());
    ar.tag(0x43555253);  // "CURS"
    ar.value(cursor);
    if (ar.loading() && cursor.phase >= phases.size()) throw CheckpointError("checkpoint's protocol cursor is past the end");
    for (auto& p : phases) p->serialize(ar);
    ctx.serialize(ar, sim.timers());
    rec.serialize(ar);
    ar.tag(0x454e4421);  // "END!"
    if (ar.loading() && !ar.at_end()) throw CheckpointError("checkpoint has trailing bytes");
  };
  if (ckpt.resume) {
    Archive ar = Archive::reader(*ckpt.resume);
    serialize_run(ar);  // the state at the checkpoint: forces, list and springs included
    if (s.n_total() != sim_n_total)
      throw CheckpointError("checkpoint's particle count does not match the scene's");
  } else {
    sim.initialize();
  }
  auto boundary = [&] {
    if (!ckpt.due || !ckpt.due()) return;
    Archive ar = Archive::writer();
    serialize_run(ar);
    ckpt.save(ar.bytes());
    if (ckpt.stop && ckpt.stop())
      throw RunInterrupted(fmt::format("stopped in phase {} at step {} (strain {:.4g})", phases[cursor.phase]->name(),
                                       s.step, s.strain));
  };
  run_protocol(sim, phases, cursor, guard_every, guard, boundary);
  const StepTimers& timers0 = ctx.timers0;
  const std::int64_t rebuilds0 = ctx.rebuilds0;
  const auto t_shear = ctx.t_shear;
  const double seconds_measure = ctx.seconds_measure;

  sim.restore_order();  // disks back at their original indices (spatial re-sorting)
  info.wall_time_seconds = seconds_since(t_shear);
  const std::int64_t shear_steps = info.steps_transient + info.steps_measure;
  info.particle_steps_per_second =
      info.wall_time_seconds > 0 ? double(s.n_free) * double(shear_steps) / info.wall_time_seconds : 0;
  info.seconds_force = sim.timers().force - timers0.force;
  info.seconds_neighbors = sim.timers().neighbors - timers0.neighbors;
  info.seconds_integrate = sim.timers().integrate - timers0.integrate;
  info.seconds_measure = seconds_measure;
  info.neighbor_rebuilds = s.rebuilds - rebuilds0;

  // ---- summary ----
  const int blocks = sc.measure.blocks;
  const std::vector<double>& p_shear = rec.p_shear;
  const double p_mean = function_of_means(p_shear, p_shear, blocks, [](double a, double) { return a; }).mean;
  // R and x are normalised by p: the imposed p = 1 where the pressure is imposed (walls, the
  // barostat), the measured ⟨σ_yy⟩ over the whole measured strain at imposed volume — one
  // constant per run, applied to the series and the summary alike (docs/schema.md)
  const bool measured_p = rec.pressure_fixed_volume();
  const double p_ref = measured_p ? p_mean : 1.0;
  info.p_ref = p_ref;
  info.p_ref_measured = measured_p;
  std::vector<double> R_raw;
  if (measured_p)
    for (Series& se : rec.series)
      if (se.name == "R") {
        R_raw = se.values;
        for (double& v : se.values) v /= p_ref * p_ref;
      }
  out.timeseries = rec.series;
  for (const Series& se : out.timeseries) {
    if (se.name == "strain" || se.name == "time") continue;
    NamedEstimate ne{se.name, se.unit, {}};
    if (se.name == "mu" || se.name == "mu_wall") {
      // a ratio of means over the measured strain, never the mean of the per-sample ratios
      // (biased by ≈ Var σ_yy/⟨σ_yy⟩², a bias that moves with I): docs/schema.md
      const bool wall = se.name == "mu_wall";
      ne.value = ratio_of_means(rec.values(wall ? "sigma_xy_wall" : "sigma_xy"),
                                rec.values(wall ? "sigma_yy_wall" : "sigma_yy"), blocks);
    } else if (se.name == "R" && measured_p) {
      // ⟨Σ m u_N²/n_c⟩ k_n/⟨σ_yy⟩²: halves and blocks take their own ⟨σ_yy⟩
      ne.value = function_of_means(R_raw, p_shear, blocks, [](double a, double b) { return a / (b * b); });
    } else if (se.name == "L_T_rms" || se.name == "L_T_mean") {
      // samples without any sliding contact have no slip speed (NaN): averaged over the others
      std::vector<double> finite;
      for (double v : se.values) if (std::isfinite(v)) finite.push_back(v);
      ne.value = estimate(finite, blocks);
    } else {
      ne.value = estimate(se.values, blocks);
    }
    out.summary.push_back(ne);
  }
  Estimate ib;
  if constexpr (walls) {
    const double H_mean = rec.H_sum / std::max<std::int64_t>(1, rec.profile_samples);
    std::vector<double> per_block;
    for (int b = 0; b < rec.blocks; ++b) per_block.push_back(rec.fit_slope(rec.bvsum[b], rec.bcnt[b], H_mean));
    ib = estimate(per_block, rec.blocks);
    ib.mean = rec.fit_slope(rec.vsum, rec.cnt, H_mean);
    ib.samples = static_cast<std::int64_t>(rec.profile_samples);
  } else {
    ib.mean = ib.half1 = ib.half2 = I;
    ib.samples = static_cast<std::int64_t>(out.timeseries.front().values.size());
  }
  out.summary.push_back({"I_bulk", "1", ib});
  // The effective I and Δ at the pressure the flow has (p = σ_yy; walls: the wall load σ_yy_wall):
  // walls: I = I_bulk (γ̇ in the bulk at the imposed p = 1, which ⟨σ_yy_wall⟩ equals on average
  // by the top wall's force balance); Lees–Edwards: I = γ̇ D̄ sqrt(ρ/⟨σ_yy⟩). Δ = ⟨p⟩/k_n.
  const double k_n = law.k_n;
  const Estimate I_eff = walls ? ib : function_of_means(p_shear, p_shear, blocks, [I](double a, double) {
    return I / std::sqrt(a);
  });
  out.summary.push_back({"I", "1", I_eff});
  out.summary.push_back(
      {"Delta", "1", function_of_means(p_shear, p_shear, blocks, [k_n](double a, double) { return a / k_n; })});
  auto exact = [&](double v) {
    Estimate e;
    e.mean = e.half1 = e.half2 = v;
    e.samples = static_cast<std::int64_t>(p_shear.size());
    return e;
  };
  out.summary.push_back({"I_imposed", "1", exact(I)});  // γ̇ (walls: V/H as set)
  out.summary.push_back({"Delta_imposed", "1", exact(sc.contact.delta)});

  if (sc.measure.pdf_x && Law::has_tangential_history) {
    const LogHistogram& h = rec.pdf;
    const int nb = static_cast<int>(h.counts.size());
    out.pdf.edges.resize(nb + 1);
    // x was binned in units of the imposed p D̄ = 1; at imposed volume it is x/⟨σ_yy⟩: edges
    // divided by p_ref (density multiplied by it), the counts unchanged
    for (int k = 0; k <= nb; ++k) out.pdf.edges[k] = std::exp(h.log_min + (h.log_max - h.log_min) * k / nb) / p_ref;
    out.pdf.counts = h.counts;
    out.pdf.density.resize(nb);
    for (int k = 0; k < nb; ++k) {
      const double w = out.pdf.edges[k + 1] - out.pdf.edges[k];
      out.pdf.density[k] = h.total > 0 ? double(h.counts[k]) / (double(h.total) * w) : 0.0;
    }
    out.pdf.below = h.below;
    out.pdf.above = h.above;
    out.pdf.total = h.total;
  }
  if (sc.measure.profile && rec.profile_samples > 0) {
    const double Lmean = rec.H_sum / rec.profile_samples;
    for (int b = 0; b < rec.bins; ++b) {
      out.profile.y.push_back((b + 0.5) / rec.bins * Lmean);
      out.profile.vx.push_back(rec.cnt[b] > 0 ? rec.vsum[b] / rec.cnt[b] : std::numeric_limits<double>::quiet_NaN());
      out.profile.phi.push_back(rec.areasum[b] / rec.profile_samples);
      out.profile.samples.push_back(rec.cnt[b]);
    }
  }
  return out;
}

template <class DriveT>
RunOutput dispatch_law(const Scene& sc, const ProgressCallback& cb, const CheckpointControl& ck, RunState& s) {
  const bool friction = sc.contact.mu_p > 0;
  const bool damped = sc.contact.restitution < 1;
  if (friction && damped) return run_impl<FrictionalDamped, DriveT>(sc, cb, ck, s);
  if (friction) return run_impl<FrictionalElastic, DriveT>(sc, cb, ck, s);
  if (damped) return run_impl<FrictionlessDamped, DriveT>(sc, cb, ck, s);
  return run_impl<FrictionlessElastic, DriveT>(sc, cb, ck, s);
}

}  // namespace

// The instantiated combinations: {frictional, frictionless} × {damped, elastic} × {walls, lees-edwards}.
RunOutput run_shear(const Scene& sc, const ProgressCallback& cb, const CheckpointControl& ck, RunState& s) {
  validate_scene(sc);
  RunOutput out;
  try {
    out = sc.drive.mode == DriveMode::walls ? dispatch_law<RoughWalls>(sc, cb, ck, s)
                                            : dispatch_law<LeesEdwards>(sc, cb, ck, s);
  } catch (const DivergenceError& e) {
    throw DivergenceError(e.cause(), e.step(), e.detail() + "; " + divergence_remedy(e.cause(), sc));
  }
  require_measured(out);
  return out;
}

RunOutput run_shear(const Scene& sc, const ProgressCallback& cb, RunState& s) {
  return run_shear(sc, cb, CheckpointControl{}, s);
}

RunOutput run_shear(const Scene& sc, const ProgressCallback& cb, const CheckpointControl& ck) {
  RunState s;
  return run_shear(sc, cb, ck, s);
}

RunOutput run_shear(const Scene& sc, const ProgressCallback& cb) {
  RunState s;
  return run_shear(sc, cb, CheckpointControl{}, s);
}

}  // namespace gouge::dem
