#pragma once
// Implicit viscosity after Weiler, Koschier, Brand & Bender 2018, "A Physically
// Consistent Implicit Viscosity Solver for SPH Fluids" (scene: "effects":
// {"viscosity": {"model": "weiler2018", "nu": ...}}), for high viscosity
// (honey, lava) where the explicit limit dt <= 0.125 (2r)^2 / nu would force
// tiny steps.
//
// The velocity Laplacian is their Eq. 11 (the same Monaghan / Morris form as
// the "standard" model, sim/effects/viscosity_standard.h), made symmetric for
// variable h with rho_ij = (rho_i + rho_j) / 2 and the averaged kernel gradient:
//   (L u)_i = 2 (D + 2) nu sum_j m_j / rho_ij (u_ij . x_ij) / (|x_ij|^2 + 0.01 (2r)^2) gradW_ij
//           + 2 (D + 2) nu_b sum_b rho0 V_b / rho_i (u_i . x_ib) / (|x_ib|^2 + 0.01 (2r)^2) gradW_ib
// (walls at rest). Backward Euler (their Eq. 13, A v' = v, A = I - dt L) is
// solved for the change dv = v' - v:
//   (I - dt L) dv = dt L v,   a_i += dv_i / dt,
// so that the tolerance is relative to the viscous change, not to v. m_i L_ij
// is symmetric (pair terms m_i m_j / rho_ij) and -L is positive semi-definite,
// so A is symmetric positive definite in the mass inner product <a, b> =
// sum_i m_i a_i . b_i: matrix-free conjugate gradients in that inner product,
// Jacobi preconditioned (the diagonal of A per component), stopping when
// |r|_M <= tolerance |dt L v|_M or after max_iterations. Warm start: the
// previous step's viscous acceleration times dt, carried with the particles
// (FluidParticles::carry, "weiler2018_a<d>").
//
// Step size. The solvers choose dt after the non-pressure forces (from the
// accelerations), so the solve uses the last step's dt' (world.last_dt_s;
// time.dt_max before the first step). Applying a = dv / dt' over a step dt
// damps each mode by 1 - dt lambda / (1 + dt' lambda): unconditionally stable
// for dt < 2 dt'; max_dt caps the step at 1.5 dt'. There is no diffusion limit.

#include <memory>
#include <vector>

#include "sim/world.h"

namespace vslsph {

template <int D>
class ViscosityWeiler2018 final : public Effect<D> {
 public:
  /// nu, nu_boundary: kinematic viscosities, m^2/s; tolerance: relative
  /// residual of the CG solve (dimensionless, > 0); max_iterations >= 1.
  ViscosityWeiler2018(Real nu, Real nu_boundary, Real tolerance, int max_iterations)
      : nu_(nu), nu_boundary_(nu_boundary), tolerance_(tolerance), max_iterations_(max_iterations) {}
  const char* name() const override { return "viscosity (Weiler 2018, implicit)"; }
  const char* key() const override { return "viscosity"; }
  /// Uses the kernel gradient factors of the step's compute_density.
  void add_acceleration(World<D>& world) override;
  /// 1.5 times the step the last solve assumed (s): see the header comment.
  Real max_dt(const World<D>& world) const override;

  int last_iterations() const { return last_iterations_; }
  /// |r|_M / |dt L v|_M at the end of the last solve.
  Real last_residual() const { return last_residual_; }
  /// CG iterations summed over every solve so far.
  long total_iterations() const { return total_iterations_; }
  std::size_t heap_bytes() const override {
    std::size_t bytes = vslsph::heap_bytes(fluid_coef_) + vslsph::heap_bytes(boundary_coef_);
    for (const VecArray<D>* v : {&rhs_, &dv_, &r_, &z_, &p_, &q_, &inv_diag_}) bytes += vslsph::heap_bytes(*v);
    return bytes;
  }

 private:
  /// out = A u = u - dt L u over the pair coefficients of this step.
  void apply(const World<D>& w, const VecArray<D>& u, VecArray<D>& out) const;
  /// out = L u (1/s times u's unit).
  void laplacian(const World<D>& w, const VecArray<D>& u, VecArray<D>& out) const;

  Real nu_, nu_boundary_, tolerance_;
  int max_iterations_;
  Real dt_ = 0;  ///< s, the step of the last solve
  int last_iterations_ = 0;
  Real last_residual_ = 0;
  long total_iterations_ = 0;
  // Per-step scratch, kept so that a step allocates nothing.
  std::vector<Real> fluid_coef_, boundary_coef_;  ///< 1/s per m^2 of x_ij x_ij^T, one per neighbour entry
  VecArray<D> rhs_, dv_, r_, z_, p_, q_, inv_diag_;
};

}  // namespace vslsph
