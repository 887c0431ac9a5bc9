// θ_s, δf and β from P(x); see pdf_x.hpp.
#include "gouge/fits/pdf_x.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "gouge/support/error.hpp"

namespace gouge::fits {

Points pdf_points(const PdfData& pdf, const std::string& label, double min_counts) {
  if (pdf.density.empty() || pdf.total <= 0)
    throw ConfigError(label, "P(x) is empty (no non-sliding contacts sampled; μ_p = 0 or measure.pdf_x off)");
  Points p;
  for (std::size_t b = 0; b < pdf.density.size(); ++b) {
    if (!(pdf.counts[b] >= min_counts) || !(pdf.density[b] > 0)) continue;
    const double x = std::sqrt(pdf.edges[b] * pdf.edges[b + 1]);
    p.push(x, pdf.density[b], pdf.density[b] / std::sqrt(pdf.counts[b]), label);
  }
  if (p.size() < 2) throw ConfigError(label, fmt::format("P(x) has only {} bins with ≥ {:g} counts", p.size(), min_counts));
  return p;
}

PowerLawFit fit_theta_s(const PdfData& pdf, const PowerLawOptions& options, const std::string& label) {
  PowerLawOptions o = options;
  // P(x) diverges (θ_s < 0); below δf it is nearly flat, a straight part with slope ≈ 0 that
  // must not be taken for the power law: automatic windows need a slope below −0.1 by 2σ.
  if (!o.auto_window.exponent_below) o.auto_window.exponent_below = theta_s_window_slope_bound;
  return fit_power_law(pdf_points(pdf, label), o);
}

namespace {
struct Scaled { std::vector<double> x, y, rel; };  // y = P x^{−θ}, rel = σ_y / y
Scaled scaled(const PdfData& pdf, double theta_s, double x_hi, double min_counts) {
  const Points p = pdf_points(pdf, "P(x)", min_counts);
  Scaled out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i] > x_hi) break;
    out.x.push_back(p.x[i]);
    out.y.push_back(p.y[i] * std::pow(p.x[i], -theta_s));
    out.rel.push_back(p.sigma[i] / p.y[i]);
  }
  return out;
}
}  // namespace

std::optional<Departure> departure_point(const PdfData& pdf, double theta_s, double x_hi, double ratio,
                                         double min_counts) {
  const Scaled d = scaled(pdf, theta_s, x_hi, min_counts);
  const std::size_t n = d.x.size();
  if (n < 3) return std::nullopt;
  std::size_t peak = 0;
  double plateau = -1, plateau_rel = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    double sw = 0, swy = 0;
    for (std::size_t k = i - 1; k <= i + 1; ++k) {
      const double w = 1 / (d.rel[k] * d.y[k] * d.rel[k] * d.y[k]);
      sw += w;
      swy += w * d.y[k];
    }
    if (swy / sw > plateau) { plateau = swy / sw; plateau_rel = std::sqrt(1 / sw) / plateau; peak = i; }
  }
  for (std::size_t k = peak; k-- > 0;) {
    const double r = d.y[k] / plateau;
    if (r < ratio) {
      const double r1 = d.y[k + 1] / plateau;
      const double lx0 = std::log(d.x[k]), lx1 = std::log(d.x[k + 1]);
      const double slope = (std::log(r1) - std::log(r)) / (lx1 - lx0);
      const double t = (std::log(ratio) - std::log(r)) / (std::log(r1) - std::log(r));
      Departure out;
      out.x = std::exp(lx0 + t * (lx1 - lx0));
      const double rel = std::sqrt((1 - t) * (1 - t) * d.rel[k] * d.rel[k] + t * t * d.rel[k + 1] * d.rel[k + 1] +
                                   plateau_rel * plateau_rel);
      out.sigma_ln = rel / std::max(std::abs(slope), 0.05);
      out.plateau = plateau;
      out.x_peak = d.x[peak];
      return out;
    }
  }
  return std::nullopt;
}

