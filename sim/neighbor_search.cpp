#include "sim/neighbor_search.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vslsph {

template <int D>
void CellGrid<D>::build(const VecArray<D>& x, const std::vector<Real>& h, Real min_cell_size,
                        const std::vector<Real>* skin) {
  const std::size_t n = x.size();
  box_counts_ = std::vector<Index>();
  sorted_.resize(n);
  hs_.resize(n);
  if (skin)
    ss_.resize(n);
  else
    ss_ = std::vector<Real>();
  max_skin_ = 0;
  for (auto& p : ps_) p.resize(n);
  cell_of_.resize(n);
  max_h_ = 0;
  if (n == 0) {
    cell_start_.assign(2, 0);
    near_max_h_.assign(1, 0.0f);
    dims_.setOnes();
    return;
  }
  Vec<D> lo = x[0], hi = x[0];
  Real max_h = 0, min_h = std::numeric_limits<Real>::infinity();
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    finite = finite && x[i].allFinite();
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
    max_h = std::max(max_h, h[i]);
    min_h = std::min(min_h, h[i]);
  }
  if (!finite) throw std::runtime_error("neighbour search: a particle position is not finite (NaN or inf)");
  max_h_ = max_h;
  // Cells of half the smallest support: a query of that h scans 5^D cells of (h/2)^D,
  // (2.5 h)^D in all, instead of 3^D cells of h^D, (3 h)^D: 42% fewer candidates in 3D.
  // Most queries are of about the smallest h (VSLSPH's bulk sits at h0, its
  // least with the default h_min_factor of 1); the few larger ones scan more,
  // smaller cells. On VSLSPH's dam break at 0.4 s (h up to 1.055 h0) the fluid
  // search took 5 % less than with half the largest h (sim_bench's
  // FluidSearch3DVariableH; docs/benchmarks.md). At least a quarter of the
  // largest h, so that a query spans at most about 11 cells per axis (9 for
  // an exact query, 2 more for the largest margin).
  cell_size_ = std::max({min_h / 2, max_h / 4, min_cell_size, Real(1e-9)});
  // A dense grid over a far-flung set would be huge: grow the cells until the
  // grid has at most a few cells per point. Queries stay correct for any edge.
  for (;;) {
    double cells = 1;
    for (int d = 0; d < D; ++d) cells *= std::floor((hi[d] - lo[d]) / cell_size_) + 1;
    if (cells <= 4.0 * double(n) + 4096.0) break;
    cell_size_ *= 2;
  }
  origin_ = lo;
  std::size_t cells = 1;
  for (int d = 0; d < D; ++d) {
    dims_[d] = long(std::floor((hi[d] - lo[d]) / cell_size_)) + 1;
    cells *= std::size_t(dims_[d]);
  }
  cell_start_.assign(cells + 1, 0);
  const Real inv = Real(1) / cell_size_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t c = 0;
    for (int d = D - 1; d >= 0; --d) {
      long k = long((x[i][d] - origin_[d]) * inv);
      k = std::min(std::max(k, 0L), dims_[d] - 1);
      c = c * std::size_t(dims_[d]) + std::size_t(k);
    }
    cell_of_[i] = Index(c);
  }
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  // Stable scatter: within a cell, particles keep their storage order.
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill_[cell_of_[i]]++] = Index(i);
  Real max_skin = 0;
