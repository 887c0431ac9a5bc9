// The whole sweep analysis on a planted sweep written in the run schema: every exponent,
// collapse, θ_s, β, hysteresis depth and χ_c(N) comes back near the truth, and the report
// files are written (with and without plots).
#include <catch2/catch.hpp>

#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "../unit/fits_planted.hpp"
#include "gouge/fits/analysis.hpp"
#include "gouge/fits/report.hpp"

using namespace gouge::fits;
namespace fs = std::filesystem;

namespace {
const ComparisonRow& row(const Report& rep, const std::string& family_prefix, const std::string& symbol) {
  for (const auto& r : rep.rows)
    if (r.symbol == symbol && r.family.rfind(family_prefix, 0) == 0) return r;
  FAIL("no row " << symbol << " for " << family_prefix);
  throw;
}
AnalysisOptions quick() {
  AnalysisOptions o;
  o.power_law.bootstrap = 300;
  o.collapse.bootstrap = 60;
  o.collapse.grid_step = 0.01;
  o.collapse_beta.bootstrap = 30;
  o.collapse_beta.grid_step = 0.01;
  return o;
}
}  // namespace

TEST_CASE("analysis of a planted sweep recovers the planted exponents", "[validation]") {
  const fs::path dir = planted::temp_path("gouge_fits_planted_sweep");
  fs::remove_all(dir);
  const planted::SweepTruth t;
  const int n = planted::write_planted_sweep(dir, 51, t);
  const SweepTable table = read_sweep(dir);
  REQUIRE(table.runs.size() == static_cast<std::size_t>(n));
  const Report rep = analyze_sweep(table, quick());
  for (const auto& r : rep.rows)
    std::cout << r.family << " " << r.symbol << ": " << (r.measured ? fmt::format("{:.4f} ± {:.4f}", r.value, r.error) : "—")
              << " " << r.note << "\n";
  for (const auto& nt : rep.notes) std::cout << "note: " << nt << "\n";

  // Each check: |ours − truth| ≤ 3σ (σ our 1σ error). With ~14 such checks at 99.7 % each, a
  // correct analysis fails one by chance with probability ≈ 4 %; the seed is fixed.
  auto within3 = [](const ComparisonRow& r, double truth) {
    INFO(r.family << " " << r.symbol << " = " << r.value << " ± " << r.error << ", truth " << truth << "; " << r.note);
    REQUIRE(r.measured);
    CHECK(std::abs(r.value - truth) <= 3 * r.error);
  };
  // The direct power law of χ is biased low by the finite-size plateau χ_c (planted visible
  // here, as in the paper's N = 10^3 data): the automatic window cannot tell the slow
  // crossover from curvature at 3 % noise. The SI fit form's a₃ (Eq. A.1) accounts for it.
  CHECK(row(rep, "N=1000", "alpha_chi").value < t.alpha);
  within3(row(rep, "N=1000", "alpha_chi_form"), t.alpha);
  within3(row(rep, "N=1000", "minus_alpha_LT"), -t.alpha);
  within3(row(rep, "N=1000", "gamma_R"), t.gamma);
  within3(row(rep, "N=1000", "lambda_chi"), 0.25);
  within3(row(rep, "N=1000", "lambda_LT"), 0.25);
  within3(row(rep, "N=1000", "lambda_R"), 0.25);
  // on the measured collapse (λ̂ ≈ 1/4 here) the same exponents, λ̂'s uncertainty included
  within3(row(rep, "N=1000", "minus_alpha_LT_lhat"), -t.alpha);
  within3(row(rep, "N=1000", "gamma_R_lhat"), t.gamma);
  CHECK(row(rep, "N=1000", "gamma_R_lhat").in_summary);
  CHECK_FALSE(row(rep, "N=1000", "gamma_R").in_summary);
  within3(row(rep, "N=1000", "theta_s"), t.theta);
  within3(row(rep, "N=1000", "beta_departure"), t.beta);
  // β from the collapse: the plateau of P x^{−θ} is estimated 0.04 %–1 % low, more so at large
  // s (the cutoff e^{−x/20} of the planted P), which biases β by up to −0.01 on this model
  // (measured over s ranges and counts 1e8–1e10); 3σ_stat alone (σ ≈ 0.001) cannot hold it.
  {
    const auto& b = row(rep, "N=1000", "beta_collapse");
    REQUIRE(b.measured);
    CHECK(std::abs(b.value - t.beta) <= 3 * b.error + 0.012);
  }
  within3(row(rep, "mu_p=0.3", "chi_c_decay"), t.chi_c_exponent);
  CHECK(row(rep, "mu_p=0.3", "chi_c_decay").error < 0.1);  // 4 values of N over a decade: informative

  // theory columns: θ_s = −1/3 gives α = 2/5, γ = 6/5, β = 3/5 (theory/exponents.hpp)
  const auto& a = row(rep, "N=1000", "alpha_chi");
  REQUIRE(a.theory_default.has_value());
  CHECK(*a.theory_default == Approx(0.4).margin(1e-12));
  CHECK(a.theory_measured.has_value());
  CHECK(row(rep, "N=1000", "gamma_R").paper == 1.6);

  // hysteresis: planted Δμ at the sampled minimum, per (N, Δ)
  REQUIRE(rep.hysteresis.size() == 10);
  for (const auto& h : rep.hysteresis) {
    const double N = std::stod(h.family.substr(2, h.family.find(' ') - 2));
    const auto Is = t.Is();
    double lowest = 1e9;
    for (double I : Is) lowest = std::min(lowest, t.mu(I, N));
    const double truth = t.mu(Is.front(), N) - lowest;
    INFO(h.family << " Delta " << h.delta << ": " << h.h.delta_mu << " ± " << h.h.error() << " truth " << truth);
    CHECK(h.h.interior_minimum);
    // μ errors 0.001 per point: the depth's σ is √2·0.001, 4σ allows for the min over 8 noisy points
    CHECK(std::abs(h.h.delta_mu - truth) <= 4 * std::sqrt(2.0) * 0.001);
  }
  // χ fit form per family: the planted a₃ = α
  REQUIRE(rep.chi_form.size() == 4);
  for (const auto& c : rep.chi_form) {
    INFO(c.family << " a3 = " << c.fit.a[2] << " ± " << c.fit.a_error[2]);
    CHECK(std::abs(c.fit.a[2] - t.alpha) <= 3 * c.fit.a_error[2]);
  }
  fs::remove_all(dir);
}

