#pragma once
// The stress schedule's time series and its flow events (drive.mode = "stress-walls",
// boundary/stress_walls.hpp): at each sample the schedule phase, the applied friction μ_app,
// the inertial number I = V_x/H (mean over the interval since the last sample, from the top
// wall's travel; and at the sample step), the wall stresses and their ratio μ_wall (means over
// the interval's steps: what the grains resist with; in steady flow μ_wall = μ_app), and H.
// The summary: μ_start, μ_stop and Δμ = μ_start − μ_stop (observe/flow_events.hpp) of the last
// cycle when detected, and the /flow_events table (every cycle's events, each cycle's samples
// searched on their own). Units: μ dimensionless, σ [p], H [D̄], time [D̄ sqrt(ρ/p)].
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "gouge/dem/observe/flow_events.hpp"
#include "gouge/dem/observe/observer.hpp"

namespace gouge::dem {

class StressSchedule final : public Observer {
 public:
  // I_threshold, persist: the detection (flow_events.hpp); I_max: the runaway guard (a sample of
  // the ramp up or the hold with V_x/H beyond it ended that phase).
  StressSchedule(double I_threshold, int persist, double I_max)
      : I_threshold_(I_threshold), persist_(persist), I_max_(I_max) {
    cycle_ = series_.add("stress_cycle", "1", "up-hold-down cycle of the sample, from 0");
    phase_ = series_.add("stress_phase", "1", "schedule phase of the sample: 0 ramp up, 1 hold, 2 ramp down");
    mu_app_ = series_.add("mu_app", "1", "applied friction: the imposed x force on the top wall over p L_x");
    I_ = series_.add("I", "1", "inertial number V_x/H, mean over the interval since the last sample (top wall's travel)");
    I_now_ = series_.add("I_now", "1", "V_x/H at the sample step");
    xy_ = series_.add("sigma_xy_wall", "p", "xy stress from the forces of the disks on the walls, mean over the interval");
    yy_ = series_.add("sigma_yy_wall", "p", "yy stress from the forces of the disks on the walls, mean over the interval");
    mu_wall_ = series_.add("mu_wall", "1", "sigma_xy_wall/sigma_yy_wall of the interval means (measured friction)");
    H_ = series_.add("H", "D", "H, the gap between the walls' disk centres");
  }
  const char* name() const override { return "stress_schedule"; }
  void sample(const Sample& x) override {
    if (!x.stress) throw std::logic_error("StressSchedule: a sample without the stress drive's reading");
    const StressReading& r = *x.stress;
    series_.push(cycle_, r.cycle);
    series_.push(phase_, r.phase);
    series_.push(mu_app_, r.mu_app);
    series_.push(I_, r.I);
    series_.push(I_now_, r.I_now);
    series_.push(xy_, r.sigma_xy_wall);
    series_.push(yy_, r.sigma_yy_wall);
    series_.push(mu_wall_, r.sigma_xy_wall / r.sigma_yy_wall);
    series_.push(H_, x.region.height);
  }
  void serialize(Archive& ar) override { series_.serialize(ar); }
  void summarise(const SummaryContext&, RunOutput& out) const override;

 private:
  SeriesSet series_;
  std::size_t cycle_ = 0, phase_ = 0, mu_app_ = 0, I_ = 0, I_now_ = 0, xy_ = 0, yy_ = 0, mu_wall_ = 0, H_ = 0;
  double I_threshold_;
  int persist_;
  double I_max_;
  // the times of the samples come from StrainClock's series "time" (registered before this)
};

inline void StressSchedule::summarise(const SummaryContext&, RunOutput& out) const {
  for (const Series& s : series_.all()) out.timeseries.push_back(s);
  const Series* t = out.find("time");
  if (!t) throw std::logic_error("StressSchedule: register StrainClock first");
  const std::vector<double>& cyc = series_.values(cycle_);
  const std::vector<double>& I = series_.values(I_);
  const std::vector<double>& mu = series_.values(mu_app_);
  auto exact = [&](double v) {
    Estimate est;
    est.mean = est.half1 = est.half2 = v;
    est.samples = 1;
    return est;
  };
  Table tb;
  tb.name = "flow_events";
  std::vector<std::int64_t> kind, cycle, sample, bursts;
  std::vector<double> time, mu_ev, I_ev;
  auto add = [&](int k, int c, std::size_t i) {
    kind.push_back(k);
    cycle.push_back(c);
    sample.push_back(static_cast<std::int64_t>(i));
    time.push_back(t->values[i]);
    mu_ev.push_back(mu[i]);
    I_ev.push_back(I[i]);
  };
  FlowEvents last;
  std::int64_t runaways = 0;
  for (std::size_t b = 0; b < cyc.size();) {  // each cycle's samples [b, e)
    std::size_t e = b, down = 0;
    bool runaway = false, seen_down = false;
    while (e < cyc.size() && cyc[e] == cyc[b]) {
      const double ph = series_.values(phase_)[e];
      if (ph < 2 && series_.values(I_now_)[e] > I_max_) runaway = true;
      if (ph == 2 && !seen_down) { seen_down = true; down = e - b; }
      ++e;
    }
    if (!seen_down) down = e - b;
    const auto span = [&](const std::vector<double>& v) { return std::span<const double>(v.data() + b, e - b); };
    FlowEvents ev = detect_flow_events(span(I), span(mu), span(t->values), I_threshold_,
                                       static_cast<std::size_t>(persist_), down);
    bursts.push_back(static_cast<std::int64_t>(ev.bursts));
    const int c = static_cast<int>(cyc[b]);
    if (ev.started) add(0, c, b + ev.start);
    if (ev.stopped) add(1, c, b + ev.stop);
    runaways += runaway ? 1 : 0;
    last = ev;
    b = e;
  }
  if (last.started) out.summary.push_back({"mu_start", "1", exact(last.mu_start)});
  if (last.stopped) out.summary.push_back({"mu_stop", "1", exact(last.mu_stop)});
  if (last.started && last.stopped) out.summary.push_back({"delta_mu", "1", exact(last.mu_start - last.mu_stop)});
  double mu_top = 0;
  for (double m : mu) mu_top = std::max(mu_top, m);
  out.summary.push_back({"mu_app_max", "1", exact(mu_top)});

  tb.reals = {{"time", time}, {"mu_app", mu_ev}, {"I", I_ev}};
  tb.integers = {{"kind", kind}, {"cycle", cycle}, {"sample", sample}, {"bursts", bursts}};
  tb.integer_attributes = {{"started", last.started ? 1 : 0},
                           {"stopped", last.stopped ? 1 : 0},
                           {"runaway_cycles", runaways},
                           {"persist", persist_}};
  tb.text_attributes = {{"kind", "0 start (the run of samples with I above stress.I_threshold, at least "
                                 "stress.persist long, that lasts to the top of the ramp up), 1 stop (I below it "
                                 "for stress.persist samples, in the ramp down after the start); bursts: per cycle, "
                                 "the runs above the threshold before the start that stopped again; started, "
                                 "stopped: in the last cycle"}};
  out.tables.push_back(std::move(tb));
}

}  // namespace gouge::dem
