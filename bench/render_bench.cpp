// Render throughput: Embree primary and shadow rays (Mrays/s) and seconds per
// 1280x720 frame at 16 spp for the 3D dam break's camera, sun and sky.
//
// The fluid mesh is the surface stage's mesh when VSLSPH_BENCH_MESH names a
// PLY file (e.g. out/dam_break_3d/mesh/mesh_0025.ply); otherwise a synthetic
// stand-in of the same size class: the initial water column of
// scenes/dam_break_3d.json (0.96 x 0.96 x 1.14 m) tessellated at 0.01 m
// (about 124k triangles, like a level-set mesh at voxel 0.01 m) with a wavy top.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>

#include "render/camera.h"
#include "render/integrator.h"
#include "render/mesh_io.h"
#include "render/world_builder.h"
#include "sim/scene.h"

namespace {

using namespace vslsph;
using namespace vslsph::render;

/// A box of quads of about `step` metres, top face (y = hi) displaced by waves.
TriangleMesh synthetic_water_column(const Vec3f& lo, const Vec3f& hi, float step) {
  TriangleMesh m;
  const auto face = [&](Vec3f origin, Vec3f u, Vec3f v) {
    const int nu = std::max(1, int(std::lround(u.norm() / step))), nv = std::max(1, int(std::lround(v.norm() / step)));
    TriangleMesh f;
    for (int j = 0; j <= nv; ++j)
      for (int i = 0; i <= nu; ++i) {
        Vec3f p = origin + u * (float(i) / nu) + v * (float(j) / nv);
        if (p.y() > hi.y() - 1e-6f) p.y() += 0.03f * std::sin(9 * p.x()) * std::cos(7 * p.z());
        f.vertices.push_back(p);
      }
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        const auto a = std::uint32_t(j * (nu + 1) + i), b = a + 1, c = a + std::uint32_t(nu + 1), d = c + 1;
        f.triangles.push_back({a, b, d});
        f.triangles.push_back({a, d, c});
      }
    append_mesh(&m, f);
  };
  const Vec3f d = hi - lo, x(d.x(), 0, 0), y(0, d.y(), 0), z(0, 0, d.z());
  face(lo, y, x);
  face(lo + z, x, y);
  face(lo, z, y);
  face(lo + x, y, z);
  face(lo, x, z);
  face(lo + y, z, x);
  compute_vertex_normals(&m);
  return m;
}

struct Fixture {
  Scene scene;
  RenderSettings settings;
  std::unique_ptr<RenderWorld> world;
  bool real_mesh = false;

  Fixture() : scene(load_scene(std::string(VSLSPH_SOURCE_DIR) + "/scenes/dam_break_3d.json")) {
    settings = parse_render_settings(scene);
    settings.width = 1280;
    settings.height = 720;
    settings.spp = 16;
    TriangleMesh fluid;
    if (const char* path = std::getenv("VSLSPH_BENCH_MESH")) {
      fluid = load_mesh(path);
      real_mesh = true;
    } else {
      fluid = synthetic_water_column(Vec3f(0, 0, 0), Vec3f(0.96f, 0.96f, 1.14f), 0.01f);
    }
    world = build_world(settings, fluid, load_obstacles(scene, settings));
  }
};

Fixture& fixture() {
  static Fixture f;  // built once per process (BVH build is not what is measured)
  return f;
}

void BM_PrimaryRays(benchmark::State& state) {
  Fixture& f = fixture();
  const Camera cam(f.settings.camera, f.settings.width, f.settings.height);
  std::int64_t rays = 0, hits = 0;
  for (auto _ : state) {
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : hits)
    for (int y = 0; y < f.settings.height; ++y)
      for (int x = 0; x < f.settings.width; ++x) {
        Hit h;
        hits += f.world->rays.intersect(cam.position(), cam.direction(x + 0.5f, y + 0.5f), 0, 1e30f, kMaskAll, &h);
      }
    rays += std::int64_t(f.settings.width) * f.settings.height;
  }
  state.counters["Mrays/s"] = benchmark::Counter(double(rays) / 1e6, benchmark::Counter::kIsRate);
  state.counters["rays"] = double(rays);
  state.counters["hit_fraction"] = double(hits) / double(rays);
  state.counters["triangles"] = double(f.world->rays.triangle_count());
  state.counters["real_mesh"] = f.real_mesh;
}
BENCHMARK(BM_PrimaryRays)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_ShadowRays(benchmark::State& state) {
  Fixture& f = fixture();
  const Camera cam(f.settings.camera, f.settings.width, f.settings.height);
  std::vector<Vec3f> origins;  // primary hit points, offset along the normal
  for (int y = 0; y < f.settings.height; ++y)
    for (int x = 0; x < f.settings.width; ++x) {
      Hit h;
      if (f.world->rays.intersect(cam.position(), cam.direction(x + 0.5f, y + 0.5f), 0, 1e30f, kMaskAll, &h))
        origins.push_back(h.position + 1e-4f * (h.geometric_normal.dot(f.settings.sun.direction) > 0 ? 1.0f : -1.0f) *
                                           h.geometric_normal);
    }
  std::int64_t rays = 0, blocked = 0;
  const Vec3f sun = f.settings.sun.direction;
  for (auto _ : state) {
#pragma omp parallel for schedule(static) reduction(+ : blocked)
    for (std::size_t i = 0; i < origins.size(); ++i) blocked += f.world->rays.occluded(origins[i], sun, 0, 1e30f, kMaskAll);
    rays += std::int64_t(origins.size());
  }
  state.counters["Mrays/s"] = benchmark::Counter(double(rays) / 1e6, benchmark::Counter::kIsRate);
  state.counters["rays"] = double(rays);
  state.counters["occluded_fraction"] = double(blocked) / double(std::max<std::int64_t>(rays, 1));
}
BENCHMARK(BM_ShadowRays)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_Frame1280x720At16spp(benchmark::State& state) {
  Fixture& f = fixture();
  RenderStats total;
  for (auto _ : state) {
    RenderStats s;
    benchmark::DoNotOptimize(render_image(*f.world, f.settings, 1, &s));
    total.primary_rays += s.primary_rays;
    total.specular_rays += s.specular_rays;
    total.shadow_rays += s.shadow_rays;
    total.seconds += s.seconds;
  }
  state.counters["s/frame"] = total.seconds / double(state.iterations());
  state.counters["primary"] = double(total.primary_rays) / double(state.iterations());
  state.counters["specular"] = double(total.specular_rays) / double(state.iterations());
  state.counters["shadow"] = double(total.shadow_rays) / double(state.iterations());
  state.counters["Mrays/s_all"] =
      double(total.primary_rays + total.specular_rays + total.shadow_rays) / 1e6 / std::max(total.seconds, 1e-9);
}
BENCHMARK(BM_Frame1280x720At16spp)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
