// Neighbour search and one WCSPH step on the paper's 3D dam break (131328
// fluid particles, support 4 r). Run: build/bench/sim_bench [--benchmark_filter=...]
// Counters: particles, neighbours per particle, ns per particle.
#include <benchmark/benchmark.h>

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

void set_counters(benchmark::State& state, const World<3>& w) {
  const double n = double(w.fluid.size());
  state.counters["particles"] = n;
  state.counters["fluid_nbrs_per_particle"] = double(w.fluid_neighbors.total()) / n;
  state.counters["boundary_nbrs_per_particle"] = double(w.boundary_neighbors.total()) / n;
  state.counters["ns_per_particle"] =
      benchmark::Counter(n * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_NeighborSearch3D(benchmark::State& state) {
  World<3>& w = dam_break_3d().world();
  for (auto _ : state) update_neighbors(w);
  set_counters(state, w);
}
BENCHMARK(BM_NeighborSearch3D)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_WcsphStep3D(benchmark::State& state) {
  Simulation<3>& sim = dam_break_3d();
  for (auto _ : state) sim.step(1.0);
  set_counters(state, sim.world());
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
