#include "sim/solvers/dfsph/dfsph.h"

#include <algorithm>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "sim/sph_ops.h"

namespace vslsph {
namespace {
Real mean_of(const std::vector<Real>& v) {
  Real sum = 0;  // serial: a fixed order keeps iteration counts reproducible
  for (Real x : v) sum += x;
  return v.empty() ? Real(0) : sum / Real(v.size());
}
}  // namespace

template <int D>
Dfsph<D>::Dfsph(JsonObject& params, const Scene& scene)
    : density_(IterationControl::read(params, "", 0.1, 2)),
      divergence_(IterationControl::read(params, "divergence_", 0.1, 1)) {
  divergence_solver_ = params.boolean("divergence_solver", true);
  warm_start_ = params.boolean("warm_start", false);
  warm_fraction_ = params.number("warm_start_fraction", warm_fraction_);
  if (!(warm_fraction_ > 0 && warm_fraction_ <= 1))
    params.fail("warm_start_fraction", "expected a share of the last kappa in (0, 1]");
  this->variable_h_ = VariableSmoothingLength<D>::read_optional(params);
  // Above kMaxCfl the step is refused up front rather than run into a blow-up
  // (issue 12: CFL 1.0 diverged on a 59k dam break; docs/stability.md).
  if (scene.time.cfl > kMaxCfl)
    throw InputError(scene.file, "time.cfl",
                     "DFSPH is unstable at CFL " + std::to_string(scene.time.cfl) + "; expected at most " +
                         std::to_string(kMaxCfl) + " with solver dfsph (docs/stability.md)");
}

// source_[i]: divergence solve: max(Drho_i, 0) dt / rho0 (dimensionless), zero for sparse particles;
// density solve: max(rho*_i - rho0, 0) / rho0. Fluid pairs read the step's m_j gradW_ij (grad_);
// the walls are static, so their sum is rho0 v_i . sum_b V_b gradW_ib, one dot product with the
// boundary gradient compute_density cached, instead of a loop over the wall neighbours.
// In the same pass, kappa_[i] = scale source_[i] alpha_i / rho_i (the next iteration's k_i = kappa_i / rho_i).
template <int D>
void Dfsph<D>::compute_source(World<D>& w, Real dt, bool divergence, Real scale) {
  const FluidParticles<D>& f = w.fluid;
  const Real rho0 = w.rest_density;
  const Index min_neighbors = D == 3 ? 20 : 7;
  const std::ptrdiff_t sn = std::ptrdiff_t(f.size());
  const Index* const offset = w.fluid_neighbors.offset.data();
  const Index* const index = w.fluid_neighbors.index.data();
  const PairVec<D>* const grad = grad_.data();
  const Vec<D>* const v = v_.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    if (divergence && neighbor_count_[i] < min_neighbors) {
      source_[i] = 0;
      kappa_[i] = 0;
      continue;
    }
    const Vec<D> vi = v[i];
    Real drho = 0;
    for (Index e = offset[i]; e < offset[i + 1]; ++e) drho += (vi - v[index[e]]).dot(grad[e].template cast<Real>());
    drho += rho0 * vi.dot(boundary_volume_gradient(w, std::size_t(i)));
    if (divergence) source_[i] = std::max(drho, Real(0)) * dt / rho0;
    else source_[i] = std::max(f.rho[i] + dt * drho - rho0, Real(0)) / rho0;
    kappa_[i] = scale * source_[i] * alpha_[i] / f.rho[i];
  }
}

template <int D>
int Dfsph<D>::solve(World<D>& w, Real dt, bool divergence) {
  const FluidParticles<D>& f = w.fluid;
  // The warm start, kappa dt^2 (m^2) or kappa^v dt (m^2/s) per particle, is
  // carried with the particles (sim/particles.h); an emitted particle starts at 0.
  std::vector<Real>* warm = nullptr;
  if (warm_start_) {
    const std::size_t slot = w.fluid.carry(divergence ? "dfsph.warm_divergence" : "dfsph.warm_density", 0);
    warm = &w.fluid.carried_values(slot);
  }
  const Real rho0 = w.rest_density;
  const std::size_t n = f.size();
  const std::ptrdiff_t sn = std::ptrdiff_t(n);
  const IterationControl& control = divergence ? divergence_ : density_;
  // kappa = (rho* - rho0) alpha / dt^2 (density) and kappa^v = Drho alpha / dt
  // (divergence) are both rho0 source alpha / dt^2 with the sources above.
  const Real scale = rho0 / (dt * dt);
  const Real warm_scale = divergence ? 1 / dt : 1 / (dt * dt);
  // Velocity correction for k_i = kappa_i / rho_i (m^(2+D) / (kg s^2)).
  const Index* const offset = w.fluid_neighbors.offset.data();
  const Index* const index = w.fluid_neighbors.index.data();
  const PairVec<D>* const grad = grad_.data();
  // With `accumulate`, total[i] += k[i] in the same pass.
  std::vector<Real>& total = total_;  // kappa / rho, summed over the warm start and the iterations
  auto correct = [&](const std::vector<Real>& k, bool accumulate) {
    const Real* const kk = k.data();
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      const Real ki = kk[i];
      Vec<D> dv = Vec<D>::Zero();
      for (Index e = offset[i]; e < offset[i + 1]; ++e) dv -= (ki + kk[index[e]]) * grad[e].template cast<Real>();
      dv -= (rho0 * ki) * boundary_volume_gradient(w, std::size_t(i));
      v_[i] += dt * dv;
      if (accumulate) total[i] += ki;
    }
  };
  total.assign(n, Real(0));
  compute_source(w, dt, divergence, scale);
  // Warm start only where there is something to correct (as SPlisHSPlasH): a
  // last-step kappa re-applied to a particle that is no longer compressed
  // would push it apart again every step, since the clamped solver never pulls back.
  if (warm) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) total[i] = source_[i] > 0 ? warm_fraction_ * (*warm)[i] * warm_scale / f.rho[i] : Real(0);
    correct(total, false);
    compute_source(w, dt, divergence, scale);
  }
  Real error = mean_of(source_);
  int it = 0;
  while (it < control.max_iterations && (it < control.min_iterations || error > control.max_error)) {
    correct(kappa_, true);
    compute_source(w, dt, divergence, scale);
    error = mean_of(source_);
    ++it;
  }
  if (warm) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) (*warm)[i] = total[i] * f.rho[i] / warm_scale;
  }
  if (!divergence) last_density_error_ = error;
  return it;
}

