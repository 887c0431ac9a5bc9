// Eq. 8 with ν free (fits/chi_vs_R.hpp): planted χ = χ_c + ½ C_χ R^ν recovered inside the
// intervals for both laws' ν, the profile of χ_c, the seed bootstrap, fixed χ_c, bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <fmt/format.h>

#include "gouge/fits/chi_vs_R.hpp"
#include "gouge/support/error.hpp"
#include "gouge/theory/exponents.hpp"

using namespace gouge::fits;

namespace {

// 8 values of R over 1.5 decades, `seeds` noisy copies each (relative noise 2 % on χ, 5 % on R)
std::vector<ClosurePoint> planted(double nu, double chi_c, double C_chi, int seeds, unsigned seed, std::vector<double>& group) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<ClosurePoint> v;
  group.clear();
  for (int sd = 0; sd < seeds; ++sd)
    for (int k = 0; k < 8; ++k) {
      const double R = 1e-4 * std::pow(10.0, 1.5 * k / 7.0);
      const double chi = chi_c + 0.5 * C_chi * std::pow(R, nu);
      ClosurePoint p;
      p.label = fmt::format("R{}_s{}", k, sd);
      p.chi_error = 0.02 * chi;
      p.R_error = 0.05 * R;
      p.chi = chi + p.chi_error * g(rng);
      p.R = R * (1 + 0.05 * g(rng));
      v.push_back(p);
      group.push_back(sd);
    }
  return v;
}

}  // namespace

TEST_CASE("chi vs R: planted nu of both laws and chi_c recovered inside the intervals", "[unit]") {
  for (auto law : {gouge::theory::ContactLaw::linear, gouge::theory::ContactLaw::hertz}) {
    const double nu = gouge::theory::sliding_exponent(-1.0 / 3.0, law);
    std::vector<double> group;
    const auto runs = planted(nu, 0.05, 1.2, 6, 7u, group);
    ChiVsROptions o;
    o.bootstrap = 200;
    const ChiVsRFit f = fit_chi_vs_R(runs, group, o);
    INFO("law " << gouge::theory::contact_law_name(law) << " nu " << f.nu << " ci [" << f.ci.lo << ", " << f.ci.hi
                << "] chi_c " << f.chi_c);
    CHECK(f.ci.contains(nu));
    CHECK(f.ci_profile.lo <= f.ci_conditional.lo);
    CHECK(f.chi_c_range.lo <= 0.05);
    CHECK(f.chi_c_range.hi >= 0.05);
    CHECK(std::abs(f.nu - nu) < 0.1);
    REQUIRE(f.ci_bootstrap);
    CHECK(f.groups == 6);
    CHECK(f.dof == runs.size() - 3);
  }
}

TEST_CASE("chi vs R: exact data give nu and chi_c to the fitter precision, and a fixed chi_c", "[unit]") {
  std::vector<ClosurePoint> runs;
  for (int k = 0; k < 10; ++k) {
    ClosurePoint p;
    p.label = fmt::format("r{}", k);
    p.R = 1e-4 * std::pow(10.0, 0.2 * k);
    p.chi = 0.03 + 0.5 * 0.9 * std::pow(p.R, 0.4);
    p.chi_error = 1e-3 * p.chi;
    p.R_error = 0;
    runs.push_back(p);
  }
  ChiVsROptions o;
  o.bootstrap = 0;
  o.grid = 400;
  const ChiVsRFit f = fit_chi_vs_R(runs, {}, o);
  CHECK(std::abs(f.nu - 0.4) < 1e-6);
  CHECK(std::abs(f.chi_c - 0.03) < 1e-6);
  CHECK(std::abs(f.C_chi - 0.9) < 1e-5);
  CHECK(f.chi2 < 1e-6);
  o.chi_c = 0.03;
  const ChiVsRFit g = fit_chi_vs_R(runs, {}, o);
  CHECK(std::abs(g.nu - 0.4) < 1e-9);
  CHECK(g.dof == runs.size() - 2);
  o.chi_c = 0.5;  // above min χ
  CHECK_THROWS_AS(fit_chi_vs_R(runs, {}, o), gouge::ConfigError);
  CHECK_THROWS_AS(fit_chi_vs_R(std::vector<ClosurePoint>(runs.begin(), runs.begin() + 3)), gouge::ConfigError);
  CHECK_THROWS_AS(fit_chi_vs_R(runs, {1.0, 2.0}), gouge::ConfigError);
}
