#pragma once
// Neighbour search for particles that each carry their own support radius.
//
// Two particles i, j are neighbours iff |x_i - x_j| < max(h_i, h_j) (Li et al.
// 2023, "Symmetrical forces"): the relation is symmetric, so pair forces built
// on it are equal and opposite. The paper calls grid search "not applicable" to
// variable h; it is: particles are counting-sorted into a uniform grid whose
// cell edge is half the smallest support in the set (at least a quarter of
// the largest), and each row of cells
// along x is one contiguous run of the sorted positions. A query of radius r
// reaches max(r, h_near) + margin, h_near the largest h of the points close
// enough to reach its cell (a per-cell maximum, dilated once per build), so
// one particle with a large h widens only the queries near it (issue 14),
// not every query of the set.
//
// Verlet candidate lists carry a skin per particle (update_neighbors sizes it
// by the particle's own motion): a grid built with skins s lists j for a query
// of radius r and skin s_i when |x - x_j| < max(r, h_j) + s_i + s_j.
//
// Lists are stored as CSR (offsets + indices), built in one parallel pass with
// per-thread buffers; the order is deterministic for a fixed thread count.

#include <algorithm>
#include <array>
#include <type_traits>
#include <vector>

#include "sim/simd.h"  // VSLSPH_GATHER_AVX512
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
  std::size_t heap_bytes() const { return vslsph::heap_bytes(offset) + vslsph::heap_bytes(index); }
};

/// The growing output of one thread's list pass: entries [0, size) of a
/// region. The region is first a slice of the output lists' own storage
/// (start()), sized by a guess from the last build, so that the lists are
/// written in place with no second copy kept (issue 14: the kept per-thread
/// buffers were a quarter of the heap); past the slice's end it moves to the
/// buffer's own vector (spilled), freed after the build. room(extra) makes
/// space for `extra` more entries without writing them, so a scan can store
/// every candidate and advance `size` only past the accepted ones (no branch
/// per candidate, no per-entry capacity check). One cache line each: the
/// threads' buffers sit side by side and `size` changes once per row scanned,
/// so two sharing a line made the cores fight over it (issue 14: on 2 threads
/// the impact frame's search took twice as long in most runs).
struct alignas(64) ListBuffer {
  Index* base = nullptr;        ///< the region: a slice of the lists, or own.data() once spilled
  std::size_t capacity = 0;     ///< entries the region holds
  std::size_t size = 0;
  bool spilled = false;
  std::vector<Index> own;       ///< the region once spilled

  void start(Index* slice, std::size_t slice_capacity) {
    base = slice;
    capacity = slice_capacity;
    size = 0;
    spilled = false;
  }
  Index* room(std::size_t extra) {
    if (size + extra > capacity) spill(size + extra);
    return base + size;
  }
  /// Moves the region into own, with room for at least `needed` entries.
  void spill(std::size_t needed) {
    if (!spilled) own.assign(base, base + size);
    resize_with_slack(own, std::max(needed, 2 * size));
    base = own.data();
    capacity = own.size();
    spilled = true;
  }
};

/// Points counting-sorted into a dense uniform grid over their bounding box.
/// Keeps sorted copies of the positions (one array per axis) and radii so
/// queries stream memory.
template <int D>
class CellGrid {
 public:
  /// Sorts x into cells of edge max(min h / 2, max h / 4, min_cell_size). With `skin`
  /// (m, one per point, each >= 0) every query's reach grows by the skin of
  /// the point tested (see for_each_near). Throws std::runtime_error if a
  /// position is not finite.
  void build(const VecArray<D>& x, const std::vector<Real>& h, Real min_cell_size = 0,
             const std::vector<Real>* skin = nullptr);

  /// Tabulates how many points every box of cells holds (a summed-area table,
  /// 4 bytes per cell corner, (dims + 1)^D of them), so that a query whose box
  /// holds none returns at once instead of scanning its rows. For a grid built
  /// once and queried every build, the walls': most fluid particles have no
  /// wall within reach (issue 14: the wall search was 16 % of a grid search on
  /// the 3D dam break). The next build drops the table.
  void count_boxes();

  std::size_t size() const { return sorted_.size(); }
  Real cell_size() const { return cell_size_; }
  Real max_radius() const { return max_h_; }
  /// sorted()[k] is the particle stored at sorted position k.
  const std::vector<Index>& sorted() const { return sorted_; }
  /// Bytes of the cell table (and the box counts), the sorted copies and the scratch of build.
  std::size_t heap_bytes() const;

