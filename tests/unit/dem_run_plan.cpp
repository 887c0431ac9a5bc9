// The run plan: step counts before a run, and refusal of scenes whose keys are each in range
// but cannot run together (issue 11: `--set drive.inertial_number=1e-300` used to run 300
// steps and report μ = −0.02 with exit 0).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "gouge/dem/run_plan.hpp"
#include "gouge/support/error.hpp"

using namespace gouge::dem;
using Catch::Matchers::Contains;

namespace {

std::string refusal(const Scene& sc) {
  try {
    plan_run(sc);
  } catch (const gouge::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("plan: the defaults give the step counts of the formulas", "[unit][dem]") {
  const Scene sc;
  const RunPlan p = plan_run(sc);
  CHECK(p.dt == sc.run.dt_over_tc * p.t_c);
  const double per_step = sc.drive.inertial_number * p.dt;
  CHECK(p.steps_transient == static_cast<std::int64_t>(std::ceil(sc.run.strain_transient / per_step)));
  CHECK(p.samples == 200);  // strain_measure 2 / sample_every 0.01
  CHECK(p.steps_per_sample == std::llround(sc.run.sample_every / per_step));
  CHECK(p.steps_measure == p.samples * p.steps_per_sample);
  CHECK(p.particle_steps == 500.0 * double(p.steps_transient + p.steps_measure));
  CHECK(p.estimated_seconds() > 0);
}

TEST_CASE("plan: step counts beyond any machine are refused with the keys named", "[unit][dem]") {
  Scene sc;
  sc.drive.inertial_number = 1e-300;  // the example: ~1e302 steps, overflowed to a negative count
  CHECK_THAT(refusal(sc), Contains("drive.inertial_number") && Contains("steps") && Contains("1e+15"));
  sc = Scene{};
  sc.contact.delta = 1e-300;  // k_n = 1e300: dt ≈ 1e-152, even the preparation cannot run
  CHECK_THAT(refusal(sc), Contains("contact.delta") && Contains("prepare.max_time"));
  sc = Scene{};
  sc.run.dt_over_tc = 1e-300;
  CHECK_THAT(refusal(sc), Contains("run.dt_over_tc"));
  sc = Scene{};
  sc.drive.inertial_number = 1e-13;  // dt ≈ 1e-3: a sample is 1e14 steps (allowed), 200 of them are not
  sc.run.strain_transient = 0;
  CHECK_THAT(refusal(sc), Contains("run.strain_measure") && Contains("measurement"));
}

TEST_CASE("plan: a sample interval shorter than one step, or too many samples, is refused", "[unit][dem]") {
  Scene sc;
  sc.run.sample_every = 1e-9;  // one step shears I·dt ≈ 0.01 · 1e-3 here
  CHECK_THAT(refusal(sc), Contains("run.sample_every") && Contains("one step"));
  sc = Scene{};
  sc.drive.inertial_number = 1;
  sc.contact.delta = 0.1;  // t_c ∝ sqrt(Δ): one step shears ≈ 0.01; every 0.05 over 1e5 → 2e6 samples, allowed
  sc.run.strain_measure = 1e5;
  sc.run.sample_every = 0.05;
  CHECK(refusal(sc).empty());
  sc.run.sample_every = 0.021;  // ≈ 4.8e6 samples: still allowed
  CHECK(refusal(sc).empty());
  sc.contact.delta = 1e-7;  // one step ≈ 1e-5: 1e5/1e-3 = 1e8 samples, more than memory holds
  sc.run.sample_every = 1e-3;
  CHECK_THAT(refusal(sc), Contains("run.strain_measure, run.sample_every") && Contains("samples"));
}

TEST_CASE("require_measured: a run that measured nothing gives no summary", "[unit][dem]") {
  RunOutput out;
  out.timeseries.push_back({"strain", "1", "", {0.1, 0.2}});
  out.info.steps_measure = 200;
  out.summary.push_back({"mu", "1", Estimate{.mean = 0.3}});
  out.summary.push_back({"I", "1", Estimate{.mean = 1e-2}});
  CHECK_NOTHROW(require_measured(out));
  RunOutput none = out;
  none.info.steps_measure = 0;
  CHECK_THROWS_WITH(require_measured(none), Contains("measured nothing"));
  none = out;
  none.timeseries.front().values = {0.0, 0.0};  // strain did not advance
  CHECK_THROWS_WITH(require_measured(none), Contains("measured nothing"));
  RunOutput backwards = out;
  backwards.summary[1].value.mean = -1.8e-4;  // the I
  CHECK_THROWS_WITH(require_measured(backwards), Contains("did not flow") && Contains("-0.00018"));
  RunOutput nan_mu = out;
  nan_mu.summary[0].value.mean = std::nan("");
  CHECK_THROWS_WITH(require_measured(nan_mu), Contains("mu = nan"));
}
