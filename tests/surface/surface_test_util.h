#pragma once
// Synthetic particle frames for the surface tests.

#include <array>
#include <cmath>
#include <functional>

#include "sim/io/particle_frame.h"
#include "surface/level_set.h"

namespace vslsph::test {

/// Appends one particle; pscale = r h / h0 as the simulate stage writes it.
inline void add_particle(ParticleFrame* f, std::array<float, 3> p, float r, float h, float h0,
                         std::array<float, 3> v = {0, 0, 0}) {
  f->position.push_back(p);
  f->velocity.push_back(v);
  f->pscale.push_back(r * h / h0);
  f->h.push_back(h);
  f->density.push_back(1000.f);
  f->neighbors.push_back(0);
  f->id.push_back(std::int32_t(f->id.size()));
}

/// A block of n[0] x n[1] x n[2] particles at rest on a lattice of spacing
/// 2 r, cell centres from `origin` + r: the fluid box is origin .. origin + 2 r n.
inline ParticleFrame lattice_block(std::array<int, 3> n, float r, std::array<float, 3> origin = {0, 0, 0}) {
  ParticleFrame f;
  const float h0 = 4 * r;
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k)
        add_particle(&f, {origin[0] + (2 * i + 1) * r, origin[1] + (2 * j + 1) * r, origin[2] + (2 * k + 1) * r},
                     r, h0, h0);
  return f;
}

/// Distance from `c` along unit direction `dir` to the zero crossing of the
/// level set, by bisection between 0 and max_m (c must be inside).
inline double zero_crossing(const SurfaceVolume& s, std::array<double, 3> c, std::array<double, 3> dir,
                            double max_m) {
  double a = 0, b = max_m;
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (a + b);
    const double phi = s.signed_distance({c[0] + m * dir[0], c[1] + m * dir[1], c[2] + m * dir[2]});
    (phi < 0 ? a : b) = m;
  }
  return 0.5 * (a + b);
}

/// The 26 lattice directions (faces, edges, corners), normalised.
inline std::vector<std::array<double, 3>> directions26() {
  std::vector<std::array<double, 3>> out;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        if (!i && !j && !k) continue;
        const double n = std::sqrt(double(i * i + j * j + k * k));
        out.push_back({i / n, j / n, k / n});
      }
  return out;
}

}  // namespace vslsph::test
