#pragma once
// What one `gouge shear` run produces, handed from the simulator to the writer
// (io/run_writer.cpp) and to the CLI summary. Physics exposes this; it never writes files.
// Schema of the file it becomes: docs/schema.md.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gouge/dem/estimate.hpp"

namespace gouge::dem {

// One sampled observable: values[k] taken at timeseries "strain"[k].
struct Series {
  std::string name;         // HDF5 dataset name, e.g. "mu", "chi", "L_T_rms"
  std::string unit;         // e.g. "1", "p", "gammadot*D"
  std::string description;  // one line, paper's definition
  std::vector<double> values;
};

// P(x) over non-sliding contacts, accumulated over all samples, logarithmic bins.
struct PdfX {
  std::vector<double> edges;               // size bins+1, x in units of p D̄
  std::vector<double> density;             // counts / (total non-sliding contacts · bin width)
  std::vector<std::int64_t> counts;        // per bin
  std::int64_t below = 0, above = 0;       // non-sliding contacts outside [edges.front, edges.back]
  std::int64_t total = 0;                  // all non-sliding contacts sampled (in range or not)
};

// Profiles across y (walls: between the walls; lees-edwards: across the box), averaged over samples.
struct Profile {
  std::vector<double> y;       // bin centres [D̄], measured from the bottom wall's disks' centres
  std::vector<double> vx;      // mean x velocity [sqrt(p/ρ)]
  std::vector<double> phi;     // local packing fraction (disk area in the bin / bin area)
  std::vector<std::int64_t> samples;
};

// Facts about the run that are not time series.
struct RunInfo {
  std::int64_t steps_prepare = 0, steps_transient = 0, steps_measure = 0;
  double dt = 0, t_c = 0;                 // [D̄ sqrt(ρ/p)]
  double k_n = 0, k_t = 0;                // [p]
  double eta_n_small = 0;                 // normal damping of a small–small pair [sqrt(ρ p) D̄]
  double Q = 0;                           // sqrt(m k_n / η_n²) of a small–small pair (the paper's Q)
  double L_x = 0, L_y = 0;                // box at the start of shear [D̄]; walls: L_y = gap H
  int n_wall_disks = 0;
  double wall_time_seconds = 0;           // measured part + transient (not preparation)
  double particle_steps_per_second = 0;   // n · steps / wall time (transient + measure)
  double wall_time_measure_seconds = 0;   // measured part only (steady flow): steps_measure take this long
  // Split of the wall time (seconds) over the phases of a step.
  double seconds_force = 0, seconds_neighbors = 0, seconds_integrate = 0, seconds_measure = 0;
  std::int64_t neighbor_rebuilds = 0;
  // The p that R and x are normalised by [p]: 1 (imposed: walls, barostat) or, at imposed
  // volume, ⟨σ_yy⟩ over the measured strain (p_ref_measured).
  double p_ref = 1;
  bool p_ref_measured = false;
};

struct RunOutput {
  std::vector<Series> timeseries;   // first entry is "strain" (measured strain since start of measure)
  std::vector<NamedEstimate> summary;
  PdfX pdf;                         // empty edges when not measured
  Profile profile;                  // empty when not measured
  RunInfo info;
  const Series* find(const std::string& name) const {
    for (const auto& s : timeseries) if (s.name == name) return &s;
    return nullptr;
  }
};

// Called by the simulator every few hundred steps and at phase changes, so a front end can
// draw a progress bar. Never called from inside the force loop.
struct Progress {
  std::string phase;      // "prepare", "transient", "measure"
  double strain = 0;      // strain reached in this phase
  double strain_target = 0;
  std::int64_t steps = 0; // steps taken in this phase
  double seconds = 0;     // wall time in this phase
};
using ProgressCallback = std::function<void(const Progress&)>;

}  // namespace gouge::dem
