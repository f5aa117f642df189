// vslsph render SCENE: ray-traced frames (Embree) of the surface meshes.
#include <fmt/format.h>

#include "apps/cli.h"
#include "render/render_stage.h"
#include "sim/run.h"
#include "sim/scene.h"

namespace vslsph::cli {

Command add_render_command(CLI::App& app) {
  auto* sub = app.add_subcommand("render", "Ray trace the surface meshes (mesh/mesh_NNNN.ply) with the scene's "
                                           "obstacles, ground, sun and sky: frames/frame_NNNN.png");
  struct Args {
    std::string scene, out, frames;
    int width = 0, height = 0, spp = 0, threads = 0;
    long seed = -1;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("scene", a->scene, "Scene file (JSON)")->required();
  sub->add_option("--out", a->out, "Output folder holding mesh/ (default: out/<scene name>)");
  sub->add_option("--frames", a->frames, "Frame range A-B (from 1); default: all");
  sub->add_option("--width", a->width, "Image width in pixels (default: render.width, 1280)")->check(CLI::Range(2, 16384));
  sub->add_option("--height", a->height, "Image height in pixels (default: render.height, 720)")->check(CLI::Range(2, 16384));
  sub->add_option("--spp", a->spp, "Samples per pixel (default: render.spp, 16)")->check(CLI::Range(1, 65536));
  sub->add_option("--seed", a->seed, "Random seed (default: render.seed, 1)")->check(CLI::NonNegativeNumber);
  sub->add_option("--threads", a->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--force", a->force, "Re-render frames whose PNG is up to date");
  return {sub, [a] {
            set_threads(a->threads);
            const Scene scene = load_scene(a->scene);
            render::RenderOptions opt;
            opt.out_dir = a->out;
            if (!a->frames.empty()) parse_frame_range(a->frames, &opt.first_frame, &opt.last_frame);
            opt.width = a->width;
            opt.height = a->height;
            opt.spp = a->spp;
            opt.seed = a->seed;
            opt.force = a->force;
            auto progress = make_console_progress();
            const render::RenderSummary s = render::render_frames(scene, opt, progress.get());
            progress.reset();
            if (const int code = report_stop("render")) return code;
            const std::string dir = opt.out_dir.empty() ? default_output_dir(scene.name) : opt.out_dir;
            const std::uint64_t rays = s.rays.primary_rays + s.rays.specular_rays + s.rays.shadow_rays;
            fmt::print(stderr, "{}/frames: {} frames rendered, {} up to date, {:.1f} s ({:.2f} Mrays/s)\n", dir,
                       s.frames_written, s.frames_skipped, s.wall_s,
                       s.rays.seconds > 0 ? double(rays) / 1e6 / s.rays.seconds : 0.0);
            return int(kOk);
          }};
}

}  // namespace vslsph::cli
