#pragma once
// A whole sweep analysed: runs grouped into families (family.hpp: every scene key that changes
// the physics and is not swept separates them); in each family the exponents of χ, L_T, R
// against s = I/Δ^{1/4} (Eqs. 9–11), the collapse exponent λ̂ of χ, L_T, R against I/Δ^λ,
// the same exponents against I/Δ^λ̂ (collapse_power_law.hpp), θ_s and β from P(x) (Eq. 12,
// Fig. 4), the SI χ fit
// form (Eq. A.1), the theory's prefactors; per (family, Δ) the hysteresis depth (Fig. 1b,c);
// across N, χ_c(N) (SI Fig. A.4). Every number is set beside the theory's prediction
// (theory/exponents.hpp with θ_s = −1/3 and with the measured θ_s) and the paper's value,
// with the distance in standard errors. Data points that cannot enter a fit (missing, NaN,
// ≤ 0 in a log fit) are listed, never silently dropped. Used by `gouge report` / `gouge fit`.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gouge/fits/calibration.hpp"
#include "gouge/fits/closure_calibration.hpp"
#include "gouge/fits/chi_fit.hpp"
#include "gouge/fits/collapse.hpp"
#include "gouge/fits/family.hpp"
#include "gouge/fits/hysteresis.hpp"
#include "gouge/fits/power_law.hpp"
#include "gouge/fits/pdf_x.hpp"
#include "gouge/fits/sweep.hpp"
#include "gouge/theory/closure.hpp"
#include "gouge/theory/io/params_file.hpp"

