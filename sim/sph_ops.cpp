#include "sim/sph_ops.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sim/simd.h"

#include "sim/guard.h"

namespace vslsph {

template <int D>
void update_neighbors(World<D>& w) {
  using Clock = std::chrono::steady_clock;
  const auto since = [](Clock::time_point t) { return std::chrono::duration<Real>(Clock::now() - t).count(); };
  const auto start = Clock::now();
  const FluidParticles<D>& f = w.fluid;
  auto& c = w.candidates;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  // The lists hold every pair while each particle's drift since the build,
  // |x - x_ref| + max(h - h_ref, 0), is under its own skin: a pair's distance
  // has shrunk by at most the two displacements and its reach max(h_i, h_j)
  // grown by at most the larger growth of h, so by less than s_i + s_j.
  const bool same_storage = c.generation == w.storage_generation && c.x_ref.size() == f.size();
  bool valid = same_storage && !c.skin.empty() && c.skin.size() == f.size();
  if (valid) {
    int crossed = 0;
#pragma omp parallel for reduction(| : crossed) schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const Real room = c.skin[i] - std::max(f.h[i] - c.h_ref[i], Real(0));
      // (written so that a NaN position counts as crossed: the grid build then rejects it)
      crossed |= int(room <= 0 || !((f.x[i] - c.x_ref[i]).squaredNorm() < room * room));
    }
    valid = crossed == 0;
  }
  if (valid) {
    ++c.uses;
    const auto t0 = Clock::now();
    w.search.filter(c.fluid, f.x, f.h, f.x, f.h, &w.fluid_neighbors);
    w.search.filter(c.boundary, f.x, f.h, w.boundary.x, w.boundary.h, &w.boundary_neighbors);
    w.neighbor_filter_s += since(t0);
  } else {
    // Each skin is what the particle drifts in kStepsPerList steps at its
    // present pace (its velocity times the step size the next step grows from,
    // or its drift per step since the last build if that was more), within
    // [largest / 8, largest]. (dt_growth_ref_s, not last_dt_s: it is
    // checkpointed, so a resumed run sizes the same skins.)
    // One global skin made the fastest particle set every list's life: at the
    // 3D dam break's impact a list lasted under 4 steps and every step
    // searched the grid, though the median particle moved a fifth as far as
    // the fastest (issue 14). Lists end when the first particle outruns its
    // skin (one that sped up), so they last fewer steps than kStepsPerList:
    // 5.0 on average over the dam break's first 0.6 s (12 kept against 8,
    // within this machine's noise; docs/benchmarks.md, "A skin per particle").
    constexpr Real kStepsPerList = 12;
    Real h_max = 0;
    for (Real h : f.h) h_max = std::max(h_max, h);
    const Real largest = w.skin_fraction * h_max, smallest = largest / 8;
    const Real dt = w.dt_growth_ref_s;
    const bool rates = same_storage && c.uses > 0;
    // The farthest any particle gets in kMinStepsPerList steps at its pace, m.
    constexpr Real kMinStepsPerList = 3;
    Real farthest = 0;
    if (largest > 0) {
      c.skin.resize(f.size());
#pragma omp parallel for reduction(max : farthest) schedule(static)
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        Real pace = f.v[i].norm() * dt;  // m a step
        if (rates)
          pace = std::max(pace, ((f.x[i] - c.x_ref[i]).norm() + std::max(f.h[i] - c.h_ref[i], Real(0))) /
                                    Real(c.uses));
        // (a NaN pace gets the largest skin)
        c.skin[i] = pace < largest / kStepsPerList ? std::max(kStepsPerList * pace, smallest) : largest;
        farthest = std::max(farthest, kMinStepsPerList * pace);
      }
    }
    // A skin costs a wider search and a filter every step; it pays only when
    // the lists serve several steps. Measured on the 3D dam break: a build
    // with a skin of 0.15 h costs 2.3 times an exact search, a filter 0.6
    // times. So when some particle would outrun the largest skin within
    // kMinStepsPerList steps (DFSPH's large steps), the lists are built exact,
    // with no candidates, and the paces are measured again next step. (3, not
    // the 4 of the single skin: the dam break's impact kept more lists, 927
    // grid searches against 993 in 4650 steps, and DFSPH's choices were the same.)
    if (!(farthest < largest)) c.skin.clear();
    auto t0 = Clock::now();
    w.fluid_grid.build(f.x, f.h, 0, c.skin.empty() ? nullptr : &c.skin);
    w.neighbor_grid_s += since(t0);
    t0 = Clock::now();
    if (!c.skin.empty()) {
      w.search.find_with_exact(f.x, f.h, w.fluid_grid, f.h, true, 0, &c.fluid, &w.fluid_neighbors, &c.skin);
      w.search.find_with_exact(f.x, f.h, w.boundary_grid, w.boundary.h, false, 0, &c.boundary,
                               &w.boundary_neighbors, &c.skin);
    } else {
      w.search.find(f.x, f.h, w.fluid_grid, true, &w.fluid_neighbors);
      w.search.find(f.x, f.h, w.boundary_grid, false, &w.boundary_neighbors);
    }
    w.neighbor_find_s += since(t0);
    if (largest > 0) {
      c.x_ref = f.x;
      c.h_ref = f.h;
    } else if (c.x_ref.capacity() + c.fluid.index.capacity() > 0) {
      // No skins at all (skin_fraction 0): the paces above are never measured,
      // so neither the reference state nor old candidates are kept.
      c = typename World<D>::Candidates{};
    }
    c.generation = w.storage_generation;
    c.uses = 1;
    ++w.neighbor_rebuilds;
  }
  w.neighbor_search_s += since(start);
}

