// The analogue of Li et al. 2023, Table 1: every pressure solver on one scene
// (default: the 3D dam break, 131328 particles) for a fixed simulated time,
// recording per method the mean dt, wall time per step, neighbour-search time
// per step, pressure-solver iterations per step and the compression error
// mean_i max(rho_i/rho0 - 1, 0) averaged over the steps (and its largest value).
//
//   solvers_bench [--scene FILE] [--time SECONDS] [--methods a,b,...] [--skin-fraction F]
//                 [Google Benchmark flags]
//
// Defaults: scenes/dam_break_3d.json, 0.1 s, wcsph,pcisph,iisph,dfsph,vslsph.
// --skin-fraction sets World::skin_fraction, the Verlet lists' largest skin
// over max h (default 0.1); 0 builds exact lists from the grid every step and
// keeps no candidate lists: the memory-lean end of the trade (issue 14).
// A method named "<method>+vh" runs with variable h ("smoothing_length":
// {"mode": "variable"}, its defaults; sim/smoothing_length/smoothing_length.h).
// Each method is one benchmark run of one iteration (the simulation is the
// measurement; repeating it would only multiply minutes). Setup (seeding,
// boundary volumes) is excluded from the timing. Counters: dt_ms, ms_per_step,
// ns_ms_per_step (and its parts ns_grid_ms, ns_find_ms, ns_filter_ms per step),
// density_ms_per_step (compute_density / compute_gather_density, World::density_s),
// rebuilds (grid searches), fluid_pairs_k and boundary_pairs_k (thousands of list
// entries per step), cand_over_exact (candidate over exact entries on the steps
// served by candidate lists), iterations, density_err_mean_pct,
// density_err_max_pct, neighbors_var (the variance of each particle's fluid +
// boundary neighbour count, averaged over the steps: the paper's Fig. 4),
// wall_s_per_sim_s, steps, particles, cpu_ms_per_step (CPU time of all
// threads per step: the figure to compare on a loaded machine), and heap_B,
// candidates_B, factors_B (Simulation::memory_use at the end: all of it, the
// candidate lists', the pair factors', bytes per fluid particle).
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/scene.h"
#include "sim/simulation.h"
#include "sim/sph_ops.h"

