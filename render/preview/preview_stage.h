#pragma once
// The preview stage: particle frames <out>/particles/particles_NNNN.vdb drawn
// with OSMesa (render/preview/gl_splatter.h) as sprites coloured by h,
// neighbour count, density or speed through a perceptual colour map, with a
// legend giving the quantity and its value range, written as
// <out>/preview/preview_NNNN.png. Reproduces the look of the paper's Figs. 2, 3, 5, 6.

#include <memory>
#include <string>

#include "render/image.h"
#include "render/preview/gl_splatter.h"
#include "render/preview/preview_settings.h"
#include "sim/io/particle_frame.h"
#include "sim/progress.h"
#include "sim/scene.h"

namespace vslsph::render {

struct PreviewOptions {
  std::string out_dir;  ///< default: out/<scene name>
  int first_frame = 1;
  int last_frame = -1;
  bool force = false;
  std::string color;    ///< overrides the scene's preview.color when non-empty
  int width = 0, height = 0;
};

struct PreviewSummary {
  int frames_written = 0, frames_skipped = 0;
  double wall_s = 0;
  bool cancelled = false;
};

/// Draws frames of one scene with one OpenGL context.
class PreviewPainter {
 public:
  PreviewPainter(const Scene& scene, const PreviewSettings& settings);
  /// The final image (width x height); *low / *high receive the colour range used.
  Image8 paint(const ParticleFrame& frame, int frame_number, double* low = nullptr, double* high = nullptr);
  int width() const { return width_; }
  int height() const { return height_; }
  /// Pixel coordinates (x right, y down) of a world point in the final image; false if behind the camera.
  bool to_pixel(const std::array<float, 3>& p, float* x, float* y) const;

 private:
  const Scene& scene_;
  PreviewSettings s_;
  int width_ = 0, height_ = 0;
  GlView view_;
  std::vector<float> walls_, obstacles_;  ///< grey triangles, 9 floats each
  std::unique_ptr<GlSplatter> gl_;
};

/// The per-particle quantity; throws std::runtime_error if the frame lacks it.
std::vector<float> preview_values(const ParticleFrame& frame, PreviewQuantity q);

/// Throws InputError (bad scene section or option) or std::runtime_error (missing frames, OpenGL).
PreviewSummary preview_frames(const Scene& scene, const PreviewOptions& options, Progress* progress);

}  // namespace vslsph::render