  /// Calls visit(j, x - x_j, |x - x_j|^2) for every point j with
  /// |x - x_j| < max(r, h_j) + margin + s_j, s_j the point's skin (0 unless
  /// the grid was built with skins).
  template <typename Visit>
  void for_each_near(const Vec<D>& x, Real r, Visit&& visit, Real margin = 0) const;

  /// Appends to `out` every point j != skip with |x - x_j| < max(r, h_j) + margin + s_j,
  /// in for_each_near's order, and, when `exact` is given, to it those with
  /// |x - x_j| < max(r, h_j): the same entries as for_each_near, with the
  /// same arithmetic, written without a branch per candidate.
  void gather(const Vec<D>& x, Real r, Real margin, Index skip, ListBuffer* out, ListBuffer* exact) const {
    if (ss_.empty())
      gather_rows<false>(x, r, margin, skip, out, exact);
    else
      gather_rows<true>(x, r, margin, skip, out, exact);
  }

 private:
  template <bool kSkins>
  void gather_rows(const Vec<D>& x, Real r, Real margin, Index skip, ListBuffer* out, ListBuffer* exact) const;

  /// out[c] = the largest in[c'] over the cells c' within `reach` cells of c
  /// along one axis (of `dim` cells, `stride` apart in the table); in != out.
  static void dilate_along_axis(const float* in, float* out, std::size_t cells, std::size_t stride,
                                std::size_t dim, std::size_t reach);

  /// The cell box [lo, hi] a query of radius r and margin scans; false if it
  /// misses the grid.
  bool query_box(const Vec<D>& x, Real r, Real margin, Eigen::Matrix<long, D, 1>* lo,
                 Eigen::Matrix<long, D, 1>* hi) const;

  Vec<D> origin_ = Vec<D>::Zero();
  Real cell_size_ = 1;
  Real max_h_ = 0;
  Eigen::Matrix<long, D, 1> dims_ = Eigen::Matrix<long, D, 1>::Ones();
  std::vector<Index> cell_start_;  // dense, size cells + 1
  /// With count_boxes: box_counts_[c'] the points in the cells below c' along
  /// every axis, c' over (dims + 1)^D; empty otherwise.
  std::vector<Index> box_counts_;
  /// Per cell c, the largest h of any point within R = floor((max h +
  /// near_margin_) / cell edge) + 1 cells of c along every axis (m, build's
  /// dilation): every point that can reach a query point in c
  /// with a margin up to near_margin_.
  /// In float, rounded up (a bound on the reach, not a distance: a query may
  /// scan one cell more, never fewer): half the bytes of the largest table.
  std::vector<float> near_max_h_;
  std::vector<float> dilate_scratch_;
  Real near_margin_ = 0;  ///< m
  Real max_skin_ = 0;     ///< m, the largest of ss_ (0 without skins)
  std::vector<Index> fill_;        // scratch of build
  std::vector<Index> sorted_;
  std::vector<Index> cell_of_;     // scratch
  std::vector<Real> hs_;           // radii in sorted order
  std::vector<Real> ss_;           // skins in sorted order; empty without skins
  std::array<std::vector<Real>, D> ps_;  // positions in sorted order, one array per axis (SIMD loads)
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
  /// With skin_a (m, one per point a), point a's margin is margin + skin_a[a]:
  /// with a grid built with skins, candidates are the pairs with
  /// |x_a - x_b| < max(h_a, h_b) + margin + s_a + s_b.
  void find_with_exact(const VecArray<D>& xa, const std::vector<Real>& ha, const CellGrid<D>& grid_b,
                       const std::vector<Real>& hb, bool same_set, Real margin, NeighborLists* candidates,
                       NeighborLists* exact, const std::vector<Real>* skin_a = nullptr);

  /// Keeps the entries of `candidates` (points a against points b) with
  /// |x_a - x_b| < max(h_a, h_b), in their order.
  void filter(const NeighborLists& candidates, const VecArray<D>& xa, const std::vector<Real>& ha,
              const VecArray<D>& xb, const std::vector<Real>& hb, NeighborLists* out);

  /// Bytes of the per-thread buffers (nothing between builds but their headers:
  /// a spilled region is freed at the end of its build).
  std::size_t heap_bytes() const;

 private:
  std::vector<ListBuffer> thread_buffers_;
};