ThetaEstimate estimate_theta_s(const std::vector<PdfRun>& runs, const PowerLawOptions& o, double fraction) {
  std::vector<const PdfRun*> ok;
  for (const auto& r : runs)
    if (!r.pdf.density.empty() && r.pdf.total > 0) ok.push_back(&r);
  if (ok.empty()) throw ConfigError("P(x)", "no run has a non-empty /pdf: θ_s cannot be measured");
  std::sort(ok.begin(), ok.end(), [](const PdfRun* a, const PdfRun* b) { return a->s < b->s; });
  const std::size_t n_use = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(fraction * ok.size())));
  ThetaEstimate e;
  double sw = 0, swx = 0;
  std::vector<double> th, er;
  std::vector<std::string> failed;
  for (std::size_t i = 0; i < n_use; ++i) {
    PowerLawOptions oi = o;
    oi.seed = o.seed + i;
    PowerLawFit f;
    try {
      f = fit_theta_s(ok[i]->pdf, oi, ok[i]->label);
    } catch (const ConfigError& err) {
      failed.push_back(fmt::format("{}: {}", ok[i]->label, err.what()));
      continue;
    }
    e.fits.push_back(f);
    e.runs_used.push_back(ok[i]->label);
    const double w = 1.0 / (f.exponent_error * f.exponent_error);
    sw += w;
    swx += w * f.exponent;
    th.push_back(f.exponent);
    er.push_back(f.exponent_error);
  }
  if (th.empty())
    throw ConfigError("P(x)", fmt::format("no power law found in the {} runs of lowest s: {}", n_use, fmt::join(failed, "; ")));
  if (!failed.empty()) e.note = fmt::format("left out: {}", fmt::join(failed, "; "));
  e.theta_s = swx / sw;
  e.error = std::sqrt(1.0 / sw);
  std::size_t dof = 0;
  bool scaled = false;
  if (th.size() > 1) {
    double chi2 = 0;
    for (std::size_t i = 0; i < th.size(); ++i) chi2 += std::pow((th[i] - e.theta_s) / er[i], 2);
    dof = th.size() - 1;
    if (chi2 > static_cast<double>(dof)) { e.error *= std::sqrt(chi2 / static_cast<double>(dof)); scaled = true; }
  }
  // each run's interval already uses its own quantile; the mean uses t(dof) when scaled
  const double z = interval_quantile(o.confidence, dof, scaled);
  e.ci = {e.theta_s - z * e.error, e.theta_s + z * e.error};
  if (th.size() == 1) e.note += (e.note.empty() ? "" : "; ") + std::string("θ_s from a single run (its fit interval)");
  return e;
}

BetaEstimate estimate_beta(const std::vector<PdfRun>& runs, double theta_s, double x_hi, const PowerLawOptions& beta_o,
                           const CollapseOptions& co, double ratio) {
  BetaEstimate b;
  std::vector<Curve> curves;
  for (const auto& r : runs) {
    if (r.pdf.density.empty() || r.pdf.total <= 0) continue;
    const auto d = departure_point(r.pdf, theta_s, x_hi, ratio);
    if (!d) {
      b.notes.push_back(fmt::format("{}: P(x) x^(-theta_s) does not fall below {:g} of its plateau", r.label, ratio));
      continue;
    }
    if (d->x > x_hi / departure_resolution) {
      b.notes.push_back(fmt::format("{}: departure point x = {:.3g} is within a factor {:g} of the window's upper edge "
                                    "{:.3g}: the plateau is not resolved, run left out of β", r.label, d->x,
                                    departure_resolution, x_hi));
      continue;
    }
    b.departure_points.push(r.s, d->x, d->x * d->sigma_ln, r.label);
    const Scaled sc = scaled(r.pdf, theta_s, x_hi, 10);
    Curve c{r.label, r.s, {}, {}};
    // only the part below the plateau carries δf: bins with y < collapse_plateau_fraction ×
    // plateau left of the peak. The plateau itself (smallest Poisson errors) would let tiny
    // x-dependent effects (the cutoff of P at x ~ 1) dominate S(β) and bias β.
    for (std::size_t i = 0; i < sc.x.size() && sc.x[i] <= d->x_peak; ++i)
      if (sc.y[i] < collapse_plateau_fraction * d->plateau)
        c.points.push(sc.x[i], sc.y[i] / d->plateau, sc.rel[i] * sc.y[i] / d->plateau);
    if (c.points.size() >= 2) curves.push_back(c);
  }
  if (b.departure_points.size() >= 2) {
    try {
      b.from_departure = fit_power_law(b.departure_points, beta_o);
    } catch (const ConfigError& e) {
      b.notes.push_back(std::string("β from δf: ") + e.what());
    }
  } else {
    b.notes.push_back(fmt::format("β from δf: only {} runs with a departure point", b.departure_points.size()));
  }
  try {
    b.from_collapse = fit_collapse(curves, co);
  } catch (const ConfigError& e) {
    b.notes.push_back(std::string("β from the collapse of P(x): ") + e.what());
  }
  return b;
}

}  // namespace gouge::fits
