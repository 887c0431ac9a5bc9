// report.md, exponents.csv, report.json, runs.csv, plots.json and the PNGs (via Python).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "gouge/fits/report.hpp"
#include "gouge/support/error.hpp"
#include "gouge/support/version.hpp"

#ifndef GOUGE_FITS_SCRIPT_DIR
#define GOUGE_FITS_SCRIPT_DIR ""
#endif

namespace gouge::fits {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json opt(const std::optional<double>& v) { return v && std::isfinite(*v) ? json(*v) : json(nullptr); }
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json interval(const std::optional<Interval>& i) { return i ? json{{"lo", num(i->lo)}, {"hi", num(i->hi)}} : json(nullptr); }

std::string f3(const std::optional<double>& v, const char* fmtstr = "{:.3g}") {
  return v && std::isfinite(*v) ? fmt::format(fmt::runtime(fmtstr), *v) : std::string("–");
}
std::string csv_num(const std::optional<double>& v) { return v && std::isfinite(*v) ? fmt::format("{:.10g}", *v) : ""; }
std::string csv_text(const std::string& s) {
  std::string out = "\"";
  for (char c : s) { if (c == '"') out += "\"\""; else out += c; }
  return out + "\"";
}
std::string md(const std::string& s) {  // keep table cells on one line
  std::string out;
  for (char c : s) out += (c == '|') ? '/' : (c == '\n' ? ' ' : c);
  return out;
}

void write_text(const fs::path& p, const std::string& text, std::vector<fs::path>& files) {
  std::ofstream out(p);
  if (!out) throw IoError("cannot write " + p.string());
  out << text;
  if (!out) throw IoError("error while writing " + p.string());
  files.push_back(p);
}

json row_json(const ComparisonRow& r) {
  return {{"family", r.family}, {"symbol", r.symbol}, {"quantity", r.quantity}, {"method", r.method},
          {"theory_theta_default", opt(r.theory_default)}, {"theory_theta_measured", opt(r.theory_measured)},
          {"theory_theta_measured_error", opt(r.theory_measured_error)}, {"paper", opt(r.paper)},
          {"paper_source", r.paper_source}, {"measured", r.measured},
          {"value", r.measured ? num(r.value) : json(nullptr)}, {"error", r.measured ? num(r.error) : json(nullptr)},
          {"ci95", r.measured ? interval(r.ci) : json(nullptr)}, {"ci95_bootstrap", interval(r.ci_bootstrap)},
          {"z_theory_default", opt(r.z_theory_default)}, {"z_theory_measured", opt(r.z_theory_measured)},
          {"z_paper", opt(r.z_paper)}, {"n_points", r.n_points},
          {"window", r.window ? json{{"lo", num(r.window->x_min)}, {"hi", num(r.window->x_max)}} : json(nullptr)},
          {"in_summary", r.in_summary}, {"note", r.note}};
}

std::string csv(const Report& rep) {
  std::string s = "family,symbol,quantity,theory_theta_default,theory_theta_measured,theory_theta_measured_error,paper,"
                  "value,error,ci95_lo,ci95_hi,bootstrap_lo,bootstrap_hi,z_theory_default,z_theory_measured,z_paper,"
                  "n_points,window_lo,window_hi,method,note,in_summary\n";
  for (const auto& r : rep.rows) {
    auto m = [&](double v) { return r.measured ? csv_num(v) : std::string(); };
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_text(r.family), r.symbol,
                     csv_text(r.quantity), csv_num(r.theory_default), csv_num(r.theory_measured),
                     csv_num(r.theory_measured_error), csv_num(r.paper), m(r.value), m(r.error), m(r.ci.lo), m(r.ci.hi),
                     r.ci_bootstrap ? csv_num(r.ci_bootstrap->lo) : "", r.ci_bootstrap ? csv_num(r.ci_bootstrap->hi) : "",
                     csv_num(r.z_theory_default), csv_num(r.z_theory_measured), csv_num(r.z_paper), r.n_points,
                     r.window ? csv_num(r.window->x_min) : "", r.window ? csv_num(r.window->x_max) : "", csv_text(r.method),
                     csv_text(r.note), r.in_summary ? 1 : 0);
  }
  return s;
}

