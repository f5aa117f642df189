#pragma once
// SPH smoothing kernels on a compact support of radius h (the paper's
// "smoothing length": W(r, h) = 0 for r >= h), templated on the dimension.
//
// Cubic spline: Monaghan's M4 in the normalisation used by SPlisHSPlasH
// (Koschier et al. 2019, Eq. 4). Wendland C2: Wendland 1995, with the 2D and
// 3D constants of Dehnen & Aly 2012. Both integrate to 1 over the support.
//
// Variable h: the pair kernels average the two particles' kernels, as in
// Li et al. 2023, Eq. 17-18, W_ij = (W(x_ij, h_i) + W(x_ij, h_j)) / 2, so that
// every pair interaction is symmetric and forces are equal and opposite.

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "sim/simd.h"
#include "sim/types.h"

namespace vslsph {

enum class KernelKind { kCubicSpline, kWendlandC2 };

/// Parses "cubic_spline" or "wendland_c2"; returns false for anything else.
bool parse_kernel_kind(std::string_view name, KernelKind* out);
const char* kernel_kind_name(KernelKind kind);

/// Constants of one support radius h, m: 1/h, the normalisation sigma_D / h^D
/// and sigma_D / h^(D+1), so that loops over a particle's neighbours divide once
/// per particle rather than once per pair. Made by Kernel<D>::radius.
struct KernelRadius {
  Real h = 1, inv_h = 1, norm = 1, norm_over_h = 1;
};

template <int D>
class Kernel {
 public:
  explicit Kernel(KernelKind kind = KernelKind::kCubicSpline) : kind_(kind) {}
  KernelKind kind() const { return kind_; }

  /// W(r, h) in 1/m^D, r >= 0 the distance, h > 0 the support radius.
  Real value(Real r, Real h) const {
    const Real q = r / h;
    if (q >= Real(1)) return Real(0);
    Real w, dw_dq;
    shape(q, &w, &dw_dq);
    return norm(h) * w;
  }

  /// dW/dr in 1/m^(D+1).
  Real derivative(Real r, Real h) const {
    const Real q = r / h;
    if (q >= Real(1)) return Real(0);
    return (norm(h) / h) * shape_slope(q);
  }

  /// Laplacian of W, d2W/dr2 + (D-1)/r dW/dr, in 1/m^(D+2). Negative near the
  /// centre for both kernels: use the Brookshaw-style operator for viscosity.
  Real laplacian(Real r, Real h) const {
    const Real q = r / h;
    if (q >= Real(1)) return Real(0);
    const Real k = norm(h) / (h * h);
    Real d2, d1_over_q;  // in units of k: d2W/dq2 and (dW/dq)/q
    if (kind_ == KernelKind::kCubicSpline) {
      if (q <= Real(0.5)) {
        d2 = Real(36) * q - Real(12);
        d1_over_q = Real(18) * q - Real(12);
      } else {
        const Real f = Real(1) - q;
        d2 = Real(12) * f;
        d1_over_q = -Real(6) * f * f / q;
      }
    } else {
      const Real f = Real(1) - q;
      d2 = Real(20) * f * f * (Real(4) * q - Real(1));
      d1_over_q = -Real(20) * f * f * f;
    }
    return k * (d2 + Real(D - 1) * d1_over_q);
  }

  /// Constants of one support radius (KernelRadius).
  using Radius = KernelRadius;
  Radius radius(Real h) const {
    Radius c;
    c.h = h;
    c.inv_h = Real(1) / h;
    c.norm = norm(h);
    c.norm_over_h = c.norm * c.inv_h;
    return c;
  }

  /// W(r, h) and dW/dr together (one evaluation of the shared terms).
  void value_and_derivative(Real r, Real h, Real* w, Real* dw) const {
    value_and_derivative(r, radius(h), w, dw);
  }
  /// dW/dr alone, from the constants of c (the same bits as value_and_derivative's).
  Real derivative(Real r, const Radius& c) const { return c.norm_over_h * shape_slope(r * c.inv_h); }
  void value_and_derivative(Real r, const Radius& c, Real* w, Real* dw) const {
    Real shape_w, dw_dq;
    shape(r * c.inv_h, &shape_w, &dw_dq);
    *w = c.norm * shape_w;
    *dw = c.norm_over_h * dw_dq;
  }

  /// grad W(x, h) for x = x_i - x_j with |x| = r, in 1/m^(D+1).
  Vec<D> gradient(const Vec<D>& x, Real r, Real h) const {
    if (r <= Real(0) || r >= h) return Vec<D>::Zero();
    return (derivative(r, h) / r) * x;
  }

  /// W at r = 0: the particle's own contribution to its density.
  Real self_value(Real h) const { return value(Real(0), h); }

