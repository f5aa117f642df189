#pragma once
// Spray: the isolated particles (fewer than surface.spray_neighbors
// neighbours) that the density method's colour field leaves outside its
// surface, written as points beside the surface instead of being drawn into
// it as balls
// (surface.spray "points", docs/scene-format.md). The render stage draws them
// as small white scattering spheres: a cloud of resolved glass balls, one per
// SPH particle, reads as beads, while real spray at this size scatters white
// (the whitewater particles of Houdini's FLIP and of Ihmsen et al. 2012 are
// kept apart from the liquid surface for the same reason).
//
// File <out>/spray/spray_NNNN.ply: binary little-endian PLY 1.0, one element
// vertex with float x y z (m, Y up), float pscale (ball radius, m) and float
// vx vy vz (m/s); Houdini and Blender import it as a point cloud.

#include <array>
#include <string>
#include <vector>

namespace vslsph {

struct SprayPoints {
  std::vector<std::array<float, 3>> position;  ///< m
  std::vector<float> radius;                   ///< m, > 0
  std::vector<std::array<float, 3>> velocity;  ///< m/s (zero when the frame had none)
  std::size_t size() const { return position.size(); }
};

/// Writes `spray` atomically (temporary name, then rename). Throws std::runtime_error naming the file.
void write_spray_ply(const std::string& path, const SprayPoints& spray);

/// Reads a file written by write_spray_ply. Throws std::runtime_error naming
/// the file for another layout, a truncated file or a non-finite or
/// non-positive value.
SprayPoints read_spray_ply(const std::string& path);

}  // namespace vslsph
