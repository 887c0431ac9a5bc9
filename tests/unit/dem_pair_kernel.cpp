// The pair kernel of the force loop (force/pair_kernel.hpp): the series for the
// mid-step tangent's norm stays within its stated bound, and the vectorised loop of plain steps
// gives the same bits as the scalar loop of sample steps, rare pairs (onsets, fast pairs)
// included. In a build without AVX2 both steps run the scalar loop: the comparison then only
// checks the sampling instantiation against the plain scalar one, and a third test case
// reports the vectorised loop as skipped.
#include <catch2/catch.hpp>

#include <cmath>

#include "dem_helpers.hpp"
#include "skip.hpp"

using namespace gouge::dem;
using namespace gouge::dem::testing;

TEST_CASE("pair kernel: (1+eps)^(-1/2) series within 0.28 eps^4 for |eps| <= its limit", "[unit][dem]") {
  const int n = 20001;
  double worst = 0;
  for (int k = 0; k < n; ++k) {
    const double eps = inv_sqrt1p_series_max * (2.0 * k / (n - 1) - 1.0);
    const double exact = 1.0 / std::sqrt(1.0 + eps);
    const double err = std::abs(inv_sqrt1p_series(eps) - exact);
    CHECK(err <= 0.28 * std::pow(eps, 4) + 4e-16);  // truncation + a few round-offs
    worst = std::max(worst, err);
  }
  CHECK(worst > 1e-13);  // the truncation is seen at the ends (2.7e-13), so the bound is tight
}

TEST_CASE("pair kernel: vectorised plain steps and scalar sample steps give identical states", "[unit][dem]") {
  RunState s1 = dense_gas(7), s2 = s1;
  GasSim plain = gas_sim(s1), sampled = gas_sim(s2);
  plain.initialize();
  sampled.initialize();
  ContactSample cs;
  std::int64_t contacts = 0;
  for (int step = 0; step < 400; ++step) {
    cs.reset();
    plain.step<false>();
    sampled.step<true>(&cs);
    contacts += cs.n_contacts;
    REQUIRE(s1.fx == s2.fx);  // bit-identical at every step
    REQUIRE(s1.torque == s2.torque);
  }
  CHECK(s1.x == s2.x);
  CHECK(s1.omega == s2.omega);
  CHECK(s1.pairs.xi == s2.pairs.xi);
  CHECK(contacts > 400);  // the gas collides: onsets and fast pairs occur
}

#if !defined(__AVX2__)
TEST_CASE("pair kernel: the vectorised pair loop (needs AVX2)", "[unit][dem]") {
  gouge::testing::skip_test("this build has no AVX2 (GOUGE_NATIVE=OFF or an older CPU): the vectorised pair loop is not built");
}
#endif
