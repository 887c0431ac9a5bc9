// Spatial re-sorting (Simulation::set_sort_every): the permutation changes only where disks are
// stored, not the physics. A sheared dense gas stepped with a re-sort at every rebuild and put
// back in its original order (restore_order) matches the unsorted run up to the round-off of the
// reordered force sums, with the same pairs and springs. No timing here (benchmarks are commands).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "dem_helpers.hpp"
#include "gouge/dem/prepare/placement.hpp"

using namespace gouge::dem;
using namespace gouge::dem::testing;

namespace {

RunState sheared_gas(std::uint64_t seed) {
  const int n = 400;
  std::mt19937_64 rng(seed);
  RunState s = random_gas(n, 0.55, rng);
  const double L = s.L_x;
  for (int a = 0; a < n; ++a) {
    s.vx[a] = 2 * uniform01(rng) - 1 + 0.5 * (s.y[a] - 0.5 * L);
    s.vy[a] = 2 * uniform01(rng) - 1;
  }
  s.gammadot = 0.5;
  return s;
}

}  // namespace

TEST_CASE("re-sorting: same trajectory up to round-off, same pairs and springs, original order restored",
          "[unit][dem]") {
  RunState a = sheared_gas(11), b = a;
  GasSim sa = gas_sim(a), sb = gas_sim(b);
  sb.set_sort_every(1);  // re-sort at every rebuild
  sa.initialize();
  sb.initialize();
  for (int k = 0; k < 400; ++k) {
    sa.step<false>();
    sb.step<false>();
  }
  CHECK(sb.sorts() >= 2);        // initial build plus rebuilds of the fast gas
  CHECK(a.rebuilds == b.rebuilds);
  REQUIRE(!b.id.empty());
  bool moved = false;
  for (int k = 0; k < b.n_free; ++k) moved = moved || b.id[k] != k;
  CHECK(moved);  // the sort did permute
  sb.restore_order();
  CHECK(b.id.empty());
  // 400 steps of a colliding gas: reordered sums differ by 1 ulp per step and grow slowly
  // (8 collision times); 1e-9 D̄ is far above that and far below any real difference.
  double dmax = 0;
  for (int k = 0; k < a.n_free; ++k)
    dmax = std::max({dmax, std::abs(a.x[k] - b.x[k]), std::abs(a.y[k] - b.y[k]), std::abs(a.vx[k] - b.vx[k])});
  CHECK(dmax < 1e-9);
  CHECK(a.radius == b.radius);  // exact: copied, never computed
  REQUIRE(a.pairs.size() == b.pairs.size());
  CHECK(a.pairs.i == b.pairs.i);
  CHECK(a.pairs.j == b.pairs.j);
  CHECK(a.pairs.image == b.pairs.image);
  double xmax = 0;
  int nonzero = 0;
  for (std::size_t k = 0; k < a.pairs.size(); ++k) {
    xmax = std::max(xmax, std::abs(a.pairs.xi[k] - b.pairs.xi[k]));
    nonzero += a.pairs.xi[k] != 0;
  }
  CHECK(nonzero > 10);   // springs exist, so carrying them through the permutation is tested
  CHECK(xmax < 1e-12);   // ξ ~ 1e-4 D̄; round-off as above
}