template <int D>
const std::vector<KernelRadius>& update_kernel_radius(World<D>& w) {
  std::vector<KernelRadius>& radius = w.kernel_radius;
  radius.resize(w.fluid.size());
  const std::ptrdiff_t n = std::ptrdiff_t(radius.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) radius[i] = w.kernel.radius(w.fluid.h[i]);
  return radius;
}

template <int D>
void update_near_spacing(World<D>& w) {
  if (!w.track_near_spacing) return;
  const FluidParticles<D>& f = w.fluid;
  w.near_spacing_m.resize(f.size());
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Real nearest = std::numeric_limits<Real>::infinity(), second = nearest;
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Real r = (f.x[i] - f.x[w.fluid_neighbors.index[e]]).norm();
      if (r < nearest) {
        second = nearest;
        nearest = r;
      } else if (r < second) {
        second = r;
      }
    }
    // The mean of the two nearest (the nearest alone if it is the only one).
    w.near_spacing_m[i] = std::isfinite(second) ? Real(0.5) * (nearest + second) : nearest;
  }
}

namespace {

// Particle i's sum_j m_j W_ij over its fluid entries [begin, end), W_ij the
// kernel averaged over h_i and h_j (Kernel::pair_value_and_derivative: the same
// operations), and each entry's factor (dW_ij/dr) / r. Eight entries at a time
// where it can (sim/simd.h); radius is World::kernel_radius read as Reals.
template <int D, KernelKind K>
Real fluid_density_sum(const Real* x, const Real* mass, const Real* radius, const Index* index, Index begin,
                       Index end, const Vec<D>& xi, const KernelRadius& ci, PairFactor* factor) {
  static_assert(sizeof(KernelRadius) == 4 * sizeof(Real), "fluid_density_sum reads KernelRadius as 4 Reals");
  return simd::sum_entries<1>(begin, end, [&](Index e, auto& sums) {
    using R = std::decay_t<decltype(sums[0])>;
    using simd::gather;
    const auto j = simd::neighbor_indices<R>(index, e);
    const auto [r, inv_r] = simd::distance_and_inverse<D, R>(xi, x, j);
    const auto [wi, dwi] =
        Kernel<D>::template value_and_derivative_at<K>(r, R(ci.inv_h), R(ci.norm), R(ci.norm_over_h));
    const auto [wj, dwj] = Kernel<D>::template value_and_derivative_at<K>(
        r, gather<4, 1>(radius, j), gather<4, 2>(radius, j), gather<4, 3>(radius, j));
    const auto same_h = gather<4, 0>(radius, j) == R(ci.h);
    const R w_pair = simd::select(same_h, wi, R(Real(0.5)) * (wi + wj));
    const R dw_pair = simd::select(same_h, dwi, R(Real(0.5)) * (dwi + dwj));
    sums[0] += gather(mass, j) * w_pair;
    simd::store(factor + e, dw_pair * inv_r);
  })[0];
}

}  // namespace

