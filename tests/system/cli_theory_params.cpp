// `gouge theory … --params FILE`: the file's values reach every solver, flags on the command
// line override them, provenance is recorded, and a bad file is exit 2 naming --params.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "gouge/support/h5.hpp"
#include "gouge/theory/closure.hpp"
#include "gouge/theory/finite_size.hpp"
#include "gouge/theory/io/params_file.hpp"
#include "temp_path.hpp"

namespace {

using Run = gouge::testing::CliResult;
Run run(const std::string& args) { return gouge::testing::run_cli(args); }

// Column `name` of the first data row of CSV `out`.
double cell(const std::string& out, const std::string& name) {
  std::istringstream is(out);
  std::string header, row;
  std::getline(is, header);
  std::getline(is, row);
  std::istringstream hs(header), rs(row);
  for (std::string h, v; std::getline(hs, h, ',') && std::getline(rs, v, ',');)
    if (h == name) return std::stod(v);
  FAIL("no column " << name);
  return 0;
}

std::filesystem::path write_file(const std::string& name) {
  namespace tio = gouge::theory::io;
  tio::ParamsFile f;
  f.set("C_R", {2.5, tio::ParamInterval{2.0, 3.0}, 0.95, "test sweep"});
  f.set("C_L", {0.5});
  f.set("C_chi", {1.5});
  f.set("theta_s", {-0.4});
  f.set("mu_c", {0.25});
  f.set("b", {0.5});
  f.set("C_ext", {2.0});
  f.set("C0", {120.0});
  f.provenance["sweep"] = "runs/test";
  const auto path = std::filesystem::temp_directory_path() / name;
  tio::write_params_file(path, f);
  return path;
}

// A Hertz family's parameter file (its provenance says law = "hertz") with one key set.
std::filesystem::path write_hertz_file(const std::string& name, const std::string& key, double value) {
  namespace tio = gouge::theory::io;
  tio::ParamsFile f;
  f.set(key, {value});
  f.provenance["law"] = "hertz";
  const auto path = std::filesystem::temp_directory_path() / name;
  tio::write_params_file(path, f);
  return path;
}

}  // namespace

TEST_CASE("theory CLI: --params supplies values, flags override them", "[system]") {
  const auto path = write_file("gouge_cli_params_a.toml");
  const Run r = run("theory closure --I 1e-3 --params " + path.string());
  REQUIRE(r.status == 0);
  CHECK(cell(r.out, "C_R") == 2.5);
  CHECK(cell(r.out, "C_L") == 0.5);
  CHECK(cell(r.out, "theta_s") == -0.4);
  gouge::theory::ClosureParams p;
  p.C_R = 2.5;
  p.C_L = 0.5;
  p.C_chi = 1.5;
  p.theta_s = -0.4;
  CHECK_THAT(cell(r.out, "chi"), Catch::Matchers::WithinRel(gouge::theory::solve_closure(1e-3, p).chi, 1e-14));

  const Run o = run("theory closure --I 1e-3 --C-R 7 --params " + path.string());
  REQUIRE(o.status == 0);
  CHECK(cell(o.out, "C_R") == 7.0);
  CHECK(cell(o.out, "C_L") == 0.5);

  // Every subcommand takes the file; mu and noise --yield read mu_c and b from it.
  const Run m = run("theory mu --I 1e-3 --params " + path.string());
  REQUIRE(m.status == 0);
  CHECK(cell(m.out, "mu_c") == 0.25);
  CHECK(cell(m.out, "b") == 0.5);
  const Run y = run("theory noise --yield --delta-mu 1e-3 --params " + path.string());
  REQUIRE(y.status == 0);
  CHECK(cell(y.out, "mu_c") == 0.25);
  CHECK(cell(y.out, "C_ext") == 2.0);
  for (const char* sub : {"finite-size", "noise", "mu --summary", "loop --summary --rate 1e-3"}) {
    INFO(sub);
    CHECK(run(std::string("theory ") + sub + " --params " + path.string()).status == 0);
  }
  std::filesystem::remove(path);
}

TEST_CASE("theory CLI: --params provenance in the HDF5 output", "[system]") {
  const auto path = write_file("gouge_cli_params_b.toml");
  const auto out = gouge::testing::temp_path("gouge_cli_params_b.h5");
  std::filesystem::remove(out);
  REQUIRE(run("theory closure --I 1e-3 --C-L 2 --params " + path.string() + " --out " + out.string()).status == 0);
  H5::H5File f(out.string(), H5F_ACC_RDONLY);
  H5::Group root = f.openGroup("/");
  CHECK(gouge::h5::get_attr_string(root, "params.file") == path.string());
  CHECK(gouge::h5::get_attr_string(root, "params.applied") == "theta_s,C_R,C_chi");  // C_L from the flag
  CHECK(gouge::h5::get_attr_string(root, "params.unused") == "C0,C_ext,b,mu_c");
  CHECK(gouge::h5::get_attr_string(root, "params.provenance.sweep") == "runs/test");
  f.close();
  std::filesystem::remove(out);
  std::filesystem::remove(path);
}