namespace vslsph {
namespace {

// CPU seconds of every thread of this process so far. On a loaded machine the
// wall time of a step also counts the time other processes held the cores;
// the CPU time does not (run with OMP_WAIT_POLICY=PASSIVE, or it counts spinning).
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct BenchConfig {
  std::string scene = std::string(VSLSPH_SOURCE_DIR) + "/scenes/dam_break_3d.json";
  double time_s = 0.1;
  std::vector<std::string> methods = {"wcsph", "pcisph", "iisph", "dfsph", "vslsph"};
  double skin_fraction = -1;  ///< World::skin_fraction; negative: the simulation's default
};

template <int D>
void run_method(benchmark::State& state, const Scene& scene, const std::string& method, double end_s,
                double skin_fraction) {
  for (auto _ : state) {
    state.PauseTiming();
    Simulation<D> sim(scene, method);
    if (skin_fraction >= 0) sim.world().skin_fraction = Real(skin_fraction);
    state.ResumeTiming();
    long steps = 0, iterations = 0;
    double err_sum = 0, err_max = 0, var_sum = 0;
    const double ns_before = sim.world().neighbor_search_s, density_before = sim.world().density_s;
    const double grid_before = sim.world().neighbor_grid_s, find_before = sim.world().neighbor_find_s,
                 filter_before = sim.world().neighbor_filter_s;
    const auto rebuilds_before = sim.world().neighbor_rebuilds;
    double fluid_pairs = 0, boundary_pairs = 0, candidate_pairs = 0, exact_on_candidate_steps = 0;
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_s();
    double measure_s = 0;  // time spent on the error figures below, not the solver's
    while (sim.world().time_s < end_s - 1e-12) {
      const StepReport r = sim.step(end_s - sim.world().time_s);
      ++steps;
      iterations += r.iterations;
      // Densities the step computed (before its position update).
      const auto m0 = std::chrono::steady_clock::now();
      const auto& f = sim.world().fluid;
      const auto& wr = sim.world();
      fluid_pairs += double(wr.fluid_neighbors.total());
      boundary_pairs += double(wr.boundary_neighbors.total());
      if (!wr.candidates.skin.empty()) {
        candidate_pairs += double(wr.candidates.fluid.total() + wr.candidates.boundary.total());
        exact_on_candidate_steps += double(wr.fluid_neighbors.total() + wr.boundary_neighbors.total());
      }
      const double err = mean_compression_error(f.rho, sim.world().rest_density);
      err_sum += err;
      double e_max = 0;
      for (Real rho : f.rho) e_max = std::max(e_max, double(rho / sim.world().rest_density - 1));
      err_max = std::max(err_max, e_max);
      // The lists cover the particles the step saw (as stats.csv's neighbors_var, simulation.cpp).
      const std::size_t listed = sim.listed_particles();
      double nb_sum = 0, nb_sq = 0;
      for (std::size_t i = 0; i < listed; ++i) {
        const double nb = double(wr.fluid_neighbors.count(i) + wr.boundary_neighbors.count(i));
        nb_sum += nb;
        nb_sq += nb * nb;
      }
      if (listed > 0) var_sum += nb_sq / double(listed) - (nb_sum / double(listed)) * (nb_sum / double(listed));
      measure_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cpu_s = process_cpu_s() - cpu_start;
    state.PauseTiming();
    const double ns = sim.world().neighbor_search_s - ns_before;
    state.counters["steps"] = double(steps);
    state.counters["particles"] = double(sim.world().fluid.size());
    state.counters["dt_ms"] = 1e3 * sim.world().time_s / double(steps);
    state.counters["ns_ms_per_step"] = 1e3 * ns / double(steps);
    state.counters["density_ms_per_step"] = 1e3 * (sim.world().density_s - density_before) / double(steps);
    // The parts of ns_ms_per_step, the lists' sizes and how often they were rebuilt.
    const World<D>& w = sim.world();
    state.counters["ns_grid_ms"] = 1e3 * (w.neighbor_grid_s - grid_before) / double(steps);
    state.counters["ns_find_ms"] = 1e3 * (w.neighbor_find_s - find_before) / double(steps);
    state.counters["ns_filter_ms"] = 1e3 * (w.neighbor_filter_s - filter_before) / double(steps);
    state.counters["rebuilds"] = double(w.neighbor_rebuilds - rebuilds_before);
    state.counters["fluid_pairs_k"] = 1e-3 * fluid_pairs / double(steps);
    state.counters["boundary_pairs_k"] = 1e-3 * boundary_pairs / double(steps);
    // Candidate entries (fluid + boundary) over exact ones, on the steps that had candidates.
    state.counters["cand_over_exact"] =
        exact_on_candidate_steps > 0 ? candidate_pairs / exact_on_candidate_steps : 0.0;
    state.counters["iterations"] = double(iterations) / double(steps);
    state.counters["density_err_mean_pct"] = 100 * err_sum / double(steps);
    state.counters["density_err_max_pct"] = 100 * err_max;
    state.counters["neighbors_var"] = var_sum / double(steps);
    state.counters["wall_s_per_sim_s"] = (wall_s - measure_s) / sim.world().time_s;
    state.counters["ms_per_step"] = 1e3 * (wall_s - measure_s) / double(steps);
    // measure_s runs on one thread, so its wall time is its CPU time.
    state.counters["cpu_ms_per_step"] = 1e3 * (cpu_s - measure_s) / double(steps);
    // The simulation's heap accounts at the end (Simulation::memory_use), bytes per fluid particle.
    const MemoryUse heap = sim.memory_use();
    const double per_particle = 1.0 / double(sim.world().fluid.size());
    state.counters["heap_B"] = double(heap.total()) * per_particle;
    state.counters["candidates_B"] = double(heap.candidate_lists) * per_particle;
    state.counters["factors_B"] = double(heap.pair_factors) * per_particle;
    state.ResumeTiming();
  }
}

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace
}  // namespace vslsph

int main(int argc, char** argv) {
  using namespace vslsph;
  BenchConfig config;
  // Our own flags first; the rest go to Google Benchmark.
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--scene" || a == "--time" || a == "--methods" || a == "--skin-fraction") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--scene") config.scene = v;
      else if (a == "--time") config.time_s = std::stod(v);
      else if (a == "--skin-fraction") config.skin_fraction = std::stod(v);
      else config.methods = split(v);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int bench_argc = int(rest.size());
  benchmark::Initialize(&bench_argc, rest.data());
  Scene scene;
  try {
    scene = load_scene(config.scene);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  for (const std::string& spec : config.methods) {
    const std::string name = "Solver/" + spec + "/" + scene.name;
    // "<method>+vh": the scene under that method with variable h; its other parameters are the
    // scene's if it names that method, else the defaults (as for a plain override).
    const std::string suffix = "+vh";
    const bool variable_h = spec.size() > suffix.size() && spec.compare(spec.size() - suffix.size(), suffix.size(), suffix) == 0;
    const std::string method = variable_h ? spec.substr(0, spec.size() - suffix.size()) : spec;
    if (variable_h && method == "vslsph") {
      std::cerr << "--methods: vslsph's h is always variable (no \"vslsph+vh\")\n";
      return 2;
    }
    Scene run_scene = scene;
    if (variable_h) {
      if (method != scene.solver.method) run_scene.solver.params = nlohmann::json::object();
      run_scene.solver.method = method;
      run_scene.solver.params["smoothing_length"] = {{"mode", "variable"}};
    }
    auto* b = benchmark::RegisterBenchmark(name.c_str(), [run_scene, method, config](benchmark::State& st) {
      if (run_scene.dimension == 2) run_method<2>(st, run_scene, method, config.time_s, config.skin_fraction);
      else run_method<3>(st, run_scene, method, config.time_s, config.skin_fraction);
    });
    b->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
