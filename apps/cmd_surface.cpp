// vslsph surface SCENE: particle frames -> level-set VDBs (and meshes).
#include <fmt/format.h>

#include "apps/cli.h"
#include "render/render_settings.h"
#include "render/world_builder.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "surface/surface_stage.h"

namespace vslsph::cli {

Command add_surface_command(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "surface", "Build level sets from the particle frames: surface/surface_NNNN.vdb (grids \"surface\" and "
                 "\"vel\"), and mesh/mesh_NNNN.ply with --mesh; skips finished frames unless --force");
  struct Args {
    std::string scene, out, frames;
    double voxel = 0;
    int threads = 0;
    bool force = false, mesh = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("scene", a->scene, "Scene file (JSON)")->required();
  sub->add_option("--out", a->out, "Output folder holding particles/ (default: out/<scene name>)");
  sub->add_option("--frames", a->frames, "Frame range A-B (from 1); default: every frame simulated so far");
  sub->add_option("--voxel", a->voxel, "Voxel size in metres (default: surface.voxel_size of the scene)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--threads", a->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--force", a->force, "Rewrite frames whose outputs exist");
  sub->add_flag("--mesh", a->mesh, "Also write triangle meshes (binary PLY), as surface.mesh does");
  return {sub, [a] {
            set_threads(a->threads);
            const Scene scene = load_scene(a->scene);
            SurfaceOptions opt;
            opt.out_dir = a->out;
            if (!a->frames.empty()) {
              parse_frame_range(a->frames, &opt.first_frame, &opt.last_frame);
              opt.frames_given = true;
            }
            opt.voxel_size_m = a->voxel;
            opt.force = a->force;
            opt.mesh = a->mesh;
            // The meshes are the renderer's (at the scene's image size): cut off where it draws no wall.
            if (opt.mesh || parse_surface_params(scene).mesh)
              opt.mesh_cut = render::undrawn_domain_faces(scene, render::parse_render_settings(scene));
            auto progress = make_console_progress();
            const SurfaceSummary s = run_surface_stage(scene, opt, progress.get());
            progress.reset();
            if (const int code = report_stop("surface")) return code;
            const std::string dir = opt.out_dir.empty() ? default_output_dir(scene.name) : opt.out_dir;
            fmt::print(stderr, "{}: {} surface frames written, {} already complete, voxel {:g} m, {:.1f} s\n", dir,
                       s.frames_written, s.frames_skipped, s.voxel_size_m, s.wall_s);
            if (s.frames_missing > 0)
              fmt::print(stderr, "{}: {} frames have no particle file yet (run `vslsph simulate` first)\n", dir,
                         s.frames_missing);
            if (s.frames_written == 0 && s.frames_skipped == 0) {
              fmt::print(stderr, "error: {}: no particle frames found in {}/particles\n", scene.file, dir);
              return int(kRuntimeError);
            }
            if (s.too_small > 0)
              fmt::print(stderr,
                         "warning: {} of {} particles were too small for the voxel size and were not "
                         "rasterised (see the frame lines above)\n",
                         s.too_small, s.particles);
            return int(kOk);
          }};
}

}  // namespace vslsph::cli
