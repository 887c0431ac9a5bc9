#include "gouge/fits/closure_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include <fmt/format.h>
#include <gsl/gsl_fit.h>

#include "gouge/fits/calibration.hpp"
#include "gouge/fits/power_law.hpp"
#include "gouge/support/error.hpp"
#include "gsl_util.hpp"

namespace gouge::fits {

namespace {

void need_positive(const ClosurePoint& r, const char* name, double v, double err) {
  if (!std::isfinite(v) || !(v > 0)) throw ConfigError(fmt::format("{} ({})", name, r.label), v, "> 0 and finite");
  if (!std::isfinite(err) || !(err >= 0)) throw ConfigError(fmt::format("{} error ({})", name, r.label), err, ">= 0 and finite");
}

double rel2(double err, double v) { return (err / v) * (err / v); }

// Weighted mean of z with weights w over the indices `idx`.
double weighted_mean(const std::vector<double>& z, const std::vector<double>& w, const std::vector<std::size_t>& idx) {
  double sw = 0, swz = 0;
  for (std::size_t i : idx) {
    sw += w[i];
    swz += w[i] * z[i];
  }
  return swz / sw;
}

std::vector<std::size_t> all_indices(std::size_t n) {
  std::vector<std::size_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

// Percentile interval of stat(resample) over `o.bootstrap` resamples of n runs with
// replacement; resamples where stat throws or is not finite are skipped (counted out).
std::optional<Interval> bootstrap_runs(std::size_t n, const ClosureCalibrationOptions& o,
                                       const std::function<double(const std::vector<std::size_t>&)>& stat, int& used) {
  used = 0;
  if (o.bootstrap <= 0 || n < 2) return std::nullopt;
  auto rng = detail::make_rng(o.seed);
  std::vector<double> v;
  std::vector<std::size_t> draw(n);
  for (int b = 0; b < o.bootstrap; ++b) {
    for (auto& k : draw) k = gsl_rng_uniform_int(rng.get(), n);
    try {
      const double x = stat(draw);
      if (std::isfinite(x)) v.push_back(x);
    } catch (const std::exception&) {
    }
  }
  used = static_cast<int>(v.size());
  if (v.size() < 20) return std::nullopt;
  std::sort(v.begin(), v.end());
  const double a = 0.5 * (1 - o.confidence);
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(std::floor(q * (v.size() - 1) + 0.5)))]; };
  return Interval{at(a), at(1 - a)};
}

Interval hull(const Interval& a, const std::optional<Interval>& b) {
  if (!b) return a;
  return {std::min(a.lo, b->lo), std::max(a.hi, b->hi)};
}

// ln C as the weighted mean of z (weights 1/var), error scaled by sqrt(χ²/dof) when > 1,
// bootstrap over runs of the same mean.
ClosurePrefactor log_mean_prefactor(const std::vector<double>& z, const std::vector<double>& var,
                                    const ClosureCalibrationOptions& o, const std::string& what) {
  if (z.size() < 2) throw ConfigError(what, fmt::format("needs at least 2 runs, got {}", z.size()));
  if (!(o.confidence > 0 && o.confidence < 1)) throw ConfigError("confidence", o.confidence, "(0, 1)");
  std::vector<double> w;
  for (double v : var) {
    if (!(v > 0)) throw ConfigError(what, "a run has zero error on every quantity it uses: its weight is undefined");
    w.push_back(1 / v);
  }
  const auto idx = all_indices(z.size());
  const double lnC = weighted_mean(z, w, idx);
  double sw = 0, chi2 = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    sw += w[i];
    chi2 += w[i] * (z[i] - lnC) * (z[i] - lnC);
  }
  ClosurePrefactor c;
  c.n_points = z.size();
  const std::size_t dof = z.size() - 1;
  c.chi2_per_dof = chi2 / static_cast<double>(dof);
  c.log_error = std::sqrt(1 / sw);
  if (c.chi2_per_dof > 1) {
    c.log_error *= std::sqrt(c.chi2_per_dof);
    c.scaled = true;
  }
  c.value = std::exp(lnC);
  const double q = interval_quantile(o.confidence, dof, c.scaled);
  c.ci_fit = {std::exp(lnC - q * c.log_error), std::exp(lnC + q * c.log_error)};
  c.ci_bootstrap = bootstrap_runs(z.size(), o, [&](const std::vector<std::size_t>& d) { return std::exp(weighted_mean(z, w, d)); },
                                  c.bootstrap_used);
  c.ci = hull(c.ci_fit, c.ci_bootstrap);
  return c;
}

}  // namespace