std::string runs_csv(const Report& rep) {
  std::string s = "file,particles.n,contact.mu_p,contact.delta,contact.restitution,drive.mode,drive.inertial_number,I,Delta,s\n";
  for (const RunRecord* r : rep.runs) {
    auto n = [&](const char* k) { auto it = r->numbers.find(k); return it == r->numbers.end() ? std::string() : csv_num(it->second); };
    s += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", csv_text(r->path.filename().string()), n("particles.n"), n("contact.mu_p"),
                     n("contact.delta"), n("contact.restitution"), r->string("drive.mode"), n("drive.inertial_number"),
                     csv_num(r->inertial_number()), csv_num(r->delta()), csv_num(r->s()));
  }
  return s;
}

json plots_json(const Report& rep) {
  json figs = json::array();
  for (const auto& p : rep.plots) {
    json series = json::array();
    for (const auto& s : p.series) {
      json x = json::array(), y = json::array(), e = json::array();
      for (double v : s.x) x.push_back(num(v));
      for (double v : s.y) y.push_back(num(v));
      for (double v : s.yerr) e.push_back(num(v));
      series.push_back({{"label", s.label}, {"style", s.style}, {"x", x}, {"y", y}, {"yerr", e}});
    }
    figs.push_back({{"file", p.file}, {"title", p.title}, {"xlabel", p.xlabel}, {"ylabel", p.ylabel},
                    {"xlog", p.xlog}, {"ylog", p.ylog}, {"series", series}});
  }
  return {{"figures", figs}};
}

const char* const summary_rule =
    "Exponents of chi, L_T and R: the summary uses the fit against I/Delta^lambda_hat (symbol ..._lhat; lambda_hat the "
    "quantity's measured collapse exponent, its uncertainty carried by a bootstrap over runs that repeats the collapse) "
    "where it was measured, else the fit against s = I/Delta^(1/4). Both are in the comparison table.";