/// Brute-force O(N M) reference of NeighborSearch::find, for tests.
template <int D>
void find_neighbors_brute_force(const VecArray<D>& xa, const std::vector<Real>& ha, const VecArray<D>& xb,
                                const std::vector<Real>& hb, bool same_set, NeighborLists* out);

// ---------------------------------------------------------------------------

template <int D>
inline bool CellGrid<D>::query_box(const Vec<D>& x, Real r, Real margin, Eigen::Matrix<long, D, 1>* lo_out,
                                   Eigen::Matrix<long, D, 1>* hi_out) const {
  if (sorted_.empty()) return false;
  // The largest h that can reach x: that of the cells around x's cell (see
  // near_max_h_), or of the whole set if x lies outside the grid or the margin
  // exceeds the one near_max_h_ was dilated for.
  Real h_near = max_h_;
  margin += max_skin_;  // the farthest any point's own skin reaches
  if (margin <= near_margin_) {
    std::size_t c = 0;
    bool inside = true;
    for (int d = D - 1; d >= 0; --d) {
      const Real k = (x[d] - origin_[d]) / cell_size_;
      inside = inside && k >= 0 && k < Real(dims_[d]);
      c = c * std::size_t(dims_[d]) + (inside ? std::size_t(k) : 0);
    }
    if (inside) h_near = Real(near_max_h_[c]);
  }
  const Real reach = (r > h_near ? r : h_near) + margin;
  Eigen::Matrix<long, D, 1>& lo = *lo_out;
  Eigen::Matrix<long, D, 1>& hi = *hi_out;
  for (int d = 0; d < D; ++d) {
    const Real a = (x[d] - reach - origin_[d]) / cell_size_;
    const Real b = (x[d] + reach - origin_[d]) / cell_size_;
    if (b < 0 || a >= Real(dims_[d])) return false;  // query entirely outside the grid
    lo[d] = a < 0 ? 0 : long(a);
    hi[d] = b >= Real(dims_[d]) ? dims_[d] - 1 : long(b);
  }
  if (!box_counts_.empty()) {
    // The points in the box [lo, hi] by inclusion-exclusion over its 2^D
    // corners (modulo 2^32: the true count is below it).
    Index in_box = 0;
    for (int corner = 0; corner < (1 << D); ++corner) {
      std::size_t c = 0;
      bool negative = false;
      for (int d = D - 1; d >= 0; --d) {
        const bool upper = (corner >> d) & 1;
        c = c * std::size_t(dims_[d] + 1) + std::size_t(upper ? hi[d] + 1 : lo[d]);
        negative ^= !upper;
      }
      in_box = negative ? in_box - box_counts_[c] : in_box + box_counts_[c];
    }
    if (in_box == 0) return false;
  }
  return true;
}

