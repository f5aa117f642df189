// The neighbour search alone (sim/neighbor_search.h), on a cubic lattice block
// of 48^3 = 110592 particles at spacing 2 r = 0.02 m with support h = 4 r:
//   - Uniform: every h = h0;
//   - OneBigH: the same, with one particle in a corner at 1.5 h0 (a VSLSPH
//     particle that lost its neighbours). Issue 14: with a query reach of
//     max(h_i, max_j h_j) this one particle made every query scan ~2x more.
// Each is timed as an exact search (no skin) and as a candidate search with
// one margin of 0.15 h_max for every pair (update_neighbors' former single
// skin; it now gives each particle a skin of its own, at most 0.1 h_max).
// Only the search is timed, not the grid build. FilterJittered times the step
// between searches instead: the exact lists filtered from candidate lists.
// Counters: particles, nbrs_per_particle (entries of the lists per particle),
// ns_per_particle; the filter also candidates_per_particle.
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

Block make_block(bool one_big_h, bool jittered = false) {
  Block b;
  const int n = 48;
  const Real spacing = 0.02, h0 = 0.04;  // m
  std::uint32_t state = 12345;
  const auto uniform = [&state] {  // in [0, 1): a fixed LCG, the same block every run
    state = state * 1664525u + 1013904223u;
    return Real(state >> 8) / Real(1 << 24);
  };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        Vec<3> p(i * spacing, j * spacing, k * spacing);
        if (jittered)
          for (int d = 0; d < 3; ++d) p[d] += Real(0.3) * spacing * (2 * uniform() - 1);
        b.x.push_back(p);
      }
  b.h.assign(b.x.size(), h0);
  if (jittered)
    for (Real& h : b.h) h = h0 * (1 + Real(0.05) * uniform());
  if (one_big_h) b.h[0] = Real(1.5) * h0;
  b.grid.build(b.x, b.h);
  return b;
}

void run_block(benchmark::State& state, Block& b, Real skin_fraction) {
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

void run(benchmark::State& state, bool one_big_h, Real skin_fraction) {
  static Block uniform = make_block(false), big = make_block(true);
  run_block(state, one_big_h ? big : uniform, skin_fraction);
}

void run_jittered(benchmark::State& state, Real skin_fraction) {
  static Block jittered = make_block(false, true);
  run_block(state, jittered, skin_fraction);
}

// The step between grid searches (update_neighbors): the exact lists filtered
// from candidate lists of margin 0.1 h_max, found once, after every point has
// moved up to a twentieth of the spacing along each axis (at random), so that
// some pairs leave and some enter the exact lists.
void BM_FilterJittered(benchmark::State& state) {
  static Block b = make_block(false, true);
  NeighborSearch<3> search;
  NeighborLists candidates, exact;
  search.find(b.x, b.h, b.grid, true, &candidates, Real(0.1) * b.grid.max_radius());
  VecArray<3> moved = b.x;
  std::uint32_t seed = 777;
  for (Vec<3>& p : moved)
    for (int d = 0; d < 3; ++d) {
      seed = seed * 1664525u + 1013904223u;
      p[d] += Real(0.002) * (Real(seed >> 8) / Real(1 << 24) - Real(0.5));
    }
  for (auto _ : state) search.filter(candidates, moved, b.h, moved, b.h, &exact);
  const double n = double(b.x.size());
  state.counters["particles"] = n;
  state.counters["candidates_per_particle"] = double(candidates.total()) / n;
  state.counters["nbrs_per_particle"] = double(exact.total()) / n;
  state.counters["ns_per_particle"] =
      benchmark::Counter(n * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_FindUniform(benchmark::State& s) { run(s, false, 0); }
void BM_FindJittered(benchmark::State& s) { run_jittered(s, 0); }
void BM_FindSkinJittered(benchmark::State& s) { run_jittered(s, Real(0.15)); }
void BM_FindOneBigH(benchmark::State& s) { run(s, true, 0); }
void BM_FindSkinUniform(benchmark::State& s) { run(s, false, Real(0.15)); }
void BM_FindSkinOneBigH(benchmark::State& s) { run(s, true, Real(0.15)); }
BENCHMARK(BM_FindUniform)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FindOneBigH)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FindSkinUniform)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FindSkinOneBigH)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FindJittered)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FindSkinJittered)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FilterJittered)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace
}  // namespace vslsph

BENCHMARK_MAIN();
