// `gouge theory …` end to end: CSV layout and values against the library, grids, HDF5
// output with provenance, and bad input → exit 2, a message naming the flag, no file.
#include <catch2/catch.hpp>

#include "cli_run.hpp"


#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "gouge/support/h5.hpp"
#include "gouge/theory/closure.hpp"
#include "temp_path.hpp"

namespace {

using Run = gouge::testing::CliResult;

Run run(const std::string& args) { return gouge::testing::run_cli(args); }

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream is(s);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

std::vector<double> numbers(const std::string& line) {
  std::vector<double> v;
  std::istringstream is(line);
  for (std::string cell; std::getline(is, cell, ',');) v.push_back(std::stod(cell));
  return v;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> v;
  std::istringstream is(line);
  for (std::string cell; std::getline(is, cell, ',');) v.push_back(cell);
  return v;
}

}  // namespace

TEST_CASE("theory CLI: closure CSV has the named columns and the library's values", "[system]") {
  const Run r = run("theory closure --I 1e-5:1e-1:5log --Delta 1e-4,1e-3 --chi-c 0.01");
  REQUIRE(r.status == 0);
  const auto ls = lines(r.out);
  REQUIRE(ls.size() == 1 + 5 * 2);
  CHECK(ls[0].rfind("I,Delta,s,chi,chi_above_1,L_T,R,delta_f,", 0) == 0);
  gouge::theory::ClosureParams p;
  p.chi_c = 0.01;
  p.Delta = 1e-3;
  const auto row = numbers(ls[6]);  // first row of the second Δ (I varies fastest)
  CHECK(row[0] == 1e-5);
  CHECK(row[1] == 1e-3);
  // CSV carries 15 significant digits.
  CHECK_THAT(row[3], Catch::Matchers::WithinRel(gouge::theory::solve_closure(1e-5, p).chi, 1e-14));
}

TEST_CASE("theory CLI: every subcommand runs with its defaults", "[system]") {
  for (const char* sub : {"closure", "finite-size", "noise", "noise --yield", "mu", "mu --summary --Delta 1e-2:1e-5:4log",
                          "loop --rate 1e-4", "loop --summary --rate 1e-3,1e-4 --chi fit"}) {
    INFO(sub);
    const Run r = run(std::string("theory ") + sub);
    CHECK(r.status == 0);
    CHECK(lines(r.out).size() > 1);
    CHECK(r.out.find("nan") == std::string::npos);
  }
}

TEST_CASE("theory CLI: HDF5 output carries parameters and provenance", "[system]") {
  const auto path = gouge::testing::temp_path("gouge_cli_theory_noise.h5");
  std::filesystem::remove(path);
  const Run r = run("theory noise --I 1e-6:1e-2:9log --V 1e-6 --format h5 --out " + path.string());
  REQUIRE(r.status == 0);
  H5::H5File f(path.string(), H5F_ACC_RDONLY);
  H5::Group root = f.openGroup("/");
  CHECK(gouge::h5::get_attr_string(root, "schema") == "gouge-theory");
  CHECK(gouge::h5::get_attr_string(root, "command") == "gouge theory noise");
  CHECK(gouge::h5::get_attr_string(root, "param.V") == "1e-6");
  H5::Group g = f.openGroup("/noise");
  CHECK(gouge::h5::read_vector(g, "R_tot").size() == 9);
  CHECK(gouge::h5::read_vector(g, "I_dagger").size() == 9);
  f.close();
  std::filesystem::remove(path);
}

