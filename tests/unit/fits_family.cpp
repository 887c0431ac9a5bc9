// Families: every scene key that changes the physics separates runs, the swept and
// non-physics keys do not, and a sweep mixing two kt_over_kn is not pooled into one fit.
#include <catch2/catch.hpp>

#include <fstream>

#include <nlohmann/json.hpp>

#include "fits_planted.hpp"
#include "gouge/fits/analysis.hpp"
#include "gouge/fits/family.hpp"
#include "gouge/fits/report.hpp"

using namespace gouge::fits;
namespace fs = std::filesystem;

namespace {

// A run with every scene key `gouge shear` writes (docs/scene.md), at its default.
SyntheticRun full_scene(double I, double delta) {
  auto run = planted::scene(I, delta, 500, 0.3);
  run.numbers["particles.size_ratio"] = 1.4;
  run.strings["particles.polydispersity"] = "bidisperse";
  run.numbers["contact.kt_over_kn"] = 0.5;
  run.strings["drive.control"] = "pressure";
  run.numbers["drive.phi"] = 0.82;
  run.numbers["drive.aspect"] = 1;
  run.numbers["drive.wall_mass"] = 1;
  run.numbers["drive.barostat_tau"] = 1;
  run.numbers["prepare.phi_init"] = 0.5;
  run.numbers["prepare.tolerance"] = 0.01;
  run.numbers["run.dt_over_tc"] = 0.02;
  run.numbers["run.strain_measure"] = 2;
  run.numbers["run.threads"] = 1;
  run.numbers["run.skin"] = 0.1;
  run.strings["run.integrator"] = "velocity-verlet";
  run.numbers["measure.pdf_bins"] = 48;
  run.summary["I"] = planted::exact(I, 0.01 * I);
  run.summary["chi"] = planted::exact(0.1, 0.002);
  return run;
}

std::size_t n_families(const std::vector<SyntheticRun>& runs) {
  const planted::TempDir tmp("gouge_fits_family");
  int k = 0;
  for (const auto& r : runs) write_synthetic_run(tmp.path() / fmt::format("r{:02d}.h5", k++), r);
  return group_families(read_sweep(tmp.path())).size();
}

}  // namespace