  // Pair kernels for variable h (Li et al. 2023, Eq. 17-18). The two radii
  // are taken in a fixed order so that (i, j) and (j, i) evaluate the same
  // floating-point expression: pair forces are then exactly opposite.
  Real pair_value(Real r, Real hi, Real hj) const {
    if (hi == hj) return value(r, hi);
    const auto [a, b] = std::minmax(hi, hj);
    return Real(0.5) * (value(r, a) + value(r, b));
  }
  Vec<D> pair_gradient(const Vec<D>& x, Real r, Real hi, Real hj) const {
    if (r <= Real(0)) return Vec<D>::Zero();
    return (pair_derivative(r, hi, hj) / r) * x;
  }
  Real pair_derivative(Real r, Real hi, Real hj) const {
    if (hi == hj) return derivative(r, hi);
    const auto [a, b] = std::minmax(hi, hj);
    return Real(0.5) * (derivative(r, a) + derivative(r, b));
  }
  /// Pair kernel with particle i's constants precomputed (the common case h_i == h_j is then division-free).
  void pair_value_and_derivative(Real r, const Radius& ci, Real hj, Real* w, Real* dw) const {
    if (ci.h == hj) return value_and_derivative(r, ci, w, dw);
    pair_value_and_derivative(r, ci.h, hj, w, dw);
  }
  void pair_value_and_derivative(Real r, Real hi, Real hj, Real* w, Real* dw) const {
    if (hi == hj) return value_and_derivative(r, hi, w, dw);
    const auto [a, b] = std::minmax(hi, hj);
    Real wa, dwa, wb, dwb;
    value_and_derivative(r, a, &wa, &dwa);
    value_and_derivative(r, b, &wb, &dwb);
    *w = Real(0.5) * (wa + wb);
    *dw = Real(0.5) * (dwa + dwb);
  }
  Real pair_laplacian(Real r, Real hi, Real hj) const {
    if (hi == hj) return laplacian(r, hi);
    const auto [a, b] = std::minmax(hi, hj);
    return Real(0.5) * (laplacian(r, a) + laplacian(r, b));
  }

  /// The kernel's shape in q = r / h >= 0: W / norm and (dW/dq) / norm, 0 for
  /// q >= 1, for the kind K and the number type R (Real, or simd::Real8 for
  /// eight q at once, sim/simd.h). Written without a branch on q (the max()
  /// clamps make the pieces), so that pair loops evaluate it for neighbours at
  /// random q without mispredicting. Cubic spline: 2 (1 - q)^3 - 8 (1/2 - q)^3
  /// below q = 1/2 is 6 q^3 - 6 q^2 + 1.
  template <KernelKind K, typename R>
  static R shape_value(R q) {
    const R f = simd::max(R(Real(1)) - q, R(Real(0)));
    if constexpr (K == KernelKind::kCubicSpline) {
      const R g = simd::max(R(Real(0.5)) - q, R(Real(0)));
      return R(Real(2)) * (f * f * f) - R(Real(8)) * (g * g * g);
    } else {
      return (f * f) * (f * f) * (R(Real(1)) + R(Real(4)) * q);
    }
  }
  template <KernelKind K, typename R>
  static R shape_slope(R q) {
    const R f = simd::max(R(Real(1)) - q, R(Real(0)));
    if constexpr (K == KernelKind::kCubicSpline) {
      const R g = simd::max(R(Real(0.5)) - q, R(Real(0)));
      return R(Real(24)) * (g * g) - R(Real(6)) * (f * f);
    } else {
      return R(Real(-20)) * q * (f * f * f);
    }
  }

  /// W(r, h) and dW/dr from the constants of one support radius (Radius's
  /// inv_h, norm and norm_over_h), for the kind K and the number type R: the
  /// pair loops' evaluation, broadcast for particle i or gathered for eight j.
  template <KernelKind K, typename R>
  static std::array<R, 2> value_and_derivative_at(R r, R inv_h, R norm, R norm_over_h) {
    const R q = r * inv_h;
    return {norm * shape_value<K>(q), norm_over_h * shape_slope<K>(q)};
  }

 private:
  void shape(Real q, Real* w, Real* dw_dq) const {
    *w = kind_ == KernelKind::kCubicSpline ? shape_value<KernelKind::kCubicSpline>(q)
                                           : shape_value<KernelKind::kWendlandC2>(q);
    *dw_dq = shape_slope(q);
  }
  Real shape_slope(Real q) const {
    return kind_ == KernelKind::kCubicSpline ? shape_slope<KernelKind::kCubicSpline>(q)
                                             : shape_slope<KernelKind::kWendlandC2>(q);
  }

  /// Normalisation constant sigma_D / h^D.
  Real norm(Real h) const {
    Real hd = h;
    for (int i = 1; i < D; ++i) hd *= h;
    if (kind_ == KernelKind::kCubicSpline)
      return (D == 2 ? Real(40) / (Real(7) * kPi) : Real(8) / kPi) / hd;
    return (D == 2 ? Real(7) / kPi : Real(21) / (Real(2) * kPi)) / hd;
  }

  KernelKind kind_;
};

}  // namespace vslsph
