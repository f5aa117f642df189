// vslsph preview SCENE: OSMesa particle previews coloured by h, neighbours, density or speed.
#include <fmt/format.h>

#include "apps/cli.h"
#include "render/preview/preview_stage.h"
#include "sim/run.h"
#include "sim/scene.h"

namespace vslsph::cli {

Command add_preview_command(CLI::App& app) {
  auto* sub = app.add_subcommand("preview", "Draw the particle frames headless (OSMesa) coloured by a quantity "
                                            "with a legend: preview/preview_NNNN.png");
  struct Args {
    std::string scene, out, frames, color;
    int width = 0, height = 0;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("scene", a->scene, "Scene file (JSON)")->required();
  sub->add_option("--out", a->out, "Output folder holding particles/ (default: out/<scene name>)");
  sub->add_option("--frames", a->frames, "Frame range A-B (from 1); default: all");
  sub->add_option("--color", a->color, "Colour by h, neighbors, density or speed (default: preview.color)")
      ->check(CLI::IsMember({"h", "neighbors", "density", "speed"}));
  sub->add_option("--width", a->width, "Image width in pixels (default: preview.width, 1280)")->check(CLI::Range(16, 16384));
  sub->add_option("--height", a->height, "Image height in pixels (default: from the domain)")->check(CLI::Range(16, 16384));
  sub->add_flag("--force", a->force, "Redraw frames whose PNG is up to date");
  return {sub, [a] {
            const Scene scene = load_scene(a->scene);
            render::PreviewOptions opt;
            opt.out_dir = a->out;
            if (!a->frames.empty()) parse_frame_range(a->frames, &opt.first_frame, &opt.last_frame);
            opt.color = a->color;
            opt.width = a->width;
            opt.height = a->height;
            opt.force = a->force;
            auto progress = make_console_progress();
            const render::PreviewSummary s = render::preview_frames(scene, opt, progress.get());
            progress.reset();
            if (const int code = report_stop("preview")) return code;
            const std::string dir = opt.out_dir.empty() ? default_output_dir(scene.name) : opt.out_dir;
            fmt::print(stderr, "{}/preview: {} frames drawn, {} up to date, {:.1f} s\n", dir, s.frames_written,
                       s.frames_skipped, s.wall_s);
            return int(kOk);
          }};
}

}  // namespace vslsph::cli
