// The sweep table reader: layout of docs/schema.md, skipped files and their reasons.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "fits_planted.hpp"
#include "gouge/fits/sweep.hpp"
#include "gouge/support/error.hpp"

using namespace gouge::fits;
namespace fs = std::filesystem;

namespace {
SyntheticRun good_run(double I, double delta) {
  auto run = planted::scene(I, delta, 2000, 0.3);
  run.summary["I"] = planted::exact(I, 0.01 * I);
  run.summary["chi"] = planted::exact(0.1, 0.002);
  return run;
}
}  // namespace

TEST_CASE("a run file round-trips through the reader", "[unit]") {
  const planted::TempDir tmp("gouge_fits_roundtrip");
  const fs::path& d = tmp.path();
  auto run = good_run(1e-3, 1e-4);
  run.summary["mu"] = Measured{0.3, 0.01, 0.008, 0.01, 0.29, 0.31, true, 100};
  auto r = planted::rng(3);
  run.pdf = planted::pdf(r.get(), -1.0 / 3.0, 1e-3, 1e5);
  write_synthetic_run(d / "a.h5", run);
  const RunRecord rec = read_run(d / "a.h5");
  CHECK(rec.delta() == 1e-4);
  CHECK(rec.mu_p() == 0.3);
  CHECK(rec.n_particles() == 2000);
  CHECK(rec.string("drive.mode") == "walls");
  CHECK(rec.inertial_number() == 1e-3);
  CHECK(rec.s() == Approx(1e-3 / 0.1).epsilon(1e-14));  // Δ^{1/4} = 0.1
  const Measured& mu = rec.get("mu");
  CHECK(mu.value == 0.3);
  CHECK(mu.error == 0.01);
  CHECK(mu.error_halves == 0.008);
  CHECK(mu.half1 == 0.29);
  CHECK(mu.half2 == 0.31);
  CHECK(mu.samples == 100);
  REQUIRE(rec.pdf.has_value());
  CHECK(rec.pdf->edges.size() == 49);
  CHECK(rec.pdf->counts == run.pdf->counts);
  REQUIRE(rec.Q.has_value());
  CHECK(*rec.Q == 2.0);
  CHECK_THROWS_WITH(rec.get("R"), Catch::Contains("a.h5") && Catch::Contains("/summary/R"));
}

TEST_CASE("an empty folder is an error", "[unit]") {
  const planted::TempDir tmp("gouge_fits_empty");
  const fs::path& d = tmp.path();
  CHECK_THROWS_AS(read_sweep(d), gouge::IoError);
  CHECK_THROWS_WITH(read_sweep(d), Catch::Contains("no run files"));
  CHECK_THROWS_WITH(read_sweep(d / "missing"), Catch::Contains("not a directory"));
}

TEST_CASE("bad files are skipped and listed with the reason", "[unit]") {
  const planted::TempDir tmp("gouge_fits_skips");
  const fs::path& d = tmp.path();
  write_synthetic_run(d / "good.h5", good_run(1e-3, 1e-4));
  auto v3 = good_run(1e-3, 1e-4);
  v3.schema_version = 3;
  write_synthetic_run(d / "version3.h5", v3);
  auto no_delta_summary = good_run(1e-3, 1e-4);
  no_delta_summary.summary.erase("Delta");
  write_synthetic_run(d / "no_Delta.h5", no_delta_summary);
  auto v1_volume = good_run(1e-3, 1e-4);
  v1_volume.schema_version = 1;
  v1_volume.strings["drive.mode"] = "lees-edwards";
  v1_volume.strings["drive.control"] = "volume";
  write_synthetic_run(d / "v1_volume.h5", v1_volume);
  auto other = good_run(1e-3, 1e-4);
  other.schema = "something-else";
  write_synthetic_run(d / "other.h5", other);
  auto no_i = good_run(1e-3, 1e-4);
  no_i.summary.erase("I");
  write_synthetic_run(d / "no_I.h5", no_i);
  auto no_delta = good_run(1e-3, 1e-4);
  no_delta.numbers.erase("contact.delta");
  write_synthetic_run(d / "no_delta.h5", no_delta);
  { std::ofstream(d / "garbage.h5") << "this is not HDF5"; }
  { std::ofstream(d / "run.h5.tmp-1234") << "half written"; }
  { std::ofstream(d / "notes.txt") << "ignored: not a .h5 file"; }

  const SweepTable t = read_sweep(d);
  REQUIRE(t.runs.size() == 1);
  CHECK(t.runs[0].path.filename() == "good.h5");
  REQUIRE(t.skipped.size() == 8);
  auto reason = [&](const std::string& file) {
    for (const auto& s : t.skipped) if (s.path.filename() == file) return s.reason;
    return std::string("(not skipped)");
  };
  CHECK_THAT(reason("version3.h5"), Catch::Contains("schema_version = 3") && Catch::Contains("supports 1 to 2"));
  CHECK_THAT(reason("no_Delta.h5"), Catch::Contains("/summary/Delta"));
  CHECK_THAT(reason("v1_volume.h5"), Catch::Contains("fixed volume") && Catch::Contains("imposed"));
  CHECK_THAT(reason("other.h5"), Catch::Contains("something-else"));
  CHECK_THAT(reason("no_I.h5"), Catch::Contains("/summary/I"));
  CHECK_THAT(reason("no_delta.h5"), Catch::Contains("contact.delta"));
  CHECK_THAT(reason("garbage.h5"), Catch::Contains("cannot be opened"));
  CHECK_THAT(reason("run.h5.tmp-1234"), Catch::Contains("unfinished"));
}

