#include "render/camera.h"

#include <cmath>

namespace vslsph::render {

Camera::Camera(const CameraDesc& d, int width, int height)
    : position_(d.position), width_(width), height_(height) {
  forward_ = (d.look_at - d.position).normalized();
  right_ = forward_.cross(d.up).normalized();
  up_ = right_.cross(forward_);
  tan_half_y_ = std::tan(0.5f * d.fov_y_deg * 3.14159265358979f / 180.0f);
  aspect_ = float(width) / float(height);
}

Vec3f Camera::direction(float x, float y) const {
  const float sx = (2 * x / float(width_) - 1) * tan_half_y_ * aspect_;
  const float sy = (1 - 2 * y / float(height_)) * tan_half_y_;
  return (forward_ + sx * right_ + sy * up_).normalized();
}

bool Camera::project(const Vec3f& p, float* x, float* y) const {
  const Vec3f q = p - position_;
  const float depth = q.dot(forward_);
  if (depth <= 0) return false;
  const float sx = q.dot(right_) / depth, sy = q.dot(up_) / depth;
  *x = 0.5f * (sx / (tan_half_y_ * aspect_) + 1) * float(width_);
  *y = 0.5f * (1 - sy / tan_half_y_) * float(height_);
  return true;
}

}  // namespace vslsph::render
