#include "surface/surface_stage.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "sim/io/particle_frame.h"
#include "sim/json_reader.h"
#include "sim/run.h"
#include "surface/level_set.h"
#include "surface/triangle_mesh.h"

namespace vslsph {
namespace fs = std::filesystem;

SceneSolids scene_solids(const Scene& scene, const SurfaceParams& params) {
  SceneSolids s;
  if (!(params.into_solids_m > 0) || (!scene.domain_walls && scene.obstacles.empty())) return s;
  const double dx = params.level_set.voxel_size_m;
  s.contact.offset_m = 1.5 * dx;  // past the liquid's face that lies on the solid's
  s.contact.depth_m = std::max(params.into_solids_m, 2 * dx);
  const std::vector<double> none;
  s.field = std::make_unique<SolidField>(scene.domain_walls ? scene.domain.min : none,
                                         scene.domain_walls ? scene.domain.max : none, scene.obstacles, dx,
                                         s.contact.offset_m + s.contact.depth_m + 2 * dx);
  s.contact.solids = s.field.get();
  return s;
}

SurfaceSummary run_surface_stage(const Scene& scene, const SurfaceOptions& opt, Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  if (scene.dimension != 3)
    throw InputError(scene.file, "dimension",
                     "the surface stage needs a 3D scene (2D scenes are previewed, not surfaced: "
                     "use `vslsph preview`)");
  SurfaceParams params = parse_surface_params(scene);
  if (opt.voxel_size_m < 0) throw InputError(scene.file, "--voxel", "expected a voxel size > 0 (m)");
  if (opt.voxel_size_m > 0) params.level_set.voxel_size_m = opt.voxel_size_m;
  const bool mesh = params.mesh || opt.mesh;

  const int last = checked_last_frame(scene, opt.first_frame, opt.last_frame);
  const std::string dir = opt.out_dir.empty() ? default_output_dir(scene.name) : opt.out_dir;
  const std::string part_dir = (fs::path(dir) / "particles").string();
  const std::string surf_dir = (fs::path(dir) / "surface").string();
  const std::string mesh_dir = (fs::path(dir) / "mesh").string();
  const std::string spray_dir = (fs::path(dir) / "spray").string();
  const bool spray = params.level_set.method == LevelSetParams::Method::kDensity &&
                     params.level_set.spray == LevelSetParams::Spray::kPoints && params.level_set.droplet_radius_m > 0;

  SurfaceSummary summary;
  summary.voxel_size_m = params.level_set.voxel_size_m;
  const double rmin_m = params.level_set.min_radius_voxels * params.level_set.voxel_size_m;
  const SceneSolids solids = scene_solids(scene, params);  // once for the sequence: they do not move
  int done = 0;
  for (int frame = opt.first_frame; frame <= last; ++frame, ++done) {
    if (progress && progress->cancelled()) break;
    const std::string in = frame_path(part_dir, "particles", frame, "vdb");
    const std::string vdb = frame_path(surf_dir, "surface", frame, "vdb");
    const std::string ply = frame_path(mesh_dir, "mesh", frame, "ply");
    const std::string spray_ply = frame_path(spray_dir, "spray", frame, "ply");
    // A mesh cut for other walls or another camera (SurfaceOptions::mesh_cut) is not done.
    const bool mesh_done = !mesh || (fs::exists(ply) && read_ply_comment(ply, "vslsph_cut") == opt.mesh_cut.tag());
    if (!opt.force && fs::exists(vdb) && mesh_done && (!spray || fs::exists(spray_ply))) {
      ++summary.frames_skipped;
      continue;
    }
    if (!fs::exists(in)) {
      if (opt.frames_given)
        throw std::runtime_error(in + ": no particle frame (run `vslsph simulate " + scene.file +
                                 "` first, with the same --out)");
      ++summary.frames_missing;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const ParticleFrame particles = read_particle_frame_vdb(in);
    if (particles.dimension != 3)
      throw std::runtime_error(in + ": a " + std::to_string(particles.dimension) +
                               "D particle frame; the surface stage needs 3D frames");
    const SurfaceVolume surface = build_surface(particles, params.level_set, solids.contact);
    // The VDB last: it marks the frame complete for the next run and for render.
    if (spray) {
      write_spray_ply(spray_ply, surface.spray());
    } else {
      std::error_code ignored;  // a spray file of an earlier run with spray points would be drawn by render
      fs::remove(spray_ply, ignored);
    }
    std::size_t triangles = 0;
    if (mesh) {
      const TriangleMesh m = surface.mesh(params.mesh_adaptivity, 0, opt.mesh_cut);
      write_mesh_ply(ply, m, {"vslsph_cut " + opt.mesh_cut.tag()});
      triangles = m.faces.size();
    }
    surface.write_vdb(vdb, frame, particles.time_s, params.vdb);
    const RasterStats& s = surface.stats();
    summary.too_small += s.too_small;
    summary.particles += s.particles;
    ++summary.frames_written;
    if (progress) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ProgressInfo info;
      info.stage = "surface";
      info.frame = frame;
      info.first_frame = opt.first_frame;
      info.last_frame = last;
      info.fraction = double(done + 1) / double(last - opt.first_frame + 1);
      info.eta_s = wall * (1 - info.fraction) / info.fraction;
      info.message = fmt::format(
          "frame {:4d}  particles {}  sphere radius {:.4f}-{:.4f} m  voxels {}  {:.2f} MB{}{}  {:.2f} s", frame,
          s.particles, s.min_sphere_radius_m, s.max_sphere_radius_m, surface.active_voxels(),
          double(fs::file_size(vdb)) / 1e6, mesh ? fmt::format("  triangles {}", triangles) : "",
          spray ? fmt::format("  spray {}", surface.spray().size()) : "",
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (s.too_small > 0)
        info.message += fmt::format(
            "\n  warning: frame {}: {} of {} particles have a sphere radius below {:.4f} m ({} voxels) and "
            "were NOT rasterised; use a smaller --voxel (now {:g} m) or surface.min_radius",
            frame, s.too_small, s.particles, rmin_m, params.level_set.min_radius_voxels,
            params.level_set.voxel_size_m);
      progress->update(info);
    }
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace vslsph
