// The report's closure calibration on a planted closure sweep in the run schema (runs that obey
// Eqs. 4, 5, 8 with planted C_R, C_L, C_χ, χ_c, two seeds per point, P(x) with A_P/(1+θ_s) =
// C_χ): the prefactors come back inside their intervals, C_χ agrees with the measured P(x),
// Eq. 7 on each run's P(x) gives its χ, and the parameter file holds what was calibrated.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "../unit/fits_planted.hpp"
#include "gouge/fits/analysis.hpp"
#include "gouge/fits/report.hpp"
#include "gouge/theory/io/params_file.hpp"

using namespace gouge::fits;
namespace fs = std::filesystem;

namespace {
AnalysisOptions quick() {
  AnalysisOptions o;
  o.power_law.bootstrap = 300;
  o.collapse.bootstrap = 30;
  o.collapse.grid_step = 0.01;
  o.collapse_beta.bootstrap = 20;
  o.collapse_beta.grid_step = 0.01;
  return o;
}
bool inside(const Interval& i, double v) { return i.lo <= v && v <= i.hi; }
}  // namespace

TEST_CASE("the report calibrates planted closure prefactors and writes them to a parameter file", "[validation]") {
  const planted::TempDir dir("gouge_fits_closure_sweep"), out("gouge_fits_closure_report");
  const planted::ClosureTruth t;
  const int n = planted::write_closure_sweep(dir.path(), 81, t);
  const SweepTable table = read_sweep(dir.path());  // the report points into it
  const Report rep = analyze_sweep(table, quick());
  REQUIRE(rep.calibrations.size() == 1);
  const ClosureCalibrationRow& c = rep.calibrations.front();
  for (const auto& note : c.notes) std::cout << "note: " << note << "\n";
  REQUIRE(c.C_R);
  REQUIRE(c.C_L);
  REQUIRE(c.chi);
  INFO("C_R " << c.C_R->value << " [" << c.C_R->ci.lo << ", " << c.C_R->ci.hi << "] truth " << t.C_R);
  INFO("C_L " << c.C_L->value << " [" << c.C_L->ci.lo << ", " << c.C_L->ci.hi << "] truth " << t.C_L);
  INFO("C_chi " << c.chi->C_chi.value << " [" << c.chi->C_chi.ci.lo << ", " << c.chi->C_chi.ci.hi << "] truth " << t.C_chi());
  INFO("chi_c " << c.chi->chi_c << " ± " << c.chi->chi_c_error << " truth " << t.chi_c << "; theta_s " << c.theta_s);
  CHECK(c.C_R->n_points == static_cast<std::size_t>(n));
  CHECK(inside(c.C_R->ci, t.C_R));
  CHECK(inside(c.C_L->ci, t.C_L));
  // θ_s measured from P(x) (±0.01 or so) enters C_χ through ν: still inside
  REQUIRE(c.theta_s_measured);
  CHECK(std::abs(c.theta_s - t.theta) < 0.02);
  CHECK(inside(c.chi->C_chi.ci, t.C_chi()));
  REQUIRE(c.chi->chi_c_ci);
  CHECK(inside(*c.chi->chi_c_ci, t.chi_c));
  REQUIRE(c.Q);
  CHECK(*c.Q == t.Q);
  // C₀ = C_R/(2 m^{3/2}) and its distance from the paper's 10²
  REQUIRE(c.C0);
  CHECK(*c.C0 == Approx(t.C_R / (2 * std::pow(M_PI / 4, 1.5))).epsilon(0.05));
  REQUIRE(c.log10_C0_over_paper);
  CHECK(*c.log10_C0_over_paper == Approx(std::log10(*c.C0 / 100.0)).margin(1e-12));
  // C_χ against A_P/(1+θ_s) from the measured P(x): planted equal
  REQUIRE(c.C_chi_pdf);
  REQUIRE(c.z_C_chi);
  INFO("C_chi from P(x) " << c.C_chi_pdf->C_chi << " [" << c.C_chi_pdf->ci.lo << ", " << c.C_chi_pdf->ci.hi << "], z " << *c.z_C_chi);
  CHECK(inside(c.C_chi_pdf->ci, t.C_chi()));
  CHECK(std::abs(*c.z_C_chi) < 3);

  // The calibrated closure goes through the runs' means: at each (I, Δ) within 3 % of truth.
  const auto p = c.closure(1e-4);
  REQUIRE(p);
  for (double I : t.Is()) {
    auto q = *p;
    const auto fit = gouge::theory::solve_closure(I, q);
    const auto truth = gouge::theory::solve_closure(I, t.params(1e-4));
    CHECK(fit.chi == Approx(truth.chi).epsilon(0.03));
    CHECK(fit.R == Approx(truth.R).epsilon(0.06));
  }

  // Eq. 7 on each run's own P(x), at its measured R: gives its χ (planted consistent)
  REQUIRE(rep.eq7.size() == static_cast<std::size_t>(n));
  int far = 0;
  for (const auto& e : rep.eq7) {
    INFO(e.file << ": chi " << e.chi.value << ", Eq. 7 " << e.chi_eq7_measured_R.value_or(-1) << ", closure "
                << e.chi_closure.value_or(-1) << "; " << e.note);
    REQUIRE(e.z_eq7);
    REQUIRE(e.chi_closure);
    far += std::abs(*e.z_eq7) > 3;
    CHECK(*e.chi_closure == Approx(e.chi.value).epsilon(0.15));
  }
  CHECK(far <= 2);  // 42 runs at 99.7 %: more than 2 beyond 3σ means a bias

  // The parameter file: written, read back equal, with intervals and sources.
  PlotOptions po;
  po.python = "/nonexistent/python3";
  write_report(rep, out.path(), po);
  REQUIRE_FALSE(c.params_file.empty());
  const auto f = gouge::theory::io::read_params_file(out.path() / c.params_file);
  CHECK(f == c.params);
  for (const char* k : {"C_R", "C_L", "C_chi", "chi_c", "C0", "theta_s", "Q"}) CHECK(f.has(k));
  CHECK(f.value("C_R") == c.C_R->value);
  REQUIRE(f.entries.at("C_R").interval);
  CHECK(f.entries.at("C_R").interval->lo == c.C_R->ci.lo);
  CHECK_THAT(f.entries.at("C_R").source, Catch::Contains("Eq. 4"));
  std::ifstream js(out.path() / "report.json");
  const auto j = nlohmann::json::parse(js);
  REQUIRE(j["calibrations"].size() == 1);
  CHECK(j["calibrations"][0]["C0_paper"] == 100.0);
  CHECK(j["calibrations"][0]["params_file"] == c.params_file);
  CHECK(j["calibrations"][0]["law"] == "linear");  // the family's contact.law
  std::ifstream md(out.path() / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("decades") && Catch::Contains(c.params_file) && Catch::Contains("A_P/(1+θ_s)"));
  // the summary at the top says how far C₀ is from the paper's ~10²
  const std::string summary = text.substr(0, text.find("## Families"));
  CHECK_THAT(summary, Catch::Contains(fmt::format("{:+.2f} decades from the paper's ~10²", *c.log10_C0_over_paper)));
}