json report_json(const Report& rep, const ReportOutput& out) {
  json j;
  j["generator"] = fmt::format("gouge {} ({})", gouge::version, gouge::git_describe);
  j["sweep_dir"] = rep.sweep_dir;
  j["theta_s_measured"] = opt(rep.theta_s_measured);
  j["theta_s_error"] = opt(rep.theta_s_error);
  j["families"] = json::array();
  for (const auto& f : rep.families) {
    json fixed = json::object();
    for (const auto& [k, v] : f.fixed) fixed[k] = v;
    json runs = json::array();
    for (const RunRecord* r : f.runs) runs.push_back(r->path.filename().string());
    j["families"].push_back({{"label", f.label}, {"fixed", fixed}, {"runs", runs}});
  }
  j["family_free_keys"] = json::array();
  for (const auto& k : family_free_keys()) j["family_free_keys"].push_back({{"key", k.key}, {"why", k.why}});
  j["summary_rule"] = summary_rule;
  j["comparisons"] = json::array();
  for (const auto& r : rep.rows) j["comparisons"].push_back(row_json(r));
  j["hysteresis"] = json::array();
  for (const auto& h : rep.hysteresis)
    j["hysteresis"].push_back({{"family", h.family}, {"delta", h.delta}, {"I0", h.h.I0}, {"I_star", h.h.I_star},
                               {"delta_mu_hyst", num(h.h.delta_mu)}, {"error_halves", num(h.h.error_halves)},
                               {"error_propagated", num(h.h.error_propagated)}, {"delta_mu_half1", num(h.h.delta_mu_half1)},
                               {"delta_mu_half2", num(h.h.delta_mu_half2)}, {"I_star_half1", h.h.I_star_half1},
                               {"I_star_half2", h.h.I_star_half2}, {"log10_I_star_error", num(h.h.log10_I_star_error)},
                               {"interior_minimum", h.h.interior_minimum}, {"n_points", h.h.n_points}});
  j["chi_form"] = json::array();
  for (const auto& c : rep.chi_form) {
    json a = json::array(), e = json::array();
    for (int k = 0; k < 4; ++k) { a.push_back(num(c.fit.a[k])); e.push_back(num(c.fit.a_error[k])); }
    j["chi_form"].push_back({{"family", c.family}, {"N", c.N}, {"a", a}, {"a_error", e}, {"chi_c", num(c.fit.chi_c)},
                             {"chi_c_ci95", interval(c.fit.chi_c_interval)}, {"chi2_per_dof", num(c.fit.chi2_per_dof())},
                             {"n_points", c.fit.n_points}, {"status", c.fit.status}});
  }
  j["prefactors"] = json::array();
  for (const auto& p : rep.prefactors)
    j["prefactors"].push_back({{"family", p.family}, {"name", p.name}, {"theta_s", p.theta_s}, {"exponent", p.c.exponent},
                               {"value", num(p.c.value)}, {"ci95", interval(p.c.ci)}, {"chi2_per_dof", num(p.c.chi2_per_dof)},
                               {"n_points", p.c.n_points}});
  auto pref = [](const ClosurePrefactor& p) -> json {
    return {{"value", num(p.value)}, {"ci95", interval(p.ci)}, {"ci95_fit", interval(p.ci_fit)},
            {"ci95_bootstrap", p.ci_bootstrap ? interval(*p.ci_bootstrap) : json(nullptr)}, {"bootstrap_used", p.bootstrap_used},
            {"log_error", num(p.log_error)}, {"chi2_per_dof", num(p.chi2_per_dof)}, {"scaled", p.scaled}, {"n_runs", p.n_points}};
  };
  j["calibrations"] = json::array();
  for (const auto& c : rep.calibrations) {
    json pdf = nullptr;
    if (c.C_chi_pdf)
      pdf = {{"A_P", num(c.C_chi_pdf->A_P)}, {"C_chi", num(c.C_chi_pdf->C_chi)}, {"log_error", num(c.C_chi_pdf->log_error)},
             {"log_error_stat", num(c.C_chi_pdf->log_error_stat)}, {"ci95", interval(c.C_chi_pdf->ci)},
             {"n_runs", c.C_chi_pdf->n_runs}, {"n_bins", c.C_chi_pdf->n_bins}};
    json chi = nullptr, chi_c = nullptr;
    if (c.chi) {
      chi = pref(c.chi->C_chi);
      chi_c = {{"value", num(c.chi->chi_c)}, {"error", num(c.chi->chi_c_error)}, {"fitted", c.chi->chi_c_fitted},
               {"ci95", c.chi->chi_c_ci ? interval(*c.chi->chi_c_ci) : json(nullptr)}};
    }
    j["calibrations"].push_back(
        {{"family", c.family}, {"theta_s", c.theta_s}, {"theta_s_measured", c.theta_s_measured},
         {"law", theory::contact_law_name(c.law)}, {"Q", opt(c.Q)},
         {"C_R", c.C_R ? pref(*c.C_R) : json(nullptr)}, {"C_L", c.C_L ? pref(*c.C_L) : json(nullptr)}, {"C_chi", chi}, {"chi_c", chi_c},
         {"C0", opt(c.C0)}, {"C0_ci95", c.C0 ? interval(c.C0_ci) : json(nullptr)}, {"C0_paper", paper_C0},
         {"log10_C0_over_paper", opt(c.log10_C0_over_paper)}, {"C_chi_from_pdf", pdf}, {"z_C_chi", opt(c.z_C_chi)},
         {"params_file", c.params_file.empty() ? json(nullptr) : json(c.params_file)}, {"notes", c.notes}});
  }
  j["eq7"] = json::array();
  for (const auto& e : rep.eq7)
    j["eq7"].push_back({{"family", e.family}, {"file", e.file}, {"I", num(e.I)}, {"s", num(e.s)}, {"chi", num(e.chi.value)},
                        {"chi_error", num(e.chi.error)}, {"chi_c", num(e.chi_c)}, {"chi_eq7_measured_R", opt(e.chi_eq7_measured_R)},
                        {"chi_eq7_error", num(e.eq7_error)}, {"chi_closure", opt(e.chi_closure)}, {"R_closure", opt(e.R_closure)},
                        {"z_eq7", opt(e.z_eq7)}, {"z_closure", opt(e.z_closure)}, {"note", e.note}});
  j["runs_used"] = json::array();
  for (const RunRecord* r : rep.runs) j["runs_used"].push_back(r->path.filename().string());
  // Per run the values every fit used: the effective I and Δ and s = I/Δ^{1/4}.
  j["run_table"] = json::array();
  for (const auto& f : rep.families)
    for (const RunRecord* r : f.runs)
      j["run_table"].push_back({{"file", r->path.filename().string()}, {"family", f.label}, {"schema_version", r->schema_version},
                                {"I", num(r->inertial_number())}, {"Delta", num(r->delta())}, {"s", num(r->s())}});
  j["runs_skipped"] = json::array();
  for (const auto& s : rep.skipped) j["runs_skipped"].push_back({{"file", s.path.filename().string()}, {"reason", s.reason}});
  j["points_left_out"] = json::array();
  for (const auto& e : rep.excluded) j["points_left_out"].push_back({{"file", e.file}, {"quantity", e.quantity}, {"reason", e.reason}});
  j["notes"] = rep.notes;
  j["plots"] = {{"made", out.plots_made}, {"message", out.plots_message}};
  return j;
}