#pragma omp parallel for schedule(static) reduction(max : max_skin)
  for (std::size_t k = 0; k < n; ++k) {
    hs_[k] = h[sorted_[k]];
    for (int d = 0; d < D; ++d) ps_[d][k] = x[sorted_[k]][d];
    if (skin) {
      ss_[k] = (*skin)[sorted_[k]];
      max_skin = std::max(max_skin, ss_[k]);
    }
  }
  max_skin_ = max_skin;
  // near_max_h_: the largest h per cell, then dilated by a separable max
  // filter over +-R cells per axis, R covering max h plus a margin of up to
  // 0.25 max h (a candidate pair's margin s_i + s_j in update_neighbors is at
  // most 0.2 max h).
  // With one h for every point the table would hold max h wherever a point can
  // reach: skip it (a negative near_margin_ sends every query to max_h_). The
  // lists are the same, since only the per-point test decides membership.
  if (min_h == max_h) {
    near_margin_ = -1;
    return;
  }
  near_margin_ = Real(0.25) * max_h;
  const long R = long(std::floor((max_h + near_margin_) / cell_size_)) + 1;
  near_max_h_.resize(cells);
  const std::ptrdiff_t n_cells = std::ptrdiff_t(cells);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < n_cells; ++c) {
    Real m = 0;
    for (Index k = cell_start_[c]; k < cell_start_[c + 1]; ++k) m = std::max(m, hs_[k]);
    float bound = float(m);
    if (Real(bound) < m) bound = std::nextafter(bound, std::numeric_limits<float>::infinity());
    near_max_h_[std::size_t(c)] = bound;
  }
  dilate_scratch_.resize(cells);
  std::size_t stride = 1;
  for (int d = 0; d < D; ++d) {
    dilate_along_axis(near_max_h_.data(), dilate_scratch_.data(), cells, stride, std::size_t(dims_[d]),
                      std::size_t(R));
    near_max_h_.swap(dilate_scratch_);
    stride *= std::size_t(dims_[d]);
  }
}

template <int D>
void CellGrid<D>::dilate_along_axis(const float* in, float* out, std::size_t cells, std::size_t stride,
                                    std::size_t dim, std::size_t reach) {
  // The table is blocks of dim slices, a slice being `stride` contiguous cells
  // (one per combination of the lower axes). Shifting a block by q slices
  // compares whole contiguous runs, so the inner loops stream memory and
  // vectorise; a loop over cells with the window inside read the z axis at a
  // stride of a whole xy plane and took most of a build (issue 14).
  // Work is split into (block, run of columns) pieces: the outermost axis is
  // one block, and its columns must still spread over the threads.
  constexpr std::size_t kColumns = 1024;
  const std::size_t block = stride * dim;
  const std::size_t blocks = cells / block;
  const std::size_t pieces_per_block = (stride + kColumns - 1) / kColumns;
  const std::ptrdiff_t pieces = std::ptrdiff_t(blocks * pieces_per_block);
  const std::size_t r = std::min(reach, dim - 1);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t piece = 0; piece < pieces; ++piece) {
    const std::size_t b = std::size_t(piece) / pieces_per_block;
    const std::size_t c0 = (std::size_t(piece) % pieces_per_block) * kColumns;
    const std::size_t c1 = std::min(stride, c0 + kColumns);
    const float* const src = in + b * block;
    float* const dst = out + b * block;
    for (std::size_t k = 0; k < dim; ++k)
      std::copy(src + k * stride + c0, src + k * stride + c1, dst + k * stride + c0);
    for (std::size_t q = 1; q <= r; ++q) {
      for (std::size_t k = 0; k + q < dim; ++k) {
        const float* const near = src + k * stride;         // slice k
        const float* const far = src + (k + q) * stride;    // slice k + q
        float* const to_near = dst + k * stride;
        float* const to_far = dst + (k + q) * stride;
        for (std::size_t c = c0; c < c1; ++c) {
          to_near[c] = std::max(to_near[c], far[c]);
          to_far[c] = std::max(to_far[c], near[c]);
        }
      }
    }
  }
}

