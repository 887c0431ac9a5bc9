// `gouge fit` and `gouge report` through the binary on a planted sweep: files written,
// skipped runs listed, bad input → exit 2 naming the flag, empty folder → exit 1.
#include <catch2/catch.hpp>

#include "cli_run.hpp"


#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../unit/fits_planted.hpp"

namespace {

namespace fs = std::filesystem;

using Result = gouge::testing::CliResult;

Result run_gouge(const std::string& args) { return gouge::testing::run_cli(args); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path planted_sweep() {
  static const planted::TempDir dir("gouge_cli_fits_sweep");  // removed when the test process exits
  static const bool written = [] {
    planted::write_planted_sweep(dir.path(), 61, {}, 1e7);
    std::ofstream(dir.path() / "zz_broken.h5") << "not hdf5";
    return true;
  }();
  (void)written;
  return dir.path();
}

}  // namespace

TEST_CASE("gouge report writes report.md, CSV, JSON and lists skipped files", "[system]") {
  const fs::path out = planted::temp_path("gouge_cli_fits_report");
  fs::remove_all(out);
  const Result r = run_gouge(fmt::format("report {} --out {} --bootstrap 100 --collapse-bootstrap 20 --python /nonexistent/python",
                                     planted_sweep().string(), out.string()));
  INFO(r.out);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("80 runs used, 1 files skipped"));
  CHECK_THAT(r.out, Catch::Contains("plots: skipped"));
  for (const char* f : {"report.md", "exponents.csv", "report.json", "runs.csv", "plots.json"}) CHECK(fs::exists(out / f));
  const std::string md = slurp(out / "report.md");
  CHECK_THAT(md, Catch::Contains("zz_broken.h5") && Catch::Contains("Plots were skipped"));
  CHECK_THAT(md, Catch::Contains("minus_alpha_LT") && Catch::Contains("lambda_chi") && Catch::Contains("Δμ_hyst"));
  fs::remove_all(out);
}

// Hidden from test discovery ([.png]): tests/CMakeLists.txt runs it through a wrapper that
// reports SKIP to ctest when matplotlib is missing. Here matplotlib must be present.
TEST_CASE("gouge report draws PNGs when matplotlib is there", "[system][.png]") {
  REQUIRE(std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0);
  const fs::path out = planted::temp_path("gouge_cli_fits_report_png");
  fs::remove_all(out);
  const Result r = run_gouge(fmt::format("report {} --out {} --bootstrap 50 --collapse-bootstrap 10", planted_sweep().string(), out.string()));
  INFO(r.out);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("PNG files drawn"));
  CHECK(fs::exists(out / "hysteresis_vs_N.png"));
  CHECK_THAT(slurp(out / "report.md"), Catch::Contains("![") && Catch::Contains(".png)"));
  fs::remove_all(out);
}

TEST_CASE("gouge fit prints the power law per family", "[system]") {
  const Result r = run_gouge(fmt::format("fit {} --quantity R --bootstrap 100 --collapse", planted_sweep().string()));
  INFO(r.out);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("N=1000 mu_p=0.3") && Catch::Contains("power law R ~ s^e") && Catch::Contains("lambda ="));
  CHECK_THAT(r.out, Catch::Contains("skipped zz_broken.h5"));
}

TEST_CASE("gouge fit and report refuse bad input with a clear error", "[system]") {
  const fs::path empty = planted::temp_path("gouge_cli_fits_empty");
  fs::remove_all(empty);
  fs::create_directories(empty);
  const Result e = run_gouge(fmt::format("report {} --out {}/out", empty.string(), empty.string()));
  CHECK(e.status == 1);
  CHECK_THAT(e.out, Catch::Contains("no run files"));
  CHECK_FALSE(fs::exists(empty / "out"));

  const Result w = run_gouge(fmt::format("report {} --out {}/out --window chi=0.1", planted_sweep().string(), empty.string()));
  CHECK(w.status == 2);
  CHECK_THAT(w.out, Catch::Contains("--window") && Catch::Contains("QUANTITY=LO:HI"));
  const Result q = run_gouge(fmt::format("report {} --out {}/out --window mu=0.1:1", planted_sweep().string(), empty.string()));
  CHECK(q.status == 2);
  const Result t = run_gouge(fmt::format("report {} --out {}/out --theta-s 0.5", planted_sweep().string(), empty.string()));
  CHECK(t.status == 2);
  CHECK_THAT(t.out, Catch::Contains("--theta-s"));
  const Result f = run_gouge(fmt::format("fit {} --quantity chi --window 1:0.5", planted_sweep().string()));
  CHECK(f.status == 2);
  const Result c = run_gouge(fmt::format("fit {} --quantity R --chi-form", planted_sweep().string()));
  CHECK(c.status == 2);
  CHECK_THAT(c.out, Catch::Contains("--chi-form"));
  CHECK_FALSE(fs::exists(empty / "out"));
  fs::remove_all(empty);
}
