#include "surface/colour_field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace vslsph {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kCoarse = 4;                       // coarse lattice spacing, voxels
constexpr std::size_t kMaxDense = std::size_t(1) << 26;

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
int floor_mod(int a, int b) { return a - b * floor_div(a, b); }

// The cubic spline's shape, W(r, h) = 8 / (pi h^3) * shape(r / h) (sim/kernels.h).
inline float spline_shape(float q) {
  if (q <= 0.5f) return 6.f * q * q * (q - 1.f) + 1.f;
  const float f = 1.f - q;
  return 2.f * f * f * f;
}

// The same for q in [0, 1] without a branch (both pieces, then a select), clamped at q = 1.
inline float spline_shape_branchless(float q) {
  q = std::min(q, 1.f);
  const float f = 1.f - q, inner = 6.f * q * q * (q - 1.f) + 1.f, outer = 2.f * f * f * f;
  return q <= 0.5f ? inner : outer;
}

// w[k] = scale * shape(sqrt(ab + (z_k - pz)^2) / h), z_k = oz + k, k = 0..7: one
// row of a block along z, whole (zero beyond the support). z_k is an integer,
// exact in float, so z_k - pz rounds once, as in a loop over k. The same
// operations in the same order on both paths, so the sums do not depend on
// the instruction set.
inline void row_weights(float oz, float pz, float ab, float inv_h, float scale, float* w) {
#if defined(__AVX__)
  const __m256 z = _mm256_add_ps(_mm256_set1_ps(oz), _mm256_setr_ps(0.f, 1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f));
  const __m256 e = _mm256_sub_ps(z, _mm256_set1_ps(pz));
  const __m256 one = _mm256_set1_ps(1.f);
  const __m256 r = _mm256_sqrt_ps(_mm256_add_ps(_mm256_set1_ps(ab), _mm256_mul_ps(e, e)));
  const __m256 q = _mm256_min_ps(_mm256_mul_ps(r, _mm256_set1_ps(inv_h)), one);
  const __m256 f = _mm256_sub_ps(one, q);
  const __m256 inner =
      _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(6.f), q), q), _mm256_sub_ps(q, one)), one);
  const __m256 outer = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(2.f), f), f), f);
  const __m256 shape = _mm256_blendv_ps(outer, inner, _mm256_cmp_ps(q, _mm256_set1_ps(0.5f), _CMP_LE_OQ));
  _mm256_storeu_ps(w, _mm256_mul_ps(_mm256_set1_ps(scale), shape));
#else
  for (int k = 0; k < 8; ++k) {
    const float e = (oz + float(k)) - pz;
    w[k] = scale * spline_shape_branchless(std::sqrt(ab + e * e) * inv_h);
  }
#endif
}

#if defined(__AVX512F__)
// Two rows at once, j and j + 1 (lanes 0-7 and 8-15, ab0 and ab1): the same
// operations as row_weights lane by lane, so the same bits.
inline __m512 row_pair_weights(float oz, float pz, float ab0, float ab1, float inv_h, float scale) {
  const __m512 iota = _mm512_setr_ps(0.f, 1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f, 0.f, 1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f);
  const __m512 e = _mm512_sub_ps(_mm512_add_ps(_mm512_set1_ps(oz), iota), _mm512_set1_ps(pz));
  const __m512 ab = _mm512_mask_blend_ps(__mmask16(0xFF00), _mm512_set1_ps(ab0), _mm512_set1_ps(ab1));
  const __m512 one = _mm512_set1_ps(1.f);
  // (the mask forms with every lane on: GCC 12's plain sqrt and min warn of their undefined source)
  const __mmask16 all = 0xFFFF;
  const __m512 r2 = _mm512_add_ps(ab, _mm512_mul_ps(e, e));
  const __m512 r = _mm512_mask_sqrt_ps(r2, all, r2);
  const __m512 rq = _mm512_mul_ps(r, _mm512_set1_ps(inv_h));
  const __m512 q = _mm512_mask_min_ps(rq, all, rq, one);
  const __m512 f = _mm512_sub_ps(one, q);
  const __m512 inner =
      _mm512_add_ps(_mm512_mul_ps(_mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(6.f), q), q), _mm512_sub_ps(q, one)), one);
  const __m512 outer = _mm512_mul_ps(_mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(2.f), f), f), f);
  const __m512 shape = _mm512_mask_blend_ps(_mm512_cmp_ps_mask(q, _mm512_set1_ps(0.5f), _CMP_LE_OQ), outer, inner);
  return _mm512_mul_ps(_mm512_set1_ps(scale), shape);
}
#endif