TEST_CASE("the report folder holds report.md, CSV and JSON without plots", "[validation]") {
  const fs::path dir = planted::temp_path("gouge_fits_report_sweep");
  const fs::path out = planted::temp_path("gouge_fits_report_out");
  fs::remove_all(dir);
  fs::remove_all(out);
  planted::write_planted_sweep(dir, 52, {}, 1e7);
  { std::ofstream(dir / "broken.h5") << "not hdf5"; }
  const SweepTable table = read_sweep(dir);
  const Report rep = analyze_sweep(table, quick());

  {  // without Python the report is still written and says plots were skipped
    PlotOptions po;
    po.python = "/nonexistent/python3";
    const ReportOutput o = write_report(rep, out, po);
    CHECK_FALSE(o.plots_made);
    for (const char* f : {"report.md", "exponents.csv", "report.json", "runs.csv", "plots.json"}) CHECK(fs::exists(out / f));
    std::ifstream md(out / "report.md");
    const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
    CHECK_THAT(text, Catch::Contains("Plots were skipped") && Catch::Contains("/nonexistent/python3"));
    CHECK_THAT(text, Catch::Contains("broken.h5") && Catch::Contains("cannot be opened"));
    std::ifstream js(out / "report.json");
    const auto j = nlohmann::json::parse(js);
    CHECK(j["runs_used"].size() == table.runs.size());
    CHECK(j["runs_skipped"].size() == 1);
    CHECK(j["plots"]["made"] == false);
    CHECK(j["comparisons"].size() == rep.rows.size());
    std::ifstream csv(out / "exponents.csv");
    std::string header;
    std::getline(csv, header);
    CHECK_THAT(header, Catch::Contains("theory_theta_default") && Catch::Contains("z_paper"));
  }
  fs::remove_all(dir);
  fs::remove_all(out);
}

