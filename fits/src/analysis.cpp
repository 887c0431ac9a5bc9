// The sweep analysis behind `gouge report`: see analysis.hpp.
#include "gouge/fits/analysis.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "gouge/fits/collapse_power_law.hpp"
#include "gouge/fits/pdf_x.hpp"
#include "gouge/support/error.hpp"
#include "gouge/theory/exponents.hpp"
#include "gouge/theory/closure.hpp"
#include "gouge/theory/finite_size.hpp"
#include "gouge/theory/tabulated_pdf.hpp"

namespace gouge::fits {

namespace {

std::string fname(const RunRecord* r) { return r->path.filename().string(); }

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.') ? c : '_';
  return out;
}

// Theory value of an exponent symbol at θ_s; nullopt when the theory predicts none.
std::optional<double> theory_value(std::string symbol, double theta_s, theory::ContactLaw law = theory::ContactLaw::linear) {
  // an exponent on the measured collapse (…_lhat) has the same theory value as against s
  if (symbol.size() > 5 && symbol.compare(symbol.size() - 5, 5, "_lhat") == 0) symbol.resize(symbol.size() - 5);
  if (symbol.rfind("lambda_", 0) == 0) return 0.25;  // I/Δ^{1/4} (Eq. 4), whatever θ_s
  if (symbol == "theta_s") return theta_s;            // an input of the theory (from P(x)), not a prediction
  if (!(theta_s > -1 && theta_s < 0)) return std::nullopt;
  const theory::Exponents e = theory::exponents(theta_s, law);
  if (symbol == "alpha_chi" || symbol == "alpha_chi_form") return e.alpha;
  if (symbol == "minus_alpha_LT") return -e.alpha;
  if (symbol == "gamma_R") return e.gamma;
  if (symbol.rfind("beta_", 0) == 0) return e.beta;
  return std::nullopt;
}

void set_theory_and_z(ComparisonRow& row, double theta_default, std::optional<double> theta_hat,
                      std::optional<double> theta_err, theory::ContactLaw law = theory::ContactLaw::linear) {
  row.theory_default = theory_value(row.symbol, theta_default, law);
  if (theta_hat && row.symbol != "theta_s") {
    row.theory_measured = theory_value(row.symbol, *theta_hat, law);
    if (row.theory_measured && theta_err) {
      const double h = 1e-5;
      const auto up = theory_value(row.symbol, *theta_hat + h, law), dn = theory_value(row.symbol, *theta_hat - h, law);
      row.theory_measured_error = (up && dn) ? std::abs((*up - *dn) / (2 * h)) * *theta_err : 0.0;
    }
  }
  if (!row.measured || !(row.error > 0)) return;
  if (row.theory_default) row.z_theory_default = (row.value - *row.theory_default) / row.error;
  if (row.theory_measured) {
    const double s2 = row.error * row.error + std::pow(row.theory_measured_error.value_or(0.0), 2);
    row.z_theory_measured = (row.value - *row.theory_measured) / std::sqrt(s2);
  }
  if (row.paper) row.z_paper = (row.value - *row.paper) / row.error;
}

PlotSeries line_of(const std::string& label, double lo, double hi, const std::function<double(double)>& f) {
  PlotSeries s;
  s.label = label;
  s.style = "line";
  for (int i = 0; i <= 60; ++i) {
    const double x = lo * std::pow(hi / lo, i / 60.0);
    s.x.push_back(x);
    s.y.push_back(f(x));
  }
  return s;
}

// Points of one quantity split by the scene's Δ (and φ at fixed volume), for plots.
std::vector<PlotSeries> series_by_delta(const std::vector<const RunRecord*>& runs, const std::string& name, bool use_s) {
  std::map<std::pair<double, double>, PlotSeries> by;
  for (const RunRecord* r : runs) {
    if (!r->has(name)) continue;
    const Measured& m = r->get(name);
    if (!std::isfinite(m.value) || !(m.value > 0)) continue;
    auto& s = by[series_key(*r)];
    s.label = series_label(*r, "Δ = {:.2g}");
    s.x.push_back(use_s ? r->s() : r->inertial_number());
    s.y.push_back(m.value);
    s.yerr.push_back(std::isfinite(m.error) ? m.error : 0.0);
  }
  std::vector<PlotSeries> out;
  for (auto& [d, s] : by) out.push_back(std::move(s));
  return out;
}

std::string window_key(const std::string& q) { return q; }

ComparisonRow make_row(std::string family, std::string symbol, std::string quantity, std::string method) {
  ComparisonRow r;
  r.family = std::move(family);
  r.symbol = std::move(symbol);
  r.quantity = std::move(quantity);
  r.method = std::move(method);
  return r;
}

}  // namespace

std::pair<double, double> series_key(const RunRecord& r) {
  const bool volume = r.string("drive.mode") == "lees-edwards" && r.string("drive.control", "pressure") == "volume";
  auto phi = r.numbers.find("drive.phi");
  return {r.delta_scene(), volume && phi != r.numbers.end() ? phi->second : 0.0};
}

std::string series_label(const RunRecord& r, const std::string& delta_format) {
  const auto [d, phi] = series_key(r);
  std::string l = fmt::format(fmt::runtime(delta_format), d);
  if (phi > 0) l += fmt::format(" phi={:g}", phi);
  return l;
}

std::vector<Curve> delta_curves(const std::vector<const RunRecord*>& runs, const std::string& name) {
  std::map<std::pair<double, double>, Curve> by;
  for (const RunRecord* r : runs) {
    const Points one = quantity_points({r}, name, false, nullptr);
    if (one.size() == 0) continue;
    const double d = r->delta();
    if (!std::isfinite(d) || !(d > 0)) continue;
    auto& c = by[series_key(*r)];
    c.label = series_label(*r, "Delta={:g}");
    c.scale = d;
    c.points.push(one.x[0], one.y[0], one.sigma[0], one.label[0]);
    c.scales.push_back(d);
  }
  std::vector<Curve> curves;
  for (auto& [k, c] : by)
    if (c.points.size() >= 2) curves.push_back(std::move(c));
  return curves;
}