ClosurePrefactor calibrate_C_R(const std::vector<ClosurePoint>& runs, const ClosureCalibrationOptions& o) {
  std::vector<double> z, var;
  for (const auto& r : runs) {
    need_positive(r, "R", r.R, r.R_error);
    need_positive(r, "L_T", r.L_T, r.L_T_error);
    need_positive(r, "s", r.s, r.s_error);
    need_positive(r, "Q", r.Q, 0);
    z.push_back(std::log(r.R) - std::log(r.Q) - 2 * std::log(r.L_T) - 2 * std::log(r.s));  // ln(R / (Q L_T² s²))
    var.push_back(rel2(r.R_error, r.R) + 4 * rel2(r.L_T_error, r.L_T) + 4 * rel2(r.s_error, r.s));
  }
  return log_mean_prefactor(z, var, o, "C_R calibration (Eq. 4)");
}

ClosurePrefactor calibrate_C_L(const std::vector<ClosurePoint>& runs, const ClosureCalibrationOptions& o) {
  std::vector<double> z, var;
  for (const auto& r : runs) {
    need_positive(r, "L_T", r.L_T, r.L_T_error);
    need_positive(r, "chi", r.chi, r.chi_error);
    z.push_back(std::log(r.L_T) + std::log(r.chi));  // ln(L_T χ)
    var.push_back(rel2(r.L_T_error, r.L_T) + rel2(r.chi_error, r.chi));
  }
  return log_mean_prefactor(z, var, o, "C_L calibration (Eq. 5)");
}

namespace {

struct LineFit {
  double c0 = 0, c1 = 0, var0 = 0, var1 = 0, chi2 = 0;
};

// χ = c0 + c1 x (or c1 x alone when !with_intercept), weights w, over the indices idx.
LineFit line_fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w,
                 const std::vector<std::size_t>& idx, bool with_intercept) {
  detail::gsl_errors_off();
  std::vector<double> X, Y, W;
  for (std::size_t i : idx) {
    X.push_back(x[i]);
    Y.push_back(y[i]);
    W.push_back(w[i]);
  }
  LineFit f;
  double cov01 = 0;
  const int status = with_intercept
                         ? gsl_fit_wlinear(X.data(), 1, W.data(), 1, Y.data(), 1, X.size(), &f.c0, &f.c1, &f.var0, &cov01, &f.var1, &f.chi2)
                         : gsl_fit_wmul(X.data(), 1, W.data(), 1, Y.data(), 1, X.size(), &f.c1, &f.var1, &f.chi2);
  if (status != 0 || !std::isfinite(f.c1)) throw NumericalError(fmt::format("gsl_fit_wlinear failed ({}) on {} runs", status, X.size()));
  return f;
}

}  // namespace

