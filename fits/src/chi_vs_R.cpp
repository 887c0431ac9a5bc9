// Eq. 8 with ν free, χ_c profiled: see chi_vs_R.hpp.
#include "gouge/fits/chi_vs_R.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <gsl/gsl_statistics_double.h>

#include "gouge/fits/power_law.hpp"
#include "gouge/support/error.hpp"
#include "gsl_util.hpp"

namespace gouge::fits {

namespace {

struct Trial {
  double chi_c = 0, nu = 0, nu_error = 0, log_prefactor = 0, chi2 = 0;
};

// The power law (χ − χ_c) = A R^ν at one χ_c, effective-variance weights iterated twice.
Trial fit_at(const std::vector<const ClosurePoint*>& pts, double chi_c) {
  Trial t;
  t.chi_c = chi_c;
  double nu = 0.4;
  PowerLawFit f;
  for (int it = 0; it < 3; ++it) {
    Points p;
    for (const ClosurePoint* r : pts) {
      const double y = r->chi - chi_c;
      const double sr = nu * y * r->R_error / r->R;
      p.push(r->R, y, std::sqrt(r->chi_error * r->chi_error + sr * sr), r->label);
    }
    f = fit_power_law_fixed(sorted_by_x(p), ErrorScaling::given, 0.95);
    nu = f.exponent;
  }
  t.nu = f.exponent;
  t.nu_error = f.exponent_error;
  t.log_prefactor = f.log_prefactor;
  t.chi2 = f.chi2;
  return t;
}

struct Profile {
  Trial best;
  std::vector<Trial> grid;
};

Profile profile(const std::vector<const ClosurePoint*>& pts, const ChiVsROptions& o) {
  Profile pr;
  if (o.chi_c) {
    pr.best = fit_at(pts, *o.chi_c);
    pr.grid = {pr.best};
    return pr;
  }
  double chi_min = pts.front()->chi;
  for (const ClosurePoint* r : pts) chi_min = std::min(chi_min, r->chi);
  const double top = 0.98 * chi_min;
  std::size_t k_best = 0;
  for (int k = 0; k <= o.grid; ++k) {
    pr.grid.push_back(fit_at(pts, top * k / o.grid));
    if (pr.grid.back().chi2 < pr.grid[k_best].chi2) k_best = pr.grid.size() - 1;
  }
  // golden section on the bracket around the best grid point
  double a = pr.grid[k_best > 0 ? k_best - 1 : 0].chi_c, b = pr.grid[std::min<std::size_t>(k_best + 1, o.grid)].chi_c;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  Trial c = fit_at(pts, b - g * (b - a)), d = fit_at(pts, a + g * (b - a));
  for (int it = 0; it < 60 && b - a > 1e-12; ++it) {
    if (c.chi2 < d.chi2) {
      b = d.chi_c;
      d = c;
      c = fit_at(pts, b - g * (b - a));
    } else {
      a = c.chi_c;
      c = d;
      d = fit_at(pts, a + g * (b - a));
    }
  }
  pr.best = c.chi2 < d.chi2 ? c : d;
  if (pr.grid[k_best].chi2 < pr.best.chi2) pr.best = pr.grid[k_best];
  return pr;
}

}  // namespace

ChiVsRFit fit_chi_vs_R(const std::vector<ClosurePoint>& runs, const std::vector<double>& group, const ChiVsROptions& o) {
  detail::gsl_errors_off();
  const std::string what = "chi vs R (Eq. 8, nu free)";
  if (runs.size() < 4) throw ConfigError(what, fmt::format("needs at least 4 runs, got {}", runs.size()));
  if (!group.empty() && group.size() != runs.size())
    throw ConfigError(what, fmt::format("{} groups for {} runs", group.size(), runs.size()));
  for (const auto& r : runs) {
    if (!(r.chi > 0 && std::isfinite(r.chi)) || !(r.R > 0 && std::isfinite(r.R)))
      throw ConfigError(fmt::format("{}: run {}", what, r.label), "chi and R must be finite and > 0");
    if (!(r.chi_error > 0) || !(r.R_error >= 0))
      throw ConfigError(fmt::format("{}: run {}", what, r.label), "needs a chi error > 0 and an R error >= 0");
  }
  if (o.chi_c && !(*o.chi_c >= 0 && *o.chi_c < std::min_element(runs.begin(), runs.end(), [](auto& x, auto& y) {
                                                   return x.chi < y.chi;
                                                 })->chi))
    throw ConfigError("chi_c", *o.chi_c, "[0, min chi)");
  std::vector<const ClosurePoint*> all;
  for (const auto& r : runs) all.push_back(&r);
  const Profile pr = profile(all, o);
  ChiVsRFit out;
  out.n_points = runs.size();
  out.dof = runs.size() - (o.chi_c ? 2 : 3);
  out.nu = pr.best.nu;
  out.chi_c = pr.best.chi_c;
  out.C_chi = 2 * std::exp(pr.best.log_prefactor);
  out.chi2 = pr.best.chi2;
  const double F = std::max(1.0, out.chi2_per_dof());
  const double q = interval_quantile(o.confidence, out.dof, F > 1);
  out.nu_error = pr.best.nu_error * std::sqrt(F);
  out.ci_conditional = {out.nu - q * out.nu_error, out.nu + q * out.nu_error};
  out.ci_profile = out.ci_conditional;
  out.chi_c_range = {out.chi_c, out.chi_c};
  const double z = interval_quantile(o.confidence, 0, false);
  for (const Trial& t : pr.grid) {
    if (t.chi2 - pr.best.chi2 > z * z * F) continue;
    out.ci_profile.lo = std::min(out.ci_profile.lo, t.nu - q * t.nu_error * std::sqrt(F));
    out.ci_profile.hi = std::max(out.ci_profile.hi, t.nu + q * t.nu_error * std::sqrt(F));
    out.chi_c_range.lo = std::min(out.chi_c_range.lo, t.chi_c);
    out.chi_c_range.hi = std::max(out.chi_c_range.hi, t.chi_c);
  }
  out.ci = out.ci_profile;
  // bootstrap over groups
  std::map<double, std::vector<const ClosurePoint*>> groups;
  for (std::size_t i = 0; i < runs.size(); ++i) groups[group.empty() ? static_cast<double>(i) : group[i]].push_back(&runs[i]);
  out.groups = groups.size();
  if (o.bootstrap > 0 && groups.size() >= 2) {
    std::vector<const std::vector<const ClosurePoint*>*> gs;
    for (const auto& [k, v] : groups) gs.push_back(&v);
    auto rng = detail::make_rng(o.seed);
    ChiVsROptions inner = o;
    inner.grid = std::min(o.grid, 50);
    std::vector<double> nus;
    for (int b = 0; b < o.bootstrap; ++b) {
      std::vector<const ClosurePoint*> draw;
      for (std::size_t k = 0; k < gs.size(); ++k) {
        const auto& g = *gs[gsl_rng_uniform_int(rng.get(), gs.size())];
        draw.insert(draw.end(), g.begin(), g.end());
      }
      try {
        const double nu = profile(draw, inner).best.nu;
        if (std::isfinite(nu)) nus.push_back(nu);
      } catch (const std::exception&) {
      }
    }
    out.bootstrap_used = static_cast<int>(nus.size());
    if (nus.size() >= 10) {
      std::sort(nus.begin(), nus.end());
      const double tail = 0.5 * (1 - o.confidence);
      out.ci_bootstrap = Interval{gsl_stats_quantile_from_sorted_data(nus.data(), 1, nus.size(), tail),
                                  gsl_stats_quantile_from_sorted_data(nus.data(), 1, nus.size(), 1 - tail)};
      out.ci.lo = std::min(out.ci.lo, out.ci_bootstrap->lo);
      out.ci.hi = std::max(out.ci.hi, out.ci_bootstrap->hi);
    }
  }
  return out;
}

}  // namespace gouge::fits