Points quantity_points(const std::vector<const RunRecord*>& runs, const std::string& name, bool use_s,
                       std::vector<ExcludedPoint>* excluded) {
  Points p;
  for (const RunRecord* r : runs) {
    auto skip = [&](const std::string& why) {
      if (excluded) excluded->push_back({fname(r), name, why});
    };
    if (!r->has(name)) { skip(fmt::format("no /summary/{}", name)); continue; }
    const Measured& m = r->get(name);
    const double x = use_s ? r->s() : r->inertial_number();
    if (!std::isfinite(m.value)) { skip("value is NaN or infinite"); continue; }
    if (!(m.value > 0)) { skip(fmt::format("value {:g} ≤ 0 cannot enter a log fit", m.value)); continue; }
    if (!std::isfinite(m.error) || !(m.error > 0)) { skip(fmt::format("error {:g} is not > 0", m.error)); continue; }
    if (!std::isfinite(x) || !(x > 0)) { skip(fmt::format("{} = {:g} is not > 0", use_s ? "s" : "I", x)); continue; }
    p.push(x, m.value, m.error, fname(r));
  }
  return p;
}

std::optional<theory::ClosureParams> ClosureCalibrationRow::closure(double Delta) const {
  if (!C_R || !C_L || !chi || !Q) return std::nullopt;
  theory::ClosureParams p;
  p.Delta = Delta;
  p.Q = *Q;
  p.theta_s = theta_s;
  p.chi_c = chi->chi_c;
  p.C_R = C_R->value;
  p.C_L = C_L->value;
  p.C_chi = chi->C_chi.value;
  p.law = law;
  return p;
}

