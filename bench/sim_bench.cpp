// Neighbour search and one WCSPH step on the paper's 3D dam break (131328
// fluid particles, support 4 r), and the search's rebuild on the same scene
// under VSLSPH (variable h). Run: build/bench/sim_bench [--benchmark_filter=...]
// Counters: particles, neighbours per particle, ns per particle (the time per
// iteration divided by the particle count), for the step also the share of
// steps that rebuilt the candidate lists and the neighbour-search ms per step.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>

#include "sim/scene.h"
#include "sim/simulation.h"
#include "sim/sph_ops.h"

namespace vslsph {
namespace {

// The scene after 0.1 s of collapse (a moving, no longer lattice-like state), shared by the benchmarks.
Simulation<3>& dam_break_3d() {
  static Simulation<3>* sim = [] {
    auto* s = new Simulation<3>(load_scene(VSLSPH_SOURCE_DIR "/scenes/dam_break_3d.json"), "wcsph");
    FrameAccumulator acc;
    s->advance_to(0.1, &acc);
    return s;
  }();
  return *sim;
}

// The same scene under VSLSPH after 0.1 s (or VSLSPH_BENCH_T seconds): each
// particle's h from its density (h0 to 1.5 h0 allowed, the larger at the free
// surface; 1.07 h0 at most at 0.1 s), as the variable-h search sees it.
Simulation<3>& dam_break_3d_vslsph() {
  static Simulation<3>* sim = [] {
    auto* s = new Simulation<3>(load_scene(VSLSPH_SOURCE_DIR "/scenes/dam_break_3d.json"), "vslsph");
    FrameAccumulator acc;
    s->advance_to(std::getenv("VSLSPH_BENCH_T") ? std::atof(std::getenv("VSLSPH_BENCH_T")) : 0.1, &acc);
    return s;
  }();
  return *sim;
}

void set_counters(benchmark::State& state, const World<3>& w) {
  const double n = double(w.fluid.size());
  state.counters["particles"] = n;
  state.counters["fluid_nbrs_per_particle"] = double(w.fluid_neighbors.total()) / n;
  state.counters["boundary_nbrs_per_particle"] = double(w.boundary_neighbors.total()) / n;
  state.counters["ns_per_particle"] =
      benchmark::Counter(n * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// A full grid search (cell grid + candidate lists with the skin + the exact
// lists filtered from them): what a step pays when particles moved past the skin.
void BM_NeighborSearch3DRebuild(benchmark::State& state) {
  World<3>& w = dam_break_3d().world();
  for (auto _ : state) {
    ++w.storage_generation;  // invalidates the candidate lists
    update_neighbors(w);
  }
  set_counters(state, w);
}
BENCHMARK(BM_NeighborSearch3DRebuild)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The rebuild on the VSLSPH state: variable h (counter: largest h over the smallest).
void BM_NeighborSearch3DRebuildVariableH(benchmark::State& state) {
  World<3>& w = dam_break_3d_vslsph().world();
  for (auto _ : state) {
    ++w.storage_generation;
    update_neighbors(w);
  }
  set_counters(state, w);
  const auto [smallest, largest] = std::minmax_element(w.fluid.h.begin(), w.fluid.h.end());
  state.counters["h_max_over_min"] = *largest / *smallest;
}
BENCHMARK(BM_NeighborSearch3DRebuildVariableH)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The fluid grid's build and its candidate and exact lists alone, on the VSLSPH
// state (its skins from a rebuild), with cells of half the smallest h (as
// CellGrid::build chooses) and of half the largest h (the former rule, forced
// through min_cell_size): the same points and skins in one process, the
// storage sorted by each rule's cells first (as Simulation::step sorts it).
// Counters: cell edge over the smallest h, candidates per particle.
void run_fluid_search_variable_h(benchmark::State& state, bool half_largest) {
  World<3>& w = dam_break_3d_vslsph().world();
  const auto [lowest, highest] = std::minmax_element(w.fluid.h.begin(), w.fluid.h.end());
  const Real smallest = *lowest, largest = *highest;  // (values: the sort below moves the elements)
  const Real min_cell = half_largest ? largest / 2 : 0;
  CellGrid<3> grid;
  // Storage sorted by this rule's cells, as Simulation::step sorts it.
  grid.build(w.fluid.x, w.fluid.h, min_cell);
  const std::vector<Index> order = grid.sorted();
  w.fluid.permute(order);
  ++w.storage_generation;
  update_neighbors(w);  // skins for the present state
  const std::vector<Real>& skin = w.candidates.skin;
  NeighborSearch<3> search;
  NeighborLists candidates, exact;
  for (auto _ : state) {
    grid.build(w.fluid.x, w.fluid.h, min_cell, skin.empty() ? nullptr : &skin);
    search.find_with_exact(w.fluid.x, w.fluid.h, grid, w.fluid.h, true, 0, &candidates, &exact,
                           skin.empty() ? nullptr : &skin);
  }
  const double n = double(w.fluid.size());
  state.counters["cell_over_min_h"] = grid.cell_size() / smallest;
  state.counters["h_max_over_min"] = largest / smallest;
  state.counters["candidates_per_particle"] = double(candidates.total()) / n;
  state.counters["fluid_nbrs_per_particle"] = double(exact.total()) / n;
}
void BM_FluidSearch3DVariableHCellsOfSmallestH(benchmark::State& state) { run_fluid_search_variable_h(state, false); }
void BM_FluidSearch3DVariableHCellsOfLargestH(benchmark::State& state) { run_fluid_search_variable_h(state, true); }
BENCHMARK(BM_FluidSearch3DVariableHCellsOfSmallestH)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FluidSearch3DVariableHCellsOfLargestH)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Exact lists straight from the grid (no skin): what a step of a fast flow pays.
void BM_NeighborSearch3DExact(benchmark::State& state) {
  World<3>& w = dam_break_3d().world();
  const Real skin_fraction = w.skin_fraction;
  w.skin_fraction = 0;
  for (auto _ : state) {
    ++w.storage_generation;
    update_neighbors(w);
  }
  w.skin_fraction = skin_fraction;
  set_counters(state, w);
}
BENCHMARK(BM_NeighborSearch3DExact)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Only the exact lists filtered from still-valid candidate lists: what a step
// pays while every particle stays within the skin.
void BM_NeighborSearch3DFilter(benchmark::State& state) {
  World<3>& w = dam_break_3d().world();
  update_neighbors(w);
  for (auto _ : state) update_neighbors(w);
  set_counters(state, w);
}
BENCHMARK(BM_NeighborSearch3DFilter)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The exact wall lists alone, from the walls' grid with its box counts
// (CellGrid::count_boxes, as every run has them) and from the same grid
// without them: queries with no wall in their box return at once or scan
// their empty rows. Run both in one process, interleaved:
//   sim_bench --benchmark_filter=WallSearch --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
void run_wall_search(benchmark::State& state, bool counted) {
  World<3>& w = dam_break_3d().world();
  CellGrid<3> scanned;
  if (!counted) scanned.build(w.boundary.x, w.boundary.h);
  const CellGrid<3>& grid = counted ? w.boundary_grid : scanned;
  NeighborSearch<3> search;
  NeighborLists lists;
  for (auto _ : state) search.find(w.fluid.x, w.fluid.h, grid, false, &lists);
  const double n = double(w.fluid.size());
  std::size_t without = 0;
  for (std::size_t i = 0; i < lists.size(); ++i) without += lists.count(i) == 0;
  state.counters["particles"] = n;
  state.counters["boundary_nbrs_per_particle"] = double(lists.total()) / n;
  state.counters["share_without_walls"] = double(without) / n;
}
void BM_WallSearch3DCounted(benchmark::State& state) { run_wall_search(state, true); }
void BM_WallSearch3DScanned(benchmark::State& state) { run_wall_search(state, false); }
BENCHMARK(BM_WallSearch3DCounted)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WallSearch3DScanned)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_WcsphStep3D(benchmark::State& state) {
  Simulation<3>& sim = dam_break_3d();
  const std::uint64_t rebuilds_before = sim.world().neighbor_rebuilds;
  const double ns_before = sim.world().neighbor_search_s;
  for (auto _ : state) sim.step(1.0);
  set_counters(state, sim.world());
  const double steps = double(state.iterations());
  state.counters["rebuild_share"] = double(sim.world().neighbor_rebuilds - rebuilds_before) / steps;
  state.counters["ns_ms_per_step"] = 1e3 * (sim.world().neighbor_search_s - ns_before) / steps;
}
BENCHMARK(BM_WcsphStep3D)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_Density3D(benchmark::State& state) {
  World<3>& w = dam_break_3d().world();
  update_neighbors(w);
  for (auto _ : state) compute_density(w);
  set_counters(state, w);
}
BENCHMARK(BM_Density3D)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace vslsph

BENCHMARK_MAIN();
