// vslsph video SCENE: ffmpeg assembles rendered or preview frames into an H.264 mp4.
#include <fmt/format.h>

#include <filesystem>

#include "apps/cli.h"
#include "apps/stage_video.h"
#include "render/frame_files.h"
#include "render/output_settings.h"
#include "render/video.h"
#include "sim/json_reader.h"
#include "sim/run.h"
#include "sim/scene.h"

namespace vslsph::cli {

/// The mp4 of one image stage: <out>/<scene>.mp4 (frames) or <out>/<scene>_preview.mp4.
std::string video_path(const std::string& out, const Scene& scene, bool preview) {
  return (std::filesystem::path(out) / (scene.name + (preview ? "_preview.mp4" : ".mp4"))).string();
}

/// Makes the video of `from` ("frames" or "preview") over [first, last]
/// (last < 0: every consecutive frame present from `first`). Returns the mp4 path.
std::string run_video(const Scene& scene, const std::string& out, const std::string& from, int first, int last,
                      double fps, int crf) {
  const bool preview = from == "preview";
  render::VideoOptions v;
  v.frames_dir = (std::filesystem::path(out) / (preview ? "preview" : "frames")).string();
  v.stem = preview ? "preview" : "frame";
  v.first_frame = first;
  if (last < 0) {
    last = first - 1;
    while (last < scene.frame_count() && render::file_exists(frame_path(v.frames_dir, v.stem, last + 1, "png"))) ++last;
    if (last < first)
      throw std::runtime_error(frame_path(v.frames_dir, v.stem, first, "png") + ": no frames to assemble (run `vslsph " +
                               (preview ? "preview" : "render") + " " + scene.file + "` first)");
  }
  v.last_frame = last;
  v.fps = fps;
  v.crf = crf;
  v.output = video_path(out, scene, preview);
  render::make_video(v);
  return v.output;
}

Command add_video_command(CLI::App& app) {
  auto* sub = app.add_subcommand("video", "Assemble frames into an H.264 mp4 (yuv420p) with ffmpeg: "
                                          "<out>/<scene>.mp4 or <out>/<scene>_preview.mp4");
  struct Args {
    std::string scene, out, frames, from = "frames";
    double fps = 0;
    int crf = -1;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("scene", a->scene, "Scene file (JSON)")->required();
  sub->add_option("--out", a->out, "Output folder (default: out/<scene name>)");
  sub->add_option("--from", a->from, "Frames to assemble: frames (render) or preview")
      ->check(CLI::IsMember({"frames", "preview"}));
  sub->add_option("--frames", a->frames, "Frame range A-B (default: consecutive frames from 1)");
  sub->add_option("--fps", a->fps, "Frame rate (default: output.fps, the scene's time.fps)")->check(CLI::PositiveNumber);
  sub->add_option("--crf", a->crf, "x264 quality, 0-51 (default: output.crf, 18)")->check(CLI::Range(0, 51));
  return {sub, [a] {
            const Scene scene = load_scene(a->scene);
            const render::OutputSettings o = render::parse_output_settings(scene);
            const std::string out = a->out.empty() ? default_output_dir(scene.name) : a->out;
            int first = 1, last = -1;
            if (!a->frames.empty()) parse_frame_range(a->frames, &first, &last);
            const std::string mp4 = run_video(scene, out, a->from, first, last, a->fps > 0 ? a->fps : o.fps,
                                              a->crf >= 0 ? a->crf : o.crf);
            fmt::print(stderr, "{}: written\n", mp4);
            return int(kOk);
          }};
}

}  // namespace vslsph::cli
