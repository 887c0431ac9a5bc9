#pragma once
// Preparation, step 1: disk sizes and a random non-overlapping placement from the seed.
// Sizes (docs/dem.md "Particles"): bidisperse 50:50 by number with d_large/d_small = size_ratio, or
// uniform in [d_min, size_ratio·d_min] (deterministic quantiles, no randomness); either way
// the number mean is D̄ = 1. Placement is random sequential addition, largest disks first,
// uniform in the region, rejecting overlaps (O(1) per trial with a cell grid). The RNG
// (mt19937_64 from particles.seed, our own uniform map so every platform draws the same
// numbers) is used here only.
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "gouge/dem/scene.hpp"
#include "gouge/dem/state.hpp"

namespace gouge::dem {

// Diameters of n free disks, ordered small to large. Mean exactly 1 (up to round-off).
std::vector<double> disk_diameters(int n, double size_ratio, Polydispersity poly);

// Uniform double in [0, 1) from 53 random bits.
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct PlacementRegion {
  double L_x = 0;         // periodic in x, [0, L_x)
  double y_lo = 0, y_hi = 0;  // centres in [y_lo + r, y_hi − r], or [y_lo, y_hi) when periodic_y
  bool periodic_y = false;
};

// Places disks of the given radii; returns x, y. Throws ConfigError("prepare.phi_init", …)
// if a disk cannot be placed within max_trials.
void place_random(std::vector<double>& x, std::vector<double>& y, const std::vector<double>& radius,
                  const PlacementRegion& region, std::mt19937_64& rng, double phi_init,
                  std::int64_t max_trials = 200000);

// At rest, with mass m = ρπr² (ρ = 1) and moment of inertia m r²/2 = m d²/8, every disk of
// s.radius; disks from index n_free on are immovable (inverse mass and inertia 0: walls,
// fixed obstacles). The one place these formulas are written.
inline void assign_disks_at_rest(RunState& s, int n_free) {
  const std::size_t n = s.radius.size();
  s.vx.assign(n, 0);
  s.vy.assign(n, 0);
  s.omega.assign(n, 0);
  s.mass.resize(n);
  s.inv_mass.resize(n);
  s.inv_inertia.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    const double r = s.radius[a];
    s.mass[a] = std::numbers::pi * r * r;
    const bool free = static_cast<int>(a) < n_free;
    s.inv_mass[a] = free ? 1.0 / s.mass[a] : 0.0;
    s.inv_inertia[a] = free ? 1.0 / (0.5 * s.mass[a] * r * r) : 0.0;
  }
}

}  // namespace gouge::dem
