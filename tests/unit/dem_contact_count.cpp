// What a sample step counts as a contact and as sliding (observe/contact_sample.hpp): a
// hand-built configuration with known sticking, sliding, clipped (h > 0, f_N = 0) and
// free–wall contacts, and two contacts 10⁻⁹ (relative) inside and outside the Coulomb cone, so
// that any tolerance in the sliding test would miscount one of them.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "gouge/dem/boundary/lees_edwards.hpp"
#include "gouge/dem/contact/contact_parameters.hpp"
#include "gouge/dem/contact/linear_spring_dashpot.hpp"
#include "gouge/dem/integrate/velocity_verlet.hpp"
#include "gouge/dem/prepare/hand_placed.hpp"

using namespace gouge::dem;

namespace {

constexpr double kDelta = 1e-3, kMuP = 0.3, kKtOverKn = 0.5;

struct Built {
  RunState s;
  std::vector<double> h;  // overlap of pair q = disks (2q, 2q+1)
};

// Six pairs of unit disks (r = 0.5) along x, 3 D̄ apart, in a 40 × 40 periodic box; the last
// disk (index 11) is immovable and beyond n_free: pair 5 is a free–wall contact.
Built build() {
  Built b;
  std::vector<double> x, y, r;
  const std::vector<double> h = {2e-4, 3e-4, 1e-4, 2e-4, 2.5e-4, 2.5e-4};
  for (std::size_t q = 0; q < h.size(); ++q) {
    const double x0 = 3.0 + 3.0 * static_cast<double>(q);
    x.push_back(x0);
    x.push_back(x0 + 1.0 - h[q]);
    y.push_back(20.0);
    y.push_back(20.0);
    r.push_back(0.5);
    r.push_back(0.5);
  }
  // pair 5 becomes free (10) – wall (11)
  b.s = make_state(x, y, r, 40.0, {11});
  b.s.n_free = 11;
  b.s.n_bottom = 1;  // the immovable disk is a (one-disk) wall
  b.h = h;
  return b;
}

std::size_t pair_index(const RunState& s, int i, int j) {
  for (std::size_t k = 0; k < s.pairs.size(); ++k)
    if (s.pairs.i[k] == i && s.pairs.j[k] == j) return k;
  FAIL("no listed pair " << i << "-" << j);
  return 0;
}

}  // namespace

TEST_CASE("sample step: contacts need f_N > 0, sliding is the cap's own flag, free-wall counted apart", "[unit][dem]") {
  Built b = build();
  RunState& s = b.s;
  // dt tiny, so that within the step f_N and ξ move by ≪ 10⁻⁹ of themselves (the disks'
  // repulsion gives u_N ≈ dt F/m, a dashpot change ≈ 10⁻¹¹ f_N at dt = 10⁻¹²)
  const double dt = 1e-12;
  const double m = std::numbers::pi * 0.25;
  const NormalContactParameters cp = normal_contact_parameters(kDelta, 0.5, m, m);
  auto law = make_law<FrictionalDamped>(kDelta, kMuP, kKtOverKn, dt);
  // pair 2 separates fast: η u_N ≫ k_n h, the dashpot clips f_N to 0 while h > 0
  s.vx[4] = -1.0;
  s.vx[5] = 1.0;
  Simulation<FrictionalDamped, LeesEdwards> sim(s, law, fixed_box(), cp.zeta, 0.3);
  sim.initialize();
  REQUIRE(s.pairs.size() == 6);
  const double k_n = law.k_n, k_t = law.k_t;
  auto xi_at = [&](int q, double ratio_to_cap) {  // |k_t ξ| = ratio · μ_p k_n h
    s.pairs.xi[pair_index(s, 2 * q, 2 * q + 1)] = ratio_to_cap * kMuP * k_n * b.h[q] / k_t;
  };
  xi_at(0, 0.5);             // pair 0: sticking, well inside the cone
  xi_at(1, 2.0);             // pair 1: sliding
  xi_at(2, 0.5);             // pair 2: clipped (f_N = 0), ξ ≠ 0: no contact (schema 1 counted it as sliding)
  xi_at(3, 1.0 + 1e-9);      // pair 3: just outside the cone: slides
  xi_at(4, 1.0 - 1e-9);      // pair 4: just inside: sticks
  xi_at(5, 2.0);             // pair 5: free–wall, sliding
  ContactSample cs;
  cs.mu_p = kMuP;
  sim.step<true>(&cs);
  CHECK(cs.n_clipped == 1);
  CHECK(cs.n_contacts == 5);            // pairs 0, 1, 3, 4, 5
  CHECK(cs.n_sliding == 3);             // 1, 3, 5
  CHECK(cs.n_free_free == 4);           // 0, 1, 3, 4
  CHECK(cs.n_sliding_free_free == 2);   // 1, 3
  // the headline χ and Z of this configuration (n_free = 11)
  CHECK(double(cs.n_sliding_free_free) / double(cs.n_free_free) == 0.5);
  CHECK(2.0 * double(cs.n_free_free) / s.n_free == 8.0 / 11.0);
}

TEST_CASE("sample step: the cap flag of a contact at the cone does not depend on how far inside it is", "[unit][dem]") {
  // the same pair scanned across the cone in relative steps of 10⁻¹⁰ ... 10⁻²: it slides
  // exactly when the trial force exceeds μ_p f_N, with no tolerance band either side
  for (double eps : {1e-2, 1e-6, 1e-9}) {
    for (int side : {-1, 1}) {
      Built b = build();
      RunState& s = b.s;
      const double m = std::numbers::pi * 0.25;
      const NormalContactParameters cp = normal_contact_parameters(kDelta, 0.5, m, m);
      auto law = make_law<FrictionalDamped>(kDelta, kMuP, kKtOverKn, 1e-12);
      Simulation<FrictionalDamped, LeesEdwards> sim(s, law, fixed_box(), cp.zeta, 0.3);
      sim.initialize();
      for (int q = 0; q < 6; ++q)
        s.pairs.xi[pair_index(s, 2 * q, 2 * q + 1)] = (1.0 + side * eps) * kMuP * law.k_n * b.h[q] / law.k_t;
      ContactSample cs;
      cs.mu_p = kMuP;
      sim.step<true>(&cs);
      INFO("eps " << eps << " side " << side);
      CHECK(cs.n_contacts == 6);
      CHECK(cs.n_sliding == (side > 0 ? 6 : 0));
    }
  }
}