template <int D>
StepReport Dfsph<D>::step(World<D>& w, Real dt_limit_s) {
  if (this->variable_h_) this->variable_h_->update(w);
  update_neighbors(w);
  compute_density(w);
  FluidParticles<D>& f = w.fluid;
  const std::size_t n = f.size();
  const std::ptrdiff_t sn = std::ptrdiff_t(n);
  const Real rho0 = w.rest_density;
  alpha_.resize(n);
  kappa_.resize(n);
  source_.resize(n);
  neighbor_count_.resize(n);
  resize_with_slack(grad_, w.fluid_neighbors.total());
  StepReport report;
  if (n == 0) {
    report.dt_s = std::min(w.time.dt_max_s, dt_limit_s);
    return report;
  }
  // Factor alpha_i (Eq. 8), with a floor on the denominator at 1e-6 of a full
  // neighbourhood's value so that nearly isolated particles get alpha = 0.
  const auto [gs, sg] = prototype_gradient_sums(w.kernel, w.spacing(), f.h0[0]);
  const Real floor = Real(1e-6) * f.mass[0] * f.mass[0] * (gs + sg);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    Vec<D> sum = Vec<D>::Zero();
    Real sum_sq = 0;
    for (const Index* jt = w.fluid_neighbors.begin(i); jt != w.fluid_neighbors.end(i); ++jt) {
      const Vec<D> g = f.mass[*jt] * fluid_pair_gradient(w, std::size_t(i), jt);
      // alpha from the stored (rounded) gradients, as the iterations see them.
      const Vec<D> stored = (grad_[std::size_t(jt - w.fluid_neighbors.index.data())] = g.template cast<PairFactor>())
                                .template cast<Real>();
      sum += stored;
      sum_sq += stored.squaredNorm();
    }
    sum += rho0 * boundary_volume_gradient(w, std::size_t(i));
    const Real denom = sum.squaredNorm() + sum_sq;
    alpha_[i] = denom > floor ? f.rho[i] / denom : Real(0);
    neighbor_count_[i] = w.fluid_neighbors.count(std::size_t(i)) + w.boundary_neighbors.count(std::size_t(i));
  }
  compute_nonpressure_acceleration(w);
  const Real dt = cfl_time_step(w, 0, dt_limit_s);
  report.dt_s = dt;
  v_ = f.v;
  // The pressure the step applied, p_i = rho_i^2 k_i summed over both solves
  // (the correction dv_i = -dt [sum_j m_j (k_i + k_j) gradW_ij + rho0 k_i
  // sum_b V_b gradW_ib] is the symmetric pressure force with Akinci's single
  // wall term for p_i / rho_i^2 = k_i): what probes read. Nothing in the step
  // reads it back; checkpoints carry it.
  std::fill(f.p.begin(), f.p.end(), Real(0));
  auto add_pressure = [&] {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) f.p[i] += f.rho[i] * f.rho[i] * total_[i];
  };
  last_divergence_iterations_ = 0;
  if (divergence_solver_) {
    last_divergence_iterations_ = solve(w, dt, true);
    add_pressure();
  }
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) v_[i] += dt * f.a[i];
  last_density_iterations_ = solve(w, dt, false);
  add_pressure();
  report.iterations = last_divergence_iterations_ + last_density_iterations_;
  report.hit_iteration_cap = density_.capped(last_density_iterations_, last_density_error_);
  // Hand the corrected velocity to the shared integrator as an acceleration.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) f.a[i] = (v_[i] - f.v[i]) / dt;
  if (this->variable_h_) this->variable_h_->predict_density(w, dt);
  integrate_symplectic_euler(w, dt);
  return report;
}

template class Dfsph<2>;
template class Dfsph<3>;

}  // namespace vslsph