TEST_CASE("every physics key separates families, swept and protocol keys do not", "[unit]") {
  const auto base = full_scene(1e-3, 1e-4);
  // keys named by the issue, one string key, and a key this code has never heard of
  const std::vector<std::pair<std::string, double>> physics{
      {"contact.kt_over_kn", 0.3}, {"particles.size_ratio", 1.2}, {"contact.restitution", 0.9},
      {"drive.aspect", 2}, {"drive.wall_mass", 5}, {"run.dt_over_tc", 0.01}, {"contact.mu_p", 0.5},
      {"particles.n", 1000}, {"contact.rolling_friction", 0.1}};
  for (const auto& [key, value] : physics) {
    INFO(key);
    auto other = base;
    other.numbers[key] = value;
    CHECK(n_families({base, other}) == 2);
  }
  {
    auto other = base;
    other.strings["particles.polydispersity"] = "uniform";
    CHECK(n_families({base, other}) == 2);
  }
  {  // drive.control separates under lees-edwards
    auto le = base, le_v = base;
    le.strings["drive.mode"] = le_v.strings["drive.mode"] = "lees-edwards";
    le_v.strings["drive.control"] = "volume";
    CHECK(n_families({le, le_v}) == 2);
    // and barostat_tau separates under pressure control only
    auto le_tau = le;
    le_tau.numbers["drive.barostat_tau"] = 5;
    CHECK(n_families({le, le_tau}) == 2);
    auto le_v_tau = le_v;
    le_v_tau.numbers["drive.barostat_tau"] = 5;
    CHECK(n_families({le_v, le_v_tau}) == 1);
    // walls-only keys say nothing about a lees-edwards run
    auto le_aspect = le;
    le_aspect.numbers["drive.aspect"] = 3;
    CHECK(n_families({le, le_aspect}) == 1);
  }
  {  // external noise: a forced run is its own family, by its V; no forcing pools with files without the keys
    auto none = base;
    none.strings["forcing.mode"] = "none";
    none.numbers["forcing.V"] = 0;
    none.numbers["forcing.correlation_time_over_tc"] = 1;
    CHECK(n_families({base, none}) == 1);
    auto none_tau = none;
    none_tau.numbers["forcing.correlation_time_over_tc"] = 5;  // not read without a forcing
    CHECK(n_families({none, none_tau}) == 1);
    auto bulk = none, bulk2 = none;
    bulk.strings["forcing.mode"] = bulk2.strings["forcing.mode"] = "bulk";
    bulk.numbers["forcing.V"] = 1e-4;
    bulk2.numbers["forcing.V"] = 3e-4;
    CHECK(n_families({none, bulk}) == 2);
    CHECK(n_families({base, bulk}) == 2);
    CHECK(n_families({bulk, bulk2}) == 2);
    // the vibrating wall: its own family, by A and ω; the bulk keys are not read under it, the
    // wall keys not under the bulk forcing (a bulk file from before the wall keys pools)
    auto wall = none;
    wall.strings["forcing.mode"] = "wall";
    wall.numbers["forcing.amplitude"] = 0.01;
    wall.numbers["forcing.omega"] = 1;
    auto wall_A = wall, wall_w = wall, wall_tau = wall;
    wall_A.numbers["forcing.amplitude"] = 0.1;
    wall_w.numbers["forcing.omega"] = 0.1;  // the same A ω, another (A, ω): kept apart
    wall_tau.numbers["forcing.correlation_time_over_tc"] = 5;
    CHECK(n_families({none, wall}) == 2);
    CHECK(n_families({bulk, wall}) == 2);
    CHECK(n_families({wall, wall_A}) == 2);
    CHECK(n_families({wall_A, wall_w}) == 2);
    CHECK(n_families({wall, wall_tau}) == 1);
    auto bulk_new = bulk;
    bulk_new.numbers["forcing.amplitude"] = 0;
    bulk_new.numbers["forcing.omega"] = 0;
    CHECK(n_families({bulk, bulk_new}) == 1);
  }
  {  // walls runs: drive.control is not read
    auto other = base;
    other.strings["drive.control"] = "volume";
    CHECK(n_families({base, other}) == 1);
  }
  {  // the [stress] schedule is read by "stress-walls" only: another value, or a file written
     // before the keys existed, pools with walls runs; under stress-walls it separates
    auto with = base, other = base;
    with.numbers["stress.mu_max"] = 0.5;
    other.numbers["stress.mu_max"] = 0.4;
    CHECK(n_families({base, with, other}) == 1);
    auto sw = with, sw_other = other;
    sw.strings["drive.mode"] = sw_other.strings["drive.mode"] = "stress-walls";
    CHECK(n_families({sw, sw_other}) == 2);
  }
  const std::vector<std::pair<std::string, double>> free{
      {"drive.inertial_number", 1e-2}, {"contact.delta", 1e-3}, {"particles.seed", 7}, {"run.threads", 2},
      {"run.skin", 0.3}, {"run.strain_measure", 10}, {"measure.pdf_bins", 96}, {"prepare.tolerance", 0.001},
      {"drive.phi", 0.84}};
  for (const auto& [key, value] : free) {
    INFO(key);
    auto other = base;
    other.numbers[key] = value;
    CHECK(n_families({base, other}) == 1);
  }
  {  // a key written by newer code only: not pooled with files that lack it
    auto other = base;
    other.numbers.erase("contact.kt_over_kn");
    CHECK(n_families({base, other}) == 2);
  }
  {  // contact.law separates; a file without it (older code) ran the linear law
    auto linear = base, hertz = base;
    linear.strings["contact.law"] = "linear";
    hertz.strings["contact.law"] = "hertz";
    CHECK(n_families({linear, hertz}) == 2);
    CHECK(n_families({base, linear}) == 1);
    CHECK(n_families({base, hertz}) == 2);
  }
}