Report analyze_sweep(const SweepTable& table, const AnalysisOptions& o) {
  Report rep;
  rep.sweep_dir = table.dir.string();
  rep.skipped = table.skipped;
  for (const auto& r : table.runs) rep.runs.push_back(&r);
  std::vector<std::pair<std::string, std::string>> left_out;
  const std::vector<Family> families = group_families(table, &left_out);
  for (const auto& [file, why] : left_out) rep.excluded.push_back({file, "I", why});

  auto pl_options = [&](const std::string& q) {
    PowerLawOptions po = o.power_law;
    auto it = o.windows.find(window_key(q));
    if (it != o.windows.end()) po.window = it->second;
    return po;
  };

  // θ_s per family first (the measured-θ_s theory column needs it everywhere).
  struct ThetaOut { std::optional<ThetaEstimate> est; std::vector<PdfRun> pdf_runs; std::string why; };
  std::map<std::string, ThetaOut> thetas;
  for (const Family& F : families) {
    const auto& runs = F.runs;
    ThetaOut t;
    for (const RunRecord* r : runs)
      if (r->pdf && r->pdf->total > 0) t.pdf_runs.push_back({fname(r), r->s(), *r->pdf});
    if (F.mu_p == 0) t.why = "frictionless (μ_p = 0): no Coulomb cone, no P(x)";
    else if (t.pdf_runs.empty()) t.why = "no run of this family has a non-empty /pdf";
    else {
      try {
        t.est = estimate_theta_s(t.pdf_runs, pl_options("theta_s"), o.theta_fraction);
      } catch (const std::exception& e) {
        t.why = e.what();
      }
    }
    if (t.est && !rep.theta_s_measured) { rep.theta_s_measured = t.est->theta_s; rep.theta_s_error = t.est->error; }
    thetas[F.label] = std::move(t);
  }

  // indices into rep.chi_form, by family key without N, with the label without N
  std::map<std::string, std::pair<std::string, std::vector<std::size_t>>> chi_c_groups;
  for (const Family& F : families) {
    const auto& runs = F.runs;
    const std::string fam = F.label;
    const std::string fs = slug(fam);
    rep.families.push_back(F);
    const bool frictional = F.mu_p > 0;
    // the contact law of the family (a family key): the theory's exponents and δf(R) follow it
    const theory::ContactLaw law = theory::parse_contact_law(
        "contact.law", runs.empty() ? "linear" : runs.front()->string("contact.law", "linear").c_str());
    const ThetaOut& th = thetas[fam];
    std::optional<double> theta_hat, theta_err;
    if (th.est) { theta_hat = th.est->theta_s; theta_err = th.est->error; }
    else if (rep.theta_s_measured) { theta_hat = rep.theta_s_measured; theta_err = rep.theta_s_error; }

    // θ_s row
    {
      ComparisonRow row = make_row(fam, "theta_s", "exponent of P(x) ~ x^theta_s (Fig. 4)", "weighted power law of P(x), runs of lowest s");
      row.paper = -1.0 / 3.0;
      row.paper_source = "Fig. 4: dashed line of slope -1/3";
      if (th.est) {
        row.measured = true;
        row.value = th.est->theta_s;
        row.error = th.est->error;
        row.ci = th.est->ci;
        row.n_points = th.est->runs_used.size();
        row.window = th.est->fits.front().window;
        row.note = fmt::format("runs: {}", fmt::join(th.est->runs_used, ", "));
        if (!th.est->note.empty()) row.note += "; " + th.est->note;
      } else {
        row.note = th.why;
      }
      set_theory_and_z(row, o.theta_s_default, std::nullopt, std::nullopt);
      rep.rows.push_back(row);
    }

    // Exponents against s and the theory prefactors.
    struct Q { std::string name, symbol, quantity, paper_source; std::optional<double> paper; bool needs_friction; std::string pre; };
    const std::vector<Q> qs{
        {"chi", "alpha_chi", "exponent of chi vs s (Eq. 9)", "Fig. 2b (no number quoted; agreement once chi_c is included, SI)", std::nullopt, true, "A_chi"},
        {o.L_T_name, "minus_alpha_LT", "exponent of L_T vs s (Eq. 10)", "Fig. 6a: dotted line s^(-2/5)", -0.4, true, "A_LT"},
        {"R", "gamma_R", "exponent of the R proxy vs s (Eq. 11)", "Fig. 5b: dotted line of slope 1.6", 1.6, false, "A_R"}};
    std::map<std::string, PowerLawFit> fits_by_name;
    for (const auto& q : qs) {
      ComparisonRow row = make_row(fam, q.symbol, q.quantity, "weighted power law in ln s, automatic window");
      row.paper = q.paper;
      row.paper_source = q.paper_source;
      const std::string wk = q.name == o.L_T_name ? "L_T" : q.name;
      if (o.windows.count(wk)) row.method = "weighted power law in ln s, given window";
      if (q.needs_friction && !frictional) {
        row.note = "frictionless (μ_p = 0): no sliding contacts";
      } else {
        const Points p = quantity_points(runs, q.name, true, &rep.excluded);
        try {
          const PowerLawFit f = fit_power_law(p, pl_options(wk));
          fits_by_name[q.name] = f;
          row.measured = true;
          row.value = f.exponent;
          row.error = f.exponent_error;
          row.ci = f.ci;
          row.ci_bootstrap = f.ci_bootstrap;
          row.n_points = f.n_points;
          row.window = f.window;
          row.note = f.note;
          if (f.scaled) row.note += (row.note.empty() ? "" : "; ") + fmt::format("errors scaled by sqrt(chi2/dof) = {:.3g}", std::sqrt(f.chi2_per_dof()));
          if (q.symbol == "alpha_chi")
            row.note += (row.note.empty() ? "" : "; ") + std::string("a finite-size plateau chi_c biases this low; see alpha_chi_form");
          // prefactors with the theory's exponent, in the same window
          for (const auto& [tlabel, tv] : std::vector<std::pair<std::string, std::optional<double>>>{{"default", o.theta_s_default}, {"measured", theta_hat}}) {
            if (!tv) continue;
            const auto e = theory_value(q.symbol, *tv, law);
            if (!e) continue;
            try {
              rep.prefactors.push_back({fam, q.pre, *tv, calibrate_prefactor(p, *e, f.window)});
            } catch (const std::exception& ex) {
              rep.notes.push_back(fmt::format("{}: {} at θ_s = {:g}: {}", fam, q.pre, *tv, ex.what()));
            }
          }
        } catch (const std::exception& e) {
          row.note = fmt::format("not measured: {}", e.what());
        }
      }
      set_theory_and_z(row, o.theta_s_default, theta_hat, theta_err, law);
      rep.rows.push_back(row);
    }

    // Collapse exponent λ of χ, L_T, R against I/Δ^λ.
    std::map<std::string, CollapseFit> collapses;
    for (const auto& q : qs) {
      ComparisonRow row = make_row(fam, "lambda_" + (q.name == o.L_T_name ? std::string("LT") : q.name),
                        fmt::format("collapse exponent of {} vs I/Delta^lambda", q.name == o.L_T_name ? "L_T" : q.name),
                        "pairwise-interpolation collapse, bootstrap over runs");
      row.paper = 0.25;
      row.paper_source = "Figs. 2b, 5b, 6a: collapse with I/Delta^(1/4)";
      if (q.needs_friction && !frictional) {
        row.note = "frictionless (μ_p = 0): no sliding contacts";
      } else {
        const std::vector<Curve> curves = delta_curves(runs, q.name);
        try {
          const CollapseFit f = fit_collapse(curves, o.collapse);
          collapses[q.name] = f;
          row.measured = true;
          row.value = f.lambda;
          row.n_points = 0;
          for (const auto& c : curves) row.n_points += c.points.size();
          if (f.ci_bootstrap) {
            row.ci = *f.ci_bootstrap;
            row.ci_bootstrap = f.ci_bootstrap;
            row.error = f.error_bootstrap;
          } else if (f.hh_interval) {
            row.ci = *f.hh_interval;
            row.error = 0.5 * (f.hh_interval->hi - f.hh_interval->lo);
            row.method = "pairwise-interpolation collapse, Houdayer-Hartmann width";
          }
          row.note = fmt::format("{} values of Delta; S_min = {:.3g}", curves.size(), f.quality);
          if (!f.note.empty()) row.note += "; " + f.note;
        } catch (const std::exception& e) {
          row.note = fmt::format("not measured: {}", e.what());
        }
      }
      set_theory_and_z(row, o.theta_s_default, theta_hat, theta_err, law);
      rep.rows.push_back(row);
    }

    // Exponents on the measured collapse: against I/Δ^λ̂ with λ̂ of the same quantity.
    std::map<std::string, CollapsePowerLaw> on_collapse;
    for (const auto& q : qs) {
      const std::string qn = q.name == o.L_T_name ? std::string("L_T") : q.name;
      ComparisonRow row = make_row(fam, q.symbol + "_lhat",
                                   fmt::format("exponent of {} vs I/Delta^lambda_hat, lambda_hat = lambda_{} measured", qn,
                                               qn == "L_T" ? "LT" : qn),
                                   "weighted power law in ln(I/Delta^lambda_hat), automatic window; bootstrap over runs "
                                   "repeating the collapse");
      if (o.windows.count(qn + "_lhat")) row.method = "weighted power law in ln(I/Delta^lambda_hat), given window; bootstrap over runs repeating the collapse";
      row.paper = q.paper;
      row.paper_source = q.paper_source;
      auto c = collapses.find(q.name);
      if (q.needs_friction && !frictional) {
        row.note = "frictionless (μ_p = 0): no sliding contacts";
      } else if (c == collapses.end()) {
        row.note = "not measured: no collapse exponent lambda for this quantity";
      } else {
        try {
          const CollapsePowerLaw f = fit_power_law_on_collapse(delta_curves(runs, q.name), c->second, o.collapse, pl_options(qn + "_lhat"));
          on_collapse[q.name] = f;
          row.measured = true;
          row.value = f.fit.exponent;
          row.error = f.error();
          const double z = interval_quantile(o.power_law.confidence, 0, false);
          row.ci = f.ci_bootstrap ? *f.ci_bootstrap : Interval{row.value - z * row.error, row.value + z * row.error};
          row.ci_bootstrap = f.ci_bootstrap;
          row.n_points = f.fit.n_points;
          row.window = f.fit.window;
          row.note = fmt::format("lambda_hat = {:.4f} ± {:.4f}; fit error at lambda_hat {:.4f}; propagated with de/dlambda = {:.3g}: {:.4f}; "
                                 "bootstrap over runs with the collapse: {:.4f} ({} resamples); the larger is used",
                                 f.lambda, f.sigma_lambda, f.fit.exponent_error, f.de_dlambda, f.error_propagated,
                                 f.error_bootstrap, f.bootstrap_used);
          if (!f.fit.note.empty()) row.note += "; " + f.fit.note;
          if (!f.note.empty()) row.note += "; " + f.note;
        } catch (const std::exception& e) {
          row.note = fmt::format("not measured: {}", e.what());
        }
      }
      set_theory_and_z(row, o.theta_s_default, theta_hat, theta_err, law);
      // The summary uses the exponent on the measured collapse when it was measured, else the
      // one against s = I/Δ^{1/4}.
      for (auto& other : rep.rows)
        if (other.family == fam && other.symbol == q.symbol) (row.measured ? other : row).in_summary = false;
      rep.rows.push_back(row);
    }

    // β from P(x).
    std::optional<BetaEstimate> beta;
    if (th.est) {
      double x_hi = 0;
      for (const auto& f : th.est->fits) x_hi = std::max(x_hi, f.window.x_max);
      beta = estimate_beta(th.pdf_runs, th.est->theta_s, x_hi, pl_options("delta_f"), o.collapse_beta);
      for (const auto& n : beta->notes) rep.notes.push_back(fam + ": " + n);
    }
    {
      ComparisonRow dep = make_row(fam, "beta_departure", "exponent of delta_f (where P(x) leaves x^theta_s) vs s (Eq. 12)",
                        "weighted power law of the departure points");
      ComparisonRow col = make_row(fam, "beta_collapse", "beta from the collapse of P(x) x^-theta_s vs x/s^beta (Eq. 12)",
                        "pairwise-interpolation collapse, bootstrap over bins");
      for (auto* r : {&dep, &col}) { r->paper = 0.8; r->paper_source = "text after Eqs. 9-12; Fig. 4b rescaled by s^0.8"; }
      if (!beta) {
        dep.note = col.note = th.why.empty() ? "no θ_s" : th.why;
      } else {
        if (beta->from_departure) {
          const auto& f = *beta->from_departure;
          dep.measured = true; dep.value = f.exponent; dep.error = f.exponent_error; dep.ci = f.ci;
          dep.ci_bootstrap = f.ci_bootstrap; dep.n_points = f.n_points; dep.window = f.window; dep.note = f.note;
        } else {
          dep.note = "not measured (see notes)";
        }
        if (beta->from_collapse && beta->from_collapse->ci_bootstrap) {
          const auto& f = *beta->from_collapse;
          col.measured = true; col.value = f.lambda; col.error = f.error_bootstrap; col.ci = *f.ci_bootstrap;
          col.ci_bootstrap = f.ci_bootstrap;
          col.n_points = beta->departure_points.size();  // one curve per run with a departure point
          col.note = fmt::format("{} runs, S_min = {:.3g}", col.n_points, f.quality);
          if (!f.note.empty()) col.note += "; " + f.note;
        } else {
          col.note = "not measured (see notes)";
        }
      }
      for (auto* r : {&dep, &col}) { set_theory_and_z(*r, o.theta_s_default, theta_hat, theta_err, law); rep.rows.push_back(*r); }
    }

    // SI χ fit form.
    std::optional<ChiFit> chi_form_fit;
    if (frictional) {
      std::vector<ExcludedPoint> ignore;
      const Points p = quantity_points(runs, "chi", true, &ignore);
      ComparisonRow row = make_row(fam, "alpha_chi_form", "exponent a3 of the SI chi fit form (Eq. A.1): chi ~ s^a3 between the plateaus",
                                   "nonlinear least squares (GSL multifit_nlinear), linearised errors");
      row.paper_source = "SI Fig. A.3b fits (no value of a3 quoted)";
      try {
        chi_form_fit = fit_chi_form(p);
        rep.chi_form.push_back({fam, F.N, *chi_form_fit});
        row.measured = true;
        row.value = chi_form_fit->a[2];
        row.error = chi_form_fit->a_error[2];
        row.ci = chi_form_fit->interval(2);
        row.n_points = chi_form_fit->n_points;
        row.note = chi_form_fit->status == "ok" ? std::string() : chi_form_fit->status;
        // the finite-size theory (Eq. A.2) calibrated with this χ_c, at both θ_s
        for (const auto& tv : {std::optional<double>(o.theta_s_default), theta_hat}) {
          if (!tv || !(*tv > -1 && *tv < 0)) continue;
          try {
            rep.prefactors.push_back({fam, "CQ_A2", *tv, calibrate_finite_size(p, *tv, chi_form_fit->chi_c, 0.95, law)});
          } catch (const std::exception& e) {
            rep.notes.push_back(fmt::format("{}: Eq. A.2 calibration at θ_s = {:g}: {}", fam, *tv, e.what()));
          }
        }
      } catch (const std::exception& e) {
        rep.notes.push_back(fmt::format("{}: chi fit form (Eq. A.1) not fitted: {}", fam, e.what()));
        row.note = fmt::format("not measured: {}", e.what());
      }
      set_theory_and_z(row, o.theta_s_default, theta_hat, theta_err, law);
      rep.rows.push_back(row);
    }

    // The closure's prefactors C_R, C_L, C_χ (and C₀), C_χ checked against P(x), the theory
    // parameter file; then Eq. 7 on each run's own P(x).
    std::optional<ClosureCalibrationRow> calibration;
    if (frictional) {
      ClosureCalibrationRow cal;
      cal.family = fam;
      cal.theta_s_measured = th.est.has_value();
      cal.theta_s = th.est ? th.est->theta_s : o.theta_s_default;
      std::vector<ClosurePoint> pts;
      std::set<double> Qs;
      std::size_t unusable = 0;
      for (const RunRecord* r : runs) {
        if (!r->has("chi") || !r->has(o.L_T_name) || !r->has("R")) { ++unusable; continue; }
        const Measured& I = r->get("I");
        const Measured &chi = r->get("chi"), &L = r->get(o.L_T_name), &R = r->get("R");
        ClosurePoint c;
        c.label = fname(r);
        c.s = r->s();
        c.s_error = std::isfinite(I.error) && I.value > 0 ? c.s * I.error / I.value : 0;
        c.Q = r->Q.value_or(std::nan(""));
        c.chi = chi.value; c.chi_error = chi.error;
        c.L_T = L.value; c.L_T_error = L.error;
        c.R = R.value; c.R_error = R.error;
        auto ok = [](double v, double e) { return std::isfinite(v) && v > 0 && std::isfinite(e) && e >= 0; };
        if (ok(c.chi, c.chi_error) && ok(c.L_T, c.L_T_error) && ok(c.R, c.R_error) && std::isfinite(c.s) && c.s > 0) {
          pts.push_back(c);
          if (std::isfinite(c.Q) && c.Q > 0) Qs.insert(c.Q);
        } else {
          ++unusable;
        }
      }
      if (unusable > 0)
        cal.notes.push_back(fmt::format("{} runs lack a finite, positive chi, {}, R or s (listed under excluded points): not used", unusable,
                                        o.L_T_name));
      // Q = sqrt(m k_n)/η_n depends on the restitution only (a family key), but the runs' values
      // differ in the last bits with k_n: one Q when they agree to 1e-9.
      if (!Qs.empty() && *Qs.rbegin() <= *Qs.begin() * (1 + 1e-9)) cal.Q = *Qs.begin();
      else if (!Qs.empty())
        cal.notes.push_back(fmt::format("/info/Q ranges over [{:.6g}, {:.6g}] in one family: Q not written to the parameter file",
                                        *Qs.begin(), *Qs.rbegin()));
      auto attempt = [&](const char* name, auto&& f) -> std::optional<std::decay_t<decltype(f())>> {
        try {
          return f();
        } catch (const std::exception& e) {
          cal.notes.push_back(fmt::format("{} not calibrated: {}", name, e.what()));
          return std::nullopt;
        }
      };
      ClosureCalibrationOptions co;
      co.law = law;
      cal.law = law;
      co.confidence = o.power_law.confidence;
      co.bootstrap = o.power_law.bootstrap;
      std::vector<ClosurePoint> with_Q;
      for (const auto& c : pts) if (std::isfinite(c.Q) && c.Q > 0) with_Q.push_back(c);
      if (with_Q.size() < pts.size())
        cal.notes.push_back(fmt::format("{} runs have no finite /info/Q (e = 1?): left out of C_R", pts.size() - with_Q.size()));
      cal.C_R = attempt("C_R", [&] { return calibrate_C_R(with_Q, co); });
      cal.C_L = attempt("C_L", [&] { return calibrate_C_L(pts, co); });
      cal.chi = attempt("C_chi", [&] { return calibrate_C_chi(pts, cal.theta_s, co); });
      if (cal.chi && !cal.chi->note.empty()) cal.notes.push_back("C_chi: " + cal.chi->note);
      if (cal.C_R) {
        cal.C0 = C0_from_C_R(cal.C_R->value);
        cal.C0_ci = {C0_from_C_R(cal.C_R->ci.lo), C0_from_C_R(cal.C_R->ci.hi)};
        cal.log10_C0_over_paper = std::log10(*cal.C0 / paper_C0);
      }
      if (th.est) {
        std::vector<PdfWindow> windows;
        for (std::size_t i = 0; i < th.est->runs_used.size(); ++i)
          for (const auto& pr : th.pdf_runs)
            if (pr.label == th.est->runs_used[i]) windows.push_back({pr.label, pr.pdf, th.est->fits[i].window});
        try {
          cal.C_chi_pdf = C_chi_from_pdf(windows, th.est->theta_s, th.est->error, co.confidence);
          if (law == theory::ContactLaw::hertz) {
            // Eq. 7 with δf = (5R/4)^{3/5}: ½ A_P δf^{1+θ_s}/(1+θ_s) = ½ C_χ R^ν with C_χ = A_P (5/4)^ν/(1+θ_s)
            const double f = std::pow(1.25, theory::sliding_exponent(th.est->theta_s, law));
            cal.C_chi_pdf->C_chi *= f;
            cal.C_chi_pdf->ci = {cal.C_chi_pdf->ci.lo * f, cal.C_chi_pdf->ci.hi * f};
          }
          if (cal.chi) cal.z_C_chi = log_distance(cal.chi->C_chi.value, cal.chi->C_chi.log_error, cal.C_chi_pdf->C_chi, cal.C_chi_pdf->log_error);
        } catch (const std::exception& e) {
          cal.notes.push_back(fmt::format("C_chi from P(x) not computed: {}", e.what()));
        }
      } else {
        cal.notes.push_back(fmt::format("theta_s not measured in this family ({}): C_chi calibrated at theta_s = {:.4f}, no check against P(x)",
                                        th.why.empty() ? "no P(x)" : th.why, cal.theta_s));
      }
      // The parameter file: every value with its interval and where it came from.
      namespace tio = theory::io;
      auto put = [&](const std::string& key, double v, std::optional<Interval> ci, const std::string& src) {
        try {
          tio::ParamEntry e{v, std::nullopt, 0.0, src};
          if (ci && ci->lo <= v && v <= ci->hi && std::isfinite(ci->lo) && std::isfinite(ci->hi)) {
            e.interval = tio::ParamInterval{ci->lo, ci->hi};
            e.confidence = co.confidence;
          }
          cal.params.set(key, e);
        } catch (const std::exception& ex) {
          cal.notes.push_back(fmt::format("{} not written to the parameter file: {}", key, ex.what()));
        }
      };
      const std::string where = fmt::format("family '{}' of {}", fam, table.dir.string());
      if (cal.C_R) put("C_R", cal.C_R->value, cal.C_R->ci, fmt::format("R against Q L_T^2 s^2 (Eq. 4), {} runs of {}", cal.C_R->n_points, where));
      if (cal.C_L) put("C_L", cal.C_L->value, cal.C_L->ci, fmt::format("L_T against 1/chi (Eq. 5), {} runs of {}", cal.C_L->n_points, where));
      if (cal.chi) {
        put("C_chi", cal.chi->C_chi.value, cal.chi->C_chi.ci,
            fmt::format("chi = chi_c + C_chi/2 R^({}) (Eq. 8), theta_s = {:.4f}, {} runs of {}",
                        law == theory::ContactLaw::linear ? "(1+theta_s)/2" : "3(1+theta_s)/5, Hertz law", cal.theta_s,
                        cal.chi->C_chi.n_points, where));
        put("chi_c", cal.chi->chi_c, cal.chi->chi_c_ci,
            cal.chi->chi_c_fitted ? fmt::format("fitted with C_chi (Eq. 8), {}", where) : fmt::format("fixed at 0 ({}), {}", cal.chi->note, where));
      }
      if (cal.C0) put("C0", *cal.C0, cal.C0_ci, "C_R / (2 m^(3/2)), m = pi/4: every ~ of Eqs. 3-4 an equality, eps_v = I (order of magnitude)");
      put("theta_s", cal.theta_s, th.est ? std::optional<Interval>(th.est->ci) : std::nullopt,
          th.est ? fmt::format("P(x) ~ x^theta_s, runs of lowest s of {}", where) : "the paper's -1/3 (theta_s not measured in this family)");
      if (cal.Q) put("Q", *cal.Q, std::nullopt, fmt::format("/info/Q of the runs of {}", where));
      if (chi_form_fit && chi_form_fit->converged) {
        const char* names[4] = {"a1", "a2", "a3", "a4"};
        for (int i = 0; i < 4; ++i)
          put(names[i], chi_form_fit->a[i], chi_form_fit->at_bound[i] ? std::nullopt : std::optional<Interval>(chi_form_fit->interval(i)),
              fmt::format("Eq. A.1 fit, {}", where));
        // Eq. A.2 with the same χ_c as the closure's, so one file holds one χ_c
        if (cal.chi && cal.Q) {
          try {
            const Prefactor cq = calibrate_finite_size(quantity_points(runs, "chi", true, nullptr), cal.theta_s, cal.chi->chi_c, co.confidence, law);
            put("C", cq.value / *cal.Q, Interval{cq.ci.lo / *cal.Q, cq.ci.hi / *cal.Q},
                fmt::format("Eq. A.2 prefactor C Q / Q, Q = {:.6g}, theta_s = {:.4f}, chi_c = {:.4g}, {}", *cal.Q, cal.theta_s, cal.chi->chi_c, where));
          } catch (const std::exception& ex) {
            cal.notes.push_back(fmt::format("C (Eq. A.2) not written: {}", ex.what()));
          }
        }
      }
      cal.params.provenance["sweep"] = table.dir.string();
      cal.params.provenance["family"] = fam;
      // read back by `gouge theory --params` as the default of --law
      if (law != theory::ContactLaw::linear) cal.params.provenance["law"] = theory::contact_law_name(law);
      cal.params.provenance["written_by"] = "gouge report; docs/fits.md, section on the closure's prefactors";
      if (!cal.params.entries.empty()) cal.params_file = fmt::format("theory_params_{}.toml", fs);
      calibration = cal;
      rep.calibrations.push_back(std::move(cal));

      // Eq. 7 with each run's measured P(x).
      for (const RunRecord* r : runs) {
        if (!r->pdf || !(r->pdf->total > 0) || !r->has("chi")) continue;
        Eq7Row e;
        e.family = fam;
        e.file = fname(r);
        e.I = r->inertial_number();
        e.s = r->s();
        e.chi = r->get("chi");
        e.chi_c = calibration->chi ? calibration->chi->chi_c : 0.0;
        theory::TabulatedPdf P;
        P.edges = r->pdf->edges;
        P.density = r->pdf->density;
        P.below_mass = r->pdf->below / r->pdf->total;
        std::vector<std::string> why;
        if (!calibration->chi) why.push_back("chi_c not calibrated: 0 used");
        const bool has_sigma = std::isfinite(e.chi.error) && e.chi.error > 0;
        if (r->has("R") && std::isfinite(r->get("R").value) && r->get("R").value > 0) {
          const Measured& R = r->get("R");
          try {
            auto df = [law](double R) { return law == theory::ContactLaw::linear ? std::sqrt(R) : std::exp(theory::ln_noise_force(std::log(R), law)); };
            e.chi_eq7_measured_R = e.chi_c + theory::eq7_sliding_excess(P, df(R.value));
            // the prediction's own 1σ from R's (through df, either law), by central differences
            double sp = 0;
            if (std::isfinite(R.error) && R.error > 0 && R.error < R.value) {
              const double hi = theory::eq7_sliding_excess(P, df(R.value + R.error));
              const double lo = theory::eq7_sliding_excess(P, df(R.value - R.error));
              sp = 0.5 * (hi - lo);
            }
            e.eq7_error = sp;
            const double sig = std::hypot(has_sigma ? e.chi.error : 0.0, sp);
            if (sig > 0) e.z_eq7 = (*e.chi_eq7_measured_R - e.chi.value) / sig;
          } catch (const std::exception& ex) {
            why.push_back(fmt::format("Eq. 7 at the measured R: {}", ex.what()));
          }
        }
        if (calibration->C_R && calibration->C_L && r->Q && std::isfinite(*r->Q) && *r->Q > 0) {
          theory::ClosureParams cp;
          cp.Delta = r->delta();
          cp.Q = *r->Q;
          cp.chi_c = e.chi_c;
          cp.C_R = calibration->C_R->value;
          cp.C_L = calibration->C_L->value;
          cp.theta_s = calibration->theta_s;  // not used by the tabulated closure
          cp.law = law;
          try {
            const auto sol = theory::solve_tabulated_closure(e.I, cp, P);
            if (sol.converged) {
              e.chi_closure = sol.chi;
              e.R_closure = sol.R;
              if (has_sigma) e.z_closure = (sol.chi - e.chi.value) / e.chi.error;
            } else {
              why.push_back("closure with P(x) did not converge");
            }
          } catch (const std::exception& ex) {
            why.push_back(fmt::format("closure with P(x): {}", ex.what()));
          }
        } else {
          why.push_back("closure with P(x) not solved: C_R or C_L not calibrated, or no finite Q");
        }
        e.note = fmt::format("{}", fmt::join(why, "; "));
        rep.eq7.push_back(std::move(e));
      }
    }

    // Hysteresis per Δ.
    std::map<std::pair<double, double>, std::vector<MuPoint>> mu_by_delta;
    std::map<std::pair<double, double>, std::string> mu_labels;
    for (const RunRecord* r : runs) {
      if (!r->has("mu")) continue;
      mu_by_delta[series_key(*r)].push_back({r->inertial_number(), r->get("mu"), fname(r)});
      mu_labels[series_key(*r)] = series_label(*r, "Δ = {:.2g}");
    }
    PlotSpec mu_plot{fmt::format("mu_vs_I_{}.png", fs), fmt::format("mu(I) - mu(I0), {}", fam), "I", "mu - mu(I0)", true, false, {}};
    for (auto& [d, pts] : mu_by_delta) {
      try {
        const Hysteresis h = hysteresis_depth(pts);
        rep.hysteresis.push_back({fam, d.first, F.N, F.mu_p, h});
        PlotSeries s{mu_labels[d], "points", {}, {}, {}};
        std::sort(pts.begin(), pts.end(), [](const MuPoint& a, const MuPoint& b) { return a.I < b.I; });
        for (const auto& m : pts) { s.x.push_back(m.I); s.y.push_back(m.mu.value - h.mu_I0); s.yerr.push_back(m.mu.error); }
        mu_plot.series.push_back(s);
      } catch (const std::exception& e) {
        rep.notes.push_back(fmt::format("{} {}: no hysteresis depth: {}", fam, mu_labels[d], e.what()));
      }
    }
    if (!mu_plot.series.empty()) rep.plots.push_back(mu_plot);

    // Plots of the exponents with fits and theory lines.
    auto add_vs_s = [&](const std::string& name, const std::string& ylabel, const std::string& pre, const std::string& symbol) {
      auto series = series_by_delta(runs, name, true);
      if (series.empty()) return;
      double lo = 1e300, hi = 0;
      for (const auto& s : series) for (double x : s.x) { lo = std::min(lo, x); hi = std::max(hi, x); }
      PlotSpec spec{fmt::format("{}_vs_s_{}.png", slug(name), fs), fmt::format("{} vs s = I/Delta^(1/4), {}", ylabel, fam),
                    "s = I / Delta^(1/4)", ylabel, true, true, series};
      if (auto it = fits_by_name.find(name); it != fits_by_name.end()) {
        const PowerLawFit f = it->second;
        spec.series.push_back(line_of(fmt::format("fit: exponent {:.3f} ± {:.3f}", f.exponent, f.exponent_error),
                                      f.window.x_min, f.window.x_max, [f](double x) { return f.predict(x); }));
      }
      for (const auto& pr : rep.prefactors) {
        if (pr.family != fam || pr.name != pre) continue;
        const Prefactor c = pr.c;
        spec.series.push_back(line_of(fmt::format("theory θ_s = {:.3f}: exponent {:.3f}, {} = {:.3g}", pr.theta_s, c.exponent, pre, c.value),
                                      lo, hi, [c](double x) { return c.predict(x); }));
      }
      // The closure (Eqs. 4, 5, 8) with the prefactors calibrated on this family, the same
      // parameters as the family's theory_params file.
      if (calibration) {
        const auto cp = calibration->closure(1.0);  // Δ = 1: then I = s
        const std::string which = symbol == "alpha_chi" ? "chi" : symbol == "minus_alpha_LT" ? "L_T" : "R";
        if (cp) {
          try {
            spec.series.push_back(line_of(fmt::format("closure, {}: C_R = {:.3g}, C_L = {:.3g}, C_chi = {:.3g}, chi_c = {:.3g}, Q = {:.3g}",
                                                      calibration->params_file, cp->C_R, cp->C_L, cp->C_chi, cp->chi_c, cp->Q),
                                          lo, hi, [cp = *cp, which](double x) {
                                            const auto c = theory::solve_closure(x, cp);
                                            return which == "chi" ? c.chi : which == "L_T" ? c.L_T : c.R;
                                          }));
          } catch (const std::exception& e) {
            rep.notes.push_back(fmt::format("{}: calibrated closure line not drawn: {}", fam, e.what()));
          }
        }
      }
      if (symbol == "alpha_chi" && chi_form_fit) {
        const ChiParams a = chi_form_fit->a;
        spec.series.push_back(line_of("SI fit form (Eq. A.1)", lo, hi, [a](double x) { return chi_form(a, x); }));
        // Eq. A.2 with χ_c from Eq. A.1 and C·Q calibrated, drawn by theory/finite_size.hpp
        for (const auto& pr : rep.prefactors) {
          if (pr.family != fam || pr.name != "CQ_A2") continue;
          theory::FiniteSizeParams fp;
          fp.Delta = 1.0;  // then I = s
          fp.Q = 1.0;
          fp.theta_s = pr.theta_s;
          fp.chi_c = chi_form_fit->chi_c;
          fp.C = pr.c.value;
          fp.law = law;
          try {
            spec.series.push_back(line_of(fmt::format("theory Eq. A.2, θ_s = {:.3f}, χ_c = {:.3g}, CQ = {:.3g}", pr.theta_s, fp.chi_c, fp.C),
                                          lo, hi, [fp](double x) { return theory::solve_finite_size(x, fp).chi; }));
          } catch (const std::exception& e) {
            rep.notes.push_back(fmt::format("{}: Eq. A.2 line not drawn: {}", fam, e.what()));
          }
        }
      }
      rep.plots.push_back(spec);
      PlotSpec raw{fmt::format("{}_vs_I_{}.png", slug(name), fs), fmt::format("{} vs I, {}", ylabel, fam), "I", ylabel, true, true,
                   series_by_delta(runs, name, false)};
      rep.plots.push_back(raw);
    };
    auto add_vs_u = [&](const std::string& name, const std::string& ylabel) {
      auto it = on_collapse.find(name);
      if (it == on_collapse.end()) return;
      const CollapsePowerLaw f = it->second;
      std::map<std::pair<double, double>, PlotSeries> by;
      for (const RunRecord* r : runs) {
        const Points one = quantity_points({r}, name, false, nullptr);
        if (one.size() == 0) continue;
        auto& sr = by[series_key(*r)];
        sr.label = series_label(*r, "Δ = {:.2g}");
        sr.x.push_back(r->inertial_number() / std::pow(r->delta(), f.lambda));
        sr.y.push_back(one.y[0]);
        sr.yerr.push_back(one.sigma[0]);
      }
      PlotSpec spec{fmt::format("{}_vs_collapse_{}.png", slug(name), fs),
                    fmt::format("{} vs I/Delta^{:.3f} (measured collapse), {}", ylabel, f.lambda, fam),
                    fmt::format("I / Delta^{:.3f}", f.lambda), ylabel, true, true, {}};
      for (auto& [k, sr] : by) spec.series.push_back(std::move(sr));
      const PowerLawFit pf = f.fit;
      spec.series.push_back(line_of(fmt::format("fit: exponent {:.3f} ± {:.3f}", pf.exponent, f.error()), pf.window.x_min,
                                    pf.window.x_max, [pf](double x) { return pf.predict(x); }));
      rep.plots.push_back(spec);
    };
    if (frictional) add_vs_u("chi", "chi");
    if (frictional) add_vs_u(o.L_T_name, "L_T");
    add_vs_u("R", "R proxy");
    if (frictional) add_vs_s("chi", "chi", "A_chi", "alpha_chi");
    if (frictional) add_vs_s(o.L_T_name, "L_T", "A_LT", "minus_alpha_LT");
    add_vs_s("R", "R proxy", "A_R", "gamma_R");

    if (!collapses.empty()) {
      PlotSpec scan{fmt::format("collapse_scan_{}.png", fs), fmt::format("collapse quality S(lambda), {}", fam), "lambda",
                    "S(lambda)", false, true, {}};
      for (const auto& [n, f] : collapses) {
        PlotSeries s{n, "line", {}, {}, {}};
        for (std::size_t i = 0; i < f.scan_lambda.size(); ++i)
          if (std::isfinite(f.scan_quality[i])) { s.x.push_back(f.scan_lambda[i]); s.y.push_back(f.scan_quality[i]); }
        scan.series.push_back(s);
      }
      rep.plots.push_back(scan);
    }
    if (th.est) {
      PlotSpec raw{fmt::format("pdf_x_{}.png", fs), fmt::format("P(x), {}", fam), "x = (f_N - |f_T|/mu_p)/(p D)", "P(x)", true, true, {}};
      PlotSpec res{fmt::format("pdf_x_rescaled_{}.png", fs), fmt::format("P(x) x^-theta_s (normalised) vs x/s^beta, {}", fam),
                   "x / s^beta", "P(x) x^(-theta_s) / plateau", true, true, {}};
      const double b = (beta && beta->from_collapse) ? beta->from_collapse->lambda : 0.6;
      const std::size_t stride = std::max<std::size_t>(1, th.pdf_runs.size() / 8);
      double x_hi = 0;
      for (const auto& f : th.est->fits) x_hi = std::max(x_hi, f.window.x_max);
      for (std::size_t i = 0; i < th.pdf_runs.size(); i += stride) {
        const auto& pr = th.pdf_runs[i];
        try {
          const Points p = pdf_points(pr.pdf, pr.label);
          PlotSeries s{fmt::format("s = {:.3g}", pr.s), "points", p.x, p.y, p.sigma};
          raw.series.push_back(s);
          if (auto d = departure_point(pr.pdf, th.est->theta_s, x_hi)) {
            PlotSeries r{fmt::format("s = {:.3g}", pr.s), "points", {}, {}, {}};
            for (std::size_t j = 0; j < p.size(); ++j) {
              if (p.x[j] > x_hi) break;
              const double sc = std::pow(p.x[j], -th.est->theta_s) / d->plateau;
              r.x.push_back(p.x[j] / std::pow(pr.s, b));
              r.y.push_back(p.y[j] * sc);
              r.yerr.push_back(p.sigma[j] * sc);
            }
            res.series.push_back(r);
          }
        } catch (const std::exception&) {
        }
      }
      const PowerLawFit f0 = th.est->fits.front();
      raw.series.push_back(line_of(fmt::format("theta_s = {:.3f} (fit window)", th.est->theta_s), f0.window.x_min, f0.window.x_max,
                                   [f0](double x) { return f0.predict(x); }));
      rep.plots.push_back(raw);
      if (!res.series.empty()) rep.plots.push_back(res);
    }
    if (chi_form_fit) {
      auto& g = chi_c_groups[family_key_without(F, "particles.n")];
      g.first = label_without_N(F);
      g.second.push_back(rep.chi_form.size() - 1);
    }
  }

  // χ_c(N) across families that differ only in N.
  for (const auto& [g, labelled] : chi_c_groups) {
    const auto& [gl, rows] = labelled;
    ComparisonRow row = make_row(gl, "chi_c_decay", "exponent of chi_c = chi(I -> 0) vs N (SI Fig. A.4b)", "weighted power law over N");
    row.paper_source = "SI Fig. A.4b: chi_c -> 0 as N -> infinity (no exponent quoted)";
    Points p;
    for (std::size_t idx : rows) {
      const ChiFormRow* r = &rep.chi_form[idx];
      const ChiFit& f = r->fit;
      if (!(f.a[0] > 0) || f.at_bound[0] || !std::isfinite(f.a_error[0])) {
        rep.notes.push_back(fmt::format("{}: chi_c at its bound 0 or undetermined, left out of chi_c(N)", r->family));
        continue;
      }
      p.push(r->N, f.chi_c, f.a_error[0] / (2 * f.chi_c), r->family);
    }
    PlotSpec spec{fmt::format("chi_c_vs_N_{}.png", slug(gl)), fmt::format("chi_c(N), {}", gl), "N", "chi_c", true, true,
                  {PlotSeries{"chi_c from Eq. A.1", "points", p.x, p.y, p.sigma}}};
    try {
      PowerLawOptions po = pl_options("chi_c");
      if (!po.window) po.window = Window{0, 1e300};  // few N values: the whole range
      const PowerLawFit f = fit_power_law(p, po);
      row.measured = true; row.value = f.exponent; row.error = f.exponent_error; row.ci = f.ci;
      row.ci_bootstrap = f.ci_bootstrap; row.n_points = f.n_points; row.note = f.note;
      spec.series.push_back(line_of(fmt::format("fit: N^{:.3f}", f.exponent), f.window.x_min > 0 ? f.window.x_min : p.x.front(),
                                    *std::max_element(p.x.begin(), p.x.end()), [f](double x) { return f.predict(x); }));
    } catch (const std::exception& e) {
      row.note = fmt::format("not measured: {}", e.what());
    }
    if (p.size() > 0) rep.plots.push_back(spec);
    set_theory_and_z(row, o.theta_s_default, std::nullopt, std::nullopt);
    rep.rows.push_back(row);
  }

  // Δμ_hyst against N, one series per (Δ, μ_p).
  if (!rep.hysteresis.empty()) {
    PlotSpec spec{"hysteresis_vs_N.png", "Delta mu_hyst = mu(I0) - mu(I*) (SI Fig. A.1)", "N", "Delta mu_hyst", true, false, {}};
    std::map<std::pair<double, std::string>, PlotSeries> by;
    for (const auto& h : rep.hysteresis) {
      auto& s = by[{h.delta, fmt::format("mu_p={:g}", h.mu_p)}];
      s.label = fmt::format("Δ = {:.2g}, μ_p = {:g}", h.delta, h.mu_p);
      s.x.push_back(h.N);
      s.y.push_back(h.h.delta_mu);
      s.yerr.push_back(h.h.error());
    }
    for (auto& [k, s] : by) spec.series.push_back(s);
    rep.plots.push_back(spec);
  }
  return rep;
}

}  // namespace gouge::fits
