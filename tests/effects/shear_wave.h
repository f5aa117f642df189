#pragma once
// A shear wave v = U t sin(k n . x), t = e_x, n = e_y, on a particle lattice
// rotated by theta about e_z (its centre fixed), without pressure or gravity
// (the shear flow is divergence-free, so no pressure acts on it): viscosity
// decays it as exp(-nu k^2 t). Shared by the viscosity tests.
//
// Why the lattice is rotated: with the default support h = 2 spacings, the
// Monaghan / Morris Laplacian (standard and Weiler 2018 models) sums over a
// few lattice neighbours, and its fourth moment sum_j V_j F_ij x_a x_b x_c x_d
// / r^2 has the lattice's cubic symmetry rather than the continuum's
// isotropy: rate(theta) = nu k^2 (c1 + c2 sum_a t_a^2 n_a^2) in lattice axes.
// sum_a t_a^2 n_a^2 is 0 for a wave along a lattice axis (theta = 0), 1/2 at
// theta = 45 degrees and 1/(D + 2) averaged over all orientations, so the
// orientation average is (1 - w) rate(0) + w rate(45 deg), w = 2 / (D + 2).
#include <cmath>
#include <memory>
#include <random>

#include "sim/sph_ops.h"
#include "sim/world.h"

namespace vslsph::shear_wave {

constexpr double kSpacing = 0.01;              // m
constexpr double kWavelength = 20 * kSpacing;  // m
constexpr double kU = 1e-3;                    // m/s
const double kK = 2 * kPi / kWavelength;       // 1/m
const double kK2 = kK * kK;                    // 1/m^2

/// Weight of the 45-degree rate in the orientation average.
template <int D>
constexpr double kWeight45 = 2.0 / (D + 2);

/// Lattice coordinates (unrotated, m) of particle i, kept beside the world.
template <int D>
struct Lattice {
  World<D> world;
  VecArray<D> unrotated;
  double edge = 0;  ///< m
};

template <int D>
Vec<D> rotate(const Vec<D>& x, double theta) {
  Vec<D> y = x;
  y[0] = std::cos(theta) * x[0] - std::sin(theta) * x[1];
  y[1] = std::sin(theta) * x[0] + std::cos(theta) * x[1];
  return y;
}

template <int D>
Lattice<D> make_lattice(int n, double theta, double jitter = 0.15) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-jitter * kSpacing, jitter * kSpacing);
  Lattice<D> l;
  l.edge = n * kSpacing;
  World<D>& w = l.world;
  w.particle_radius = kSpacing / 2;
  w.kernel = Kernel<D>(KernelKind::kCubicSpline);
  const int count = D == 2 ? n * n : n * n * n;
  w.fluid.resize(std::size_t(count));
  l.unrotated.resize(std::size_t(count));
  const Vec<D> centre = Vec<D>::Constant(0.5 * l.edge);
  for (int c = 0; c < count; ++c) {
    Vec<D> x;
    int rest = c;
    for (int d = 0; d < D; ++d) {
      x[d] = (rest % n + 0.5) * kSpacing + u(rng);
      rest /= n;
    }
    l.unrotated[c] = x;
    x = centre + rotate<D>(x - centre, theta);
    w.fluid.x[c] = x;
    w.fluid.v[c] = Vec<D>::Zero();
    w.fluid.v[c][0] = kU * std::sin(kK * x[1]);
    w.fluid.mass[c] = w.rest_density * std::pow(kSpacing, D);
    w.fluid.h[c] = w.fluid.h0[c] = 2 * kSpacing;
    w.fluid.rho[c] = w.rest_density;
    w.fluid.id[c] = Index(c);
  }
  w.boundary_grid.build(w.boundary.x, w.boundary.h);
  return l;
}

/// Projection of v_x on sin(k y) over particles at least half a wavelength
/// inside the lattice (in its own axes): the lattice's free edges are excluded.
template <int D>
double amplitude(const Lattice<D>& l) {
  const double margin = 0.5 * kWavelength;
  double num = 0, den = 0;
  for (std::size_t i = 0; i < l.world.fluid.size(); ++i) {
    bool inside = true;
    for (int d = 0; d < D; ++d) inside &= l.unrotated[i][d] > margin && l.unrotated[i][d] < l.edge - margin;
    if (!inside) continue;
    const double s = std::sin(kK * l.world.fluid.x[i][1]);
    num += l.world.fluid.v[i][0] * s;
    den += s * s;
  }
  return num / den;
}

/// Kinetic energy of the whole lattice, J (J/m in 2D).
template <int D>
double kinetic_energy(const World<D>& w) {
  double e = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) e += 0.5 * w.fluid.mass[i] * w.fluid.v[i].squaredNorm();
  return e;
}

struct Decay {
  double rate = 0;        ///< 1/s, from the amplitude
  bool energy_monotone = true;  ///< kinetic energy never rose from one step to the next
  double final_amplitude_ratio = 0;
};

/// Runs `steps` steps of dt (s) with the effect alone and measures the decay; positions jittered by up to
/// `jitter` spacings.
template <int D>
Decay decay(std::unique_ptr<Effect<D>> effect, int n, double theta, double dt, int steps, double jitter = 0.15) {
  Lattice<D> l = make_lattice<D>(n, theta, jitter);
  World<D>& w = l.world;
  w.effects.push_back(std::move(effect));
  w.last_dt_s = dt;
  w.time.dt_max_s = dt;
  const double a0 = amplitude(l);
  Decay out;
  double e = kinetic_energy(w);
  for (int s = 0; s < steps; ++s) {
    update_neighbors(w);
    compute_density(w);
    compute_nonpressure_acceleration(w);
    integrate_symplectic_euler(w, dt);
    w.last_dt_s = dt;
    const double e_next = kinetic_energy(w);
    out.energy_monotone &= e_next <= e * (1 + 1e-12);
    e = e_next;
  }
  out.final_amplitude_ratio = amplitude(l) / a0;
  out.rate = -std::log(out.final_amplitude_ratio) / (steps * dt);
  return out;
}

}  // namespace vslsph::shear_wave
