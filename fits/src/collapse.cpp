// Data collapse by the pairwise interpolation measure; see collapse.hpp.
#include "gouge/fits/collapse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <gsl/gsl_statistics_double.h>

#include "gouge/support/error.hpp"
#include "gsl_util.hpp"

namespace gouge::fits {

namespace {

// A curve in logs, sorted by (ln x, ln b), duplicates (equal x and scale) merged by their
// inverse-variance mean. `ls` is the point's ln b (the curve's scale unless per-point scales
// are given).
struct LogCurve {
  std::vector<double> lx, ls, ly, var;  // var of ln y
};

LogCurve to_log(const Curve& c) {
  struct P { double lx, ls, ly, v; };
  std::vector<P> pts;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const double b = c.scales.empty() ? c.scale : c.scales[i];
    const double rel = c.points.sigma[i] / c.points.y[i];
    pts.push_back({std::log(c.points.x[i]), std::log(b), std::log(c.points.y[i]), rel * rel});
  }
  std::stable_sort(pts.begin(), pts.end(), [](const P& a, const P& b) { return a.lx < b.lx || (a.lx == b.lx && a.ls < b.ls); });
  LogCurve l;
  for (const P& p : pts) {
    if (!l.lx.empty() && l.lx.back() == p.lx && l.ls.back() == p.ls) {
      const double w1 = 1 / l.var.back(), w2 = 1 / p.v;
      l.ly.back() = (l.ly.back() * w1 + p.ly * w2) / (w1 + w2);
      l.var.back() = 1 / (w1 + w2);
    } else {
      l.lx.push_back(p.lx); l.ls.push_back(p.ls); l.ly.push_back(p.ly); l.var.push_back(p.v);
    }
  }
  return l;
}

// The curve at one λ: u = ln x − λ ln b, sorted by u; points closer than 1e-12 in u (possible
// only with per-point scales) merged, so the interpolation nodes stay distinct.
struct Shifted {
  std::vector<double> u, ly, var;
};

Shifted shift(const LogCurve& c, double lambda) {
  std::vector<std::size_t> idx(c.lx.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  auto u_of = [&](std::size_t i) { return c.lx[i] - lambda * c.ls[i]; };
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return u_of(a) < u_of(b); });
  Shifted s;
  for (std::size_t i : idx) {
    const double u = u_of(i);
    if (!s.u.empty() && u - s.u.back() < 1e-12) {
      const double w1 = 1 / s.var.back(), w2 = 1 / c.var[i];
      s.ly.back() = (s.ly.back() * w1 + c.ly[i] * w2) / (w1 + w2);
      s.var.back() = 1 / (w1 + w2);
    } else {
      s.u.push_back(u); s.ly.push_back(c.ly[i]); s.var.push_back(c.var[i]);
    }
  }
  return s;
}

double quality_log(const std::vector<LogCurve>& curves, double lambda, std::size_t min_overlaps, std::size_t* count) {
  std::vector<Shifted> cs;
  cs.reserve(curves.size());
  for (const auto& c : curves) cs.push_back(shift(c, lambda));
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t c = 0; c < cs.size(); ++c) {
    for (std::size_t k = 0; k < cs.size(); ++k) {
      if (k == c || cs[k].u.size() < 2) continue;
      const auto& K = cs[k];
      const double lo = K.u.front(), hi = K.u.back();
      for (std::size_t i = 0; i < cs[c].u.size(); ++i) {
        const double v0 = cs[c].u[i];
        if (v0 < lo || v0 > hi) continue;
        // segment j with K.u[j] ≤ u ≤ K.u[j+1]
        auto it = std::upper_bound(K.u.begin(), K.u.end(), v0);
        std::size_t j = static_cast<std::size_t>(it - K.u.begin());
        j = j == 0 ? 0 : j - 1;
        if (j + 1 >= K.u.size()) j = K.u.size() - 2;
        // quadratic (3-point Lagrange) interpolation: the segment's two points and the nearer
        // outer neighbour; linear when the curve has only 2 points. Linear interpolation of a
        // curved master curve biases λ when the errors are small (P(x) with 10^8 counts).
        double y = 0, v = 0;
        if (K.u.size() >= 3) {
          std::size_t a = j, b = j + 1, c3;
          if (j == 0) c3 = j + 2;
          else if (j + 2 >= K.u.size()) c3 = j - 1;
          else c3 = (v0 - K.u[j - 1] < K.u[j + 2] - v0) ? j - 1 : j + 2;
          const std::size_t id[3] = {a, b, c3};
          for (int q = 0; q < 3; ++q) {
            double l = 1;
            for (int r2 = 0; r2 < 3; ++r2)
              if (r2 != q) l *= (v0 - K.u[id[r2]]) / (K.u[id[q]] - K.u[id[r2]]);
            y += l * K.ly[id[q]];
            v += l * l * K.var[id[q]];
          }
        } else {
          const double t = (v0 - K.u[j]) / (K.u[j + 1] - K.u[j]);
          y = (1 - t) * K.ly[j] + t * K.ly[j + 1];
          v = (1 - t) * (1 - t) * K.var[j] + t * t * K.var[j + 1];
        }
        const double r = cs[c].ly[i] - y;
        sum += r * r / (cs[c].var[i] + v);
        ++n;
      }
    }
  }
  if (count) *count = n;
  if (n < min_overlaps || n == 0) return std::numeric_limits<double>::infinity();
  return sum / static_cast<double>(n);
}

