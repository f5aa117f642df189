// Kernel normalisation, gradient consistency and antisymmetry, in 2D and 3D.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/kernels.h"

namespace vslsph {
namespace {

// Integral of W over a fine lattice of cell size h/200, as a midpoint sum.
template <int D>
double lattice_integral(const Kernel<D>& k, double h) {
  const int n = 200;
  const double dx = h / n;
  double sum = 0;
  if constexpr (D == 2) {
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j) sum += k.value(std::hypot(i * dx, j * dx), h);
    return sum * dx * dx;
  } else {
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int l = -n; l <= n; ++l) sum += k.value(std::sqrt(double(i * i + j * j + l * l)) * dx, h);
    return sum * dx * dx * dx;
  }
}

template <int D>
void check_normalisation(KernelKind kind) {
  const Kernel<D> k(kind);
  for (double h : {0.04, 1.0}) {
    EXPECT_NEAR(lattice_integral(k, h), 1.0, 1e-3) << D << "D " << kernel_kind_name(kind) << " h=" << h;
  }
}

TEST(Kernels, CubicSplineIntegratesToOne2D) { check_normalisation<2>(KernelKind::kCubicSpline); }
TEST(Kernels, WendlandIntegratesToOne2D) { check_normalisation<2>(KernelKind::kWendlandC2); }
TEST(Kernels, CubicSplineIntegratesToOne3D) { check_normalisation<3>(KernelKind::kCubicSpline); }
TEST(Kernels, WendlandIntegratesToOne3D) { check_normalisation<3>(KernelKind::kWendlandC2); }

template <int D>
void check_gradient(KernelKind kind) {
  const Kernel<D> k(kind);
  const double h = 0.1;
  for (int trial = 0; trial < 50; ++trial) {
    Vec<D> x = Vec<D>::Random() * 0.07;
    const double r = x.norm();
    // Gradient equals the finite difference of the value, and is antisymmetric.
    Vec<D> fd;
    for (int d = 0; d < D; ++d) {
      Vec<D> e = Vec<D>::Zero();
      e[d] = 1e-7;
      fd[d] = (k.value((x + e).norm(), h) - k.value((x - e).norm(), h)) / 2e-7;
    }
    const Vec<D> g = k.gradient(x, r, h);
    EXPECT_LT((g - fd).norm(), 1e-5 * (1 + fd.norm())) << "at " << x.transpose();
    EXPECT_EQ((g + k.gradient(Vec<D>(-x), r, h)).norm(), 0.0);
    // The averaged pair gradient is antisymmetric under swapping i and j.
    const Vec<D> gp = k.pair_gradient(x, r, h, 0.8 * h);
    const Vec<D> gm = k.pair_gradient(Vec<D>(-x), r, 0.8 * h, h);
    EXPECT_EQ((gp + gm).norm(), 0.0);
  }
  EXPECT_EQ(k.value(h, h), 0.0);
  EXPECT_EQ(k.value(1.5 * h, h), 0.0);
}

TEST(Kernels, GradientMatchesFiniteDifference2D) { check_gradient<2>(KernelKind::kCubicSpline); }
TEST(Kernels, GradientMatchesFiniteDifference3D) { check_gradient<3>(KernelKind::kCubicSpline); }
TEST(Kernels, WendlandGradientMatchesFiniteDifference2D) { check_gradient<2>(KernelKind::kWendlandC2); }
TEST(Kernels, WendlandGradientMatchesFiniteDifference3D) { check_gradient<3>(KernelKind::kWendlandC2); }

// Laplacian equals the finite-difference second derivative sum.
template <int D>
void check_laplacian(KernelKind kind) {
  const Kernel<D> k(kind);
  const double h = 1.0, e = 1e-4;
  for (double r : {0.1, 0.3, 0.6, 0.9}) {
    const double d2 = (k.value(r + e, h) - 2 * k.value(r, h) + k.value(r - e, h)) / (e * e);
    const double d1 = (k.value(r + e, h) - k.value(r - e, h)) / (2 * e);
    EXPECT_NEAR(k.laplacian(r, h), d2 + (D - 1) * d1 / r, 1e-4 * (1 + std::abs(d2))) << "r=" << r;
  }
}

TEST(Kernels, LaplacianMatchesFiniteDifference) {
  check_laplacian<2>(KernelKind::kCubicSpline);
  check_laplacian<3>(KernelKind::kCubicSpline);
  check_laplacian<2>(KernelKind::kWendlandC2);
  check_laplacian<3>(KernelKind::kWendlandC2);
}

}  // namespace
}  // namespace vslsph
