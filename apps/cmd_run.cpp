// vslsph run SCENE: every stage in turn: simulate, surface (3D), render and/or
// preview (as the scene's "output" section asks), video.
#include <fmt/format.h>

#include <filesystem>

#include "apps/cli.h"
#include "apps/stage_video.h"
#include "render/frame_files.h"
#include "render/output_settings.h"
#include "render/preview/preview_stage.h"
#include "render/render_settings.h"
#include "render/render_stage.h"
#include "render/world_builder.h"
#include "sim/json_reader.h"
#include "sim/run.h"
#include "sim/scene.h"
#include "surface/surface_stage.h"
#include "surface/triangle_mesh.h"

namespace vslsph::cli {

namespace {

/// Runs the surface stage (with meshes) on every frame whose mesh is missing,
/// older than its particle frame or cut for other walls or another camera
/// (render::undrawn_domain_faces); returns the number of frames surfaced.
int surface_stale_frames(const Scene& scene, const std::string& out, int first, int last, int width, int height,
                         Progress* progress) {
  // The meshes are the renderer's: cut off where it draws no wall (the liquid goes on into walls it draws).
  const BoxCut mesh_cut = render::undrawn_domain_faces(scene, render::parse_render_settings(scene, width, height));
  int surfaced = 0;
  for (int f = first; f <= last;) {
    const auto stale = [&](int k) {
      const std::string mesh = frame_path(out + "/mesh", "mesh", k, "ply");
      return !render::output_up_to_date(mesh, {frame_path(out + "/particles", "particles", k, "vdb")}) ||
             read_ply_comment(mesh, "vslsph_cut") != mesh_cut.tag();  // cut for other walls or another camera
    };
    if (!stale(f)) {
      ++f;
      continue;
    }
    int g = f;
    while (g < last && stale(g + 1)) ++g;
    SurfaceOptions opt;
    opt.out_dir = out;
    opt.first_frame = f;
    opt.last_frame = g;
    opt.frames_given = true;
    opt.mesh = true;
    opt.mesh_cut = mesh_cut;
    opt.force = true;  // these outputs are older than their particles (or missing)
    surfaced += run_surface_stage(scene, opt, progress).frames_written;
    f = g + 1;
  }
  return surfaced;
}

/// The video of `from` unless it is newer than every one of its frames.
std::string video_if_stale(const Scene& scene, const std::string& out, const std::string& from, int first, int last,
                           const render::OutputSettings& o) {
  const bool preview = from == "preview";
  const std::string mp4 = video_path(out, scene, preview);
  std::vector<std::string> frames = {scene.file};
  for (int f = first; f <= last; ++f)
    frames.push_back(frame_path(out + (preview ? "/preview" : "/frames"), preview ? "preview" : "frame", f, "png"));
  if (render::output_up_to_date(mp4, frames)) return mp4 + " (up to date)";
  return run_video(scene, out, from, first, last, o.fps, o.crf);
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto* sub = app.add_subcommand("run", "Run every stage: simulate, surface + render (3D) and/or preview (as the "
                                        "scene's output section says), video; each stage resumes");
  struct Args {
    std::string scene, out, frames, images;
    int threads = 0, spp = 0, width = 0, height = 0;
    bool force = false, no_video = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("scene", a->scene, "Scene file (JSON)")->required();
  sub->add_option("--out", a->out, "Output folder (default: out/<scene name>)");
  sub->add_option("--frames", a->frames, "Frame range A-B (from 1); default: all");
  sub->add_option("--images", a->images, "Override output.images: render, preview or both")
      ->check(CLI::IsMember({"render", "preview", "both"}));
  sub->add_option("--threads", a->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_option("--spp", a->spp, "Render samples per pixel (default: render.spp)")->check(CLI::Range(1, 65536));
  sub->add_option("--width", a->width, "Image width for render and preview")->check(CLI::Range(16, 16384));
  sub->add_option("--height", a->height, "Image height for render and preview")->check(CLI::Range(16, 16384));
  sub->add_flag("--force", a->force, "Recompute every stage's outputs");
  sub->add_flag("--no-video", a->no_video, "Skip the video stage");
  return {sub, [a] {
            set_threads(a->threads);
            const Scene scene = load_scene(a->scene);
            render::OutputSettings o = render::parse_output_settings(scene);
            if (!a->images.empty()) {
              if (a->images != "preview" && scene.dimension != 3)
                throw InputError(scene.file, "--images", "a 2D scene has no surface to render: use preview");
              o.render = a->images != "preview";
              o.preview = a->images != "render";
            }
            const std::string out = a->out.empty() ? default_output_dir(scene.name) : a->out;
            int first = 1, last = scene.frame_count();
            if (!a->frames.empty()) parse_frame_range(a->frames, &first, &last);

            auto progress = make_console_progress();
            SimulateOptions sim;
            sim.out_dir = out;
            sim.first_frame = first;
            sim.last_frame = last;
            sim.force = a->force;
            const SimulateSummary ss = simulate(scene, sim, progress.get());
            if (const int code = report_stop("run")) return code;
            fmt::print(stderr, "\n[run] simulate: {} frames written, {} steps, {:.1f} s\n", ss.frames_written, ss.steps,
                       ss.wall_s);
            std::vector<std::string> videos;
            if (o.render) {
              const int surfaced = surface_stale_frames(scene, out, first, last, a->width, a->height, progress.get());
              if (const int code = report_stop("run")) return code;
              fmt::print(stderr, "\n[run] surface: {} frames meshed\n", surfaced);
              render::RenderOptions ro;
              ro.out_dir = out;
              ro.first_frame = first;
              ro.last_frame = last;
              ro.force = a->force;
              ro.spp = a->spp;
              ro.width = a->width;
              ro.height = a->height;
              const render::RenderSummary rs = render::render_frames(scene, ro, progress.get());
              if (const int code = report_stop("run")) return code;
              fmt::print(stderr, "\n[run] render: {} frames, {:.1f} s\n", rs.frames_written, rs.wall_s);
              if (o.video && !a->no_video) videos.push_back(video_if_stale(scene, out, "frames", first, last, o));
            }
            if (o.preview) {
              render::PreviewOptions po;
              po.out_dir = out;
              po.first_frame = first;
              po.last_frame = last;
              po.force = a->force;
              po.width = a->width;
              po.height = a->height;
              const render::PreviewSummary ps = render::preview_frames(scene, po, progress.get());
              if (const int code = report_stop("run")) return code;
              fmt::print(stderr, "\n[run] preview: {} frames, {:.1f} s\n", ps.frames_written, ps.wall_s);
              if (o.video && !a->no_video) videos.push_back(video_if_stale(scene, out, "preview", first, last, o));
            }
            progress.reset();
            for (const std::string& v : videos) fmt::print(stderr, "[run] video: {}\n", v);
            return int(kOk);
          }};
}

}  // namespace vslsph::cli