TEST_CASE("a file of another schema version is refused by read_run", "[unit]") {
  const planted::TempDir tmp("gouge_fits_v3");
  const fs::path& d = tmp.path();
  auto v3 = good_run(1e-3, 1e-4);
  v3.schema_version = 3;
  write_synthetic_run(d / "v3.h5", v3);
  CHECK_THROWS_AS(read_run(d / "v3.h5"), gouge::IoError);
  CHECK_THROWS_WITH(read_run(d / "v3.h5"), Catch::Contains("schema_version = 3"));
  // a folder holding only such files is an error that says why
  CHECK_THROWS_WITH(read_sweep(d), Catch::Contains("none of its 1 run files") && Catch::Contains("schema_version = 3"));
}

TEST_CASE("fits use the effective Delta of schema 2 and fall back to contact.delta for schema 1", "[unit]") {
  const planted::TempDir tmp("gouge_fits_effective");
  const fs::path& d = tmp.path();
  // schema 2 at fixed volume: the measured pressure is 2.5, so Δ_eff = 2.5 Δ_scene and the
  // file's /summary/I is the effective I; s must be built from these, not from the scene.
  auto v2 = good_run(4e-3, 1e-4);
  v2.strings["drive.mode"] = "lees-edwards";
  v2.strings["drive.control"] = "volume";
  v2.summary["Delta"] = planted::exact(2.5e-4, 1e-6);
  write_synthetic_run(d / "v2.h5", v2);
  const RunRecord r2 = read_run(d / "v2.h5");
  CHECK(r2.schema_version == 2);
  CHECK(r2.delta() == 2.5e-4);
  CHECK(r2.delta_scene() == 1e-4);
  CHECK(r2.s() == Approx(4e-3 / std::pow(2.5e-4, 0.25)).epsilon(1e-14));
  // schema 1 under imposed pressure: no /summary/Delta, Δ = contact.delta
  auto v1 = good_run(4e-3, 1e-4);
  v1.schema_version = 1;
  v1.summary.erase("Delta");
  write_synthetic_run(d / "v1.h5", v1);
  const RunRecord r1 = read_run(d / "v1.h5");
  CHECK(r1.schema_version == 1);
  CHECK(r1.delta() == 1e-4);
  CHECK(r1.s() == Approx(4e-3 / 0.1).epsilon(1e-14));
}

TEST_CASE("NaN summaries are read as NaN, never replaced by a number", "[unit]") {
  const planted::TempDir tmp("gouge_fits_nan");
  const fs::path& d = tmp.path();
  auto run = good_run(1e-3, 1e-4);
  run.summary["chi"] = planted::exact(std::nan(""), 0.01);
  write_synthetic_run(d / "nan.h5", run);
  const RunRecord rec = read_run(d / "nan.h5");
  CHECK(std::isnan(rec.get("chi").value));
}