// The closure section's fixed sentences (Eq. 8's exponent, the P(x) check, Eq. 7's δf) follow
// the families' contact.law: the linear text when no family is Hertz, the Hertz one when all
// are, both named when a sweep has both; the summary line names each family's own check.
// report.json's calibrations name each family's law.
TEST_CASE("the report's closure sentences follow each family's contact law", "[validation]") {
  using gouge::theory::ContactLaw;
  auto report_md = [](const std::vector<ContactLaw>& laws) {
    Report rep;
    rep.sweep_dir = "planted";
    for (std::size_t k = 0; k < laws.size(); ++k) {
      ClosureCalibrationRow c;
      c.family = fmt::format("family{}", k);
      c.law = laws[k];
      c.chi = ChiCalibration{};
      c.C_chi_pdf = PdfChiPrefactor{};
      rep.calibrations.push_back(c);
    }
    const planted::TempDir out("gouge_fits_report_laws");
    PlotOptions po;
    po.enabled = false;
    write_report(rep, out.path(), po);
    // report.json's calibrations record each family's law, in the families' order
    std::ifstream js(out.path() / "report.json");
    const auto j = nlohmann::json::parse(js);
    REQUIRE(j["calibrations"].size() == laws.size());
    for (std::size_t k = 0; k < laws.size(); ++k)
      CHECK(j["calibrations"][k]["law"] == gouge::theory::contact_law_name(laws[k]));
    std::ifstream md(out.path() / "report.md");
    return std::string((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  };
  using Catch::Contains;
  const std::string lin = report_md({ContactLaw::linear});
  CHECK_THAT(lin, Contains("χ = χ_c + ½ C_χ R^{(1+θ_s)/2} (Eq. 8, χ_c fitted with C_χ)") &&
                      Contains("in Eq. 7 gives C_χ = A_P/(1+θ_s). ") && Contains("| A_P/(1+θ_s) [95%] |") &&
                      Contains("(δf = R^{1/2}, Eq. 6; ± from R's error)") && Contains("against A_P/(1+θ_s) = "));
  CHECK_THAT(lin, !Contains("3(1+θ_s)/5") && !Contains("(5R/4)") && !Contains("(5/4)^ν"));

  const std::string hz = report_md({ContactLaw::hertz});
  CHECK_THAT(hz, Contains("χ = χ_c + ½ C_χ R^{3(1+θ_s)/5} (Eq. 8 with Hertz contacts") &&
                     Contains("gives C_χ = A_P (5/4)^ν/(1+θ_s), ν = 3(1+θ_s)/5") && Contains("| A_P (5/4)^ν/(1+θ_s) [95%] |") &&
                     Contains("(δf = (5R/4)^{3/5}, Hertz contacts; ± from R's error)") &&
                     Contains("against A_P (5/4)^ν/(1+θ_s) = "));
  CHECK_THAT(hz, !Contains("R^{(1+θ_s)/2}") && !Contains("R^{1/2}") && !Contains("A_P/(1+θ_s)"));

  const std::string both = report_md({ContactLaw::linear, ContactLaw::hertz});
  CHECK_THAT(both, Contains("R^ν (Eq. 8, ν = (1+θ_s)/2 in linear families and 3(1+θ_s)/5 in Hertz ones") &&
                       Contains("C_χ = A_P/(1+θ_s) in linear families and A_P (5/4)^ν/(1+θ_s) in Hertz ones") &&
                       Contains("| C_χ from P(x) [95%] |") &&
                       Contains("δf = R^{1/2}, Eq. 6, in linear families and (5R/4)^{3/5} in Hertz ones") &&
                       Contains("- family0: C_χ = 0 against A_P/(1+θ_s) = 0") &&
                       Contains("- family1: C_χ = 0 against A_P (5/4)^ν/(1+θ_s) = 0"));
}
