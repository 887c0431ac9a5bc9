#pragma once
// The NaN / runaway-overlap guard of a run: outside the force loop, every few steps (the force
// loop never throws). Throws DivergenceError (a NumericalError) naming the cause, the step and
// the particle(s).
#include <cmath>
#include <cstddef>

#include <fmt/format.h>

#include "gouge/dem/divergence.hpp"
#include "gouge/dem/neighbors/verlet_list.hpp"
#include "gouge/dem/state.hpp"
#include "gouge/support/error.hpp"

namespace gouge::dem {

// Every position and velocity finite, no listed pair overlapping by more than
// max_overlap_ratio (r_i + r_j).
inline void check_guard(const RunState& s, const ImageGeometry& g, double max_overlap_ratio = 0.2) {
  for (int a = 0; a < s.n_total(); ++a)
    if (!std::isfinite(s.x[a]) || !std::isfinite(s.y[a]) || !std::isfinite(s.vx[a]) || !std::isfinite(s.vy[a]) ||
        !std::isfinite(s.omega[a]))
      throw DivergenceError(DivergenceCause::non_finite, s.step,
                            fmt::format("particle {} has a non-finite position or velocity "
                                        "(x={}, y={}, vx={}, vy={}); dt too large or unstable drive?",
                                        s.id.empty() ? a : s.id[a], s.x[a], s.y[a], s.vx[a], s.vy[a]));
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    const int i = s.pairs.i[k], j = s.pairs.j[k];
    const auto [dx, dy] = branch_vector(s.pairs, k, s.x, s.y, g);
    const double R = s.radius[i] + s.radius[j];
    const double h = R - std::sqrt(dx * dx + dy * dy);
    if (h > max_overlap_ratio * R)
      throw DivergenceError(DivergenceCause::overlap, s.step,
                            fmt::format("overlap h/(r_i+r_j) = {:.3g} > {} between particles "
                                        "{} and {}; dt too large, Δ too large, or the drive blew up",
                                        h / R, max_overlap_ratio, s.id.empty() ? i : s.id[i],
                                        s.id.empty() ? j : s.id[j]));
  }
}

}  // namespace gouge::dem