std::size_t dense_size(const std::array<int, 3>& n, const char* what) {
  const std::size_t s = std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]);
  if (s > kMaxDense)
    throw std::runtime_error(std::string("colour field: the particles spread over ") + std::to_string(n[0]) + " x " +
                             std::to_string(n[1]) + " x " + std::to_string(n[2]) + " " + what +
                             " (more than 2^26): a particle far from the others, or a voxel far too small");
  return s;
}

}  // namespace

ColourField::ColourField(const ParticleFrame& f, double voxel_m) : voxel_m_(voxel_m) {
  const std::size_t n = f.size();
  if (n == 0) return;
  if (f.h.size() != n || f.pscale.size() != n)
    throw std::runtime_error("colour field: the particle frame needs the h and pscale attributes");
  std::vector<Particle> raw(n);
  float hmax = 0;
  std::array<int, 3> lo = {1 << 30, 1 << 30, 1 << 30}, hi = {-(1 << 30), -(1 << 30), -(1 << 30)};
  std::vector<std::array<int, 3>> home(n);
  for (std::size_t i = 0; i < n; ++i) {
    Particle& p = raw[i];
    for (int d = 0; d < 3; ++d) p.x[d] = float(f.position[i][d] / voxel_m);
    const double h = f.h[i], volume = std::pow(2.0 * double(f.pscale[i]), 3);
    p.h = float(h / voxel_m);
    p.scale = float(volume * 8.0 / (kPi * h * h * h));
    for (int d = 0; d < 3; ++d) p.v[d] = f.velocity.empty() ? 0.f : f.velocity[i][d];
    hmax = std::max(hmax, p.h);
    for (int d = 0; d < 3; ++d) {
      home[i][d] = int(std::floor(p.x[d] / float(kBlock)));
      lo[d] = std::min(lo[d], home[i][d]);
      hi[d] = std::max(hi[d], home[i][d]);
    }
  }
  reach_bins_ = int(std::ceil(hmax / float(kBlock)));
  for (int d = 0; d < 3; ++d) {
    bin_lo_[d] = lo[d];
    bin_n_[d] = hi[d] - lo[d] + 1;
  }
  const std::size_t bins = dense_size(bin_n_, "blocks");
  // Counting sort by home bin: the particles of one bin are contiguous.
  bin_start_.assign(bins + 1, 0);
  std::vector<std::size_t> bin_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    bin_of[i] = bin_index(home[i][0], home[i][1], home[i][2]);
    ++bin_start_[bin_of[i] + 1];
  }
  for (std::size_t b = 0; b < bins; ++b) bin_start_[b + 1] += bin_start_[b];
  particles_.resize(n);
  std::vector<std::uint32_t> fill(bin_start_.begin(), bin_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) particles_[fill[bin_of[i]]++] = raw[i];

  // Coarse C on the lattice points 4 voxels apart, and the blocks the supports touch.
  const int hreach = int(std::ceil(hmax)) + 1;
  for (int d = 0; d < 3; ++d) {
    coarse_lo_[d] = floor_div(lo[d] * kBlock - hreach, kCoarse);
    coarse_n_[d] = floor_div((hi[d] + 1) * kBlock + hreach, kCoarse) - coarse_lo_[d] + 1;
  }
  coarse_.assign(dense_size(coarse_n_, "coarse samples"), 0.f);
  std::array<int, 3> mark_lo, mark_n;
  for (int d = 0; d < 3; ++d) {
    mark_lo[d] = lo[d] - reach_bins_;
    mark_n[d] = bin_n_[d] + 2 * reach_bins_;
  }
  std::vector<std::uint8_t> mark(dense_size(mark_n, "blocks"), 0);
  for (const Particle& p : particles_) {
    int c0[3], c1[3], b0[3], b1[3];
    for (int d = 0; d < 3; ++d) {
      c0[d] = int(std::ceil((p.x[d] - p.h) / kCoarse)) - coarse_lo_[d];
      c1[d] = int(std::floor((p.x[d] + p.h) / kCoarse)) - coarse_lo_[d];
      b0[d] = floor_div(int(std::ceil(p.x[d] - p.h)), kBlock) - mark_lo[d];
      b1[d] = floor_div(int(std::floor(p.x[d] + p.h)), kBlock) - mark_lo[d];
    }
    const float inv_h = 1.f / p.h;
    for (int i = c0[0]; i <= c1[0]; ++i)
      for (int j = c0[1]; j <= c1[1]; ++j)
        for (int k = c0[2]; k <= c1[2]; ++k) {
          const float a = float((i + coarse_lo_[0]) * kCoarse) - p.x[0];
          const float b = float((j + coarse_lo_[1]) * kCoarse) - p.x[1];
          const float e = float((k + coarse_lo_[2]) * kCoarse) - p.x[2];
          const float q = std::sqrt(a * a + b * b + e * e) * inv_h;
          if (q < 1.f)
            coarse_[(std::size_t(k) * coarse_n_[1] + std::size_t(j)) * coarse_n_[0] + std::size_t(i)] +=
                p.scale * spline_shape(q);
        }
    for (int i = b0[0]; i <= b1[0]; ++i)
      for (int j = b0[1]; j <= b1[1]; ++j)
        for (int k = b0[2]; k <= b1[2]; ++k)
          mark[(std::size_t(k) * mark_n[1] + std::size_t(j)) * mark_n[0] + std::size_t(i)] = 1;
  }
  for (int k = 0; k < mark_n[2]; ++k)
    for (int j = 0; j < mark_n[1]; ++j)
      for (int i = 0; i < mark_n[0]; ++i)
        if (mark[(std::size_t(k) * mark_n[1] + std::size_t(j)) * mark_n[0] + std::size_t(i)])
          blocks_.push_back({(i + mark_lo[0]) * kBlock, (j + mark_lo[1]) * kBlock, (k + mark_lo[2]) * kBlock});
}