TEST_CASE("theory CLI: bad input exits 2, names the flag and writes nothing", "[system]") {
  const auto path = gouge::testing::temp_path("gouge_cli_theory_bad.h5");
  std::filesystem::remove(path);
  const std::pair<const char*, const char*> cases[] = {
      {"closure --theta-s 0.2", "--theta-s"}, {"closure --theta-s -1", "--theta-s"},
      {"closure --Delta 0", "--Delta"},       {"closure --chi-c 1", "--chi-c"},
      {"closure --I 1:2:0log", "--I"},        {"closure --I ''", "--I"},
      {"noise --V -1", "--V"},                {"finite-size --C 0", "--C"},
      {"mu --mu-c -1", "--mu-c"},             {"loop --rate 0", "--rate"},
      {"closure --tol 0", "--tol"},           {"mu --summary --I-min 1 --I-max 0.1", "--I-min"},
      {"loop --tau 1,2", "--tau"},            {"loop --cycles 0", "--cycles"}};
  for (const auto& [args, flag] : cases) {
    INFO(args);
    const Run r = run(std::string("theory ") + args + " --out " + path.string());
    CHECK(r.status == 2);
    CHECK(r.out.find(flag) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(path));
  }
  // HDF5 to standard output is refused.
  CHECK(run("theory closure --format h5").status == 2);
}

TEST_CASE("theory CLI: every HDF5 dataset of every subcommand is described", "[system]") {
  const auto path = gouge::testing::temp_path("gouge_cli_theory_desc.h5");
  const std::pair<const char*, const char*> cases[] = {
      {"closure --I 1e-3", "closure"},       {"finite-size --I 1e-3", "finite_size"},
      {"noise --I 1e-3", "noise"},           {"noise --yield --delta-mu 1e-3", "yield"},
      {"mu --I 1e-3", "mu"},                 {"mu --summary", "flow_curve"},
      {"loop --rate 1e-3", "loop"},          {"loop --summary --rate 1e-3", "loop_summary"}};
  for (const auto& [args, group] : cases) {
    INFO(args);
    std::filesystem::remove(path);
    REQUIRE(run(std::string("theory ") + args + " --out " + path.string()).status == 0);
    H5::H5File f(path.string(), H5F_ACC_RDONLY);
    H5::Group g = f.openGroup(std::string("/") + group);
    REQUIRE(g.getNumObjs() > 3);
    for (hsize_t k = 0; k < g.getNumObjs(); ++k) {
      const std::string name = g.getObjnameByIdx(k);
      INFO(name);
      H5::DataSet ds = g.openDataSet(name);
      REQUIRE(gouge::h5::has_attr(ds, "description"));
      CHECK_FALSE(gouge::h5::get_attr_string(ds, "description").empty());
    }
    f.close();
  }
  std::filesystem::remove(path);
}

TEST_CASE("theory CLI: mu --summary and --extrema under noise report the creep maximum and the minimum", "[system]") {
  // The window: μ rises to 0.19385 near I = 5.7e-4 and falls to 0.19373 near 1.8e-3.
  const Run r = run("theory mu --chi noise --Delta 1e-4 --V 1e-5 --summary");
  REQUIRE(r.status == 0);
  const auto ls = lines(r.out);
  REQUIRE(ls.size() == 2);
  REQUIRE(ls[0].rfind("regime,n_extrema,has_creep_maximum,I_barrier,mu_barrier,has_minimum,I_star,mu_star,", 0) == 0);
  const auto row = numbers(ls[1]);
  CHECK(row[0] == 2);  // creep
  CHECK(row[1] == 2);
  CHECK(row[5] == 1);  // has_minimum
  CHECK_THAT(row[4], Catch::Matchers::WithinAbs(0.19385, 5e-6));
  CHECK_THAT(row[7], Catch::Matchers::WithinAbs(0.19373, 5e-6));
  const Run e = run("theory mu --chi noise --Delta 1e-4 --V 1e-5 --extrema");
  REQUIRE(e.status == 0);
  const auto el = lines(e.out);
  REQUIRE(el.size() == 3);
  CHECK(numbers(el[1])[0] == 1);   // maximum first
  CHECK(numbers(el[2])[0] == -1);  // then the minimum
}