namespace gouge::fits {

struct AnalysisOptions {
  double theta_s_default = -1.0 / 3.0;       // the paper's θ_s, used for the first theory column
  PowerLawOptions power_law;                 // bootstrap count, seed, automatic-window rules
  // overrides by quantity: "chi", "L_T", "R" (in s), "chi_lhat", "L_T_lhat", "R_lhat" (in
  // I/Δ^λ̂), "delta_f", "theta_s", "chi_c"
  std::map<std::string, Window> windows;
  CollapseOptions collapse;                  // λ search for χ, L_T, R
  CollapseOptions collapse_beta = [] { CollapseOptions c; c.lambda_min = 0; c.lambda_max = 2; return c; }();
  std::string L_T_name = "L_T_rms";          // which /summary dataset is the paper's L_T
  double theta_fraction = 0.25;              // θ_s from the runs in this lowest fraction of s
};

// One line of the comparison table.
struct ComparisonRow {
  std::string family;             // e.g. "N=1000 mu_p=0.3 e=0.5 walls"
  std::string symbol;             // machine name: alpha_chi, minus_alpha_LT, gamma_R, beta_departure, ...
  std::string quantity;           // words: "exponent of χ vs s"
  std::string method;             // "weighted power law, automatic window", ...
  std::optional<double> theory_default;                 // with θ_s = −1/3
  std::optional<double> theory_measured, theory_measured_error;  // with the measured θ_s (and its error)
  std::optional<double> paper;    // the paper's measured value
  std::string paper_source;       // where the paper says it
  bool measured = false;          // false: `note` says why not
  double value = 0, error = 0;    // ours and its 1σ
  Interval ci;                    // 95 % (error propagation, or bootstrap for collapses)
  std::optional<Interval> ci_bootstrap;
  std::optional<double> z_theory_default, z_theory_measured, z_paper;  // distances in σ
  // False for the version of an exponent the summary does not use: of alpha_chi /
  // alpha_chi_lhat (and L_T, R alike) the summary takes the one on the measured collapse
  // (…_lhat) when it was measured, else the one against s.
  bool in_summary = true;
  std::size_t n_points = 0;
  std::optional<Window> window;
  std::string note;
};

struct HysteresisRow {
  std::string family;
  double delta = 0;               // the scene's Δ (contact.delta) of the μ(I) series
  double N = 0, mu_p = 0;
  Hysteresis h;
};

struct ChiFormRow {
  std::string family;
  double N = 0;
  ChiFit fit;
};

struct PrefactorRow {
  std::string family, name;       // "A_chi", "A_LT", "A_R" (amplitudes of Eqs. 9–11), "CQ_A2"
  double theta_s = 0;             // the θ_s whose exponent was used
  Prefactor c;
};

// The closure's prefactors calibrated on one family (closure_calibration.hpp), C_χ checked
// against P(x), C₀ beside the paper's ~10², and the theory parameter file written from them
// (theory/io/params_file.hpp), which `gouge theory … --params FILE` reads.
struct ClosureCalibrationRow {
  std::string family;
  double theta_s = 0;                 // θ_s used for C_χ and written to the file
  theory::ContactLaw law = theory::ContactLaw::linear;  // the family's contact.law (ν of Eq. 8)
  bool theta_s_measured = false;      // false: the default −1/3 (no P(x) in the family)
  std::optional<double> Q;            // the family's quality factor (/info/Q, one value)
  std::optional<ClosurePrefactor> C_R, C_L;
  std::optional<ChiCalibration> chi;  // C_χ and χ_c (fitted together)
  std::optional<double> C0;           // C0_from_C_R, interval from C_R's
  Interval C0_ci;
  std::optional<double> log10_C0_over_paper;     // log10(C₀/10²)
  std::optional<PdfChiPrefactor> C_chi_pdf;      // A_P/(1+θ_s) from the measured P(x)
  std::optional<double> z_C_chi;      // (ln C_χ − ln C_χ^P)/σ, both errors combined
  std::string params_file;            // file name inside the report folder ("" if not written)
  theory::io::ParamsFile params;
  std::vector<std::string> notes;
  // The calibrated closure (theory::solve_closure) at Δ, as the params file gives it.
  std::optional<theory::ClosureParams> closure(double Delta) const;
};

// χ of one run beside Eq. 7 on its own measured P(x) (theory/tabulated_pdf.hpp): at its
// measured R (δf = R^{1/2}, Eq. 6, or (5R/4)^{3/5} in a Hertz family), and from the closure
// solved with the P(x) and the family's calibrated C_R, C_L at the run's I, Δ, Q.
struct Eq7Row {
  std::string family, file;
  double I = 0, s = 0;
  Measured chi;
  double chi_c = 0;                          // the family's calibrated χ_c (0 if none)
  std::optional<double> chi_eq7_measured_R;  // χ_c + ½∫₀^{δf} P, δf(R) as above, R the run's measured R
  double eq7_error = 0;                      // its 1σ from R's error
  std::optional<double> chi_closure, R_closure;  // closure (Eqs. 4, 5, 6, 7) with the P(x)
  std::optional<double> z_eq7;               // (Eq. 7 − χ)/sqrt(σ_χ² + eq7_error²)
  std::optional<double> z_closure;           // (closure − χ)/σ_χ
  std::string note;
};

// Figure specification handed to fits/scripts/report_plots.py as JSON.
struct PlotSeries {
  std::string label;
  std::string style = "points";   // "points" (with error bars) or "line"
  std::vector<double> x, y, yerr;
};
struct PlotSpec {
  std::string file;               // PNG name inside the report folder
  std::string title, xlabel, ylabel;
  bool xlog = true, ylog = true;
  std::vector<PlotSeries> series;
};

struct ExcludedPoint {
  std::string file, quantity, reason;
};

struct Report {
  std::string sweep_dir;
  std::vector<const RunRecord*> runs;   // points into the SweepTable, which must outlive this
  std::vector<SkippedFile> skipped;
  std::vector<ExcludedPoint> excluded;
  std::vector<Family> families;
  std::vector<ComparisonRow> rows;
  std::vector<HysteresisRow> hysteresis;
  std::vector<ChiFormRow> chi_form;
  std::vector<PrefactorRow> prefactors;
  std::vector<ClosureCalibrationRow> calibrations;
  std::vector<Eq7Row> eq7;
  std::vector<PlotSpec> plots;
  std::vector<std::string> notes;
  std::optional<double> theta_s_measured, theta_s_error;  // first family with a P(x)
};

Report analyze_sweep(const SweepTable& table, const AnalysisOptions& options = {});

// The series a run belongs to inside its family: runs of equal scene Δ (contact.delta), and at
// fixed volume equal drive.phi (0 otherwise), differ only in I. Its label, e.g. "Delta=1e-4".
std::pair<double, double> series_key(const RunRecord& r);
std::string series_label(const RunRecord& r, const std::string& delta_format);

// Curves of quantity `name` against the effective I, one per series (at least 2 points), each
// point with its own scale, the run's effective Δ: the input of the collapse against I/Δ^λ.
std::vector<Curve> delta_curves(const std::vector<const RunRecord*>& runs, const std::string& name);

// The points (s, y, σ) of quantity `name` over `runs`, the rest listed in `excluded`.
Points quantity_points(const std::vector<const RunRecord*>& runs, const std::string& name, bool use_s,
                       std::vector<ExcludedPoint>* excluded);

}  // namespace gouge::fits
