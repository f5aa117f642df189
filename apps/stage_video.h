#pragma once
// Shared by `vslsph video` and `vslsph run`: the mp4 of one image stage.

#include <string>

#include "sim/scene.h"

namespace vslsph::cli {

/// <out>/<scene>.mp4 for rendered frames, <out>/<scene>_preview.mp4 for previews.
std::string video_path(const std::string& out, const Scene& scene, bool preview);

/// Assembles `from` ("frames" or "preview") frames [first, last] of `out`
/// into its mp4 (last < 0: the consecutive frames present from `first`).
/// Returns the mp4 path. Throws std::runtime_error (missing frames, ffmpeg).
std::string run_video(const Scene& scene, const std::string& out, const std::string& from, int first, int last,
                      double fps, int crf);

}  // namespace vslsph::cli
