#pragma once
// Headless OpenGL (OSMesa, Mesa's llvmpipe: no X, no GPU) drawing particles
// as camera-facing sprites: flat discs for 2D scenes, shaded sphere impostors
// with exact per-pixel depth for 3D scenes; obstacles as grey triangles.
// One OpenGL 3.3 core context per GlSplatter, current on the constructing thread.

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "render/image.h"

namespace vslsph::render {

/// One sprite: centre (m), radius (m) and display colour (sRGB in [0,1]).
struct Splat {
  std::array<float, 3> center;
  float radius;
  std::array<float, 3> color;
};

/// A view: column-major 4x4 view and projection matrices (OpenGL conventions).
struct GlView {
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();
  bool flat = false;  ///< 2D: unshaded discs; 3D: lit spheres
};

/// Orthographic view of the rectangle [x0, x1] x [y0, y1] in the z = 0 plane.
GlView orthographic_view(float x0, float x1, float y0, float y1);
/// Perspective view from `eye` towards `target` (vertical fov in degrees).
GlView perspective_view(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& up,
                        float fov_y_deg, float aspect, float near_m, float far_m);

class GlSplatter {
 public:
  /// Throws std::runtime_error if OSMesa cannot make an OpenGL 3.3 core context.
  GlSplatter(int width, int height);
  ~GlSplatter();
  GlSplatter(const GlSplatter&) = delete;
  GlSplatter& operator=(const GlSplatter&) = delete;

  /// Draws grey triangles (9 floats each: three world-space vertices):
  /// `walls` front faces only (counter-clockwise on screen), `obstacles` both
  /// faces; then the splats, over `background`. Returns the framebuffer
  /// (row 0 at the top) as 8-bit values, as the colours were given.
  Image8 draw(const GlView& view, const std::vector<Splat>& splats, const std::vector<float>& walls,
              const std::vector<float>& obstacles, const std::array<float, 3>& background);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
};

}  // namespace vslsph::render
