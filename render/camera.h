#pragma once
// A pinhole camera (CameraDesc) mapping continuous pixel coordinates
// (x right, y down, pixel (i, j) covers [i, i+1) x [j, j+1)) to world rays.

#include "render/render_settings.h"

namespace vslsph::render {

class Camera {
 public:
  Camera(const CameraDesc& desc, int width, int height);
  /// Unit direction of the ray through pixel coordinates (x, y); origin is position().
  Vec3f direction(float x, float y) const;
  const Vec3f& position() const { return position_; }
  /// Pixel coordinates of a world point in front of the camera; false if behind it.
  bool project(const Vec3f& p, float* x, float* y) const;

 private:
  Vec3f position_, forward_, right_, up_;
  float tan_half_y_, aspect_;
  int width_, height_;
};

}  // namespace vslsph::render