std::size_t ColourField::bin_index(int bx, int by, int bz) const {
  return (std::size_t(bz - bin_lo_[2]) * std::size_t(bin_n_[1]) + std::size_t(by - bin_lo_[1])) *
             std::size_t(bin_n_[0]) +
         std::size_t(bx - bin_lo_[0]);
}

ColourField::BlockKind ColourField::classify(const std::array<int, 3>& o, double iso, double margin) const {
  float lo = 1e30f, hi = -1e30f;
  for (int a = 0; a <= 2; ++a)
    for (int b = 0; b <= 2; ++b)
      for (int e = 0; e <= 2; ++e) {
        const int i = o[0] / kCoarse + a - coarse_lo_[0], j = o[1] / kCoarse + b - coarse_lo_[1],
                  k = o[2] / kCoarse + e - coarse_lo_[2];
        float c = 0;
        if (i >= 0 && j >= 0 && k >= 0 && i < coarse_n_[0] && j < coarse_n_[1] && k < coarse_n_[2])
          c = coarse_[(std::size_t(k) * coarse_n_[1] + std::size_t(j)) * coarse_n_[0] + std::size_t(i)];
        lo = std::min(lo, c);
        hi = std::max(hi, c);
      }
  if (lo > iso + margin) return BlockKind::kInterior;
  if (hi < iso - margin) return BlockKind::kExterior;
  return BlockKind::kSurface;
}

