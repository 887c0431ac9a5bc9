#pragma once
// Half Verlet list (i < j) built from a cell list, with the contact history stored with the
// pairs and carried over when the list is rebuilt (matched by (i, j); a pair can have only one
// image because the box is required to be wider than two cut-offs).
// A pair is listed when |r_i − r_j'| < r_i + r_j + skin, r_j' the periodic or Lees–Edwards
// image of j; it stays valid until twice the largest non-affine displacement plus the bound
// on affine changes exceeds the skin (displacement criterion, see RunState::affine_budget).
// Build cost O(N): cells of side ≥ 2 r_max + skin, a 3×3 stencil, and for rows across the
// Lees–Edwards boundary the 4 cells the shifted images can fall into. Boxes too small for
// distinct stencil cells fall back to the O(N²) all-pairs search (same result).
#include <cmath>
#include <cstdint>
#include <vector>

namespace gouge::dem {

// Geometry of the periodic images at the time of a build.
struct ImageGeometry {
  double L_x = 0;          // periodic in x
  double L_y = 0;          // periodic in y when periodic_y (Lees–Edwards)
  double le_offset = 0;    // x shift of the image at y + L_y
  bool periodic_y = false;
};

struct VerletList {
  std::vector<int> i, j;              // i < j
  std::vector<signed char> image;     // j's image: y_j + image·L_y, x_j + image·le_offset
  std::vector<double> eta_n;          // normal damping of the pair [sqrt(ρ p) D̄]
  std::vector<double> xi;             // tangential spring along t = ẑ × n [D̄] (empty if frictionless)
  std::vector<std::int32_t> first;    // CSR: pairs of particle a are [first[a], first[a+1])
  std::size_t size() const { return i.size(); }
};

// Branch vector d = r_i − r_j′ of listed pair k (j′ the listed image of j, nearest copy in x),
// outside the force loop (guards, diagnostics, tests).
struct Branch {
  double dx, dy;
};
inline Branch branch_vector(const VerletList& list, std::size_t k, const std::vector<double>& x,
                            const std::vector<double>& y, const ImageGeometry& g) {
  const int i = list.i[k], j = list.j[k];
  const double sg = list.image[k];
  double dx = x[i] - x[j] - sg * g.le_offset;
  dx -= g.L_x * std::nearbyint(dx / g.L_x);
  return {dx, y[i] - y[j] - sg * g.L_y};
}

struct BuildOptions {
  double skin = 0.3;                  // [D̄]
  bool carry_history = true;          // keep ξ of pairs that persist
  bool frictional = true;             // allocate ξ
  int n_free = 0;                     // pairs with both indices ≥ n_free (wall–wall) are skipped
};

// Rebuilds `list` for positions x, y (which must be wrapped into the primary box, except y
// in walls mode). η_n per pair from eta_of(i, j) — a callable — so the list does not know
// masses. Deterministic: pairs sorted by (i, j).
template <class EtaOf>
void build_verlet_list(VerletList& list, const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& radius, const ImageGeometry& g, const BuildOptions& opt,
                       EtaOf&& eta_of);

// The candidate pairs (i < j, image) of a build, before history is attached (also used by tests).
struct Candidate {
  int i, j;
  signed char image;
};
void find_candidates(std::vector<Candidate>& out, const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& radius, const ImageGeometry& g, double skin, int n_free);

// find_candidates in two halves, so that threads can share the second: the cell list of the
// positions (serial, O(N)), then the candidates of disks i ∈ [i0, i1) in (i, j) order — the
// ranges of consecutive calls concatenate to find_candidates' output.
struct CellGrid {
  bool brute_force = false;  // box too small for distinct stencil cells: all pairs
  int ncx = 0, ncy = 0;
  double w = 0;              // cell width in x (the LE shift of a row is counted in cells)
  std::vector<int> cell_of, start, members;
};
void build_cells(CellGrid& grid, const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& radius, const ImageGeometry& g, double skin);
void candidates_of_rows(std::vector<Candidate>& out, const CellGrid& grid, const std::vector<double>& x,
                        const std::vector<double>& y, const std::vector<double>& radius, const ImageGeometry& g,
                        double skin, int n_free, int i0, int i1);

// Rebuilds `list` from the candidates of a build: η_n per pair, ξ carried over from the old list.
template <class EtaOf>
void attach_history(VerletList& list, const std::vector<Candidate>& cand, int n, const BuildOptions& opt,
                    EtaOf&& eta_of);

template <class EtaOf>
void build_verlet_list(VerletList& list, const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& radius, const ImageGeometry& g, const BuildOptions& opt,
                       EtaOf&& eta_of) {
  thread_local std::vector<Candidate> cand;
  find_candidates(cand, x, y, radius, g, opt.skin, opt.n_free);
  attach_history(list, cand, static_cast<int>(x.size()), opt, eta_of);
}

template <class EtaOf>
void attach_history(VerletList& list, const std::vector<Candidate>& cand, int n, const BuildOptions& opt,
                    EtaOf&& eta_of) {
  thread_local VerletList out;  // the previous list's buffers, reused (no allocation in steady state)
  out.i.clear();
  out.j.clear();
  out.image.clear();
  out.eta_n.clear();
  out.xi.clear();
  out.first.assign(static_cast<std::size_t>(n) + 1, 0);
  const bool have_old = opt.carry_history && opt.frictional && list.first.size() == static_cast<std::size_t>(n) + 1 &&
                        list.xi.size() == list.i.size();
  // Both the old list and the candidates are sorted by (i, j): the springs are carried by one
  // merge pass over the two, no search.
  const std::size_t n_old = have_old ? list.size() : 0;
  std::size_t o = 0;
  for (const Candidate& c : cand) {
    out.i.push_back(c.i);
    out.j.push_back(c.j);
    out.image.push_back(c.image);
    out.eta_n.push_back(eta_of(c.i, c.j));
    if (opt.frictional) {
      double xi = 0;
      while (o < n_old && (list.i[o] < c.i || (list.i[o] == c.i && list.j[o] < c.j))) ++o;
      if (o < n_old && list.i[o] == c.i && list.j[o] == c.j) xi = list.xi[o];
      out.xi.push_back(xi);
    }
    ++out.first[c.i + 1];
  }
  for (int a = 0; a < n; ++a) out.first[a + 1] += out.first[a];
  std::swap(list, out);
}

}  // namespace gouge::dem