TEST_CASE("theory CLI: mu flags g < 0 (chi > 1/b) instead of passing it on", "[system]") {
  // b = 5: 1/b = 0.2. At I = 1e-6 (Δ = 1e-4, prefactors 1) χ ≈ 0.007, g ≈ 0.97; at I = 0.1,
  // s = 1, χ^{5/3} ≈ ½ so χ ≈ 0.66 and g = 1 − 5χ < 0.
  const Run r = run("theory mu --I 1e-6,1e-1 --b 5");
  REQUIRE(r.status == 0);
  const auto ls = lines(r.out);
  REQUIRE(ls.size() == 3);
  CHECK(ls[0].rfind("I,s,chi,chi_above_1,g,g_negative,mu,", 0) == 0);
  const auto lo = numbers(ls[1]), hi = numbers(ls[2]);
  CHECK(lo[4] > 0);
  CHECK(lo[5] == 0.0);
  CHECK(hi[2] > 0.2);
  CHECK(hi[4] == Approx(1 - 5 * hi[2]).epsilon(1e-12));
  CHECK(hi[4] < 0);
  CHECK(hi[5] == 1.0);
}

TEST_CASE("theory CLI: mu --summary and loop flag g < 0 where the analysis or the loop reached it", "[system]") {
  // Default b = 1: g < 0 would need chi > 1, which chi_above_1 covers; no flag.
  const Run quiet = run("theory mu --summary");
  REQUIRE(quiet.status == 0);
  const auto ql = lines(quiet.out);
  REQUIRE(ql.size() == 2);
  const auto qcols = split_csv(ql[0]);
  const auto col = [&](const std::string& name) {
    const auto it = std::find(qcols.begin(), qcols.end(), name);
    REQUIRE(it != qcols.end());
    return static_cast<std::size_t>(it - qcols.begin());
  };
  CHECK(numbers(ql[1])[col("g_negative")] == 0.0);
  CHECK(numbers(ql[1])[col("I_g_negative")] == 0.0);
  // b = 5: the scan to I_max = 1 reaches chi > 0.2, g = 1 − 5 chi < 0. The flagged I is one where g < 0.
  const Run neg = run("theory mu --summary --b 5");
  REQUIRE(neg.status == 0);
  const auto row = numbers(lines(neg.out)[1]);
  CHECK(row[col("g_negative")] == 1.0);
  const double I_g = row[col("I_g_negative")];
  REQUIRE(I_g > 0);
  std::ostringstream at_args;
  at_args.precision(17);
  at_args << "theory mu --b 5 --I " << I_g;
  const Run at = run(at_args.str());
  REQUIRE(at.status == 0);
  const auto at_row = numbers(lines(at.out)[1]);
  CHECK(at_row[4] < 0);     // g
  CHECK(at_row[5] == 1.0);  // g_negative
  // The loop: the summary's flag and the trace's per-sample column.
  const Run ls = run("theory loop --summary --b 5");
  REQUIRE(ls.status == 0);
  const auto lcols = split_csv(lines(ls.out)[0]);
  const auto gi = static_cast<std::size_t>(std::find(lcols.begin(), lcols.end(), "g_negative") - lcols.begin());
  REQUIRE(gi < lcols.size());
  CHECK(numbers(lines(ls.out)[1])[gi] == 1.0);
  const Run lq = run("theory loop --summary");
  REQUIRE(lq.status == 0);
  CHECK(numbers(lines(lq.out)[1])[gi] == 0.0);
  const Run trace = run("theory loop --b 5");
  REQUIRE(trace.status == 0);
  const auto tl = lines(trace.out);
  REQUIRE(tl[0].rfind("t,mu_app,I,flowing,g_negative,", 0) == 0);
  int flagged = 0, at_rest_flagged = 0;
  for (std::size_t k = 1; k < tl.size(); ++k) {
    const auto v = numbers(tl[k]);
    flagged += v[4] == 1.0;
    at_rest_flagged += v[4] == 1.0 && v[2] == 0.0;  // at rest chi = chi_c = 0: g = 1
  }
  CHECK(flagged > 0);
  CHECK(at_rest_flagged == 0);
}