// The contact laws of the calibrated families, for the sentences that depend on the law: the
// linear text (as before the law existed) when no family is Hertz, the Hertz text when all are,
// both, each named, when a sweep has both.
enum class Laws { linear, hertz, both };
Laws laws_of(const Report& rep) {
  bool linear = false, hertz = false;
  for (const auto& c : rep.calibrations) (c.law == theory::ContactLaw::hertz ? hertz : linear) = true;
  return hertz ? (linear ? Laws::both : Laws::hertz) : Laws::linear;
}
const char* by_law(Laws l, const char* linear, const char* hertz, const char* both) {
  return l == Laws::linear ? linear : l == Laws::hertz ? hertz : both;
}

std::string markdown(const Report& rep, const ReportOutput& out) {
  const Laws laws = laws_of(rep);
  std::ostringstream s;
  s << "# gouge report: " << rep.sweep_dir << "\n\n";
  s << fmt::format("Generated by gouge {} ({}). Runs used: {}; files skipped: {}; data points left out of fits: {}.\n"
                   "Methods, windows and intervals: docs/fits.md. Theory: theory/exponents.hpp (Eqs. 9–12); "
                   "printed equation numbers of DeGiuli & Wyart, PNAS 2017.\n\n",
                   gouge::version, gouge::git_describe, rep.runs.size(), rep.skipped.size(), rep.excluded.size());
  if (rep.theta_s_measured)
    s << fmt::format("Measured θ_s = {:.4f} ± {:.4f} (first family with P(x)); the column \"theory (θ̂_s)\" uses it.\n\n",
                     *rep.theta_s_measured, rep.theta_s_error.value_or(0.0));
  else
    s << "θ_s was not measured (no P(x) data); the column \"theory (θ̂_s)\" is empty.\n\n";

  s << "## Summary\n\n" << summary_rule << "\n\n"
       "| family | quantity | ours ± 1σ | theory θ_s=−1/3 | z | theory θ̂_s | z(θ̂_s) | paper | z paper |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rep.rows) {
    if (!r.in_summary || !r.measured) continue;
    const std::string thm = r.theory_measured ? fmt::format("{:.4f} ± {:.4f}", *r.theory_measured, r.theory_measured_error.value_or(0.0)) : "–";
    s << fmt::format("| {} | {} (`{}`) | {:.4f} ± {:.4f} | {} | {} | {} | {} | {} | {} |\n", md(r.family), md(r.quantity), r.symbol,
                     r.value, r.error, f3(r.theory_default, "{:.4f}"), f3(r.z_theory_default, "{:+.2f}"), thm,
                     f3(r.z_theory_measured, "{:+.2f}"), f3(r.paper, "{:.4f}"), f3(r.z_paper, "{:+.2f}"));
  }
  s << "\nRows not measured are in the full table below with the reason.\n\n";
  // The closure's calibration in one line per family (details: its own section below).
  for (const auto& c : rep.calibrations) {
    std::vector<std::string> parts;
    if (c.C0) parts.push_back(fmt::format("C₀ = {:.3g} [{:.3g}, {:.3g}], {:+.2f} decades from the paper's ~10²", *c.C0, c.C0_ci.lo,
                                          c.C0_ci.hi, *c.log10_C0_over_paper));
    if (c.chi && c.C_chi_pdf)
      parts.push_back(fmt::format("C_χ = {:.3g} against {} = {:.3g} from P(x) (z = {})", c.chi->C_chi.value,
                                  c.law == theory::ContactLaw::hertz ? "A_P (5/4)^ν/(1+θ_s)" : "A_P/(1+θ_s)", c.C_chi_pdf->C_chi,
                                  f3(c.z_C_chi, "{:+.2f}")));
    if (!c.params_file.empty()) parts.push_back(fmt::format("parameter file `{}`", c.params_file));
    if (parts.empty()) parts.push_back("closure not calibrated (see its section)");
    s << fmt::format("- {}: {}\n", md(c.family), fmt::join(parts, "; "));
  }
  if (!rep.calibrations.empty()) s << "\n";

  s << "## Families\n\n"
       "Runs are pooled only when every scene key that changes the physics is equal (docs/fits.md). "
       "Keys that do not separate families: ";
  {
    std::vector<std::string> free;
    for (const auto& k : family_free_keys()) free.push_back(fmt::format("`{}` ({})", k.key, k.why));
    s << fmt::format("{}", fmt::join(free, "; ")) << ". Keys a drive does not read are left out of its families.\n\n";
  }
  for (const auto& f : rep.families) {
    std::vector<std::string> kv;
    for (const auto& [k, v] : f.fixed) kv.push_back(fmt::format("`{}` = {}", k, v));
    s << fmt::format("- **{}** ({} runs): {}\n", f.label, f.runs.size(), fmt::join(kv, ", "));
  }
  if (rep.families.empty()) s << "(no family: no run has a positive I)\n";
  s << "\n";

  s << "## Exponents and collapses\n\n"
       "z = (ours − reference)/σ, σ our 1σ error (for the θ̂_s column combined with the theory's error from θ̂_s).\n\n"
       "| family | quantity | theory θ_s=−1/3 | theory θ̂_s | paper | ours ± 1σ | 95% CI | bootstrap 95% | z theory | z theory(θ̂_s) | z paper | n | window | note |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rep.rows) {
    const std::string ours = r.measured ? fmt::format("{:.4f} ± {:.4f}", r.value, r.error) : "not measured";
    const std::string ci = r.measured ? fmt::format("[{:.4f}, {:.4f}]", r.ci.lo, r.ci.hi) : "–";
    const std::string bs = r.ci_bootstrap ? fmt::format("[{:.4f}, {:.4f}]", r.ci_bootstrap->lo, r.ci_bootstrap->hi) : "–";
    const std::string thm = r.theory_measured ? fmt::format("{:.4f} ± {:.4f}", *r.theory_measured, r.theory_measured_error.value_or(0.0)) : "–";
    const std::string win = r.window ? fmt::format("[{:.3g}, {:.3g}]", r.window->x_min, r.window->x_max) : "–";
    s << fmt::format("| {} | {} (`{}`) | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", md(r.family), md(r.quantity),
                     r.symbol, f3(r.theory_default, "{:.4f}"), thm, f3(r.paper, "{:.4f}"), ours, ci, bs,
                     f3(r.z_theory_default, "{:+.2f}"), f3(r.z_theory_measured, "{:+.2f}"), f3(r.z_paper, "{:+.2f}"),
                     r.n_points, win, md(r.note + (r.paper_source.empty() ? "" : " [paper: " + r.paper_source + "]")));
  }
  s << "\n## Hysteresis: Δμ_hyst = μ(I₀) − μ(I*) (Fig. 1b,c; SI Fig. A.1)\n\n"
       "Error by the SI protocol (the two strain halves); the error propagated from μ's error bars beside it.\n\n"
       "| family | Δ | I₀ | I* | I* (halves) | Δμ_hyst | SI error | propagated error | interior minimum | points |\n"
       "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& h : rep.hysteresis)
    s << fmt::format("| {} | {:.3g} | {:.3g} | {:.3g} | {:.3g}, {:.3g} | {:.5f} | {:.5f} | {:.5f} | {} | {} |\n", md(h.family), h.delta,
                     h.h.I0, h.h.I_star, h.h.I_star_half1, h.h.I_star_half2, h.h.delta_mu, h.h.error_halves,
                     h.h.error_propagated, h.h.interior_minimum ? "yes" : "no", h.h.n_points);
  if (rep.hysteresis.empty()) s << "(no (family, Δ) with μ at 3 or more I)\n";

  s << "\n## SI χ fit form (Eq. A.1): χ = sqrt(a₁ + a₂ s^{2a₃}) / (1 + a₄ s^{a₃})\n\n"
       "| family | a₁ | a₂ | a₃ | a₄ | χ_c = sqrt(a₁) [95%] | χ²/dof | n | status |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : rep.chi_form) {
    s << "| " << md(c.family);
    for (int k = 0; k < 4; ++k) s << fmt::format(" | {:.4g} ± {:.2g}", c.fit.a[k], c.fit.a_error[k]);
    s << fmt::format(" | {:.4g} [{:.4g}, {:.4g}] | {:.3g} | {} | {} |\n", c.fit.chi_c, c.fit.chi_c_interval.lo,
                     c.fit.chi_c_interval.hi, c.fit.chi2_per_dof(), c.fit.n_points, md(c.fit.status));
  }
  if (rep.chi_form.empty()) s << "(not fitted: see notes)\n";

  s << "\n## Power-law amplitudes A (exponent fixed by the theory, Eqs. 9–11; not the closure's C)\n\n"
       "| family | prefactor | θ_s | exponent | value [95%] | χ²/dof | n |\n|---|---|---|---|---|---|---|\n";
  for (const auto& p : rep.prefactors)
    s << fmt::format("| {} | {} | {:.4f} | {:.4f} | {:.4g} [{:.4g}, {:.4g}] | {:.3g} | {} |\n", md(p.family), p.name, p.theta_s,
                     p.c.exponent, p.c.value, p.c.ci.lo, p.c.ci.hi, p.c.chi2_per_dof, p.c.n_points);

  s << "\n## Closure prefactors calibrated from this sweep (Eqs. 4, 5, 8; theory parameter files)\n\n"
       "Each run one point: R = C_R Q L_T² s² (Eq. 4, L = L_T), L_T = C_L/χ (Eq. 5), "
    << by_law(laws, "χ = χ_c + ½ C_χ R^{(1+θ_s)/2} (Eq. 8, ",
              "χ = χ_c + ½ C_χ R^{3(1+θ_s)/5} (Eq. 8 with Hertz contacts, docs/theory.md; ",
              "χ = χ_c + ½ C_χ R^ν (Eq. 8, ν = (1+θ_s)/2 in linear families and 3(1+θ_s)/5 in Hertz ones, docs/theory.md; ")
    << "χ_c fitted with C_χ). 95% intervals: the fit's (scaled by sqrt(χ²/dof) when above 1) joined with a bootstrap over runs, "
       "so the seed spread is in them; χ²/dof says how well each relation holds. C₀ = C_R/(2 m^{3/2}), m = π/4: the paper's "
       "τ = C₀ m/η_N with every ∼ of Eqs. 3–4 an equality and ε_v = I (order of magnitude only; the R proxy is a lower bound "
       "on E_noise/E_p, and so is this C₀). Check: P ≈ A_P x^{θ_s} in Eq. 7 gives "
    << by_law(laws, "C_χ = A_P/(1+θ_s)", "C_χ = A_P (5/4)^ν/(1+θ_s), ν = 3(1+θ_s)/5 (δf = (5R/4)^{3/5})",
              "C_χ = A_P/(1+θ_s) in linear families and A_P (5/4)^ν/(1+θ_s) in Hertz ones (δf = (5R/4)^{3/5})")
    << ". The file beside this report holds these values; `gouge theory closure --params FILE --Delta D` draws the "
       "calibrated line.\n\n"
       "| family | θ_s | Q | C_R [95%] | C_L [95%] | C_χ [95%] | χ_c [95%] | C₀ [95%] | C₀ vs the paper's ~10² | "
    << by_law(laws, "A_P/(1+θ_s)", "A_P (5/4)^ν/(1+θ_s)", "C_χ from P(x)")
    << " [95%] | z(C_χ, P(x)) | file |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto pr = [](const ClosurePrefactor& p) {
    return fmt::format("{:.4g} [{:.4g}, {:.4g}] (χ²/dof {:.3g}, {} runs)", p.value, p.ci.lo, p.ci.hi, p.chi2_per_dof, p.n_points);
  };
  for (const auto& c : rep.calibrations) {
    const std::string c0 = c.C0 ? fmt::format("{:.4g} [{:.4g}, {:.4g}]", *c.C0, c.C0_ci.lo, c.C0_ci.hi) : "–";
    const std::string vs = c.log10_C0_over_paper ? fmt::format("×{:.3g} ({:+.2f} decades)", *c.C0 / paper_C0, *c.log10_C0_over_paper) : "–";
    const std::string pdf = c.C_chi_pdf ? fmt::format("{:.4g} [{:.4g}, {:.4g}] (A_P = {:.4g}, {} runs)", c.C_chi_pdf->C_chi, c.C_chi_pdf->ci.lo,
                                                      c.C_chi_pdf->ci.hi, c.C_chi_pdf->A_P, c.C_chi_pdf->n_runs)
                                        : "–";
    const std::string chic = !c.chi ? "–"
                             : c.chi->chi_c_fitted && c.chi->chi_c_ci
                                 ? fmt::format("{:.4g} [{:.4g}, {:.4g}]", c.chi->chi_c, c.chi->chi_c_ci->lo, c.chi->chi_c_ci->hi)
                                 : "0 (fixed)";
    s << fmt::format("| {} | {:.4f}{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", md(c.family), c.theta_s,
                     c.theta_s_measured ? " (measured)" : " (default)", f3(c.Q, "{:.4g}"), c.C_R ? pr(*c.C_R) : "–", c.C_L ? pr(*c.C_L) : "–",
                     c.chi ? pr(c.chi->C_chi) : "–", chic, c0, vs, pdf, f3(c.z_C_chi, "{:+.2f}"),
                     c.params_file.empty() ? "–" : "`" + c.params_file + "`");
  }
  if (rep.calibrations.empty()) s << "(no frictional family)\n";
  for (const auto& c : rep.calibrations)
    for (const auto& n : c.notes) s << "- " << md(c.family) << ": " << md(n) << "\n";

  s << "\n## Eq. 7 on each run's measured P(x)\n\n"
       "χ measured beside χ_c + ½∫₀^{δf} P(x)dx with the run's own `/pdf` (theory/tabulated_pdf.hpp): at the run's measured R "
       "("
    << by_law(laws, "δf = R^{1/2}, Eq. 6", "δf = (5R/4)^{3/5}, Hertz contacts",
              "δf = R^{1/2}, Eq. 6, in linear families and (5R/4)^{3/5} in Hertz ones")
    << "; ± from R's error), and from the closure (Eqs. 4, 5, 6, 7) solved with that P(x) and the family's "
       "calibrated C_R, C_L, χ_c at the run's I, Δ and Q. z = (prediction − χ)/σ, σ of χ and of the prediction combined.\n\n"
       "| family | run | I | s | χ ± σ | χ_c | Eq. 7 at measured R | z | closure with P(x) | z | note |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : rep.eq7)
    s << fmt::format("| {} | {} | {:.3g} | {:.3g} | {:.4g} ± {:.2g} | {:.3g} | {}{} | {} | {} | {} | {} |\n", md(e.family), e.file, e.I, e.s,
                     e.chi.value, e.chi.error, e.chi_c, f3(e.chi_eq7_measured_R, "{:.4g}"),
                     e.chi_eq7_measured_R ? fmt::format(" ± {:.2g}", e.eq7_error) : "", f3(e.z_eq7, "{:+.2f}"),
                     f3(e.chi_closure, "{:.4g}"), f3(e.z_closure, "{:+.2f}"), md(e.note));
  if (rep.eq7.empty()) s << "(no run with a P(x))\n";

  s << "\n## Plots\n\n";
  if (out.plots_made) {
    s << out.plots_message << "\n\n";
    for (const auto& p : rep.plots) s << fmt::format("### {}\n\n![{}]({})\n\n", p.title, p.title, p.file);
  } else {
    s << "Plots were skipped: " << out.plots_message << "\nThe data behind every plot is in plots.json.\n";
  }

  s << "\n## Runs used (" << rep.runs.size() << ")\n\nSee runs.csv for their parameters.\n\n";
  for (const RunRecord* r : rep.runs)
    s << fmt::format("- {} (N = {:g}, μ_p = {:g}, Δ = {:.3g}, I = {:.3g}, s = {:.3g})\n", r->path.filename().string(),
                     r->n_particles(), r->mu_p(), r->delta(), r->inertial_number(), r->s());
  s << "\n## Files skipped (" << rep.skipped.size() << ")\n\n";
  for (const auto& k : rep.skipped) s << "- " << k.path.filename().string() << ": " << k.reason << "\n";
  if (rep.skipped.empty()) s << "(none)\n";
  s << "\n## Data points left out of fits (" << rep.excluded.size() << ")\n\n";
  for (const auto& e : rep.excluded) s << "- " << e.file << ", " << e.quantity << ": " << e.reason << "\n";
  if (rep.excluded.empty()) s << "(none)\n";
  s << "\n## Notes\n\n";
  for (const auto& n : rep.notes) s << "- " << n << "\n";
  if (rep.notes.empty()) s << "(none)\n";
  return s.str();
}

}  // namespace

