#pragma once
// The scene file's "output" section: which image stages `vslsph run` drives
// and how the video is made (docs/scene-format.md). Unknown keys are rejected.

#include "sim/scene.h"

namespace vslsph::render {

struct OutputSettings {
  bool render = true;    ///< ray-traced frames (3D only); default: 3D scenes
  bool preview = false;  ///< particle previews; default: 2D scenes
  bool video = true;     ///< assemble an mp4 from each image stage run
  double fps = 0;        ///< video frame rate; default: the scene's time.fps (real time)
  int crf = 18;          ///< x264 quality
};

/// Throws InputError naming the file and field (e.g. "render" for a 2D scene).
OutputSettings parse_output_settings(const Scene& scene);

}  // namespace vslsph::render
