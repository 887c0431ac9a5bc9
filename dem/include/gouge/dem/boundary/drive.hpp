#pragma once
// What the step needs from a drive (boundary conditions + how the box or walls move). A drive
// acts between the phases of a velocity-Verlet step (integrate/velocity_verlet.hpp), never
// inside the force loop; its only per-pair effect is the image geometry (shift and velocity
// jump), fixed at compile time by `periodic_y`.
#include <concepts>
#include <vector>

#include "gouge/dem/neighbors/verlet_list.hpp"
#include "gouge/dem/state.hpp"

namespace gouge::dem {

// Streaming velocity u_x(y) = a + b·y of the imposed flow, for non-affine displacements and the
// kinetic stress.
struct AffineFlow {
  double a = 0, b = 0;
  double operator()(double y) const { return a + b * y; }
};

// What a drive says about the measured region at a sample (observers read it,
// observe/observer.hpp; they need no drive type).
struct Region {
  double area = 0;      // area of the measured region [D̄²] (walls: L_x H; Lees–Edwards: L_x L_y)
  AffineFlow flow;      // streaming velocity u_x(y) of the imposed flow
  double y_bottom = 0;  // y where the region starts [D̄] (walls: the bottom wall's disk centres)
  double height = 0;    // its height [D̄] (walls: H, the gap between the walls' disk centres; LE: L_y)
};

// What the placement of the disks (prepare/placement.hpp, run_shear) tells a drive.
struct Placement {
  double free_area = 0;           // Σ π r² of the free disks [D̄²]
  double wall_half_area = 0;      // half the area of the wall disks (walls) [D̄²]
  double wall_bottom_y = 0, wall_top_y = 0;  // the walls' disk centres (walls) [D̄]
  double wall_top_disk_mass = 0;  // Σ masses of the top wall's disks (walls) [ρ D̄²]
};

template <class D>
concept Drive = requires(D d, RunState& s, const RunState& cs, double dt, double r_cut, std::vector<double>& vpx,
                         std::vector<double>& vpy) {
  { D::periodic_y } -> std::convertible_to<bool>;   // Lees–Edwards images in y
  { D::needs_virial } -> std::convertible_to<bool>; // force loop must sum σ_xx, σ_yy every step
  d.begin_step(s, dt);                      // before the first half kick
  d.after_half_kick(s, dt);                 // drive-controlled velocities at t + dt/2
  d.after_drift(s, dt, r_cut);              // box motion, barostat; adds to s.affine_budget
  d.predict(cs, dt, vpx, vpy);              // predicted v(t+dt) of drive-controlled disks
  d.end_step(s, dt);                        // after the force evaluation and final kick
  d.wrap(s);                                // into the primary box, before a rebuild
  { d.flow(cs) } -> std::same_as<AffineFlow>;
  { d.geometry(cs) } -> std::same_as<ImageGeometry>;
  { d.region(cs) } -> std::same_as<Region>;       // the measured region, for the observers
};

}  // namespace gouge::dem
