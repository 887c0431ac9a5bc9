#include "gouge/theory/flow_curve.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "checks.hpp"

namespace gouge::theory {

void FlowCurveOptions::validate() const {
  check::positive("I0", I0);
  check::positive("I_min", I_min);
  check::positive("I_max", I_max);
  if (!(I_min < I_max)) throw ConfigError("I_min", I_min, fmt::format("< I_max = {:g}", I_max));
  if (n_scan < 8 || n_scan > 100000) throw ConfigError("n_scan", static_cast<double>(n_scan), "[8, 100000]");
}

const char* regime_name(FlowRegime r) {
  switch (r) {
    case FlowRegime::monotonic: return "monotonic";
    case FlowRegime::weakening: return "weakening";
    case FlowRegime::creep: return "creep";
  }
  return "?";
}

namespace {

constexpr double ln10 = 2.302585092994046;
constexpr double ln_I_floor = -30 * ln10;  // widest scan: 1e-30 … 1
constexpr double ln_I_ceiling = 0.0;       // I = 1: Eq. 2 is not meant beyond the collisional regime

int sign(double x) { return (x > 0) - (x < 0); }

}  // namespace

FlowCurveFeatures analyze_flow_curve(const FrictionLaw& law, const FlowCurveOptions& opts) {
  opts.validate();
  FlowCurveFeatures f;
  const std::string where = fmt::format("flow curve (Delta={:.6g})", law.Delta());
  // μ(I), flagging g < 0 wherever the analysis looks (FlowCurveFeatures::g_negative).
  auto mu_at = [&](double I) {
    const FrictionPoint p = law.evaluate(I);
    if (!p.converged)
      throw NumericalError(fmt::format("{}: chi did not converge at I={:.17g} (residual {:.3g})", where, I, p.residual));
    if (p.g < 0 && (!f.g_negative || I < f.I_g_negative)) {
      f.g_negative = true;
      f.I_g_negative = I;
    }
    return p.mu;
  };
  auto mu_ln = [&](double x) { return mu_at(std::exp(x)); };
  f.mu_static = mu_at(0.0);
  f.mu_I0 = mu_at(opts.I0);

  // The scan: a log grid, widened by decades at an end where μ's trend says an extremum
  // lies beyond it. Left: μ(I) → μ(0⁺) as I → 0, so the edge's slope must point away from
  // μ(0⁺) (a curve above μ(0⁺) falling leftwards, or below it rising leftwards, has an
  // extremum further left). Right: μ must rise at the end (c₁ I wins).
  const int n = opts.n_scan;
  std::vector<double> lnI(n), mu(n);
  const double l0 = std::log(opts.I_min), l1 = std::log(opts.I_max);
  for (int k = 0; k < n; ++k) {
    lnI[k] = l0 + (l1 - l0) * k / (n - 1);
    mu[k] = mu_ln(lnI[k]);
  }
  while (lnI.front() - ln10 >= ln_I_floor && sign(mu[1] - mu[0]) != 0 &&
         sign(mu[1] - mu[0]) == -sign(mu[0] - f.mu_static)) {
    lnI.insert(lnI.begin(), lnI.front() - ln10);
    mu.insert(mu.begin(), mu_ln(lnI.front()));
  }
  while (mu.back() < mu[mu.size() - 2]) {
    if (lnI.back() + ln10 > ln_I_ceiling)
      throw NumericalError(fmt::format("{}: mu(I) still decreases at I = {:.3g}: velocity weakening throughout, no minimum up to I = 1", where,
                                       std::exp(lnI.back())));
    lnI.push_back(lnI.back() + ln10);
    mu.push_back(mu_ln(lnI.back()));
  }

  // Every sign change of the slope, refined by Brent in ln I on the neighbouring cells.
  const SolverOptions& so = law.solver_options();
  for (std::size_t k = 1; k + 1 < mu.size(); ++k) {
    const bool is_max = mu[k] > mu[k - 1] && mu[k] >= mu[k + 1];
    const bool is_min = mu[k] < mu[k - 1] && mu[k] <= mu[k + 1];
    if (!is_max && !is_min) continue;
    Extremum e;
    e.kind = is_max ? ExtremumKind::maximum : ExtremumKind::minimum;
    double x = lnI[k];
    // Brent needs the guess strictly inside; a flat cell (equal neighbour) keeps the grid point.
    if (mu[k] != mu[k + 1]) {
      const double s = is_max ? -1.0 : 1.0;
      auto F = [&](double y) { return s * mu_ln(y); };
      const RootResult m = find_minimum(F, lnI[k - 1], lnI[k], lnI[k + 1], so,
                                        where + (is_max ? ": a maximum of mu(I)" : ": a minimum of mu(I)"));
      if (!m.converged) throw NumericalError(where + ": an extremum of mu(I) did not converge");
      x = m.value;
      e.iterations = m.iterations;
    }
    e.I = std::exp(x);
    e.mu = mu_at(e.I);
    f.iterations += e.iterations;
    f.extrema.push_back(e);
  }

  // Regime from the first extrema (the right-edge widening guarantees a minimum after any maximum).
  if (!f.extrema.empty()) {
    const Extremum& first = f.extrema.front();
    if (first.kind == ExtremumKind::minimum) {
      f.regime = FlowRegime::weakening;
      f.I_star = first.I;
      f.mu_star = first.mu;
    } else {
      if (f.extrema.size() < 2)
        throw NumericalError(where + ": a maximum of mu(I) without a minimum after it");
      f.regime = FlowRegime::creep;
      f.has_creep_maximum = true;
      f.I_barrier = first.I;
      f.mu_barrier = first.mu;
      f.I_star = f.extrema[1].I;
      f.mu_star = f.extrema[1].mu;
    }
    f.has_minimum = true;
  }

  f.mu_start = f.has_creep_maximum ? std::max(f.mu_barrier, f.mu_static) : f.mu_static;
  f.mu_stop = f.has_minimum ? std::min(f.mu_star, f.mu_start) : f.mu_static;
  f.mu_rest = std::min(f.mu_stop, f.mu_static);
  f.hysteresis_width = f.mu_start - f.mu_stop;
  f.drops_to_creep = f.has_creep_maximum && f.mu_star > f.mu_static;
  f.Delta_mu_hyst_defined = f.has_minimum && opts.I0 < f.I_star;
  if (f.Delta_mu_hyst_defined) f.Delta_mu_hyst = f.mu_I0 - f.mu_star;

  if (f.has_minimum) {
    // Where the jump up lands: μ(I_start) = μ_start on the fast branch, I_start > I*.
    double hi = std::max(std::log(f.I_star), lnI.back());
    while (mu_ln(hi) <= f.mu_start && hi + ln10 <= ln_I_ceiling) hi += ln10;
    if (mu_ln(hi) > f.mu_start) {
      auto F = [&](double x) { return mu_ln(x) - f.mu_start; };
      const RootResult r = find_root(F, std::log(f.I_star), hi, so, where + ": I_start");
      if (!r.converged) throw NumericalError(where + ": I_start did not converge");
      f.has_start_jump = true;
      f.I_start = std::exp(r.value);
      f.iterations += r.iterations;
    }
  }
  if (f.drops_to_creep) {
    // Where the drop lands on the creep branch: μ(I_drop) = μ(I*), I_drop < I_barrier.
    double lo = std::min(lnI.front(), std::log(f.I_barrier));
    while (mu_ln(lo) >= f.mu_star && lo - ln10 >= ln_I_floor) lo -= ln10;
    if (!(mu_ln(lo) < f.mu_star)) throw NumericalError(where + ": I_drop: creep branch not bracketed");
    auto F = [&](double x) { return mu_ln(x) - f.mu_star; };
    const RootResult r = find_root(F, lo, std::log(f.I_barrier), so, where + ": I_drop");
    if (!r.converged) throw NumericalError(where + ": I_drop did not converge");
    f.I_drop = std::exp(r.value);
    f.iterations += r.iterations;
  }
  return f;
}

}  // namespace gouge::theory