void ColourField::evaluate(const std::array<int, 3>& o, float* c, float* cv, int cv_stride) const {
  constexpr int kVoxels = kBlock * kBlock * kBlock;
  std::fill(c, c + kVoxels, 0.f);
  if (cv) std::fill(cv, cv + 3 * kVoxels, 0.f);
  if (particles_.empty()) return;
  int b0[3], b1[3];
  for (int d = 0; d < 3; ++d) {
    const int home = floor_div(o[d], kBlock);
    b0[d] = std::max(home - reach_bins_, bin_lo_[d]);
    b1[d] = std::min(home + reach_bins_, bin_lo_[d] + bin_n_[d] - 1);
  }
  for (int bz = b0[2]; bz <= b1[2]; ++bz)
    for (int by = b0[1]; by <= b1[1]; ++by)
      for (int bx = b0[0]; bx <= b1[0]; ++bx) {
        const std::size_t bin = bin_index(bx, by, bz);
        for (std::uint32_t n = bin_start_[bin]; n < bin_start_[bin + 1]; ++n) {
          const Particle& p = particles_[n];
          int lo[3], hi[3];
          bool empty = false;
          for (int d = 0; d < 3; ++d) {
            lo[d] = std::max(int(std::ceil(p.x[d] - p.h)), o[d]);
            hi[d] = std::min(int(std::floor(p.x[d] + p.h)), o[d] + kBlock - 1);
            empty = empty || lo[d] > hi[d];
          }
          if (empty) continue;
          const float inv_h = 1.f / p.h, h2 = p.h * p.h;
          // Every row is the block's 8 voxels along z, computed whole (row_weights: one vector of 8
          // lanes), where a row cut to the support (1-8 voxels) ran scalar. A voxel beyond the support
          // gets shape(1), which is 0 exactly; one that the cut's rounding left out, at q just under 1,
          // now adds about 1e-21.
          const float oz = float(o[2]);
#if defined(__AVX512F__)
          // Rows in pairs (j, j + 1) from an even row of the block: a row outside the support adds 0.
          for (int i = lo[0]; i <= hi[0]; ++i) {
            const float a = float(i) - p.x[0];
            const bool v_plane = cv && floor_mod(i, cv_stride) == 0;
            for (int jl = (lo[1] - o[1]) & ~1; jl <= hi[1] - o[1]; jl += 2) {
              const int j = o[1] + jl;
              const float b0 = float(j) - p.x[1], b1 = float(j + 1) - p.x[1];
              const float ab0 = a * a + b0 * b0, ab1 = a * a + b1 * b1;
              if (ab0 >= h2 && ab1 >= h2) continue;
              const __m512 w16 = row_pair_weights(oz, p.x[2], ab0, ab1, inv_h, p.scale);
              float* crow = c + (((i - o[0]) << 6) | (jl << 3));
              _mm512_storeu_ps(crow, _mm512_add_ps(_mm512_loadu_ps(crow), w16));
              if (!v_plane) continue;
              float w[2 * kBlock];
              _mm512_storeu_ps(w, w16);
              for (int row = 0; row < 2; ++row) {
                if (floor_mod(j + row, cv_stride) != 0) continue;
                float* vrow = cv + 3 * (((i - o[0]) << 6) | ((jl + row) << 3));
                for (int k = 0; k < kBlock; k += cv_stride) {
                  vrow[3 * k] += w[row * kBlock + k] * p.v[0];
                  vrow[3 * k + 1] += w[row * kBlock + k] * p.v[1];
                  vrow[3 * k + 2] += w[row * kBlock + k] * p.v[2];
                }
              }
            }
          }
#else
          for (int i = lo[0]; i <= hi[0]; ++i) {
            const float a = float(i) - p.x[0];
            for (int j = lo[1]; j <= hi[1]; ++j) {
              const float b = float(j) - p.x[1], ab = a * a + b * b;
              if (ab >= h2) continue;
              float w[kBlock];
              row_weights(oz, p.x[2], ab, inv_h, p.scale, w);
              float* crow = c + (((i - o[0]) << 6) | ((j - o[1]) << 3));
              for (int k = 0; k < kBlock; ++k) crow[k] += w[k];
              if (!cv || floor_mod(i, cv_stride) != 0 || floor_mod(j, cv_stride) != 0) continue;
              // The velocity sum on its own, coarser lattice (block origins are multiples of the stride):
              // at stride 2, an eighth of the voxels.
              float* vrow = cv + 3 * (((i - o[0]) << 6) | ((j - o[1]) << 3));
              for (int k = 0; k < kBlock; k += cv_stride) {
                vrow[3 * k] += w[k] * p.v[0];
                vrow[3 * k + 1] += w[k] * p.v[1];
                vrow[3 * k + 2] += w[k] * p.v[2];
              }
            }
          }
#endif
        }
      }
}

double ColourField::value(const std::array<double, 3>& p_m) const {
  double sum = 0;
  for (const Particle& p : particles_) {
    const double a = p_m[0] / voxel_m_ - p.x[0], b = p_m[1] / voxel_m_ - p.x[1], e = p_m[2] / voxel_m_ - p.x[2];
    const double q = std::sqrt(a * a + b * b + e * e) / p.h;
    if (q < 1) sum += p.scale * spline_shape(float(q));
  }
  return sum;
}

}  // namespace vslsph