template <int D>
void CellGrid<D>::count_boxes() {
  // Each cell's count at its upper corner, then summed along every axis in
  // turn: box_counts_ over (dims + 1)^D corners, 0 on the lower faces.
  std::array<std::size_t, D> corners;
  std::size_t size = 1;
  for (int d = 0; d < D; ++d) size *= corners[d] = std::size_t(dims_[d]) + 1;
  box_counts_.assign(size, 0);
  if (sorted_.empty()) return;
  std::size_t cell = 0;
  const auto place = [&](std::size_t corner) {
    box_counts_[corner] = cell_start_[cell + 1] - cell_start_[cell];
    ++cell;
  };
  if constexpr (D == 2) {
    for (std::size_t y = 1; y < corners[1]; ++y)
      for (std::size_t x = 1; x < corners[0]; ++x) place(y * corners[0] + x);
  } else {
    for (std::size_t z = 1; z < corners[2]; ++z)
      for (std::size_t y = 1; y < corners[1]; ++y)
        for (std::size_t x = 1; x < corners[0]; ++x) place((z * corners[1] + y) * corners[0] + x);
  }
  std::size_t stride = 1;
  for (int d = 0; d < D; ++d) {
    const std::size_t span = stride * corners[d];
    for (std::size_t c = 0; c < size; ++c)
      if (c % span >= stride) box_counts_[c] += box_counts_[c - stride];
    stride = span;
  }
}

template <int D>
std::size_t CellGrid<D>::heap_bytes() const {
  std::size_t bytes = vslsph::heap_bytes(cell_start_) + vslsph::heap_bytes(box_counts_) +
                      vslsph::heap_bytes(near_max_h_) + vslsph::heap_bytes(dilate_scratch_) +
                      vslsph::heap_bytes(fill_) + vslsph::heap_bytes(sorted_) +
                      vslsph::heap_bytes(cell_of_) + vslsph::heap_bytes(hs_) + vslsph::heap_bytes(ss_);
  for (const auto& p : ps_) bytes += vslsph::heap_bytes(p);
  return bytes;
}

template <int D>
std::size_t NeighborSearch<D>::heap_bytes() const {
  std::size_t bytes = vslsph::heap_bytes(thread_buffers_);
  for (const ListBuffer& b : thread_buffers_) bytes += vslsph::heap_bytes(b.own);
  return bytes;
}

