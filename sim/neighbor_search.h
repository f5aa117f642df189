#pragma once
// Neighbour search for particles that each carry their own support radius.
//
// Two particles i, j are neighbours iff |x_i - x_j| < max(h_i, h_j) (Li et al.
// 2023, "Symmetrical forces"): the relation is symmetric, so pair forces built
// on it are equal and opposite. The paper calls grid search "not applicable" to
// variable h; it is: particles are counting-sorted into a uniform grid whose
// cell edge is half the largest support in the set, and each row of cells
// along x is one contiguous run of the sorted positions. A query of radius r
// reaches max(r, h_near) + margin, h_near the largest h of the points close
// enough to reach its cell (a per-cell maximum, dilated once per build), so
// one particle with a large h widens only the queries near it (issue 14),
// not every query of the set.
//
// Lists are stored as CSR (offsets + indices), built in one parallel pass with
// per-thread buffers; the order is deterministic for a fixed thread count.

#include <algorithm>
#include <vector>

#include "sim/types.h"

namespace vslsph {

/// Compressed neighbour lists: the neighbours of i are index[offset[i] .. offset[i+1]).
struct NeighborLists {
  std::vector<Index> offset{0};
  std::vector<Index> index;

  std::size_t size() const { return offset.size() - 1; }
  Index count(std::size_t i) const { return offset[i + 1] - offset[i]; }
  const Index* begin(std::size_t i) const { return index.data() + offset[i]; }
  const Index* end(std::size_t i) const { return index.data() + offset[i + 1]; }
  std::size_t total() const { return index.size(); }
};

/// Points counting-sorted into a dense uniform grid over their bounding box.
/// Keeps sorted copies of the positions and radii so queries stream memory.
template <int D>
class CellGrid {
 public:
  /// Sorts x into cells of edge max(min_cell_size, max h / 2). Throws
  /// std::runtime_error if a position is not finite.
  void build(const VecArray<D>& x, const std::vector<Real>& h, Real min_cell_size = 0);

  std::size_t size() const { return sorted_.size(); }
  Real cell_size() const { return cell_size_; }
  Real max_radius() const { return max_h_; }
  /// sorted()[k] is the particle stored at sorted position k.
  const std::vector<Index>& sorted() const { return sorted_; }

  /// Calls visit(j, x - x_j, |x - x_j|^2) for every point j with
  /// |x - x_j| < max(r, h_j) + margin.
  template <typename Visit>
  void for_each_near(const Vec<D>& x, Real r, Visit&& visit, Real margin = 0) const;

 private:
  Vec<D> origin_ = Vec<D>::Zero();
  Real cell_size_ = 1;
  Real max_h_ = 0;
  Eigen::Matrix<long, D, 1> dims_ = Eigen::Matrix<long, D, 1>::Ones();
  std::vector<Index> cell_start_;  // dense, size cells + 1
  /// Per cell c, the largest h of any point within near_reach_cells_ cells of
  /// c along every axis (m): every point that can reach a query point in c
  /// with a margin up to near_margin_.
  std::vector<Real> near_max_h_;
  std::vector<Real> dilate_scratch_;
  Real near_margin_ = 0;  ///< m
  std::vector<Index> fill_;        // scratch of build
  std::vector<Index> sorted_;
  std::vector<Index> cell_of_;     // scratch
  VecArray<D> xs_;                 // positions in sorted order
  std::vector<Real> hs_;           // radii in sorted order
};

/// Owns the grids and buffers reused from step to step.
template <int D>
class NeighborSearch {
 public:
  /// Neighbours of each point a in the set of points b: |x_a - x_b| < max(h_a, h_b).
  /// With `same_set`, a point is not its own neighbour.
  /// With margin > 0 the lists are candidates: |x_a - x_b| < max(h_a, h_b) + margin.
  void find(const VecArray<D>& xa, const std::vector<Real>& ha, const CellGrid<D>& grid_b,
            bool same_set, NeighborLists* out, Real margin = 0);

  /// find with the margin into `candidates` and, in the same pass, the exact
  /// lists (margin 0) into `exact`: the entries and order of find followed by
  /// filter, in one pass over the grid. hb: the radii of the points of grid_b.
  void find_with_exact(const VecArray<D>& xa, const std::vector<Real>& ha, const CellGrid<D>& grid_b,
                       const std::vector<Real>& hb, bool same_set, Real margin, NeighborLists* candidates,
                       NeighborLists* exact);

  /// Keeps the entries of `candidates` (points a against points b) with
  /// |x_a - x_b| < max(h_a, h_b), in their order.
  void filter(const NeighborLists& candidates, const VecArray<D>& xa, const std::vector<Real>& ha,
              const VecArray<D>& xb, const std::vector<Real>& hb, NeighborLists* out);

 private:
  std::vector<std::vector<Index>> thread_buffers_;
};

/// Brute-force O(N M) reference of NeighborSearch::find, for tests.
template <int D>
void find_neighbors_brute_force(const VecArray<D>& xa, const std::vector<Real>& ha, const VecArray<D>& xb,
                                const std::vector<Real>& hb, bool same_set, NeighborLists* out);

// ---------------------------------------------------------------------------

template <int D>
template <typename Visit>
void CellGrid<D>::for_each_near(const Vec<D>& x, Real r, Visit&& visit, Real margin) const {
  if (sorted_.empty()) return;
  // The largest h that can reach x: that of the cells around x's cell (see
  // near_max_h_), or of the whole set if x lies outside the grid or the margin
  // exceeds the one near_max_h_ was dilated for.
  Real h_near = max_h_;
  if (margin <= near_margin_) {
    std::size_t c = 0;
    bool inside = true;
    for (int d = D - 1; d >= 0; --d) {
      const Real k = (x[d] - origin_[d]) / cell_size_;
      inside = inside && k >= 0 && k < Real(dims_[d]);
      c = c * std::size_t(dims_[d]) + (inside ? std::size_t(k) : 0);
    }
    if (inside) h_near = near_max_h_[c];
  }
  const Real reach = (r > h_near ? r : h_near) + margin;
  Eigen::Matrix<long, D, 1> lo, hi;
  for (int d = 0; d < D; ++d) {
    const Real a = (x[d] - reach - origin_[d]) / cell_size_;
    const Real b = (x[d] + reach - origin_[d]) / cell_size_;
    if (b < 0 || a >= Real(dims_[d])) return;  // query entirely outside the grid
    lo[d] = a < 0 ? 0 : long(a);
    hi[d] = b >= Real(dims_[d]) ? dims_[d] - 1 : long(b);
  }
  auto scan_row = [&](long row_base) {
    const Index kb = cell_start_[row_base + lo[0]];
    const Index ke = cell_start_[row_base + hi[0] + 1];
    for (Index k = kb; k < ke; ++k) {
      const Vec<D> dx = x - xs_[k];
      const Real d2 = dx.squaredNorm();
      const Real reach_k = std::max(r, hs_[k]) + margin;
      if (d2 < reach_k * reach_k) visit(sorted_[k], dx, d2);
    }
  };
  if constexpr (D == 2) {
    for (long cy = lo[1]; cy <= hi[1]; ++cy) scan_row(cy * dims_[0]);
  } else {
    for (long cz = lo[2]; cz <= hi[2]; ++cz)
      for (long cy = lo[1]; cy <= hi[1]; ++cy) scan_row((cz * dims_[1] + cy) * dims_[0]);
  }
}

}  // namespace vslsph
