// Power law on the measured collapse variable I/Δ^λ̂, bootstrap over runs through the
// collapse; see collapse_power_law.hpp.
#include "gouge/fits/collapse_power_law.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <gsl/gsl_statistics_double.h>

#include "gouge/support/error.hpp"
#include "gsl_util.hpp"

namespace gouge::fits {

namespace {

struct Pt {
  std::size_t curve;
  double I, y, sigma, scale;
  std::string label;
};

std::vector<Pt> flatten(const std::vector<Curve>& curves) {
  std::vector<Pt> out;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const Curve& cv = curves[c];
    for (std::size_t i = 0; i < cv.points.size(); ++i)
      out.push_back({c, cv.points.x[i], cv.points.y[i], cv.points.sigma[i], cv.scales.empty() ? cv.scale : cv.scales[i],
                     i < cv.points.label.size() ? cv.points.label[i] : std::string()});
  }
  return out;
}

Points on_u(const std::vector<Pt>& pts, const std::vector<std::size_t>& idx, double lambda) {
  Points p;
  for (std::size_t i : idx) p.push(pts[i].I / std::pow(pts[i].scale, lambda), pts[i].y, pts[i].sigma, pts[i].label);
  return p;
}

}  // namespace

CollapsePowerLaw fit_power_law_on_collapse(const std::vector<Curve>& curves, const CollapseFit& lambda,
                                           const CollapseOptions& co, const PowerLawOptions& plo) {
  const std::vector<Pt> pts = flatten(curves);
  std::vector<std::size_t> all(pts.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  for (const Pt& p : pts)
    if (!(p.scale > 0) || !std::isfinite(p.scale)) throw ConfigError("collapse power law: scale", p.scale, "> 0");
  PowerLawOptions po = plo;
  po.bootstrap = 0;
  CollapsePowerLaw out;
  out.lambda = lambda.lambda;
  const Points u = on_u(pts, all, lambda.lambda);
  out.fit = fit_power_law(u, po);
  std::vector<std::size_t> members;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (out.fit.window.contains(u.x[i])) members.push_back(i);

  // ∂e/∂λ over the same runs; σ_λ from the collapse's bootstrap, else its Houdayer–Hartmann width.
  const double h = 0.01;
  const double e_up = fit_power_law_fixed(on_u(pts, members, lambda.lambda + h), po.scaling, po.confidence).exponent;
  const double e_dn = fit_power_law_fixed(on_u(pts, members, lambda.lambda - h), po.scaling, po.confidence).exponent;
  out.de_dlambda = (e_up - e_dn) / (2 * h);
  if (lambda.error_bootstrap > 0) out.sigma_lambda = lambda.error_bootstrap;
  else if (lambda.hh_interval) out.sigma_lambda = 0.5 * (lambda.hh_interval->hi - lambda.hh_interval->lo);
  out.error_propagated = std::hypot(out.fit.exponent_error, out.de_dlambda * out.sigma_lambda);
  if (out.sigma_lambda == 0) out.note = "no uncertainty of lambda available: propagated error is the fit's alone";

  if (co.bootstrap > 0) {
    std::vector<char> is_member(pts.size(), 0);
    for (std::size_t i : members) is_member[i] = 1;
    auto rng = detail::make_rng(co.seed + 7);
    CollapseOptions ob = co;
    ob.bootstrap = 0;
    ob.grid_step = 5 * co.grid_step;
    std::vector<double> es;
    const std::size_t n = pts.size();
    int failed = 0;
    for (int b = 0; b < co.bootstrap; ++b) {
      std::vector<std::size_t> draw(n);
      for (auto& k : draw) k = gsl_rng_uniform_int(rng.get(), n);
      std::vector<Curve> rc(curves.size());
      for (std::size_t c = 0; c < curves.size(); ++c) { rc[c].label = curves[c].label; rc[c].scale = curves[c].scale; }
      std::vector<std::size_t> in_window;
      for (std::size_t k : draw) {
        rc[pts[k].curve].points.push(pts[k].I, pts[k].y, pts[k].sigma);
        rc[pts[k].curve].scales.push_back(pts[k].scale);
        if (is_member[k]) in_window.push_back(k);
      }
      std::vector<Curve> usable;
      for (auto& c : rc)
        if (c.points.size() >= 2) usable.push_back(std::move(c));
      try {
        const double lb = fit_collapse(usable, ob).lambda;
        es.push_back(fit_power_law_fixed(on_u(pts, in_window, lb), ErrorScaling::given, po.confidence).exponent);
      } catch (const std::exception&) {
        ++failed;  // a resample with < 2 curves, no overlap, or < 2 distinct points in the window
      }
    }
    out.bootstrap_used = static_cast<int>(es.size());
    if (es.size() >= 20) {
      std::sort(es.begin(), es.end());
      const double tail = 0.5 * (1.0 - po.confidence);
      out.ci_bootstrap = Interval{gsl_stats_quantile_from_sorted_data(es.data(), 1, es.size(), tail),
                                  gsl_stats_quantile_from_sorted_data(es.data(), 1, es.size(), 1 - tail)};
      out.error_bootstrap = gsl_stats_sd(es.data(), 1, es.size());
    } else {
      out.note += (out.note.empty() ? "" : "; ") +
                  fmt::format("only {} of {} bootstrap resamples gave a collapse and a fit", es.size(), co.bootstrap);
    }
    if (failed > 0 && es.size() >= 20)
      out.note += (out.note.empty() ? "" : "; ") + fmt::format("{} of {} resamples had no collapse or fit", failed, co.bootstrap);
  }
  return out;
}

}  // namespace gouge::fits