template <int D>
template <typename Visit>
void CellGrid<D>::for_each_near(const Vec<D>& x, Real r, Visit&& visit, Real margin) const {
  Eigen::Matrix<long, D, 1> lo, hi;
  if (!query_box(x, r, margin, &lo, &hi)) return;
  auto scan_row = [&](long row_base) {
    const Index kb = cell_start_[row_base + lo[0]];
    const Index ke = cell_start_[row_base + hi[0] + 1];
    for (Index k = kb; k < ke; ++k) {
      Vec<D> dx;
      for (int d = 0; d < D; ++d) dx[d] = x[d] - ps_[d][k];
      const Real d2 = dx.squaredNorm();
      const Real reach_k = std::max(r, hs_[k]) + margin + (ss_.empty() ? Real(0) : ss_[k]);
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

template <int D>
template <bool kSkins>
inline void CellGrid<D>::gather_rows(const Vec<D>& x, Real r, Real margin, Index skip, ListBuffer* out,
                                     ListBuffer* exact) const {
  Eigen::Matrix<long, D, 1> lo, hi;
  if (!query_box(x, r, margin, &lo, &hi)) return;
  const Real* const hs = hs_.data();
  const Real* const ss = ss_.data();
  const Index* const sorted = sorted_.data();
#ifdef VSLSPH_GATHER_AVX512
  // Eight candidates at a time: the same tests as the scalar loop below, the
  // accepted indices packed in a register and stored whole (room for 8 more),
  // d2 summed in the order of Vec<D>::squaredNorm (x^2 + y^2, then + z^2).
  if constexpr (std::is_same_v<Real, double>) {
    __m512d q[D];
    for (int d = 0; d < D; ++d) q[d] = _mm512_set1_pd(x[d]);
    const __m512d rv = _mm512_set1_pd(r), mv = _mm512_set1_pd(margin);
    const __m256i skipv = _mm256_set1_epi32(int(skip));
    const Real* ps[D];  // local copies: the stores below could alias the vectors' own pointers
    for (int d = 0; d < D; ++d) ps[d] = ps_[d].data();
    const Index* const cell_start = cell_start_.data();
    auto scan_row_simd = [&](long row_base) {
      const Index kb = cell_start[row_base + lo[0]];
      const Index ke = cell_start[row_base + hi[0] + 1];
      Index* o = out->room(ke - kb + 8);
      Index* e = exact ? exact->room(ke - kb + 8) : nullptr;
      std::size_t m = 0, me = 0;
      for (Index k = kb; k < ke; k += 8) {
        const __mmask8 valid = ke - k >= 8 ? __mmask8(0xFF) : __mmask8((1u << (ke - k)) - 1);
        __m512d d2 = _mm512_setzero_pd();
        for (int d = 0; d < D; ++d) {
          const __m512d dx = _mm512_sub_pd(q[d], _mm512_maskz_loadu_pd(valid, ps[d] + k));
          d2 = d == 0 ? _mm512_mul_pd(dx, dx) : _mm512_add_pd(d2, _mm512_mul_pd(dx, dx));
        }
        // (mask_max with every lane on: GCC 12's plain _mm512_max_pd warns of its undefined source)
        const __m512d near = _mm512_mask_max_pd(rv, __mmask8(0xFF), rv, _mm512_maskz_loadu_pd(valid, hs + k));
        __m512d reach = _mm512_add_pd(near, mv);
        if constexpr (kSkins) reach = _mm512_add_pd(reach, _mm512_maskz_loadu_pd(valid, ss + k));
        const __m256i j = _mm256_maskz_loadu_epi32(valid, sorted + k);
        const __mmask8 other = _mm256_mask_cmpneq_epi32_mask(valid, j, skipv);
        const __mmask8 in = _mm512_mask_cmp_pd_mask(other, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + m), _mm256_maskz_compress_epi32(in, j));
        m += std::size_t(__builtin_popcount(in));
        if (e) {
          const __mmask8 in_e = _mm512_mask_cmp_pd_mask(other, d2, _mm512_mul_pd(near, near), _CMP_LT_OQ);
          _mm256_storeu_si256(reinterpret_cast<__m256i*>(e + me), _mm256_maskz_compress_epi32(in_e, j));
          me += std::size_t(__builtin_popcount(in_e));
        }
      }
      out->size += m;
      if (exact) exact->size += me;
    };
    if constexpr (D == 2) {
      for (long cy = lo[1]; cy <= hi[1]; ++cy) scan_row_simd(cy * dims_[0]);
    } else {
      for (long cz = lo[2]; cz <= hi[2]; ++cz)
        for (long cy = lo[1]; cy <= hi[1]; ++cy) scan_row_simd((cz * dims_[1] + cy) * dims_[0]);
    }
    return;
  }
#endif
  auto scan_row = [&](long row_base) {
    const Index kb = cell_start_[row_base + lo[0]];
    const Index ke = cell_start_[row_base + hi[0] + 1];
    Index* const o = out->room(ke - kb);
    Index* const e = exact ? exact->room(ke - kb) : nullptr;
    std::size_t m = 0, me = 0;
    for (Index k = kb; k < ke; ++k) {
      Vec<D> dx;
      for (int d = 0; d < D; ++d) dx[d] = x[d] - ps_[d][k];
      const Real d2 = dx.squaredNorm();
      const Real near = std::max(r, hs[k]);
      Real reach_k = near + margin;
      if constexpr (kSkins) reach_k += ss[k];
      const Index j = sorted[k];
      const bool other = j != skip;
      o[m] = j;
      m += std::size_t(other & (d2 < reach_k * reach_k));
      if (e) {
        e[me] = j;
        me += std::size_t(other & (d2 < near * near));
      }
    }
    out->size += m;
    if (exact) exact->size += me;
  };
  if constexpr (D == 2) {
    for (long cy = lo[1]; cy <= hi[1]; ++cy) scan_row(cy * dims_[0]);
  } else {
    for (long cz = lo[2]; cz <= hi[2]; ++cz)
      for (long cy = lo[1]; cy <= hi[1]; ++cy) scan_row((cz * dims_[1] + cy) * dims_[0]);
  }
}

}  // namespace vslsph
