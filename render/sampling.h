#pragma once
// Random numbers and sample patterns for the integrator: PCG32 (O'Neill 2014),
// seeded per pixel so images do not depend on thread scheduling; stratified
// 2D patterns (jittered grid when the count is a square, otherwise Latin
// hypercube / N-rooks, Shirley 1991); cosine-weighted hemisphere directions
// (Malley's method, PBR 3rd ed. 13.6.3).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace vslsph::render {

class Pcg32 {
 public:
  Pcg32(std::uint64_t seed, std::uint64_t stream) {
    inc_ = (stream << 1u) | 1u;
    next_u32();
    state_ += seed;
    next_u32();
  }
  std::uint32_t next_u32() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const auto xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
    const auto rot = std::uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  /// Uniform in [0, 1).
  float next_float() { return float(next_u32() >> 8) * (1.0f / 16777216.0f); }

 private:
  std::uint64_t state_ = 0, inc_ = 1;
};

/// A 64-bit mix (SplitMix64 finaliser) for deriving per-pixel seeds.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// n stratified points in [0,1)^2: a jittered sqrt(n) x sqrt(n) grid if n is
/// a square, otherwise Latin hypercube (one point per row and column stratum).
inline void stratified_2d(int n, Pcg32& rng, std::vector<Eigen::Vector2f>* out) {
  out->resize(std::size_t(n));
  const int k = int(std::lround(std::sqrt(double(n))));
  if (k * k == n) {
    for (int i = 0; i < n; ++i)
      (*out)[i] = Eigen::Vector2f((float(i % k) + rng.next_float()) / float(k), (float(i / k) + rng.next_float()) / float(k));
  } else {
    for (int i = 0; i < n; ++i)
      (*out)[i] = Eigen::Vector2f((float(i) + rng.next_float()) / float(n), (float(i) + rng.next_float()) / float(n));
    for (int i = n - 1; i > 0; --i) {  // shuffle y against x
      const int j = int(rng.next_u32() % std::uint32_t(i + 1));
      std::swap((*out)[i].y(), (*out)[j].y());
    }
  }
}

/// Shuffles the order of a point set (decorrelates two patterns used together).
inline void shuffle(std::vector<Eigen::Vector2f>* points, Pcg32& rng) {
  for (int i = int(points->size()) - 1; i > 0; --i) std::swap((*points)[i], (*points)[rng.next_u32() % std::uint32_t(i + 1)]);
}

/// Cosine-weighted direction about unit normal n (pdf cos(theta) / pi).
inline Eigen::Vector3f cosine_hemisphere(const Eigen::Vector3f& n, const Eigen::Vector2f& u) {
  const float r = std::sqrt(u.x()), phi = 2 * 3.14159265358979f * u.y();
  const float x = r * std::cos(phi), y = r * std::sin(phi), z = std::sqrt(std::max(0.0f, 1 - u.x()));
  // Orthonormal basis (Duff et al. 2017).
  const float sign = std::copysign(1.0f, n.z());
  const float a = -1.0f / (sign + n.z()), b = n.x() * n.y() * a;
  const Eigen::Vector3f t(1 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
  const Eigen::Vector3f bt(b, sign + n.y() * n.y() * a, -n.y());
  return (x * t + y * bt + z * n).normalized();
}

}  // namespace vslsph::render