namespace {

// Builds CSR lists in one parallel pass: each thread appends the neighbours of
// a contiguous range of particles (append(i, buffer)) to its slice of the
// output's own index array, sized by the last build's count for that range
// plus an eighth; then the slices are closed up. A list with no last build to
// guess from (the first of a run) is counted first, in one more pass. A thread
// that outgrows its slice (a sudden jump in the count) spills into its
// buffer's own vector, and the output is then assembled by copying.
// Deterministic for a fixed thread count. The kOutputs lists are filled at
// once; buffers holds kOutputs per thread.
template <std::size_t kOutputs, typename Append>
void build_lists(std::size_t n, std::vector<ListBuffer>* buffers, NeighborLists* const (&outs)[kOutputs],
                 Append&& append) {
  // Room past a slice's guess: a row scan asks for all of its candidates at once.
  constexpr std::size_t kSliceMargin = 4096;
  const int max_threads = omp_get_max_threads();
  if (buffers->size() < kOutputs * std::size_t(max_threads)) buffers->resize(kOutputs * std::size_t(max_threads));
  // slice[o * (threads + 1) + t]: where thread t's slice of output o starts;
  // counted[t * kOutputs + o]: thread t's entries of output o, when counted first.
  std::vector<std::size_t> slice(kOutputs * (std::size_t(max_threads) + 1));
  std::vector<std::size_t> counted(kOutputs * std::size_t(max_threads));
  bool count_first = false;
  for (NeighborLists* out : outs) count_first = count_first || out->index.empty();
  // The first point of thread k's range, of nt threads.
  const auto range_begin = [n](std::size_t k, int nt) { return n * k / std::size_t(nt); };
  int used_threads = 1;
#pragma omp parallel
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const std::size_t stride = std::size_t(nt) + 1;
    const std::size_t begin = range_begin(std::size_t(t), nt), end = range_begin(std::size_t(t) + 1, nt);
    ListBuffer* const buf = buffers->data() + kOutputs * std::size_t(t);
    if (count_first) {
      // Each point's entries in a scratch region the size of one point's scan.
      std::size_t* const c = counted.data() + kOutputs * std::size_t(t);
      for (std::size_t o = 0; o < kOutputs; ++o) buf[o].start(nullptr, 0);
      for (std::size_t i = begin; i < end; ++i) {
        for (std::size_t o = 0; o < kOutputs; ++o) buf[o].size = 0;
        append(i, buf);
        for (std::size_t o = 0; o < kOutputs; ++o) c[o] += buf[o].size;
      }
      for (std::size_t o = 0; o < kOutputs; ++o) buf[o].own = std::vector<Index>();
#pragma omp barrier
    }
#pragma omp single
    {
      used_threads = nt;
      for (std::size_t o = 0; o < kOutputs; ++o) {
        NeighborLists& out = *outs[o];
        const bool same_points = out.offset.size() == n + 1 && out.offset[n] == out.index.size();
        const std::size_t last_total = out.index.size();
        std::size_t* const s = slice.data() + o * stride;
        s[0] = 0;
        for (std::size_t k = 0; k < std::size_t(nt); ++k) {
          const std::size_t b = range_begin(k, nt), e = range_begin(k + 1, nt);
          if (count_first) {
            s[k + 1] = s[k] + counted[kOutputs * k + o] + kSliceMargin;
            continue;
          }
          const std::size_t guess = same_points ? std::size_t(out.offset[e] - out.offset[b])
                                    : n > 0     ? last_total * (e - b) / n
                                                : 0;
          s[k + 1] = s[k] + guess + guess / 8 + kSliceMargin;
        }
        // (Cleared first when it must grow: the old entries need no copy.)
        if (s[nt] > out.index.capacity()) out.index.clear();
        resize_with_slack(out.index, s[nt]);
        out.offset.resize(n + 1);
        out.offset[0] = 0;
      }
    }
    for (std::size_t o = 0; o < kOutputs; ++o) {
      const std::size_t* const s = slice.data() + o * stride;
      buf[o].start(outs[o]->index.data() + s[t], s[t + 1] - s[t]);
    }
    for (std::size_t i = begin; i < end; ++i) {
      std::size_t before[kOutputs];
      for (std::size_t o = 0; o < kOutputs; ++o) before[o] = buf[o].size;
      append(i, buf);
      for (std::size_t o = 0; o < kOutputs; ++o) outs[o]->offset[i + 1] = Index(buf[o].size - before[o]);
    }
  }
  for (std::size_t o = 0; o < kOutputs; ++o) {
    NeighborLists& out = *outs[o];
    for (std::size_t i = 0; i < n; ++i) out.offset[i + 1] += out.offset[i];
    const std::size_t total = out.offset[n];
    ListBuffer* const buf = buffers->data() + o;  // thread t's: buf[kOutputs * t]
    bool spilled = false;
    for (int t = 0; t < used_threads; ++t) spilled = spilled || buf[kOutputs * std::size_t(t)].spilled;
    if (!spilled) {
      // Close up the slices, in thread order: each moves left, past the end of
      // the one before, so no slice overwrites one not yet moved.
      for (int t = 1; t < used_threads; ++t) {
        const ListBuffer& b = buf[kOutputs * std::size_t(t)];
        const std::size_t to = out.offset[range_begin(std::size_t(t), used_threads)];
        std::copy(b.base, b.base + b.size, out.index.begin() + std::ptrdiff_t(to));
      }
      out.index.resize(total);
      continue;
    }
    std::vector<Index> joined(total);
    for (int t = 0; t < used_threads; ++t) {
      ListBuffer& b = buf[kOutputs * std::size_t(t)];
      const std::size_t to = out.offset[range_begin(std::size_t(t), used_threads)];
      std::copy(b.base, b.base + b.size, joined.begin() + std::ptrdiff_t(to));
      b.own = std::vector<Index>();
    }
    out.index.swap(joined);
  }
}

