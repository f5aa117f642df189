// Surface stage throughput: one particle frame -> rasterise (ParticlesToLevelSet,
// per-particle radius) + the scene's default filters + write the VDB, at voxel
// = particle radius and at half of it.
//
// The frame is VSLSPH_BENCH_FRAME (a particles_NNNN.vdb of the simulate stage,
// e.g. out/dam_break_3d/particles/particles_0005.vdb) with the surface section
// of VSLSPH_BENCH_SCENE (default scenes/dam_break_3d.json); without a frame it
// is the scene's initial state (the resting column, 131328 particles).
// Counters: particles, too_small, active voxels, VDB file bytes, the
// rasterise / filter / write split in ms, and process_cpu_ms, the CPU time of
// all threads per frame (on a shared machine the wall time depends on the
// load; the CPU time much less).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "sim/io/particle_frame.h"
#include "sim/scene.h"
#include "sim/simulation.h"
#include "surface/level_set.h"
#include "surface/surface_params.h"
#include "surface/surface_stage.h"

namespace {

using namespace vslsph;

const Scene& bench_scene() {
  static const Scene scene = [] {
    const char* path = std::getenv("VSLSPH_BENCH_SCENE");
    return load_scene(path ? path : std::string(VSLSPH_SOURCE_DIR) + "/scenes/dam_break_3d.json");
  }();
  return scene;
}

const ParticleFrame& bench_frame() {
  static const ParticleFrame frame = [] {
    if (const char* path = std::getenv("VSLSPH_BENCH_FRAME")) return read_particle_frame_vdb(path);
    const Simulation<3> sim(bench_scene());
    const auto& f = sim.world().fluid;
    ParticleFrame out;
    for (std::size_t i = 0; i < f.size(); ++i) {
      out.position.push_back({float(f.x[i][0]), float(f.x[i][1]), float(f.x[i][2])});
      out.velocity.push_back({float(f.v[i][0]), float(f.v[i][1]), float(f.v[i][2])});
      out.pscale.push_back(float(sim.world().particle_radius * f.h[i] / f.h0[i]));
      out.h.push_back(float(f.h[i]));
      out.density.push_back(float(f.rho[i]));
      out.neighbors.push_back(0);
      out.id.push_back(f.id[i]);
    }
    return out;
  }();
  return frame;
}

/// state.range(0): voxel size as a per-mille of the particle radius;
/// state.range(1): OpenVDB's Rmin in hundredths of a voxel (0: the scene's);
/// state.range(2): surface.method, 0 "spheres", 1 "density" (with the
/// scene's other surface keys; the method's own defaults otherwise).
/// At voxel = r the default spheres (1.24 r) are under the default Rmin of
/// 1.5 voxels and are skipped (counted in too_small), hence the Rmin 1.0 run.
void BM_SurfaceFrame(benchmark::State& state) {
  const Scene& scene = bench_scene();
  const ParticleFrame& frame = bench_frame();
  Scene method_scene = scene;
  method_scene.json["surface"]["method"] = state.range(2) == 1 ? "density" : "spheres";
  const SurfaceParams surface_params = parse_surface_params(method_scene);
  LevelSetParams params = surface_params.level_set;
  params.voxel_size_m = scene.particle_radius * double(state.range(0)) / 1000.0;
  if (state.range(1) > 0) params.min_radius_voxels = double(state.range(1)) / 100.0;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("vslsph_surface_bench_" + std::to_string(state.range(0)) + "_" +
                             std::to_string(state.range(1)) + "_" + std::to_string(state.range(2)) + ".vdb"))
                               .string();
  RasterStats last;
  double raster_s = 0, filter_s = 0, write_s = 0;
  std::size_t voxels = 0, too_small = 0;
  // The stage's contact with the scene's walls and obstacles, at this voxel (built once, as the stage does).
  SurfaceParams at_voxel = surface_params;
  at_voxel.level_set.voxel_size_m = params.voxel_size_m;
  const SceneSolids solids = scene_solids(scene, at_voxel);
  const std::clock_t cpu0 = std::clock();
  for (auto _ : state) {
    const SurfaceVolume volume = build_surface(frame, params, solids.contact);
    const auto t0 = std::chrono::steady_clock::now();
    volume.write_vdb(path, 1, frame.time_s, surface_params.vdb);
    write_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    raster_s += volume.stats().rasterise_s;
    filter_s += volume.stats().filter_s;
    voxels = volume.active_voxels();
    too_small = volume.stats().too_small;
    last = volume.stats();
  }
  const double cpu_s = double(std::clock() - cpu0) / CLOCKS_PER_SEC;  // every thread of the process
  const double n = double(state.iterations());
  state.counters["process_cpu_ms"] = 1e3 * cpu_s / n;
  state.counters["particles"] = double(frame.size());
  state.counters["voxel_mm"] = 1e3 * params.voxel_size_m;
  state.counters["rmin_voxels"] = params.min_radius_voxels;
  state.counters["too_small"] = double(too_small);
  state.counters["active_voxels"] = double(voxels);
  state.counters["vdb_bytes"] = double(std::filesystem::file_size(path));
  state.counters["rasterise_ms"] = 1e3 * raster_s / n;
  state.counters["filter_ms"] = 1e3 * filter_s / n;
  state.counters["write_ms"] = 1e3 * write_s / n;
  state.counters["total_ms"] = 1e3 * (raster_s + filter_s + write_s) / n;
  if (state.range(2) == 1) {
    state.counters["surface_blocks"] = double(last.surface_blocks);
    state.counters["interior_blocks"] = double(last.interior_blocks);
    state.counters["droplets"] = double(last.droplets);
    state.counters["rebuild_ms"] = 1e3 * last.rebuild_s;
    state.counters["droplets_ms"] = 1e3 * last.droplets_s;
  }
  std::filesystem::remove(path);
}
// The spheres runs are the "before" of docs/benchmarks.md, the density runs the "after" (one run, one frame).
BENCHMARK(BM_SurfaceFrame)
    ->Args({1000, 0, 0})
    ->Args({1000, 100, 0})
    ->Args({500, 0, 0})
    ->Args({1000, 0, 1})
    ->Args({500, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