template <int D>
void compute_density(World<D>& w) {
  const auto start = std::chrono::steady_clock::now();
  FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  const Kernel<D>& kernel = w.kernel;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  resize_with_slack(w.fluid_grad_factor, w.fluid_neighbors.total());
  w.fluid_factors_derived = false;
  resize_with_slack(w.boundary_grad_factor, w.boundary_neighbors.total());
  w.boundary_gradient.resize(f.size());
  PairFactor* const fluid_factor = w.fluid_grad_factor.data();
  PairFactor* const boundary_factor = w.boundary_grad_factor.data();
  const std::vector<KernelRadius>& radius = update_kernel_radius(w);
  const Real* const x = coordinates(f.x);
  const Real* const radius_reals = radius.empty() ? nullptr : &radius.front().h;
  const Index* const index = w.fluid_neighbors.index.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Real hi = f.h[i];
    const KernelRadius& ci = radius[i];
    const Vec<D> xi = f.x[i];
    const Index begin = w.fluid_neighbors.offset[i], end = w.fluid_neighbors.offset[i + 1];
    Real rho = f.mass[i] * kernel.self_value(hi);
    rho += kernel.kind() == KernelKind::kCubicSpline
               ? fluid_density_sum<D, KernelKind::kCubicSpline>(x, f.mass.data(), radius_reals, index, begin, end,
                                                                xi, ci, fluid_factor)
               : fluid_density_sum<D, KernelKind::kWendlandC2>(x, f.mass.data(), radius_reals, index, begin, end,
                                                               xi, ci, fluid_factor);
    Real boundary = 0;
    Vec<D> gradient = Vec<D>::Zero();  // sum_b V_b gradW_ib, see boundary_volume_gradient
    for (Index e = w.boundary_neighbors.offset[i]; e < w.boundary_neighbors.offset[i + 1]; ++e) {
      const Index k = w.boundary_neighbors.index[e];
      const Vec<D> xib = xi - b.x[k];
      const Real r = xib.norm();
      Real value, derivative;
      kernel.pair_value_and_derivative(r, ci, b.h[k], &value, &derivative);
      boundary += b.volume[k] * value;
      boundary_factor[e] = r > 0 ? derivative / r : Real(0);
      gradient += (b.volume[k] * boundary_factor[e]) * xib;
    }
    w.boundary_gradient[i] = gradient;
    f.rho[i] = rho + w.rest_density * boundary;
  }
  update_near_spacing(w);
  w.density_s += std::chrono::duration<Real>(std::chrono::steady_clock::now() - start).count();
}

template <int D>
void compute_nonpressure_acceleration(World<D>& w) {
  std::fill(w.fluid.a.begin(), w.fluid.a.end(), w.gravity);
  // Each effect is timed on its own (stats.csv's effect_<key>_s); without
  // effects there is no loop and no clock read.
  if (w.effects.empty()) return;
  w.effect_s.resize(w.effects.size(), Real(0));
  for (std::size_t k = 0; k < w.effects.size(); ++k) {
    const auto start = std::chrono::steady_clock::now();
    w.effects[k]->add_acceleration(w);
    w.effect_s[k] += std::chrono::duration<Real>(std::chrono::steady_clock::now() - start).count();
  }
}

template <int D>
Real max_speed(const World<D>& w) {
  Real v2 = 0;
  const std::ptrdiff_t n = std::ptrdiff_t(w.fluid.size());
#pragma omp parallel for reduction(max : v2) schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) v2 = std::max(v2, w.fluid.v[i].squaredNorm());
  return std::sqrt(v2);
}