constexpr Index kNoPoint = ~Index(0);

}  // namespace

template <int D>
void NeighborSearch<D>::find_with_exact(const VecArray<D>& xa, const std::vector<Real>& ha,
                                        const CellGrid<D>& grid_b, const std::vector<Real>& hb, bool same_set,
                                        Real margin, NeighborLists* candidates, NeighborLists* exact,
                                        const std::vector<Real>* skin_a) {
  // hb is the radii grid_b was built from; the grid's sorted copy of them is read.
  NeighborLists* const outs[2] = {candidates, exact};
  const Real* const skin = skin_a ? skin_a->data() : nullptr;
  build_lists(xa.size(), &thread_buffers_, outs, [&](std::size_t i, ListBuffer* buf) {
    grid_b.gather(xa[i], ha[i], skin ? margin + skin[i] : margin, same_set ? Index(i) : kNoPoint, &buf[0],
                  &buf[1]);
  });
}

template <int D>
void NeighborSearch<D>::find(const VecArray<D>& xa, const std::vector<Real>& ha, const CellGrid<D>& grid_b,
                             bool same_set, NeighborLists* out, Real margin) {
  NeighborLists* const outs[1] = {out};
  build_lists(xa.size(), &thread_buffers_, outs, [&](std::size_t i, ListBuffer* buf) {
    grid_b.gather(xa[i], ha[i], margin, same_set ? Index(i) : kNoPoint, &buf[0], nullptr);
  });
}

template <int D>
void NeighborSearch<D>::filter(const NeighborLists& candidates, const VecArray<D>& xa, const std::vector<Real>& ha,
                               const VecArray<D>& xb, const std::vector<Real>& hb, NeighborLists* out) {
  NeighborLists* const outs[1] = {out};
  build_lists(xa.size(), &thread_buffers_, outs, [&](std::size_t i, ListBuffer* buf) {
    const Vec<D> xi = xa[i];
    const Real hi = ha[i];
    const Index* const b = candidates.begin(i);
    const std::size_t count = candidates.count(i);
    Index* const o = buf[0].room(count);
    std::size_t m = 0;
    for (std::size_t c = 0; c < count; ++c) {
      const Index j = b[c];
      const Real r = std::max(hi, hb[j]);
      o[m] = j;
      m += std::size_t((xi - xb[j]).squaredNorm() < r * r);
    }
    buf[0].size += m;
  });
}

template <int D>
void find_neighbors_brute_force(const VecArray<D>& xa, const std::vector<Real>& ha, const VecArray<D>& xb,
                                const std::vector<Real>& hb, bool same_set, NeighborLists* out) {
  out->offset.assign(xa.size() + 1, 0);
  out->index.clear();
  for (std::size_t i = 0; i < xa.size(); ++i) {
    for (std::size_t j = 0; j < xb.size(); ++j) {
      if (same_set && i == j) continue;
      const Real r = std::max(ha[i], hb[j]);
      if ((xa[i] - xb[j]).squaredNorm() < r * r) out->index.push_back(Index(j));
    }
    out->offset[i + 1] = Index(out->index.size());
  }
}

template class CellGrid<2>;
template class CellGrid<3>;
template class NeighborSearch<2>;
template class NeighborSearch<3>;
template void find_neighbors_brute_force<2>(const VecArray<2>&, const std::vector<Real>&, const VecArray<2>&,
                                            const std::vector<Real>&, bool, NeighborLists*);
template void find_neighbors_brute_force<3>(const VecArray<3>&, const std::vector<Real>&, const VecArray<3>&,
                                            const std::vector<Real>&, bool, NeighborLists*);

}  // namespace vslsph
