#pragma once
// The SPH colour field of a particle frame, evaluated block by block on the
// voxel lattice without OpenVDB (surface/level_set_vdb.cpp turns the blocks
// into a level set):
//
//   C(x) = sum_j V_j W(|x - x_j|, h_j),   V_j = (2 pscale_j)^3,
//
// Muller et al. 2003, eq. 15 (the "colour field"; Zhu & Bridson 2005, sec. 3)
// with each particle's own support radius h_j and cell volume, W the cubic
// spline of sim/kernels.h. Voxel (i, j, k) has its centre at (i, j, k) * voxel.
//
// Only the blocks near the iso surface are worth evaluating voxel by voxel.
// A coarse C, splatted on every 4th lattice point (spacing 4 voxels), sorts
// the blocks the particles' supports touch into
//   interior  (every coarse sample of the block > iso + margin),
//   exterior  (every sample < iso - margin: nothing stored),
//   surface   (the rest: evaluated exactly at its 8^3 voxel centres, by
//              gathering the particles whose support reaches the block).
// The margin (0.4 of C by default) is what a thin sheet or a lone particle
// can hide between samples 4 voxels apart; tests/surface/colour_field_test.cpp
// checks the result against evaluating every block.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/io/particle_frame.h"

namespace vslsph {

/// C and the SPH velocity sum on the voxel lattice (see the file comment).
class ColourField {
 public:
  static constexpr int kBlock = 8;  ///< block edge, voxels (OpenVDB's leaf node)
  enum class BlockKind : std::uint8_t { kExterior, kInterior, kSurface };

  /// Bins the particles and splats the coarse field. frame must have h and
  /// pscale; voxel_m > 0. Throws std::runtime_error when the particles spread
  /// over more than 2^26 coarse samples (a stray particle far away).
  ColourField(const ParticleFrame& frame, double voxel_m);

  /// Origins (voxel index, multiples of kBlock) of every block that the
  /// support of some particle touches, x fastest; each appears once.
  const std::vector<std::array<int, 3>>& blocks() const { return blocks_; }
  /// Interior / exterior / surface for iso value `iso` of C, with the margin
  /// above (`margin` in units of C, in (0, iso)).
  BlockKind classify(const std::array<int, 3>& origin, double iso, double margin) const;
  /// C at the kBlock^3 voxel centres of the block, at offset
  /// (i << 6) | (j << 3) | k (OpenVDB's leaf order); with cv non-null also
  /// sum_j V_j W v_j (3 floats a voxel, m/s times C), at the voxels whose
  /// indices are all multiples of `cv_stride` (1, 2 or 4; zero elsewhere).
  void evaluate(const std::array<int, 3>& origin, float* c, float* cv, int cv_stride = 1) const;
  /// C at a world point (all particles whose support reaches it), for tests.
  double value(const std::array<double, 3>& p_m) const;

 private:
  struct Particle {
    float x[3];     // position, voxels
    float h;        // support radius, voxels
    float scale;    // V_j * 8 / (pi h_j^3): C contribution at q = 0
    float v[3];     // velocity, m/s
  };
  std::size_t bin_index(int bx, int by, int bz) const;

  double voxel_m_;
  std::vector<Particle> particles_;             // sorted by home bin
  std::array<int, 3> bin_lo_{}, bin_n_{};        // bins (one per block) over the particles' bbox
  std::vector<std::uint32_t> bin_start_;         // particles_[bin_start_[b], bin_start_[b + 1])
  int reach_bins_ = 1;                           // bins a support can reach beyond its own
  std::array<int, 3> coarse_lo_{}, coarse_n_{};  // coarse lattice points (spacing 4 voxels)
  std::vector<float> coarse_;                    // coarse C, x fastest
  std::vector<std::array<int, 3>> blocks_;
};

}  // namespace vslsph
