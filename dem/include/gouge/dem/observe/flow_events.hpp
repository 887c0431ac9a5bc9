#pragma once
// Flow start and stop on a stress ramp (issue 13; the paper's Fig. 1a): from the samples of the
// inertial number I_k and the applied friction μ_app,k of one up–down cycle of a
// stress-controlled run (observe/stress_schedule.hpp), with a threshold I_th, a persistence of
// m samples and the index u of the first sample of the ramp down (samples before it are the
// ramp up and the hold):
//  - start: the flow that keeps going to the top of the ramp. The run of samples with I > I_th
//    that ends at sample u − 1 (I above the threshold from there to the end of the ramp up and
//    hold), at least m samples long; the start is its first sample k, μ_start = μ_app,k. Bursts
//    of creep that cross I_th and stop again before the top (a static packing under a rising
//    load creeps in avalanches) are not a start; they are counted (`bursts`).
//  - stop: after the start and from the ramp down on, the first sample k with I < I_th for the m
//    samples from k on; μ_stop = μ_app,k.
// Both are resolved to one sample interval: |dμ_app/dt| times the sampling interval. Dimensionless.
#include <algorithm>
#include <cstddef>
#include <span>

namespace gouge::dem {

struct FlowEvents {
  bool started = false, stopped = false;
  std::size_t start = 0, stop = 0;  // sample indices (valid when started / stopped)
  double mu_start = 0, mu_stop = 0; // μ_app at them
  double t_start = 0, t_stop = 0;   // their times
  std::size_t bursts = 0;           // runs of I > I_th before the start (all, if none) that stopped again
};

// I, mu_app, t: one value per sample, the same length; ramp_down: the index u of the first
// sample of the ramp down (≤ the length); I_threshold > 0, persist >= 1.
inline FlowEvents detect_flow_events(std::span<const double> I, std::span<const double> mu_app,
                                     std::span<const double> t, double I_threshold, std::size_t persist,
                                     std::size_t ramp_down) {
  FlowEvents e;
  const std::size_t n = I.size(), u = std::min(ramp_down, n);
  if (persist < 1) return e;
  auto above = [&](std::size_t j) { return I[j] > I_threshold; };
  // the run of samples above the threshold that ends at u − 1
  std::size_t k = u;
  while (k > 0 && above(k - 1)) --k;
  const bool flowing_at_top = u > 0 && u - k >= persist;
  // bursts: the runs above the threshold before k (or before u, if the layer did not start)
  const std::size_t burst_end = flowing_at_top ? k : u;
  for (std::size_t j = 0; j < burst_end; ++j)
    if (above(j) && (j == 0 || !above(j - 1))) ++e.bursts;
  if (!flowing_at_top) return e;
  e.started = true;
  e.start = k;
  e.mu_start = mu_app[k];
  e.t_start = t[k];
  for (std::size_t j = std::max(u, e.start + 1); j + persist <= n; ++j) {
    bool below = true;
    for (std::size_t q = j; q < j + persist && below; ++q) below = I[q] < I_threshold;
    if (below) {
      e.stopped = true;
      e.stop = j;
      e.mu_stop = mu_app[j];
      e.t_stop = t[j];
      break;
    }
  }
  return e;
}

}  // namespace gouge::dem
