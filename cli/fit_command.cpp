// gouge fit: one quantity of a sweep fitted per family (power law, collapse, χ fit form);
// gouge report: the whole comparison with theory and paper, written to a folder.
// Thin shell over gouge_fits (fits/include/gouge/fits/*.hpp); docs/fits.md.
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "gouge/fits/analysis.hpp"
#include "gouge/fits/chi_fit.hpp"
#include "gouge/fits/chi_vs_R.hpp"
#include "gouge/fits/collapse.hpp"
#include "gouge/fits/power_law.hpp"
#include "gouge/fits/report.hpp"
#include "gouge/fits/sweep.hpp"
#include "gouge/support/error.hpp"

namespace gouge::cli {

namespace {

// "QUANTITY=LO:HI" → (quantity, window)
std::pair<std::string, fits::Window> parse_window(const std::string& flag, const std::string& text) {
  const auto eq = text.find('=');
  const auto colon = text.find(':', eq == std::string::npos ? 0 : eq);
  const std::string allowed = "QUANTITY=LO:HI with 0 < LO < HI (e.g. chi=1e-3:1e-1)";
  if (eq == std::string::npos || colon == std::string::npos) throw ConfigError(flag, text, allowed);
  try {
    const double lo = std::stod(text.substr(eq + 1, colon - eq - 1));
    const double hi = std::stod(text.substr(colon + 1));
    if (!(lo > 0 && hi > lo)) throw ConfigError(flag, text, allowed);
    return {text.substr(0, eq), fits::Window{lo, hi}};
  } catch (const std::logic_error&) {
    throw ConfigError(flag, text, allowed);
  }
}

std::string interval(const std::optional<fits::Interval>& i) {
  return i ? fmt::format("[{:.4f}, {:.4f}]", i->lo, i->hi) : std::string("–");
}

struct FitArgs {
  std::string dir, quantity = "chi", vs = "s";
  std::string window;
  int bootstrap = 1000;
  std::uint64_t seed = 20170101;
  bool collapse = false, chi_form = false;
  std::optional<double> chi_c;  // --vs R: fixed χ_c instead of the profile
};

// --vs R: Eq. 8 with ν free (chi_vs_R.hpp), one point per run, the seed as resampling group.
void run_fit_vs_R(const FitArgs& a) {
  if (a.quantity != "chi") throw ConfigError("--vs", "R is the abscissa of --quantity chi only (Eq. 8)");
  if (a.collapse || a.chi_form || !a.window.empty())
    throw ConfigError("--vs", "R takes no --collapse, --chi-form or --window (every run of the family is fitted)");
  const fits::SweepTable table = fits::read_sweep(a.dir);
  fmt::print("sweep {}: {} runs, {} files skipped\n", a.dir, table.runs.size(), table.skipped.size());
  for (const auto& s : table.skipped) fmt::print("  skipped {}: {}\n", s.path.filename().string(), s.reason);
  for (const auto& fam : fits::group_families(table)) {
    fmt::print("\n{} ({} runs)\n", fam.label, fam.runs.size());
    std::vector<fits::ClosurePoint> pts;
    std::vector<double> seeds;
    for (const fits::RunRecord* r : fam.runs) {
      if (!r->has("chi") || !r->has("R")) {
        fmt::print("  left out {}: no chi or R\n", r->path.filename().string());
        continue;
      }
      fits::ClosurePoint c;
      c.label = r->path.filename().string();
      c.chi = r->get("chi").value;
      c.chi_error = r->get("chi").error;
      c.R = r->get("R").value;
      c.R_error = r->get("R").error;
      pts.push_back(c);
      seeds.push_back(r->numbers.count("particles.seed") ? r->number("particles.seed") : static_cast<double>(pts.size()));
    }
    try {
      fits::ChiVsROptions o;
      o.bootstrap = a.bootstrap;
      o.seed = a.seed;
      o.chi_c = a.chi_c;
      const fits::ChiVsRFit f = fits::fit_chi_vs_R(pts, seeds, o);
      fmt::print("  chi - chi_c = C_chi/2 R^nu: nu = {:.4f} ± {:.4f} (at chi_c), chi_c = {:.4f} ({}), C_chi = {:.4g}, "
                 "chi2/dof = {:.3g} ({} runs, {} seeds)\n",
                 f.nu, f.nu_error, f.chi_c, a.chi_c ? "given" : "profiled", f.C_chi, f.chi2_per_dof(), f.n_points, f.groups);
      fmt::print("  95% CI of nu: at chi_c [{:.4f}, {:.4f}], chi_c profiled over [{:.4f}, {:.4f}] [{:.4f}, {:.4f}], "
                 "seed bootstrap {} ({} resamples); union [{:.4f}, {:.4f}]\n",
                 f.ci_conditional.lo, f.ci_conditional.hi, f.chi_c_range.lo, f.chi_c_range.hi, f.ci_profile.lo,
                 f.ci_profile.hi, interval(f.ci_bootstrap), f.bootstrap_used, f.ci.lo, f.ci.hi);
    } catch (const ConfigError& e) {
      fmt::print("  not fitted: {}\n", e.what());
    }
  }
}

void run_fit(const FitArgs& a) {
  if (a.vs == "R") return run_fit_vs_R(a);
  if (a.vs != "s" && a.vs != "I") throw ConfigError("--vs", a.vs, "s, I or R");
  if (a.bootstrap < 0) throw ConfigError("--bootstrap", a.bootstrap, ">= 0");
  if (a.chi_form && (a.quantity != "chi" || a.vs != "s"))
    throw ConfigError("--chi-form", "the SI fit form (Eq. A.1) is for --quantity chi --vs s");
  fits::PowerLawOptions po;
  po.bootstrap = a.bootstrap;
  po.seed = a.seed;
  if (!a.window.empty()) {
    const auto colon = a.window.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      po.window = fits::Window{std::stod(a.window.substr(0, colon)), std::stod(a.window.substr(colon + 1))};
    } catch (const std::logic_error&) {
      throw ConfigError("--window", a.window, "LO:HI with 0 < LO < HI");
    }
    if (!(po.window->x_min > 0 && po.window->x_max > po.window->x_min)) throw ConfigError("--window", a.window, "LO:HI with 0 < LO < HI");
  }
  const fits::SweepTable table = fits::read_sweep(a.dir);
  fmt::print("sweep {}: {} runs, {} files skipped\n", a.dir, table.runs.size(), table.skipped.size());
  for (const auto& s : table.skipped) fmt::print("  skipped {}: {}\n", s.path.filename().string(), s.reason);
  for (const auto& fam : fits::group_families(table)) {
    const auto& runs = fam.runs;
    fmt::print("\n{} ({} runs)\n", fam.label, runs.size());
    std::vector<fits::ExcludedPoint> excluded;
    const fits::Points p = fits::quantity_points(runs, a.quantity, a.vs == "s", &excluded);
    for (const auto& e : excluded) fmt::print("  left out {}: {}\n", e.file, e.reason);
    try {
      const fits::PowerLawFit f = fits::fit_power_law(p, po);
      fmt::print("  power law {} ~ {}^e: e = {:.4f} ± {:.4f}, 95% CI {}, bootstrap {}, chi2/dof = {:.3g}, {} points in [{:.3g}, {:.3g}] ({})\n",
                 a.quantity, a.vs, f.exponent, f.exponent_error, interval(f.ci), interval(f.ci_bootstrap),
                 f.chi2_per_dof(), f.n_points, f.window.x_min, f.window.x_max, f.window_auto ? "automatic window" : "given window");
      if (!f.note.empty()) fmt::print("  note: {}\n", f.note);
    } catch (const ConfigError& e) {
      fmt::print("  power law: not fitted: {}\n", e.what());
    }
    if (a.collapse) {
      const std::vector<fits::Curve> curves = fits::delta_curves(runs, a.quantity);
      try {
        fits::CollapseOptions co;
        co.seed = a.seed;
        const fits::CollapseFit f = fits::fit_collapse(curves, co);
        fmt::print("  collapse vs I/Delta^lambda: lambda = {:.4f}, bootstrap 95% {}, S_min = {:.3g}, {} comparisons\n", f.lambda,
                   interval(f.ci_bootstrap), f.quality, f.overlaps);
      } catch (const ConfigError& e) {
        fmt::print("  collapse: not fitted: {}\n", e.what());
      }
    }
    if (a.chi_form) {
      try {
        const fits::ChiFit f = fits::fit_chi_form(p);
        fmt::print("  chi fit form (Eq. A.1): a1 = {:.4g} ± {:.2g}, a2 = {:.4g} ± {:.2g}, a3 = {:.4g} ± {:.2g}, a4 = {:.4g} ± {:.2g}; "
                   "chi_c = {:.4g}; chi2/dof = {:.3g}; {}\n",
                   f.a[0], f.a_error[0], f.a[1], f.a_error[1], f.a[2], f.a_error[2], f.a[3], f.a_error[3], f.chi_c,
                   f.chi2_per_dof(), f.status);
      } catch (const std::exception& e) {
        fmt::print("  chi fit form: not fitted: {}\n", e.what());
      }
    }
  }
}

struct ReportArgs {
  std::string dir, out;
  int bootstrap = 1000, collapse_bootstrap = 200;
  std::uint64_t seed = 20170101;
  double theta_s = -1.0 / 3.0;
  std::vector<std::string> windows;
  bool no_plots = false;
  std::string python = "/usr/bin/python3", plot_script, L_T = "L_T_rms";
};

void run_report(const ReportArgs& a) {
  if (a.bootstrap < 0) throw ConfigError("--bootstrap", a.bootstrap, ">= 0");
  if (a.collapse_bootstrap < 0) throw ConfigError("--collapse-bootstrap", a.collapse_bootstrap, ">= 0");
  if (!(a.theta_s > -1 && a.theta_s < 0)) throw ConfigError("--theta-s", a.theta_s, "(-1, 0)");
  if (a.L_T != "L_T_rms" && a.L_T != "L_T_mean") throw ConfigError("--L-T", a.L_T, "L_T_rms or L_T_mean");
  fits::AnalysisOptions o;
  o.theta_s_default = a.theta_s;
  o.power_law.bootstrap = a.bootstrap;
  o.power_law.seed = a.seed;
  o.collapse.bootstrap = a.collapse_bootstrap;
  o.collapse.seed = a.seed + 1;
  o.collapse_beta.bootstrap = a.collapse_bootstrap;
  o.collapse_beta.seed = a.seed + 2;
  o.L_T_name = a.L_T;
  for (const auto& w : a.windows) {
    auto [q, win] = parse_window("--window", w);
    static const std::vector<std::string> known{"chi", "L_T", "R", "chi_lhat", "L_T_lhat", "R_lhat", "delta_f", "theta_s", "chi_c"};
    if (std::find(known.begin(), known.end(), q) == known.end())
      throw ConfigError("--window", w, "a quantity among chi, L_T, R, chi_lhat, L_T_lhat, R_lhat, delta_f, theta_s, chi_c");
    o.windows[q] = win;
  }
  const fits::SweepTable table = fits::read_sweep(a.dir);
  const fits::Report rep = fits::analyze_sweep(table, o);
  fits::PlotOptions po;
  po.enabled = !a.no_plots;
  po.python = a.python;
  po.script = a.plot_script;
  const fits::ReportOutput out = fits::write_report(rep, a.out, po);
  fmt::print("report: {}/report.md ({} runs used, {} files skipped, {} points left out)\n", a.out, rep.runs.size(),
             rep.skipped.size(), rep.excluded.size());
  fmt::print("plots: {}\n", out.plots_made ? out.plots_message : "skipped: " + out.plots_message);
}

}  // namespace