struct Minimum { double lambda, quality; std::vector<double> grid, values; };

Minimum minimise(const std::vector<LogCurve>& cs, const CollapseOptions& o, bool keep_scan) {
  Minimum m{0, std::numeric_limits<double>::infinity(), {}, {}};
  const int steps = std::max(2, static_cast<int>(std::ceil((o.lambda_max - o.lambda_min) / o.grid_step)));
  int best = -1;
  std::vector<double> vals(steps + 1);
  for (int i = 0; i <= steps; ++i) {
    const double l = o.lambda_min + (o.lambda_max - o.lambda_min) * i / steps;
    vals[i] = quality_log(cs, l, o.min_overlaps, nullptr);
    if (keep_scan) { m.grid.push_back(l); m.values.push_back(vals[i]); }
    if (std::isfinite(vals[i]) && (best < 0 || vals[i] < vals[best])) best = i;
  }
  if (best < 0) return m;
  // golden-section refinement on the bracketing grid cells
  const double h = (o.lambda_max - o.lambda_min) / steps;
  double a = std::max(o.lambda_min, o.lambda_min + (best - 1) * h);
  double b = std::min(o.lambda_max, o.lambda_min + (best + 1) * h);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = quality_log(cs, x1, o.min_overlaps, nullptr), f2 = quality_log(cs, x2, o.min_overlaps, nullptr);
  for (int it = 0; it < 40 && b - a > 1e-7; ++it) {
    if (f1 < f2) { b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); f1 = quality_log(cs, x1, o.min_overlaps, nullptr); }
    else { a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); f2 = quality_log(cs, x2, o.min_overlaps, nullptr); }
  }
  const double lr = 0.5 * (a + b);
  const double fr = quality_log(cs, lr, o.min_overlaps, nullptr);
  const double l0 = o.lambda_min + best * h;
  if (fr <= vals[best]) { m.lambda = lr; m.quality = fr; } else { m.lambda = l0; m.quality = vals[best]; }
  return m;
}

}  // namespace

double collapse_quality(const std::vector<Curve>& curves, double lambda, std::size_t min_overlaps, std::size_t* overlaps) {
  std::vector<LogCurve> cs;
  for (const auto& c : curves) cs.push_back(to_log(c));
  return quality_log(cs, lambda, min_overlaps, overlaps);
}

