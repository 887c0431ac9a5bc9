// run_shear: preparation (placement, compression), transient shear, sampled measurement.
// The contact law × drive combination is chosen once here; the instantiated combinations are
// the eight listed in dispatch() at the bottom of this file. docs/dem.md describes the protocol.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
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

template <class Law, class DriveT>
RunOutput run_impl(const Scene& sc, const ProgressCallback& progress, RunState& s) {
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
  sim.initialize();

  auto report = [&](const char* phase, double strain, double target, std::int64_t steps, double secs) {
    if (progress) progress(Progress{phase, strain, target, steps, secs});
  };
  constexpr int guard_every = 100;
  // NaN / overlap guard of the step, plus (walls) no free disk may leave the gap.
  auto guard = [&] {
    sim.check_guard();
    if constexpr (walls) {
      for (int a = 0; a < s.n_free; ++a)
        if (!(s.y[a] > s.wall_bottom_y && s.y[a] < s.wall_top_y))
          throw NumericalError(fmt::format("step {}: particle {} left the gap between the walls (y = {}, walls at "
                                           "{} and {}); dt or Δ too large?",
                                           s.step, s.id.empty() ? a : s.id[a], s.y[a], s.wall_bottom_y,
                                           s.wall_top_y));
    }
  };

  // ---- preparation: compression to the target pressure (or φ) ----
  {
    const auto t0 = clock_type::now();
    const std::int64_t window = std::max<std::int64_t>(200, std::llround(20 * small.t_c / dt));
    const double tol = sc.prepare.tolerance;
    std::int64_t steps = 0;
    bool done = false;
    report("prepare", 0, sc.prepare.max_time, 0, 0);
    while (!done) {
      double acc_a = 0, acc_b = 0;
      auto accumulate = [&] {
        if constexpr (walls) {
          double fb = 0;
          for (int a = s.n_free; a < s.n_free + s.n_bottom; ++a) fb -= s.fy[a];
          acc_a += s.wall_top_fy / s.L_x;
          acc_b += fb / s.L_x;
        } else {
          acc_a += 0.5 * (s.sigma_xx_last + s.sigma_yy_last);
        }
      };
      for (std::int64_t k = 0; k < window;) {  // in runs up to the next guard, as below
        const std::int64_t chunk = std::min<std::int64_t>(guard_every - steps % guard_every, window - k);
        sim.advance(chunk, accumulate);
        k += chunk;
        steps += chunk;
        if (steps % guard_every == 0) guard();
      }
      if constexpr (walls) {
        done = std::abs(acc_a / window - 1) < tol && std::abs(acc_b / window - 1) < tol;
      } else if (sc.drive.control == Control::volume) {
        done = std::abs(free_area / (s.L_x * s.L_y) / sc.drive.phi - 1) < 1e-12;
      } else {
        done = std::abs(acc_a / window - 1) < tol;
      }
      const double t = static_cast<double>(steps) * dt;
      report("prepare", t, sc.prepare.max_time, steps, seconds_since(t0));
      if (!done && t > sc.prepare.max_time)
        throw NumericalError(fmt::format(
            "preparation did not reach the target {} within prepare.max_time = {:g} (reached {:.4g}); "
            "raise prepare.max_time or prepare.tolerance",
            walls ? "wall force p L_x" : (sc.drive.control == Control::volume ? "packing fraction" : "pressure"),
            sc.prepare.max_time,
            !walls && sc.drive.control == Control::volume ? free_area / (s.L_x * s.L_y) : acc_a / window));
    }
    info.steps_prepare = steps;
  }

  // ---- start of shear ----
  const double I = sc.drive.inertial_number;
  if constexpr (walls) {
    s.wall_drag = 0;
    sim.drive().inertial_number = I;
    const double H = s.wall_top_y - s.wall_bottom_y;
    s.wall_V = I * H;
    s.gammadot = I;
    for (int a = 0; a < s.n_free; ++a) s.vx[a] += -0.5 * s.wall_V + s.wall_V * (s.y[a] - s.wall_bottom_y) / H;
    info.L_x = s.L_x;
    info.L_y = H;
  } else {
    sim.drive().control = sc.drive.control == Control::volume ? LeesEdwards::BoxControl::fixed
                                                              : LeesEdwards::BoxControl::barostat_y;
    s.gammadot = I;
    for (int a = 0; a < s.n_free; ++a) s.vx[a] += I * (s.y[a] - 0.5 * s.L_y);
    info.L_x = s.L_x;
    info.L_y = s.L_y;
  }
  s.strain = 0;
  const StepTimers timers0 = sim.timers();
  const std::int64_t rebuilds0 = s.rebuilds;
  const auto t_shear = clock_type::now();

  // ---- transient ----
  {
    const std::int64_t steps = static_cast<std::int64_t>(std::ceil(sc.run.strain_transient / (I * dt)));
    const auto t0 = clock_type::now();
    // in runs of plain steps up to the next guard (one parallel region each with threads)
    for (std::int64_t k = 0; k < steps;) {
      const std::int64_t chunk = std::min<std::int64_t>(guard_every - k % guard_every, steps - k);
      sim.advance(chunk);
      k += chunk;
      if (k % guard_every == 0) guard();
      if (k % 2000 == 0) report("transient", s.strain, sc.run.strain_transient, k, seconds_since(t0));
    }
    report("transient", s.strain, sc.run.strain_transient, steps, seconds_since(t0));
    info.steps_transient = steps;
  }

  // ---- measurement ----
  Recorder rec(sc, walls, Law::has_tangential_history, law.k_n, free_area, wall_half_area);
  double seconds_measure = 0;
  {
    const std::int64_t per = std::max<std::int64_t>(1, std::llround(sc.run.sample_every / (I * dt)));
    const std::int64_t n_samples = std::max<std::int64_t>(1, std::llround(sc.run.strain_measure / sc.run.sample_every));
    ContactSample cs;
    cs.want_sliding_velocity = sc.measure.sliding_velocity;
    cs.want_noise = sc.measure.noise;
    cs.want_pdf = sc.measure.pdf_x && Law::has_tangential_history;
    cs.mu_p = law.mu_p;
    cs.pdf = &rec.pdf;
    const double strain0 = s.strain, time0 = s.time;
    const double measure_target = static_cast<double>(per * n_samples) * I * dt;
    const auto t0 = clock_type::now();
    std::int64_t steps = 0;
    for (std::int64_t k = 0; k < n_samples; ++k) {
      for (std::int64_t left = per - 1; left > 0;) {
        const std::int64_t chunk = std::min<std::int64_t>(guard_every - steps % guard_every, left);
        sim.advance(chunk);
        steps += chunk;
        left -= chunk;
        if (steps % guard_every == 0) guard();
      }
      cs.reset();
      sim.template step<true>(&cs);
      if (++steps % guard_every == 0) guard();
      const auto tm = clock_type::now();
      const int block = static_cast<int>(k * rec.blocks / n_samples);
      rec.record(s, sim.drive(), cs, s.strain - strain0, s.time - time0, block);
      seconds_measure += seconds_since(tm);
      if ((k + 1) % 20 == 0) report("measure", s.strain - strain0, measure_target, steps, seconds_since(t0));
    }
    guard();
    report("measure", s.strain - strain0, measure_target, steps, seconds_since(t0));
    info.steps_measure = steps;
    info.wall_time_measure_seconds = seconds_since(t0);
  }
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
RunOutput dispatch_law(const Scene& sc, const ProgressCallback& cb, RunState& s) {
  const bool friction = sc.contact.mu_p > 0;
  const bool damped = sc.contact.restitution < 1;
  if (friction && damped) return run_impl<FrictionalDamped, DriveT>(sc, cb, s);
  if (friction) return run_impl<FrictionalElastic, DriveT>(sc, cb, s);
  if (damped) return run_impl<FrictionlessDamped, DriveT>(sc, cb, s);
  return run_impl<FrictionlessElastic, DriveT>(sc, cb, s);
}

}  // namespace

// The instantiated combinations: {frictional, frictionless} × {damped, elastic} × {walls, lees-edwards}.
RunOutput run_shear(const Scene& sc, const ProgressCallback& cb, RunState& s) {
  validate_scene(sc);
  if (sc.drive.mode == DriveMode::walls) return dispatch_law<RoughWalls>(sc, cb, s);
  return dispatch_law<LeesEdwards>(sc, cb, s);
}

RunOutput run_shear(const Scene& sc, const ProgressCallback& cb) {
  RunState s;
  return run_shear(sc, cb, s);
}

}  // namespace gouge::dem