TEST_CASE("family labels name the keys that differ and list every fixed key", "[unit]") {
  const planted::TempDir tmp("gouge_fits_family_labels");
  auto a = full_scene(1e-3, 1e-4), b = full_scene(1e-3, 1e-4);
  b.numbers["contact.kt_over_kn"] = 0.3;
  write_synthetic_run(tmp.path() / "a.h5", a);
  write_synthetic_run(tmp.path() / "b.h5", b);
  const auto fams = group_families(read_sweep(tmp.path()));
  REQUIRE(fams.size() == 2);
  CHECK(fams[0].label != fams[1].label);
  CHECK_THAT(fams[0].label + "|" + fams[1].label,
             Catch::Contains("kt_over_kn=0.3") && Catch::Contains("kt_over_kn=0.5") && Catch::Contains("N=500 mu_p=0.3 e=0.5 walls"));
  for (const auto& f : fams) {
    std::map<std::string, std::string> fixed(f.fixed.begin(), f.fixed.end());
    CHECK(fixed.count("contact.kt_over_kn") == 1);
    CHECK(fixed.count("run.dt_over_tc") == 1);
    CHECK(fixed.count("particles.polydispersity") == 1);
    CHECK(fixed.count("contact.delta") == 0);   // swept
    CHECK(fixed.count("run.threads") == 0);     // no physics
    CHECK(fixed.count("drive.control") == 0);   // walls do not read it
  }
}

TEST_CASE("two sweeps differing only in kt_over_kn are not pooled into one exponent", "[unit]") {
  // χ = 0.3 s^0.4 at kt/kn = 0.5 and 0.1 s^0.2 at kt/kn = 0.3, same (I, Δ) points. Pooled, a
  // single power law would come out between the two with a bad χ²; kept apart, each family
  // gives its own exponent.
  const fs::path dir = planted::temp_path("gouge_fits_family_pool");
  const fs::path out = planted::temp_path("gouge_fits_family_pool_report");
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto r = planted::rng(91);
  int k = 0;
  for (const auto& [kt, A, e] : std::vector<std::tuple<double, double, double>>{{0.5, 0.3, 0.4}, {0.3, 0.1, 0.2}}) {
    for (double delta : {1e-4, 1e-3})
      for (double I : planted::logspace(1e-4, 1e-1, 8)) {
        auto run = full_scene(I, delta);
        run.numbers["contact.kt_over_kn"] = kt;
        const double chi = A * std::pow(I / std::pow(delta, 0.25), e);
        run.summary["chi"] = planted::measured(r.get(), chi, 0.01 * chi);
        write_synthetic_run(dir / fmt::format("run_{:03d}.h5", k++), run);
      }
  }
  const SweepTable table = read_sweep(dir);
  AnalysisOptions o;
  o.power_law.bootstrap = 0;
  o.collapse.bootstrap = 0;
  o.windows["chi"] = Window{1e-6, 1e6};  // every point: the test is about pooling, not windows
  const Report rep = analyze_sweep(table, o);
  REQUIRE(rep.families.size() == 2);
  int seen = 0;
  for (const auto& row : rep.rows) {
    if (row.symbol != "alpha_chi") continue;
    REQUIRE(row.measured);
    const double truth = row.family.find("kt_over_kn=0.5") != std::string::npos ? 0.4 : 0.2;
    INFO(row.family << ": " << row.value << " ± " << row.error);
    CHECK(std::abs(row.value - truth) <= 4 * row.error);
    CHECK(row.n_points == 16);
    ++seen;
  }
  CHECK(seen == 2);
  PlotOptions no_plots;
  no_plots.enabled = false;
  write_report(rep, out, no_plots);
  std::ifstream md(out / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("## Families") && Catch::Contains("`contact.kt_over_kn` = 0.3") &&
                       Catch::Contains("`run.dt_over_tc` = 0.02"));
  std::ifstream js(out / "report.json");
  const auto j = nlohmann::json::parse(js);
  REQUIRE(j["families"].size() == 2);
  CHECK(j["families"][0]["fixed"].contains("contact.kt_over_kn"));
  CHECK(j["families"][0]["runs"].size() == 16);
  fs::remove_all(dir);
  fs::remove_all(out);
}
