#pragma once
// One frame of particles as the later stages see it, dimension-free (2D
// frames have z = 0), in single precision, as stored in OpenVDB Points files:
// attributes P, v, pscale (radius, m), h (support radius, m), density
// (kg/m^D), neighbors (count), id. Y up, metres.
//
// Only sim/io/particle_frame_vdb.cpp includes OpenVDB.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vslsph {

struct ParticleFrame {
  double time_s = 0;
  int dimension = 3;
  std::vector<std::array<float, 3>> position;  ///< m
  std::vector<std::array<float, 3>> velocity;  ///< m/s
  std::vector<float> pscale;                   ///< sphere radius, m: r h / h0
  std::vector<float> h;                        ///< support radius, m
  std::vector<float> density;                  ///< kg/m^D
  std::vector<std::int32_t> neighbors;         ///< fluid + boundary neighbour count
  std::vector<std::int32_t> id;                ///< stable particle name

  std::size_t size() const { return position.size(); }
};

/// Writes a VDB Points file (grid "points") atomically. Throws std::runtime_error.
void write_particle_frame_vdb(const std::string& path, const ParticleFrame& frame);
/// Reads a file written by write_particle_frame_vdb (or any VDB Points grid
/// with at least P; missing optional attributes are left empty).
/// Throws std::runtime_error naming the file.
ParticleFrame read_particle_frame_vdb(const std::string& path);

/// Writes the frame as a binary little-endian PLY point cloud (x y z, vx vy vz,
/// pscale, h, density, neighbors), which Blender imports. Atomic.
void write_particle_frame_ply(const std::string& path, const ParticleFrame& frame, bool z_up = false);

}  // namespace vslsph