ChiCalibration calibrate_C_chi(const std::vector<ClosurePoint>& runs, double theta_s, const ClosureCalibrationOptions& o) {
  if (!(theta_s > -1 && theta_s < 0)) throw ConfigError("theta_s", theta_s, "(-1, 0)");
  const std::string what = "C_chi calibration (Eq. 8)";
  if (runs.size() < 2) throw ConfigError(what, fmt::format("needs at least 2 runs, got {}", runs.size()));
  const double nu = theory::sliding_exponent(theta_s, o.law);
  std::vector<double> x, y, sy2, sx_rel2;
  for (const auto& r : runs) {
    need_positive(r, "chi", r.chi, r.chi_error);
    need_positive(r, "R", r.R, r.R_error);
    x.push_back(std::pow(r.R, nu));
    y.push_back(r.chi);
    sy2.push_back(r.chi_error * r.chi_error);
    sx_rel2.push_back(nu * nu * rel2(r.R_error, r.R));  // (σ_x/x)² of x = R^ν
  }
  const std::size_t n = x.size();
  const auto idx = all_indices(n);
  ChiCalibration out;
  out.theta_s = theta_s;
  bool intercept = n >= 3;
  if (!intercept) out.note = "2 runs: chi_c fixed at 0";
  // effective-variance weights, iterated from the slope through the origin
  std::vector<double> w(n);
  auto weights = [&](double c1) {
    for (std::size_t i = 0; i < n; ++i) {
      const double v = sy2[i] + c1 * c1 * x[i] * x[i] * sx_rel2[i];
      if (!(v > 0)) throw ConfigError(what, fmt::format("run {} has zero error on chi and R", runs[i].label));
      w[i] = 1 / v;
    }
  };
  double c1 = 0;
  {
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < n; ++i) { sxy += x[i] * y[i]; sxx += x[i] * x[i]; }
    c1 = sxy / sxx;
  }
  LineFit f;
  for (int it = 0; it < 6; ++it) {
    weights(c1);
    f = line_fit(x, y, w, idx, intercept);
    if (intercept && f.c0 < 0) {  // χ_c is a fraction of contacts: refit through the origin
      intercept = false;
      out.note = fmt::format("chi_c fitted {:.3g} < 0: fixed at 0", f.c0);
      f = line_fit(x, y, w, idx, false);
    }
    c1 = f.c1;
  }
  if (!(c1 > 0)) throw ConfigError(what, fmt::format("slope of chi against R^nu is {:.3g}, not > 0", c1));
  if (intercept && !(f.c0 < 1)) throw ConfigError(what, fmt::format("fitted chi_c = {:.3g} is not in [0, 1)", f.c0));
  const std::size_t dof = n - (intercept ? 2 : 1);
  auto& C = out.C_chi;
  C.n_points = n;
  C.chi2_per_dof = dof > 0 ? f.chi2 / static_cast<double>(dof) : 0.0;
  double scale = 1;
  if (dof > 0 && C.chi2_per_dof > 1) {
    scale = std::sqrt(C.chi2_per_dof);
    C.scaled = true;
  }
  C.value = 2 * c1;
  C.log_error = scale * std::sqrt(f.var1) / c1;
  const double q = interval_quantile(o.confidence, dof, C.scaled);
  C.ci_fit = {C.value * std::exp(-q * C.log_error), C.value * std::exp(q * C.log_error)};
  out.chi_c_fitted = intercept;
  if (intercept) {
    out.chi_c = f.c0;
    out.chi_c_error = scale * std::sqrt(f.var0);
  }
  // bootstrap over runs, weights held at the full fit's
  std::optional<Interval> bc;
  int used_c = 0;
  C.ci_bootstrap = bootstrap_runs(n, o, [&](const std::vector<std::size_t>& d) { return 2 * line_fit(x, y, w, d, intercept).c1; },
                                  C.bootstrap_used);
  if (intercept)
    bc = bootstrap_runs(n, o, [&](const std::vector<std::size_t>& d) { return line_fit(x, y, w, d, true).c0; }, used_c);
  C.ci = hull(C.ci_fit, C.ci_bootstrap);
  if (intercept) {
    Interval ci{out.chi_c - q * out.chi_c_error, out.chi_c + q * out.chi_c_error};
    ci = hull(ci, bc);
    ci.lo = std::max(ci.lo, 0.0);
    out.chi_c_ci = ci;
  }
  return out;
}

double C0_from_C_R(double C_R) {
  const double m = std::numbers::pi / 4;  // disk of diameter D̄ = 1, ρ = 1
  return C_R / (2 * std::pow(m, 1.5));
}

