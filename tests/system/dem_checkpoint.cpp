// Checkpoint and resume inside the library (run/checkpoint.hpp): a run stopped at checkpoint
// boundaries spread over its phases (preparation, transient, measurement) and resumed from
// the saved bytes each time gives the uninterrupted run's output and final state to the bit. Bytes that do not fit are refused. The
// end-to-end tests on real processes (signals, SIGKILL, files) are tests/system/cli_checkpoint.cpp.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>

#include "gouge/dem/run/checkpoint.hpp"
#include "gouge/dem/shear.hpp"
#include "gouge/dem/shear_state.hpp"

using namespace gouge::dem;

namespace {

Scene tiny(DriveMode mode) {
  Scene sc;
  sc.particles.n = 64;
  sc.particles.seed = 5;
  sc.contact.delta = 1e-2;
  sc.drive.mode = mode;
  sc.drive.inertial_number = 0.05;
  sc.run.strain_transient = 0.1;
  sc.run.strain_measure = 0.2;
  sc.run.sample_every = 0.02;
  sc.measure.pdf_x = true;
  sc.measure.profile = true;
  if (mode == DriveMode::stress_walls) {  // two cycles of a schedule that flows: every phase crossed
    sc.stress.mu_initial = 0;
    sc.stress.mu_max = 0.45;
    sc.stress.rate_up = 0.03;
    sc.stress.hold = 5;
    sc.stress.mu_final = 0.1;
    sc.stress.rate_down = 0.03;
    sc.stress.sample_every = 0.5;
    sc.stress.persist = 2;
    sc.stress.cycles = 2;
  }
  return sc;
}

const char* mode_name(DriveMode m) {
  return m == DriveMode::walls ? "walls" : m == DriveMode::stress_walls ? "stress-walls" : "lees-edwards";
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void check_same_output(const RunOutput& a, const RunOutput& b, std::size_t min_tables = 2) {
  REQUIRE(a.timeseries.size() == b.timeseries.size());
  for (std::size_t k = 0; k < a.timeseries.size(); ++k) {
    INFO(a.timeseries[k].name);
    REQUIRE(a.timeseries[k].values.size() == b.timeseries[k].values.size());
    for (std::size_t q = 0; q < a.timeseries[k].values.size(); ++q)
      CHECK(same_bits(a.timeseries[k].values[q], b.timeseries[k].values[q]));
  }
  REQUIRE(a.summary.size() == b.summary.size());
  for (std::size_t k = 0; k < a.summary.size(); ++k) {
    INFO(a.summary[k].name);
    CHECK(same_bits(a.summary[k].value.mean, b.summary[k].value.mean));
    CHECK(same_bits(a.summary[k].value.error(), b.summary[k].value.error()));
  }
  // every table an observer wrote (P(x), the profile), every dataset and attribute
  REQUIRE(a.tables.size() == b.tables.size());
  REQUIRE(a.tables.size() >= min_tables);  // P(x) and the profile (stress walls: the flow events)
  for (std::size_t t = 0; t < a.tables.size(); ++t) {
    INFO(a.tables[t].name);
    REQUIRE(a.tables[t].reals.size() == b.tables[t].reals.size());
    for (std::size_t c = 0; c < a.tables[t].reals.size(); ++c) {
      const auto& x = a.tables[t].reals[c].second;
      const auto& y = b.tables[t].reals[c].second;
      REQUIRE(x.size() == y.size());
      for (std::size_t k = 0; k < x.size(); ++k) CHECK(same_bits(x[k], y[k]));
    }
    CHECK(a.tables[t].integers == b.tables[t].integers);
    CHECK(a.tables[t].integer_attributes == b.tables[t].integer_attributes);
  }
  CHECK(a.info.steps_prepare == b.info.steps_prepare);
  CHECK(a.info.steps_transient == b.info.steps_transient);
  CHECK(a.info.steps_measure == b.info.steps_measure);
  CHECK(a.info.neighbor_rebuilds == b.info.neighbor_rebuilds);
  CHECK(same_bits(a.info.L_y, b.info.L_y));
}

// Runs `sc`, stopping at checkpoint boundaries number stops[0], stops[1], … (counted from the
// start of each resumed piece) and resuming from the saved bytes each time.
RunOutput run_with_stops(const Scene& sc, const std::vector<int>& stops, RunState& final_state, int& stopped) {
  std::string bytes;
  stopped = 0;
  for (std::size_t piece = 0;; ++piece) {
    int polls = 0;
    const int stop_at = piece < stops.size() ? stops[piece] : -1;
    CheckpointControl ck;
    ck.due = [&] { return ++polls == stop_at; };
    ck.save = [&](const std::string& b) { bytes = b; };
    ck.stop = [] { return true; };
    const std::string resume = bytes;
    if (piece > 0) ck.resume = &resume;
    try {
      return run_shear(sc, {}, ck, final_state);
    } catch (const RunInterrupted&) {
      ++stopped;
    }
  }
}

// Stops `sc` at 10 %, 35 %, 60 % and 85 % of its checkpoint boundaries (preparation to
// measurement), resumes each time, and compares output and final state with the uninterrupted run.
void check_stop_and_resume(const Scene& sc) {
  RunState ref_state;
  const RunOutput ref = run_shear(sc, {}, ref_state);
  // the run's checkpoint boundaries (one per chunk of ≤ 100 steps and per event), counted
  CheckpointControl count;
  int boundaries = 0;
  count.due = [&] { ++boundaries; return false; };
  run_shear(sc, {}, count);
  REQUIRE(boundaries > 40);
  const int q = boundaries / 4;
  const std::vector<int> stops = {boundaries / 10, q, q, q};
  RunState st;
  int stopped = 0;
  const RunOutput out = run_with_stops(sc, stops, st, stopped);
  CHECK(stopped == 4);
  const bool stress = sc.drive.mode == DriveMode::stress_walls;
  check_same_output(ref, out, stress ? 1 : 2);
  if (stress) {  // the schedule went through both cycles, and the layer flowed
    const Series* cyc = ref.find("stress_cycle");
    REQUIRE(cyc);
    CHECK(cyc->values.back() == 1.0);
    CHECK(ref.table("flow_events")->integer("kind").size() >= 2);
  }
  REQUIRE(st.x.size() == ref_state.x.size());
  for (std::size_t a = 0; a < st.x.size(); ++a) {
    CHECK(same_bits(st.x[a], ref_state.x[a]));
    CHECK(same_bits(st.vx[a], ref_state.vx[a]));
    CHECK(same_bits(st.omega[a], ref_state.omega[a]));
  }
  CHECK(st.pairs.xi == ref_state.pairs.xi);
  for (std::size_t a = 0; a < st.y.size(); ++a) {  // the vibrating wall's disks too
    CHECK(same_bits(st.y[a], ref_state.y[a]));
    CHECK(same_bits(st.vy[a], ref_state.vy[a]));
  }
  CHECK(st.fx_ext == ref_state.fx_ext);  // the bulk forcing's forces (empty unless forced)
  CHECK(st.fy_ext == ref_state.fy_ext);
}

}  // namespace

TEST_CASE("a run stopped and resumed from its checkpoints gives the same bits", "[system]") {
  for (DriveMode mode : {DriveMode::lees_edwards, DriveMode::walls, DriveMode::stress_walls}) {
    INFO("mode " << mode_name(mode));
    check_stop_and_resume(tiny(mode));
  }
}

TEST_CASE("a run with random bulk forcing stopped and resumed gives the same bits (its RNG is in the checkpoint)",
          "[system]") {
  for (DriveMode mode : {DriveMode::lees_edwards, DriveMode::walls, DriveMode::stress_walls}) {
    INFO("mode " << mode_name(mode));
    Scene sc = tiny(mode);
    sc.forcing.mode = ForcingMode::bulk;
    sc.forcing.V = 1e-2;  // = Δ: R_ext ~ 1, a forcing the run cannot miss
    check_stop_and_resume(sc);
    // and the forcing acts: the forced trajectory is not the unforced one
    RunState forced, plain;
    run_shear(sc, {}, forced);
    run_shear(tiny(mode), {}, plain);
    REQUIRE(forced.x.size() == plain.x.size());
    CHECK(forced.x != plain.x);
    CHECK(forced.fx_ext.size() == forced.x.size());
    CHECK(plain.fx_ext.empty());
  }
}

TEST_CASE("a run with a vibrating bottom wall stopped and resumed gives the same bits (its phase is in the checkpoint)",
          "[system]") {
  for (DriveMode mode : {DriveMode::walls, DriveMode::stress_walls}) {
    INFO("mode " << mode_name(mode));
    Scene sc = tiny(mode);
    sc.forcing.mode = ForcingMode::wall;
    sc.forcing.amplitude = 0.1;
    sc.forcing.omega = 3;  // A ω = 0.3 sqrt(p/ρ): a vibration the run cannot miss
    check_stop_and_resume(sc);
    // and the wall vibrates: the trajectory is not the unvibrated one
    RunState vibrated, plain;
    run_shear(sc, {}, vibrated);
    run_shear(tiny(mode), {}, plain);
    REQUIRE(vibrated.x.size() == plain.x.size());
    CHECK(vibrated.x != plain.x);
    CHECK(vibrated.y[vibrated.n_free] != plain.y[plain.n_free]);
  }
}

TEST_CASE("checkpoint bytes that do not fit the scene are refused", "[system]") {
  const Scene sc = tiny(DriveMode::lees_edwards);
  std::string bytes;
  CheckpointControl ck;
  int polls = 0;
  ck.due = [&] { return ++polls == 5; };
  ck.save = [&](const std::string& b) { bytes = b; };
  ck.stop = [] { return true; };
  CHECK_THROWS_AS(run_shear(sc, {}, ck), RunInterrupted);
  REQUIRE(!bytes.empty());
  CheckpointControl resume;
  const std::string truncated = bytes.substr(0, bytes.size() / 2);
  resume.resume = &truncated;
  CHECK_THROWS_AS(run_shear(sc, {}, resume), CheckpointError);
  const std::string longer = bytes + "x";
  resume.resume = &longer;
  CHECK_THROWS_AS(run_shear(sc, {}, resume), CheckpointError);
  Scene other = sc;
  other.particles.n = 70;  // another particle count
  resume.resume = &bytes;
  CHECK_THROWS_AS(run_shear(other, {}, resume), CheckpointError);
}
