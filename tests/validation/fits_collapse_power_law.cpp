// Exponents on the measured collapse: planted data that collapse with λ ≠ 1/4. The exponent
// against I/Δ^λ̂ recovers the planted one within its (bootstrap, λ̂ included) error; the one
// against s = I/Δ^{1/4} is biased; the summary takes the λ̂ version.
#include <catch2/catch.hpp>

#include <iostream>

#include "../unit/fits_planted.hpp"
#include "gouge/fits/analysis.hpp"
#include "gouge/fits/collapse_power_law.hpp"

using namespace gouge::fits;
namespace fs = std::filesystem;

namespace {

// R = C_R (I/Δ^λ)^γ with 2 % noise over 4 Δ × 8 I (the planted sweep's grid).
std::vector<Curve> planted_R(gsl_rng* r, double lambda, double gamma) {
  std::vector<Curve> cs;
  for (double delta : {1e-5, 1e-4, 1e-3, 1e-2}) {
    Curve c{fmt::format("Delta={:g}", delta), delta, {}, {}};
    for (double I : planted::logspace(2e-5, 0.1, 8)) {
      const double R = 50 * std::pow(I / std::pow(delta, lambda), gamma);
      const double y = R * (1 + 0.02 * gsl_ran_gaussian(r, 1.0));
      c.points.push(I, y, 0.02 * y);
    }
    cs.push_back(c);
  }
  return cs;
}

}  // namespace

TEST_CASE("power law on the measured collapse recovers gamma where lambda is not 1/4", "[validation]") {
  auto r = planted::rng(71);
  const double lambda = 0.45, gamma = 1.2;
  const auto cs = planted_R(r.get(), lambda, gamma);
  CollapseOptions co;
  co.bootstrap = 100;
  const CollapseFit lf = fit_collapse(cs, co);
  PowerLawOptions po;
  po.window = Window{1e-9, 1e9};  // all points: the test is about the abscissa
  const CollapsePowerLaw f = fit_power_law_on_collapse(cs, lf, co, po);
  std::cout << "lambda_hat = " << lf.lambda << " ± " << lf.error_bootstrap << "; gamma on collapse = " << f.fit.exponent
            << " ± " << f.error() << " (propagated " << f.error_propagated << ", de/dlambda " << f.de_dlambda << ")\n";
  CHECK(std::abs(lf.lambda - lambda) <= 3 * lf.error_bootstrap);
  REQUIRE(f.bootstrap_used >= 90);  // every resample has 4 curves with overlap
  CHECK(std::abs(f.fit.exponent - gamma) <= 3 * f.error());
  // y ∝ I^γ Δ^{−λγ}: ∂γ̂/∂λ is the shift of the slope when the curves are offset in ln u; it
  // must be nonzero here, else λ̂'s error would not enter.
  CHECK(std::abs(f.de_dlambda) > 0.01);
  // the bootstrap carries λ̂'s uncertainty: it is not smaller than the fit error at fixed λ
  CHECK(f.error_bootstrap > 0.8 * f.fit.exponent_error);
}

TEST_CASE("the report's exponent against s is biased when lambda is not 1/4; the lambda_hat one is not", "[validation]") {
  const fs::path dir = planted::temp_path("gouge_fits_lhat_sweep");
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto r = planted::rng(72);
  const double lambda = 0.45, gamma = 1.2;
  int k = 0;
  for (double delta : {1e-5, 1e-4, 1e-3, 1e-2})
    for (double I : planted::logspace(2e-5, 0.1, 8)) {
      auto run = planted::scene(I, delta, 1000, 0.3);
      run.summary["I"] = planted::measured(r.get(), I, 0.002 * I);
      const double R = 50 * std::pow(I / std::pow(delta, lambda), gamma);
      run.summary["R"] = planted::measured(r.get(), R, 0.02 * R);
      write_synthetic_run(dir / fmt::format("run_{:03d}.h5", k++), run);
    }
  AnalysisOptions o;
  o.power_law.bootstrap = 200;
  o.collapse.bootstrap = 100;
  o.windows["R"] = Window{1e-9, 1e9};
  o.windows["R_lhat"] = Window{1e-9, 1e9};
  const SweepTable table = read_sweep(dir);
  const Report rep = analyze_sweep(table, o);
  const ComparisonRow *on_s = nullptr, *on_lhat = nullptr, *lam = nullptr;
  for (const auto& row : rep.rows) {
    if (row.symbol == "gamma_R") on_s = &row;
    if (row.symbol == "gamma_R_lhat") on_lhat = &row;
    if (row.symbol == "lambda_R") lam = &row;
  }
  REQUIRE(on_s);
  REQUIRE(on_lhat);
  REQUIRE(lam);
  INFO("against s: " << on_s->value << " ± " << on_s->error << "; against I/Delta^lambda_hat: " << on_lhat->value << " ± "
                     << on_lhat->error << "; lambda_hat " << lam->value << " ± " << lam->error << "; " << on_lhat->note);
  std::cout << "gamma_R against s: " << on_s->value << " ± " << on_s->error << "; gamma_R_lhat: " << on_lhat->value << " ± "
            << on_lhat->error << "; lambda_R: " << lam->value << " ± " << lam->error << "\n";
  REQUIRE(on_s->measured);
  REQUIRE(on_lhat->measured);
  CHECK(std::abs(lam->value - lambda) <= 3 * lam->error);
  CHECK(std::abs(on_lhat->value - gamma) <= 3 * on_lhat->error);
  // Bias of the fit against s: with equal I ranges per Δ, the pooled slope moves by about
  // γ(λ − 1/4)/4 · var(ln Δ)/var(ln s) ≈ +0.05 here, far beyond the λ̂ version's error.
  CHECK(on_s->value - gamma > 0.02);
  CHECK(on_s->value - gamma > 5 * on_lhat->error);
  // the summary takes the λ̂ version
  CHECK(on_lhat->in_summary);
  CHECK_FALSE(on_s->in_summary);
  CHECK(on_lhat->theory_default.has_value());
  CHECK(*on_lhat->theory_default == Approx(1.2).margin(1e-12));  // γ = 2/(2+θ_s) at θ_s = −1/3
  fs::remove_all(dir);
}