template <int D>
Real cfl_time_step(const World<D>& w, Real acoustic_speed, Real dt_limit) {
  Real v2 = 0, a2 = 0;
  const std::ptrdiff_t n = std::ptrdiff_t(w.fluid.size());
#pragma omp parallel for reduction(max : v2, a2) schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    v2 = std::max(v2, w.fluid.v[i].squaredNorm());
    a2 = std::max(a2, w.fluid.a[i].squaredNorm());
  }
  const Real dx = w.spacing();
  Real dt = w.time.dt_max_s;
  // Look-ahead: the step must keep dt (v + a dt) <= cfl dx, with a the larger of
  // this step's non-pressure acceleration and the last step's total one, so a
  // fluid at rest (v = 0) or a flow being accelerated is not stepped as if v
  // stayed. The positive root of a dt^2 + v dt - cfl dx, in a form without
  // cancellation: 2 cfl dx / (v + sqrt(v^2 + 4 a cfl dx)).
  const Real speed = std::sqrt(v2), accel = std::max(std::sqrt(a2), w.last_accel_max);
  const Real reach = w.time.cfl * dx;
  if (speed > 0 || accel > 0) dt = std::min(dt, 2 * reach / (speed + std::sqrt(v2 + 4 * accel * reach)));
  if (acoustic_speed > 0) dt = std::min(dt, w.time.cfl * dx / acoustic_speed);
  if (a2 > 0) dt = std::min(dt, Real(0.25) * std::sqrt(dx / std::sqrt(a2)));
  for (const auto& effect : w.effects) dt = std::min(dt, effect->max_dt(w));
  // A step below dt_min would break the CFL condition: refuse rather than take it.
  if (!(dt >= w.time.dt_min_s))
    throw GuardError("the stable step fell to " + std::to_string(dt) + " s, below time.dt_min = " +
                             std::to_string(w.time.dt_min_s) + " s, at t = " + std::to_string(w.time_s) +
                             " s (step " + std::to_string(w.step) + ", fastest particle " +
                             std::to_string(std::sqrt(v2)) + " m/s): the flow is blowing up, or lower time.dt_min");
  // Growth limit: the first step is at most dt_first, each later one at most
  // kStepGrowth times the last (never below dt_min, which the bound above met).
  const Real cap = w.dt_growth_ref_s > 0 ? kStepGrowth * w.dt_growth_ref_s
                                         : (w.time.dt_first_s > 0 ? w.time.dt_first_s : dt);
  dt = std::min(dt, std::max(cap, w.time.dt_min_s));
  // The frame end: a remainder of one to two steps is taken as two equal steps, not as a
  // full step and a sliver. A pressure solver removes the compression it finds within the
  // step it is given, so its correction goes as 1/dt: slivers of 1e-2 to 1e-1 of the step
  // doubled the kinetic energy of the reduced 3D dam break under DFSPH and PCISPH at the
  // far-wall impact (docs/stability.md).
  if (w.limit_is_frame_end && dt_limit > dt && dt_limit < 2 * dt) return dt_limit / 2;
  return std::min(dt, dt_limit);
}

template <int D>
void integrate_symplectic_euler(World<D>& w, Real dt) {
  FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    f.v[i] += dt * f.a[i];
    f.x[i] += dt * f.v[i];
  }
}

template <int D>
std::pair<Real, Real> prototype_gradient_sums(const Kernel<D>& kernel, Real spacing, Real h) {
  const int reach = int(std::ceil(h / spacing)) + 1;
  Vec<D> sum = Vec<D>::Zero();
  Real sum_sq = 0;
  auto visit = [&](const Vec<D>& x) {
    const Real r = x.norm();
    if (r <= 0 || r >= h) return;
    const Vec<D> g = kernel.gradient(x, r, h);
    sum += g;
    sum_sq += g.squaredNorm();
  };
  for (int a = -reach; a <= reach; ++a)
    for (int b = -reach; b <= reach; ++b) {
      if constexpr (D == 2) {
        visit(Vec<D>(a * spacing, b * spacing));
      } else {
        for (int c = -reach; c <= reach; ++c) visit(Vec<D>(a * spacing, b * spacing, c * spacing));
      }
    }
  return {sum.squaredNorm(), sum_sq};
}

Real mean_compression_error(const std::vector<Real>& rho, Real rest_density) {
  if (rho.empty()) return 0;
  // Serial on purpose: a fixed summation order keeps iteration counts (and so
  // resumed runs) reproducible; it costs well under 1 ms at 10^5 particles.
  Real sum = 0;
  for (Real r : rho) sum += std::max(r / rest_density - Real(1), Real(0));
  return sum / Real(rho.size());
}

#define VSLSPH_INSTANTIATE(D)                                           \
  template void update_neighbors<D>(World<D>&);                         \
  template void compute_density<D>(World<D>&);                          \
  template const std::vector<KernelRadius>& update_kernel_radius<D>(World<D>&); \
  template void update_near_spacing<D>(World<D>&);                      \
  template void compute_nonpressure_acceleration<D>(World<D>&);         \
  template Real max_speed<D>(const World<D>&);                          \
  template Real cfl_time_step<D>(const World<D>&, Real, Real);          \
  template void integrate_symplectic_euler<D>(World<D>&, Real);         \
  template std::pair<Real, Real> prototype_gradient_sums<D>(const Kernel<D>&, Real, Real);
VSLSPH_INSTANTIATE(2)
VSLSPH_INSTANTIATE(3)
#undef VSLSPH_INSTANTIATE

}  // namespace vslsph