// Hidden from test discovery ([.png]): tests/CMakeLists.txt runs it through a wrapper that
// reports SKIP to ctest when matplotlib is missing. Here matplotlib must be present.
TEST_CASE("with matplotlib the report's PNGs are drawn", "[validation][.png]") {
  REQUIRE(std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0);
  const fs::path dir = planted::temp_path("gouge_fits_report_png_sweep");
  const fs::path out = planted::temp_path("gouge_fits_report_png_out");
  fs::remove_all(dir);
  fs::remove_all(out);
  planted::write_planted_sweep(dir, 52, {}, 1e7);
  const SweepTable table = read_sweep(dir);
  const Report rep = analyze_sweep(table, quick());
  const ReportOutput o = write_report(rep, out, PlotOptions{});
  INFO(o.plots_message);
  CHECK(o.plots_made);
  for (const auto& p : rep.plots) CHECK(fs::file_size(out / p.file) > 1000);
  fs::remove_all(dir);
  fs::remove_all(out);
}

TEST_CASE("the analysis lists points it cannot use and does not measure chi for mu_p = 0", "[unit]") {
  const fs::path dir = planted::temp_path("gouge_fits_exclusions");
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto r = planted::rng(53);
  int k = 0;
  for (double mu_p : {0.3, 0.0}) {
    for (double I : planted::logspace(1e-4, 1e-1, 6)) {
      auto run = planted::scene(I, 1e-3, 500, mu_p);
      run.summary["I"] = planted::exact(I, 0.01 * I);
      run.summary["R"] = planted::measured(r.get(), 10 * I, 0.5 * I);
      run.summary["mu"] = planted::measured(r.get(), 0.25, 0.001);
      if (mu_p > 0) run.summary["chi"] = planted::measured(r.get(), 0.3 * std::pow(I, 0.4), 0.01 * std::pow(I, 0.4));
      write_synthetic_run(dir / fmt::format("run_{:02d}.h5", k++), run);
    }
  }
  auto bad = planted::scene(2e-2, 1e-3, 500, 0.3);
  bad.summary["I"] = planted::exact(2e-2, 1e-4);
  bad.summary["chi"] = planted::exact(std::nan(""), 0.01);
  bad.summary["R"] = planted::exact(-0.5, 0.01);
  write_synthetic_run(dir / "run_bad.h5", bad);
  const SweepTable table = read_sweep(dir);
  AnalysisOptions o = quick();
  const Report rep = analyze_sweep(table, o);
  auto excluded = [&](const std::string& q) {
    for (const auto& e : rep.excluded) if (e.file == "run_bad.h5" && e.quantity == q) return e.reason;
    return std::string("(not listed)");
  };
  CHECK_THAT(excluded("chi"), Catch::Contains("NaN"));
  CHECK_THAT(excluded("R"), Catch::Contains("≤ 0"));
  const auto& chi0 = row(rep, "N=500 mu_p=0 ", "alpha_chi");
  CHECK_FALSE(chi0.measured);
  CHECK_THAT(chi0.note, Catch::Contains("frictionless"));
  CHECK(row(rep, "N=500 mu_p=0 ", "gamma_R").measured);  // R is defined without friction
  CHECK(row(rep, "N=500 mu_p=0.3", "alpha_chi").measured);
  fs::remove_all(dir);
}
