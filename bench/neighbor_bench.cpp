// The neighbour search alone (sim/neighbor_search.h), on a cubic lattice block
// of 48^3 = 110592 particles at spacing 2 r = 0.02 m with support h = 4 r:
//   - Uniform: every h = h0;
//   - OneBigH: the same, with one particle in a corner at 1.5 h0 (a VSLSPH
//     particle that lost its neighbours). Issue 14: with a query reach of
//     max(h_i, max_j h_j) this one particle made every query scan ~2x more.
// Each is timed as an exact search (no skin) and as a candidate search with
// the skin 0.15 h_max that update_neighbors uses. Only the search is timed,
// not the grid build. Counters: particles, nbrs_per_particle (entries of the
// lists per particle), ns_per_particle.
//
//   neighbor_bench [Google Benchmark flags]
#include <benchmark/benchmark.h>

#include "sim/neighbor_search.h"

namespace vslsph {
namespace {

struct Block {
  VecArray<3> x;
  std::vector<Real> h;
  CellGrid<3> grid;
};

Block make_block(bool one_big_h) {
  Block b;
  const int n = 48;
  const Real spacing = 0.02, h0 = 0.04;  // m
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) b.x.push_back(Vec<3>(i * spacing, j * spacing, k * spacing));
  b.h.assign(b.x.size(), h0);
  if (one_big_h) b.h[0] = Real(1.5) * h0;
  b.grid.build(b.x, b.h);
  return b;
}

void run(benchmark::State& state, bool one_big_h, Real skin_fraction) {
  static Block uniform = make_block(false), big = make_block(true);
  Block& b = one_big_h ? big : uniform;
  NeighborSearch<3> search;
  NeighborLists lists;
  const Real margin = skin_fraction * b.grid.max_radius();
  for (auto _ : state) search.find(b.x, b.h, b.grid, true, &lists, margin);
  const double n = double(b.x.size());
  state.counters["particles"] = n;
  state.counters["nbrs_per_particle"] = double(lists.total()) / n;
  state.counters["ns_per_particle"] =
      benchmark::Counter(n * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_FindUniform(benchmark::State& s) { run(s, false, 0); }
void BM_FindOneBigH(benchmark::State& s) { run(s, true, 0); }
void BM_FindSkinUniform(benchmark::State& s) { run(s, false, Real(0.15)); }
void BM_FindSkinOneBigH(benchmark::State& s) { run(s, true, Real(0.15)); }
BENCHMARK(BM_FindUniform)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FindOneBigH)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FindSkinUniform)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FindSkinOneBigH)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace
}  // namespace vslsph

BENCHMARK_MAIN();
