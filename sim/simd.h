#pragma once
// Eight pair entries at a time, written once.
//
// The pair loops read their neighbours through an index list, so the compiler
// does not vectorise them. With AVX-512 a loop
// body written as a template on its number type runs as Real8 (eight doubles
// in one register, neighbour data gathered by index) over whole groups of
// eight entries, and as Real over the rest. Both instantiations perform the
// same IEEE operations in the same order (no FMA: -ffp-contract=off), so each
// lane rounds exactly as the scalar code would: a pair's (i, j) and (j, i)
// entries agree bit for bit whichever path each one took.
//
// Without AVX-512 (VSLSPH_NATIVE=OFF or another CPU) only the Real path exists.

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define VSLSPH_GATHER_AVX512 1
#endif

#include "sim/types.h"

namespace vslsph {
namespace simd {

// ---- one lane: the scalar forms the loop bodies call ------------------------
inline Real max(Real a, Real b) { return std::max(a, b); }
inline Real sqrt(Real a) { return std::sqrt(a); }
inline Real select(bool take_a, Real a, Real b) { return take_a ? a : b; }
/// base[stride * j + offset]: one coordinate of an array of D-vectors, or of a struct array.
template <int Stride = 1, int Offset = 0>
inline Real gather(const Real* base, Index j) {
  return base[std::size_t(Stride) * j + Offset];
}
inline void store(float* out, Real value) { *out = float(value); }
inline Real sum(Real a) { return a; }

#ifdef VSLSPH_GATHER_AVX512
// ---- eight lanes -----------------------------------------------------------
// Every lane on, through the masked intrinsics: GCC 12's unmasked _mm512_max_pd,
// _mm512_sqrt_pd, _mm512_cvtpd_ps and _mm512_i32gather_pd warn of their
// undefined pass-through sources.
inline constexpr __mmask8 kAll = 0xFF;

struct Real8 {
  __m512d v;
  Real8() = default;
  Real8(Real a) : v(_mm512_set1_pd(a)) {}  // broadcast
  explicit Real8(__m512d a) : v(a) {}
};
struct Mask8 {
  __mmask8 m;
};
/// Eight neighbour indices.
struct Index8 {
  __m256i v;
};

inline Real8 operator+(Real8 a, Real8 b) { return Real8(_mm512_add_pd(a.v, b.v)); }
inline Real8 operator-(Real8 a, Real8 b) { return Real8(_mm512_sub_pd(a.v, b.v)); }
inline Real8 operator*(Real8 a, Real8 b) { return Real8(_mm512_mul_pd(a.v, b.v)); }
inline Real8 operator/(Real8 a, Real8 b) { return Real8(_mm512_div_pd(a.v, b.v)); }
inline Real8& operator+=(Real8& a, Real8 b) { return a = a + b; }
inline Real8& operator-=(Real8& a, Real8 b) { return a = a - b; }
inline Mask8 operator>(Real8 a, Real8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
inline Mask8 operator==(Real8 a, Real8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_EQ_OQ)}; }
// std::max(a, b) is (a < b) ? b : a; vmaxpd(a, b) is (a > b) ? a : b: the same for non-NaN inputs.
inline Real8 max(Real8 a, Real8 b) { return Real8(_mm512_mask_max_pd(a.v, kAll, a.v, b.v)); }
inline Real8 sqrt(Real8 a) { return Real8(_mm512_mask_sqrt_pd(a.v, kAll, a.v)); }
inline Real8 select(Mask8 take_a, Real8 a, Real8 b) { return Real8(_mm512_mask_blend_pd(take_a.m, b.v, a.v)); }

inline Index8 load_indices(const Index* in) { return {_mm256_loadu_si256(reinterpret_cast<const __m256i*>(in))}; }
template <int Stride = 1, int Offset = 0>
inline Real8 gather(const Real* base, Index8 j) {
  // Index * Stride in 32 bits: fine below 2^31 / Stride particles.
  const __m256i k = Stride == 1 ? j.v : _mm256_mullo_epi32(j.v, _mm256_set1_epi32(Stride));
  return Real8(_mm512_mask_i32gather_pd(_mm512_setzero_pd(), kAll, k, base + Offset, 8));
}
inline void store(float* out, Real8 value) { _mm256_storeu_ps(out, _mm512_maskz_cvtpd_ps(kAll, value.v)); }
/// The lanes' sum, in lane order.
inline Real sum(Real8 a) {
  alignas(64) Real lanes[8];
  _mm512_store_pd(lanes, a.v);
  Real s = 0;
  for (Real lane : lanes) s += lane;
  return s;
}
#endif

/// Sums N quantities over the entries [begin, end) of a neighbour list:
/// body(e, sums) adds entry e's terms to sums (a std::array of N numbers of
/// type R) and writes whatever it stores per entry. It runs with R = Real8 over
/// whole groups of eight entries (e the group's first), then with R = Real over
/// the rest. The result is each lane's sum in lane order, then the rest's.
/// Write the body as a generic lambda:
///   [&](Index e, auto& sums) { using R = std::decay_t<decltype(sums[0])>; ... }
template <std::size_t N, typename Body>
inline std::array<Real, N> sum_entries(Index begin, Index end, Body&& body) {
  std::array<Real, N> total{};
  Index e = begin;
#ifdef VSLSPH_GATHER_AVX512
  if (end - begin >= 8) {
    std::array<Real8, N> lanes;
    lanes.fill(Real8(Real(0)));
    for (; e + 8 <= end; e += 8) body(e, lanes);
    for (std::size_t k = 0; k < N; ++k) total[k] = sum(lanes[k]);
  }
#endif
  std::array<Real, N> rest{};
  for (; e < end; ++e) body(e, rest);
  for (std::size_t k = 0; k < N; ++k) total[k] += rest[k];
  return total;
}

/// The distance r = |x_i - x_j| to neighbour j (or eight, J = Index8) and 1/r,
/// 0 for coincident points; x holds D coordinates per particle. Both are
/// computed, then selected, so that no division sits under a condition.
template <int D, typename R, typename J>
inline std::array<R, 2> distance_and_inverse(const Vec<D>& xi, const Real* x, J j) {
  const R dx = R(xi[0]) - gather<D, 0>(x, j), dy = R(xi[1]) - gather<D, 1>(x, j);
  R r2 = dx * dx + dy * dy;
  if constexpr (D == 3) {
    const R dz = R(xi[2]) - gather<D, 2>(x, j);
    r2 += dz * dz;
  }
  const R r = sqrt(r2);
  const auto apart = r > R(Real(0));
  return {r, select(apart, R(Real(1)), R(Real(0))) / select(apart, r, R(Real(1)))};
}

/// The neighbour index (or eight of them) of entry e, for the number type R.
template <typename R>
inline auto neighbor_indices(const Index* index, Index e) {
#ifdef VSLSPH_GATHER_AVX512
  if constexpr (std::is_same_v<R, Real8>) return load_indices(index + e);
  else
#endif
    return index[e];
}

}  // namespace simd
}  // namespace vslsph