namespace {

struct PdfEstimate {
  double lnC = 0, err = 0;
  std::size_t bins = 0;
};

PdfEstimate pdf_estimate(const std::vector<PdfWindow>& runs, double theta_s) {
  const double k = 1 + theta_s;
  std::vector<double> z, w;
  std::size_t bins = 0;
  for (const auto& r : runs) {
    const PdfData& d = r.pdf;
    if (!(d.total > 0) || d.edges.size() != d.counts.size() + 1) throw ConfigError(r.label, "P(x) is empty or malformed");
    double sw = 0, swz = 0;
    std::size_t nb = 0;
    for (std::size_t b = 0; b < d.counts.size(); ++b) {
      const double lo = d.edges[b], hi = d.edges[b + 1];
      if (!r.window.contains(std::sqrt(lo * hi)) || !(d.counts[b] >= 10)) continue;
      const double c = (d.counts[b] / d.total) / (std::pow(hi, k) - std::pow(lo, k));
      sw += d.counts[b];  // σ_{ln c} = 1/sqrt(counts)
      swz += d.counts[b] * std::log(c);
      ++nb;
    }
    if (nb < 2) throw ConfigError(r.label, fmt::format("P(x) has {} bins with >= 10 counts in its theta_s window", nb));
    z.push_back(swz / sw);
    w.push_back(sw);
    bins += nb;
  }
  double sw = 0, swz = 0;
  for (std::size_t i = 0; i < z.size(); ++i) { sw += w[i]; swz += w[i] * z[i]; }
  PdfEstimate e;
  e.lnC = swz / sw;
  double chi2 = 0;
  for (std::size_t i = 0; i < z.size(); ++i) chi2 += w[i] * (z[i] - e.lnC) * (z[i] - e.lnC);
  e.err = std::sqrt(1 / sw);
  if (z.size() > 1 && chi2 / static_cast<double>(z.size() - 1) > 1) e.err *= std::sqrt(chi2 / static_cast<double>(z.size() - 1));
  e.bins = bins;
  return e;
}

}  // namespace

PdfChiPrefactor C_chi_from_pdf(const std::vector<PdfWindow>& runs, double theta_s, double theta_s_error, double confidence) {
  if (!(theta_s > -1 && theta_s < 0)) throw ConfigError("theta_s", theta_s, "(-1, 0)");
  if (!(theta_s_error >= 0) || !std::isfinite(theta_s_error)) throw ConfigError("theta_s error", theta_s_error, ">= 0 and finite");
  if (runs.empty()) throw ConfigError("P(x)", "no run's P(x) window to take A_P from");
  const PdfEstimate e = pdf_estimate(runs, theta_s);
  PdfChiPrefactor out;
  out.n_runs = runs.size();
  out.n_bins = e.bins;
  out.C_chi = std::exp(e.lnC);
  out.A_P = out.C_chi * (1 + theta_s);
  out.log_error_stat = e.err;
  double slope = 0;
  if (theta_s_error > 0) {
    const double h = std::min(1e-4, 0.25 * std::min(theta_s + 1, -theta_s));
    slope = (pdf_estimate(runs, theta_s + h).lnC - pdf_estimate(runs, theta_s - h).lnC) / (2 * h);
  }
  out.log_error = std::hypot(e.err, slope * theta_s_error);
  const double q = interval_quantile(confidence, 0, false);
  out.ci = {out.C_chi * std::exp(-q * out.log_error), out.C_chi * std::exp(q * out.log_error)};
  return out;
}

double log_distance(double a, double log_error_a, double b, double log_error_b) {
  const double s = std::hypot(log_error_a, log_error_b);
  if (!(a > 0 && b > 0) || !(s > 0)) throw ConfigError("log_distance", "needs a, b > 0 and a nonzero error");
  return (std::log(a) - std::log(b)) / s;
}

}  // namespace gouge::fits