void register_fit(CLI::App& app) {
  auto fa = std::make_shared<FitArgs>();
  auto* fit = app.add_subcommand("fit", "Fit one quantity of a sweep against s = I/Delta^(1/4) (or I), per family of runs");
  fit->add_option("SWEEP_DIR", fa->dir, "folder of run files (gouge shear --out)")->required();
  fit->add_option("--quantity,-q", fa->quantity, "a /summary dataset: chi, L_T_rms, L_T_mean, R, mu, ...")->capture_default_str();
  fit->add_option("--vs", fa->vs,
                  "abscissa: s (= I/Delta^(1/4)), I, or R (with -q chi: Eq. 8 chi - chi_c = C_chi/2 R^nu, nu free, "
                  "chi_c profiled, seed bootstrap)")
      ->capture_default_str();
  fit->add_option("--chi-c", fa->chi_c, "with --vs R: fix chi_c instead of profiling it");
  fit->add_option("--window", fa->window, "LO:HI window of the abscissa (default: automatic, docs/fits.md)");
  fit->add_option("--bootstrap", fa->bootstrap, "bootstrap resamples over runs (0: off)")->capture_default_str();
  fit->add_option("--seed", fa->seed, "seed of the bootstrap (GSL mt19937)")->capture_default_str();
  fit->add_flag("--collapse", fa->collapse, "also find lambda collapsing the quantity against I/Delta^lambda");
  fit->add_flag("--chi-form", fa->chi_form, "also fit the SI form chi = sqrt(a1 + a2 s^2a3)/(1 + a4 s^a3) (Eq. A.1)");
  fit->callback([fa] { run_fit(*fa); });

  auto ra = std::make_shared<ReportArgs>();
  auto* rep = app.add_subcommand("report", "Measure every exponent of a sweep and compare with theory and paper: report.md, CSV, JSON, PNG");
  rep->add_option("SWEEP_DIR", ra->dir, "folder of run files (gouge shear --out)")->required();
  rep->add_option("--out,-o", ra->out, "folder to write the report into")->required();
  rep->add_option("--bootstrap", ra->bootstrap, "bootstrap resamples of the power-law fits (0: off)")->capture_default_str();
  rep->add_option("--collapse-bootstrap", ra->collapse_bootstrap, "bootstrap resamples of the collapses (0: off)")->capture_default_str();
  rep->add_option("--seed", ra->seed, "seed of the bootstraps (GSL mt19937)")->capture_default_str();
  rep->add_option("--theta-s", ra->theta_s, "theta_s of the first theory column (paper: -1/3)")->capture_default_str();
  rep->add_option("--window", ra->windows, "QUANTITY=LO:HI overrides an automatic window (chi, L_T, R in s; chi_lhat, L_T_lhat, R_lhat in I/Delta^lambda_hat; delta_f, theta_s, chi_c); repeatable");
  rep->add_option("--L-T", ra->L_T, "which sliding-velocity dataset is the paper's L_T: L_T_rms or L_T_mean")->capture_default_str();
  rep->add_flag("--no-plots", ra->no_plots, "do not call Python for the PNG plots");
  rep->add_option("--python", ra->python, "Python interpreter with matplotlib")->capture_default_str();
  rep->add_option("--plot-script", ra->plot_script, "plot script (default: fits/scripts/report_plots.py of the source tree)");
  rep->callback([ra] { run_report(*ra); });
}

}  // namespace gouge::cli