fs::path default_plot_script() { return fs::path(GOUGE_FITS_SCRIPT_DIR) / "report_plots.py"; }

ReportOutput write_report(const Report& rep, const fs::path& dir, const PlotOptions& po) {
  ReportOutput out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw IoError(fmt::format("cannot create report folder '{}': {}", dir.string(), ec.message()));
  write_text(dir / "exponents.csv", csv(rep), out.files);
  write_text(dir / "runs.csv", runs_csv(rep), out.files);
  write_text(dir / "plots.json", plots_json(rep).dump(1), out.files);

  const fs::path script = po.script.empty() ? default_plot_script() : po.script;
  if (!po.enabled) {
    out.plots_message = "turned off (--no-plots).";
  } else if (rep.plots.empty()) {
    out.plots_message = "no data to plot.";
  } else if (::access(po.python.c_str(), X_OK) != 0) {
    out.plots_message = fmt::format("Python interpreter '{}' not found or not executable.", po.python);
  } else if (!fs::is_regular_file(script)) {
    out.plots_message = fmt::format("plot script '{}' not found.", script.string());
  } else {
    const fs::path log = dir / "plots.log";
    const std::string cmd = fmt::format("'{}' '{}' '{}' '{}' > '{}' 2>&1", po.python, script.string(), (dir / "plots.json").string(),
                                        dir.string(), log.string());
    const int rc = std::system(cmd.c_str());
    std::ifstream in(log);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    if (rc == 0) {
      out.plots_made = true;
      out.plots_message = fmt::format("{} PNG files drawn by {} with {}.", rep.plots.size(), script.filename().string(), po.python);
      for (const auto& p : rep.plots) out.files.push_back(dir / p.file);
    } else {
      const auto pos = text.rfind('\n');
      out.plots_message = fmt::format("{} exited with status {}: {}", script.filename().string(), rc,
                                      pos == std::string::npos ? text : text.substr(pos + 1));
    }
    out.files.push_back(log);
  }
  for (const auto& c : rep.calibrations) {
    if (c.params_file.empty()) continue;
    try {
      theory::io::write_params_file(dir / c.params_file, c.params);
    } catch (const std::exception& e) {
      throw IoError(fmt::format("cannot write {}: {}", (dir / c.params_file).string(), e.what()));
    }
    out.files.push_back(dir / c.params_file);
  }
  write_text(dir / "report.json", report_json(rep, out).dump(1), out.files);
  write_text(dir / "report.md", markdown(rep, out), out.files);
  return out;
}

}  // namespace gouge::fits
