#include "render/render_stage.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "render/frame_files.h"
#include "render/mesh_io.h"
#include "render/render_settings.h"
#include "render/world_builder.h"
#include "sim/json_reader.h"
#include "sim/run.h"
#include "surface/spray_points.h"
#include "surface/triangle_mesh.h"

namespace vslsph::render {
namespace {

// The surface stage's own binary PLY, read with its own reader (surface/triangle_mesh.h): it checks every
// index, and assimp 5.2's post-processing crashed on a valid 177k-face fluid mesh of the demo (frame 20).
TriangleMesh load_fluid_mesh(const std::string& path) {
  const vslsph::TriangleMesh in = read_mesh_ply(path);
  TriangleMesh mesh;
  mesh.vertices.reserve(in.vertices.size());
  for (const auto& v : in.vertices) mesh.vertices.emplace_back(v[0], v[1], v[2]);
  mesh.triangles.reserve(in.faces.size());
  for (const auto& f : in.faces)
    mesh.triangles.push_back({std::uint32_t(f[0]), std::uint32_t(f[1]), std::uint32_t(f[2])});
  compute_vertex_normals(&mesh);
  return mesh;
}

std::vector<Eigen::Vector4f> load_spray(const std::string& path, float radius_scale) {
  const SprayPoints in = read_spray_ply(path);
  std::vector<Eigen::Vector4f> spheres(in.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    spheres[i] = Eigen::Vector4f(in.position[i][0], in.position[i][1], in.position[i][2], radius_scale * in.radius[i]);
  return spheres;
}

}  // namespace

RenderSummary render_frames(const Scene& scene, const RenderOptions& opt, Progress* progress) {
  if (scene.dimension != 3)
    throw InputError(scene.file, "dimension", "render needs a 3D scene (a 2D scene has no surface mesh): use preview");
  RenderSettings s = parse_render_settings(scene, opt.width, opt.height);
  if (opt.spp > 0) s.spp = opt.spp;
  if (opt.seed >= 0) s.seed = std::uint64_t(opt.seed);
  const std::string out = opt.out_dir.empty() ? default_output_dir(scene.name) : opt.out_dir;
  int first = opt.first_frame, last = opt.last_frame;
  try {
    resolve_frame_range(scene.frame_count(), &first, &last);
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.file, "", e.what());
  }
  const ObstacleAssets obstacles = load_obstacles(scene, s);
  std::vector<std::string> static_inputs = {scene.file};
  for (const auto& o : scene.obstacles) static_inputs.push_back(o.mesh.path);

  // The meshes' cut (surface stage) should be the one these walls and this camera ask for.
  const std::string cut_tag = undrawn_domain_faces(scene, s).tag();
  bool warned_cut = false;
  RenderSummary summary;
  const auto start = std::chrono::steady_clock::now();
  double frame_seconds = 0;  // of rendered frames, for the ETA
  for (int frame = first; frame <= last; ++frame) {
    if (progress && progress->cancelled()) {
      summary.cancelled = true;
      break;
    }
    const std::string mesh_path = frame_path(out + "/mesh", "mesh", frame, "ply");
    const std::string png_path = frame_path(out + "/frames", "frame", frame, "png");
    if (!file_exists(mesh_path))
      throw std::runtime_error(mesh_path + ": no surface mesh for frame " + std::to_string(frame) +
                               " (run `vslsph surface " + scene.file + " --mesh` first)");
    // Spray points, when the surface stage wrote them (surface.spray "points").
    const std::string spray_path = frame_path(out + "/spray", "spray", frame, "ply");
    const bool spray = file_exists(spray_path);
    std::vector<std::string> inputs = static_inputs;
    inputs.push_back(mesh_path);
    if (spray) inputs.push_back(spray_path);
    if (!opt.force && output_up_to_date(png_path, inputs)) {
      ++summary.frames_skipped;
      continue;
    }
    const auto frame_start = std::chrono::steady_clock::now();
    if (!warned_cut && read_ply_comment(mesh_path, "vslsph_cut") != cut_tag) {
      warned_cut = true;
      fmt::print(stderr,
                 "warning: {} was cut off for other walls or another camera than this render's (walls, camera, "
                 "image size): water may show outside the box or against a wall; rerun `vslsph surface {} --mesh "
                 "--force` (or `vslsph run`)\n",
                 mesh_path, scene.file);
    }
    const TriangleMesh fluid = load_fluid_mesh(mesh_path);
    const auto world =
        build_world(s, fluid, obstacles, spray ? load_spray(spray_path, s.spray_radius_scale) : std::vector<Eigen::Vector4f>{});
    const int done_before = summary.frames_written;
    const int remaining = last - frame + 1;
    double next_report = 0.1;  // within-frame progress every 10 %: a log line each in non-terminal output
    const auto report = [&](double fraction) {
      if (!progress || fraction < next_report) return;
      next_report = std::floor(fraction * 10 + 1) / 10;
      ProgressInfo p;
      p.stage = "render";
      p.frame = frame;
      p.first_frame = first;
      p.last_frame = last;
      p.fraction = (double(frame - first) + fraction) / double(last - first + 1);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - frame_start).count();
      const double per_frame = done_before > 0 ? frame_seconds / done_before : (fraction > 0.05 ? elapsed / fraction : -1);
      p.eta_s = per_frame < 0 ? -1 : per_frame * (remaining - fraction);
      progress->update(p);
    };
    RenderStats stats;
    const Image img = render_image(*world, s, frame, &stats, report);
    write_png(png_path, tone_map(img, s.exposure, s.tone_map));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - frame_start).count();
    frame_seconds += seconds;
    ++summary.frames_written;
    summary.rays.primary_rays += stats.primary_rays;
    summary.rays.specular_rays += stats.specular_rays;
    summary.rays.shadow_rays += stats.shadow_rays;
    summary.rays.seconds += stats.seconds;
    if (progress) {
      ProgressInfo p;
      p.stage = "render";
      p.frame = frame;
      p.first_frame = first;
      p.last_frame = last;
      p.fraction = double(frame - first + 1) / double(last - first + 1);
      p.eta_s = frame_seconds / summary.frames_written * (last - frame);
      p.message = fmt::format("[render] frame {} -> {}: {} triangles, {} spray points, {}x{} at {} spp, {:.2f} s, {:.2f} Mrays/s",
                              frame, png_path, world->rays.triangle_count(), world->rays.sphere_count(), s.width, s.height, s.spp, seconds,
                              double(stats.primary_rays + stats.specular_rays + stats.shadow_rays) / 1e6 /
                                  std::max(stats.seconds, 1e-9));
      progress->update(p);
    }
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace vslsph::render
