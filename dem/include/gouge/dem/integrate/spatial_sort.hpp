#pragma once
// Spatial re-sorting: every `every`-th list rebuild (0: never, the default) the free disks are
// permuted into cell order (rows of cells of side ≈ r_cut, row-major), so the disks a pair loop
// touches lie close in memory. Deterministic (a stable counting sort of the state). Wall disks
// keep their indices at the end. RunState::id records the original index; restore() undoes the
// permutation. The per-disk scratch arrays of the step (predicted velocities, surface speeds)
// are permuted with the state, so a re-sort inside a step changes no value.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "gouge/dem/neighbors/verlet_list.hpp"
#include "gouge/dem/state.hpp"

namespace gouge::dem {

class SpatialSort {
 public:
  void set_every(int every) { every_ = every; }
  std::int64_t sorts() const { return sorts_; }
  // Is a re-sort due at the rebuild that follows `rebuilds` earlier ones?
  bool due(std::int64_t rebuilds) const { return every_ > 0 && rebuilds % every_ == 0; }

  // Cell order of the free disks; `scratch...` are further per-disk arrays permuted alike.
  template <class... Scratch>
  void sort(RunState& s, const ImageGeometry& g, double r_cut, Scratch&... scratch) {
    const int n = s.n_free;
    if (n < 2) return;
    double y0 = 0, y1 = g.L_y;
    if (!g.periodic_y) {
      const auto [mn, mx] = std::minmax_element(s.y.begin(), s.y.begin() + n);
      y0 = *mn;
      y1 = *mx + 1e-9 * (1.0 + std::abs(*mx));
    }
    const int ncx = std::max(1, static_cast<int>(g.L_x / r_cut));
    const int ncy = std::max(1, static_cast<int>((y1 - y0) / r_cut));
    const double wx = g.L_x / ncx, wy = (y1 - y0) / ncy;
    key_.resize(static_cast<std::size_t>(n));
    count_.assign(static_cast<std::size_t>(ncx) * ncy + 1, 0);
    for (int a = 0; a < n; ++a) {
      const int cx = std::clamp(static_cast<int>(s.x[a] / wx), 0, ncx - 1);
      const int cy = std::clamp(static_cast<int>((s.y[a] - y0) / wy), 0, ncy - 1);
      key_[a] = cy * ncx + cx;
      ++count_[static_cast<std::size_t>(key_[a]) + 1];
    }
    for (std::size_t c = 1; c < count_.size(); ++c) count_[c] += count_[c - 1];
    std::vector<int> order(static_cast<std::size_t>(s.n_total()));
    for (int a = 0; a < n; ++a) order[static_cast<std::size_t>(count_[key_[a]]++)] = a;
    for (int a = n; a < s.n_total(); ++a) order[a] = a;
    permute(s, order, scratch...);
    ++sorts_;
  }

  // Puts every disk back at its original index (RunState::id), with the pair list and its
  // springs re-indexed: the state then means what it would without re-sorting.
  template <class... Scratch>
  void restore(RunState& s, Scratch&... scratch) {
    if (s.id.empty()) return;
    std::vector<int> order(static_cast<std::size_t>(s.n_total()));
    for (int a = 0; a < s.n_total(); ++a) order[static_cast<std::size_t>(s.id[a])] = a;
    permute(s, order, scratch...);
    s.id.clear();  // identity again
  }

  // Disk order[k] moves to index k; the pair list (with ξ) is re-indexed and re-sorted by
  // (i, j), so the next build carries the springs as usual.
  template <class... Scratch>
  void permute(RunState& s, const std::vector<int>& order, Scratch&... scratch) {
    const int N = s.n_total();
    if (s.id.empty()) {
      s.id.resize(static_cast<std::size_t>(N));
      for (int a = 0; a < N; ++a) s.id[a] = a;
    }
    auto apply = [&](auto& v) {
      if (v.size() != static_cast<std::size_t>(N)) return;
      using T = typename std::decay_t<decltype(v)>::value_type;
      auto& tmp = [&]() -> std::vector<T>& {
        if constexpr (std::is_same_v<T, int>) return perm_int_; else return perm_tmp_;
      }();
      tmp.resize(v.size());
      for (int k = 0; k < N; ++k) tmp[k] = v[order[k]];
      v.swap(tmp);
    };
    apply(s.x); apply(s.y); apply(s.vx); apply(s.vy); apply(s.omega);
    apply(s.fx); apply(s.fy); apply(s.torque); apply(s.radius); apply(s.mass);
    apply(s.inv_mass); apply(s.inv_inertia); apply(s.fx_ext); apply(s.fy_ext);
    apply(s.disp_x); apply(s.disp_y);
    (apply(scratch), ...);
    apply(s.id);
    // re-index the pairs: inv[old] = new
    std::vector<int>& inv = perm_inv_;
    inv.resize(static_cast<std::size_t>(N));
    for (int k = 0; k < N; ++k) inv[order[k]] = k;
    VerletList& L = s.pairs;
    const std::size_t np = L.size();
    const bool fr = L.xi.size() == np;
    struct Old { int i, j; signed char img; double eta, xi; };
    std::vector<Old> tmp(np);
    for (std::size_t k = 0; k < np; ++k) {
      int a = inv[L.i[k]], b = inv[L.j[k]];
      signed char img = L.image[k];
      if (a > b) { std::swap(a, b); img = static_cast<signed char>(-img); }
      tmp[k] = {a, b, img, L.eta_n.empty() ? 0.0 : L.eta_n[k], fr ? L.xi[k] : 0.0};
    }
    std::sort(tmp.begin(), tmp.end(), [](const Old& p, const Old& q) { return p.i != q.i ? p.i < q.i : p.j < q.j; });
    L.first.assign(static_cast<std::size_t>(N) + 1, 0);
    for (std::size_t k = 0; k < np; ++k) {
      L.i[k] = tmp[k].i;
      L.j[k] = tmp[k].j;
      L.image[k] = tmp[k].img;
      if (!L.eta_n.empty()) L.eta_n[k] = tmp[k].eta;
      if (fr) L.xi[k] = tmp[k].xi;
      ++L.first[static_cast<std::size_t>(tmp[k].i) + 1];
    }
    for (int a = 0; a < N; ++a) L.first[a + 1] += L.first[a];
  }

 private:
  int every_ = 0;  // re-sort every this many rebuilds (0: never)
  std::int64_t sorts_ = 0;
  std::vector<int> key_, count_, perm_int_, perm_inv_;
  std::vector<double> perm_tmp_;
};

}  // namespace gouge::dem