TEST_CASE("theory CLI: a bad parameter file is exit 2 naming --params and the key", "[system]") {
  const auto path = gouge::testing::temp_path("gouge_cli_params_bad.toml");
  {
    std::ofstream os(path);
    os << "schema = \"gouge-theory-params\"\nschema_version = 1\ntheta_s = 0.2\n";
  }
  const auto out = gouge::testing::temp_path("gouge_cli_params_bad.csv");
  std::filesystem::remove(out);
  const Run r = run("theory closure --params " + path.string() + " --out " + out.string());
  CHECK(r.status == 2);
  CHECK(r.out.find("--params") != std::string::npos);
  CHECK(r.out.find("theta_s = 0.2") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(run("theory closure --params /nonexistent/p.toml").status != 0);
  std::filesystem::remove(path);
}

TEST_CASE("theory CLI: --law with --chi fit is refused, naming --law and the models that use it", "[system]") {
  const auto out = gouge::testing::temp_path("gouge_cli_law_fit.csv");
  std::filesystem::remove(out);
  for (const char* sub : {"mu", "mu --summary", "loop --summary --rate 1e-3"})
    for (const char* law : {"hertz", "linear"}) {  // typed at all: Eq. A.1 takes no law
      INFO(sub << " --law " << law);
      const Run r = run(std::string("theory ") + sub + " --chi fit --law " + law + " --out " + out.string());
      CHECK(r.status == 2);
      CHECK_THAT(r.out, Catch::Contains("--law: is not used by --chi fit") &&
                            Catch::Contains("--chi closure, finite-size and noise"));
      CHECK_FALSE(std::filesystem::exists(out));
    }
  // The models that take the law use it: Hertz chi differs from linear chi at the same point.
  for (const char* model : {"closure", "finite-size", "noise"}) {
    INFO(model);
    const Run lin = run(std::string("theory mu --I 1e-3 --chi ") + model + " --law linear");
    const Run hz = run(std::string("theory mu --I 1e-3 --chi ") + model + " --law hertz");
    REQUIRE(lin.status == 0);
    REQUIRE(hz.status == 0);
    CHECK(cell(lin.out, "chi") != cell(hz.out, "chi"));
  }
  // A Hertz family's parameter file says law = "hertz" in its provenance: --chi fit reads its
  // a1..a4 and leaves the law unused, as it leaves any other key of the file it does not take.
  const auto path = write_hertz_file("gouge_cli_params_hertz_fit.toml", "a3", 0.45);
  const Run r = run("theory mu --I 1e-3 --chi fit --params " + path.string());
  REQUIRE(r.status == 0);
  CHECK(cell(r.out, "a3") == 0.45);
  std::filesystem::remove(path);
}

TEST_CASE("theory CLI: finite-size takes --law, and a parameter file's law, as the other subcommands", "[system]") {
  namespace th = gouge::theory;
  th::FiniteSizeParams p;
  p.chi_c = 0.01;  // the subcommand's default
  const Run lin = run("theory finite-size --I 1e-3");
  const Run hz = run("theory finite-size --I 1e-3 --law hertz");
  REQUIRE(lin.status == 0);
  REQUIRE(hz.status == 0);
  CHECK_THAT(cell(lin.out, "chi"), Catch::Matchers::WithinRel(th::solve_finite_size(1e-3, p).chi, 1e-14));
  p.law = th::ContactLaw::hertz;
  const double chi_hertz = th::solve_finite_size(1e-3, p).chi;
  CHECK_THAT(cell(hz.out, "chi"), Catch::Matchers::WithinRel(chi_hertz, 1e-14));
  CHECK(cell(hz.out, "chi") != cell(lin.out, "chi"));
  CHECK(run("theory finite-size --I 1e-3 --law linear").out == lin.out);
  const Run bad = run("theory finite-size --I 1e-3 --law hooke");
  CHECK(bad.status == 2);  // CLI11's check of the choices, mapped to the status of bad input
  CHECK_THAT(bad.out, Catch::Contains("--law"));
  for (const char* cmd : {"theory closure --law hooke", "theory mu --chi bogus", "theory closure --no-such-flag"}) {
    INFO(cmd);
    CHECK(run(cmd).status == 2);
  }
  CHECK(run("theory closure --help").status == 0);

  // A Hertz family's parameter file: its law is used unless --law is given; the HDF5 output
  // says law = hertz, as closure's does.
  const auto path = write_hertz_file("gouge_cli_params_hertz_fs.toml", "C", 2.0);
  p.C = 2.0;
  const Run fr = run("theory finite-size --I 1e-3 --params " + path.string());
  REQUIRE(fr.status == 0);
  CHECK(cell(fr.out, "C") == 2.0);
  CHECK_THAT(cell(fr.out, "chi"), Catch::Matchers::WithinRel(th::solve_finite_size(1e-3, p).chi, 1e-14));
  const Run fl = run("theory finite-size --I 1e-3 --law linear --params " + path.string());
  REQUIRE(fl.status == 0);
  p.law = th::ContactLaw::linear;
  CHECK_THAT(cell(fl.out, "chi"), Catch::Matchers::WithinRel(th::solve_finite_size(1e-3, p).chi, 1e-14));
  const auto out = gouge::testing::temp_path("gouge_cli_law_fs.h5");
  std::filesystem::remove(out);
  REQUIRE(run("theory finite-size --I 1e-3 --params " + path.string() + " --out " + out.string()).status == 0);
  {
    H5::H5File h(out.string(), H5F_ACC_RDONLY);
    H5::Group root = h.openGroup("/");
    CHECK(gouge::h5::get_attr_string(root, "law") == "hertz");
    CHECK(gouge::h5::get_attr_string(root, "params.provenance.law") == "hertz");
  }
  std::filesystem::remove(out);
  std::filesystem::remove(path);
}

TEST_CASE("theory CLI: --C-chi's help names Eq. 8's exponent for both laws", "[system]") {
  for (const char* sub : {"closure", "noise", "mu", "loop"}) {
    INFO(sub);
    const Run r = run(std::string("theory ") + sub + " --help");
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("chi - chi_c = C_chi/2 R^((1+theta_s)/2) (--law hertz: R^(3(1+theta_s)/5))"));
  }
}