CollapseFit fit_collapse(const std::vector<Curve>& curves, const CollapseOptions& o) {
  if (curves.size() < 2)
    throw ConfigError("curves", fmt::format("a collapse needs at least 2 curves (e.g. 2 values of Δ), got {}", curves.size()));
  if (!(o.lambda_min < o.lambda_max)) throw ConfigError("lambda range", fmt::format("[{:g}, {:g}] is empty", o.lambda_min, o.lambda_max));
  if (!(o.grid_step > 0)) throw ConfigError("grid_step", o.grid_step, "> 0");
  std::vector<LogCurve> cs;
  for (const auto& c : curves) {
    validate_points(c.points, "collapse curve " + c.label, true);
    if (c.points.size() < 2) throw ConfigError("collapse curve " + c.label, "needs at least 2 points");
    if (c.scales.empty()) {
      if (!(c.scale > 0) || !std::isfinite(c.scale)) throw ConfigError("collapse curve " + c.label + ": scale", c.scale, "> 0");
    } else {
      if (c.scales.size() != c.points.size())
        throw ConfigError("collapse curve " + c.label + ": scales", fmt::format("{} scales for {} points", c.scales.size(), c.points.size()));
      for (std::size_t i = 0; i < c.scales.size(); ++i)
        if (!(c.scales[i] > 0) || !std::isfinite(c.scales[i]))
          throw ConfigError(fmt::format("collapse curve {}: scales[{}]", c.label, i), c.scales[i], "> 0");
    }
    cs.push_back(to_log(c));
  }
  std::vector<double> distinct_scales;
  for (const auto& c : cs) distinct_scales.insert(distinct_scales.end(), c.ls.begin(), c.ls.end());
  std::sort(distinct_scales.begin(), distinct_scales.end());
  if (std::unique(distinct_scales.begin(), distinct_scales.end()) - distinct_scales.begin() < 2)
    throw ConfigError("curves", "all curves have the same scale: λ is not determined");

  Minimum m = minimise(cs, o, true);
  if (!std::isfinite(m.quality))
    throw ConfigError("curves", fmt::format("no λ in [{:g}, {:g}] gives {} overlapping comparisons between the curves",
                                            o.lambda_min, o.lambda_max, o.min_overlaps));
  CollapseFit f;
  f.lambda = m.lambda;
  f.quality = m.quality;
  quality_log(cs, m.lambda, o.min_overlaps, &f.overlaps);
  f.scan_lambda = m.grid;
  f.scan_quality = m.values;
  if (m.lambda <= o.lambda_min + o.grid_step || m.lambda >= o.lambda_max - o.grid_step)
    f.note = fmt::format("minimum at the edge of the search range [{:g}, {:g}]", o.lambda_min, o.lambda_max);

  // Houdayer–Hartmann width: the connected range around λ̂ where S ≤ S_min + 1.
  {
    const double target = m.quality + 1.0;
    auto scan_to = [&](double dir) -> std::optional<double> {
      double prev = m.lambda;
      for (double l = m.lambda + dir * o.grid_step * 0.2; l >= o.lambda_min && l <= o.lambda_max; l += dir * o.grid_step * 0.2) {
        if (quality_log(cs, l, o.min_overlaps, nullptr) > target) return 0.5 * (prev + l);
        prev = l;
      }
      return std::nullopt;
    };
    auto lo = scan_to(-1), hi = scan_to(+1);
    if (lo && hi) f.hh_interval = Interval{*lo, *hi};
  }

  if (o.bootstrap > 0) {
    auto rng = detail::make_rng(o.seed);
    std::vector<double> ls;
    for (int b = 0; b < o.bootstrap; ++b) {
      std::vector<LogCurve> rs;
      for (const auto& c : curves) {
        Curve rc{c.label, c.scale, {}, {}};
        const std::size_t n = c.points.size();
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t k = gsl_rng_uniform_int(rng.get(), n);
          rc.points.push(c.points.x[k], c.points.y[k], c.points.sigma[k]);
          if (!c.scales.empty()) rc.scales.push_back(c.scales[k]);
        }
        rs.push_back(to_log(rc));
      }
      // resamples: a 5× coarser grid before the golden-section refinement (the resampled
      // minimum lies near λ̂; this keeps the bootstrap affordable for many curves)
      CollapseOptions ob = o;
      ob.grid_step = 5 * o.grid_step;
      const Minimum mb = minimise(rs, ob, false);
      if (std::isfinite(mb.quality)) ls.push_back(mb.lambda);
    }
    std::sort(ls.begin(), ls.end());
    f.bootstrap_used = static_cast<int>(ls.size());
    if (ls.size() >= 20) {
      const double tail = 0.5 * (1.0 - o.confidence);
      f.ci_bootstrap = Interval{gsl_stats_quantile_from_sorted_data(ls.data(), 1, ls.size(), tail),
                                gsl_stats_quantile_from_sorted_data(ls.data(), 1, ls.size(), 1 - tail)};
      f.error_bootstrap = gsl_stats_sd(ls.data(), 1, ls.size());
    } else {
      f.note += (f.note.empty() ? "" : "; ") + fmt::format("only {} bootstrap resamples had overlapping curves", ls.size());
    }
  }
  return f;
}

}  // namespace gouge::fits
