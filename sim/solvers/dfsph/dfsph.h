#pragma once
// Divergence-free SPH (Bender & Koschier 2015; 2017, Algorithms 1-3): a
// divergence-free solver and a constant-density solver, both Jacobi-style
// velocity corrections with the stiffness factor alpha_i, with Akinci
// boundaries as in SPlisHSPlasH's TimeStepDFSPH. Fixed h unless the scene asks
// for variable h (smoothing_length below). One step:
//   neighbours, densities and
//     alpha_i = rho_i / (|sum_j m_j gradW_ij + rho0 sum_b V_b gradW_ib|^2 + sum_j |m_j gradW_ij|^2)   (Eq. 8)
//   non-pressure accelerations and dt (CFL, no acoustic limit);
//   divergence solver on v (Alg. 2): Drho_i = sum_j m_j v_ij . gradW_ij + rho0 sum_b V_b v_i . gradW_ib,
//     kappa^v_i = Drho_i alpha_i / dt,
//     v_i -= dt [sum_j m_j (kappa^v_i/rho_i + kappa^v_j/rho_j) gradW_ij + rho0 sum_b V_b kappa^v_i/rho_i gradW_ib]
//     until mean_i max(Drho_i, 0) dt / rho0 <= max_divergence_error;
//   v* = v + dt a; density solver on v* (Alg. 3): rho*_i = rho_i + dt [sum_j m_j v*_ij . gradW_ij
//     + rho0 sum_b V_b v*_i . gradW_ib], kappa_i = max(rho*_i - rho0, 0) alpha_i / dt^2, the same velocity
//     correction, until mean_i max(rho*_i/rho0 - 1, 0) <= max_error;
//   x += dt v* (the corrections are passed to the shared symplectic Euler as an acceleration).
// Safeguards taken from SPlisHSPlasH: Drho_i and rho*_i - rho0 are clamped at zero (the solvers only
// push apart; the free surface has no deficit error), and a particle with fewer than 20 (3D) / 7 (2D)
// neighbours takes no part in the divergence solve. With warm_start, both solvers start from the sum of
// the last step's kappas (Bender & Koschier 2017, Sec. 4.4), stored dt-free (kappa dt^2, kappa^v dt) and
// kept with the particles (re-sorting, removal, checkpoints), a share warm_start_fraction of it
// re-applied. Default share 0.25, not SPlisHSPlasH's 0.5: in a resting 2D tank 0.5 kept the water
// moving (largest speed 0.31 m/s at 4 s, 1.0: 0.35 m/s) where 0.25 lets it settle as without a warm
// start (docs/solvers.md).
//
// Scene parameters ("solver": {"method": "dfsph", ...}):
//   max_error_percent               density target, % of rho0, default 0.1 (docs/solvers.md)
//   min_iterations / max_iterations default 2 / 100
//   divergence_solver               default true
//   divergence_max_error_percent    mean Drho dt / rho0 target, %, default 0.1 (SPlisHSPlasH's maxErrorV)
//   divergence_min_iterations / divergence_max_iterations   default 1 / 100
//   warm_start                      default false
//   warm_start_fraction             share of the last kappa re-applied, in (0, 1], default 0.25
//   smoothing_length {"mode": "variable", ...}: VSLSPH's variable h under this solver
//                    (sim/smoothing_length/smoothing_length.h); default fixed h = h0

#include <vector>

#include "sim/json_reader.h"
#include "sim/solver.h"

namespace vslsph {

template <int D>
class Dfsph final : public Solver<D> {
 public:
  /// Largest CFL number (time.cfl) accepted: measured on the suite's 2D dam
  /// break, 0.6 passes and 0.7 and 1.0 fail (docs/stability.md).
  static constexpr Real kMaxCfl = Real(0.6);

  Dfsph(JsonObject& params, const Scene& scene);
  Dfsph(const IterationControl& density, const IterationControl& divergence, bool divergence_solver,
        bool warm_start)
      : density_(density), divergence_(divergence), divergence_solver_(divergence_solver), warm_start_(warm_start) {}
  const char* name() const override { return "dfsph"; }
  bool iterative() const override { return true; }
  StepReport step(World<D>& world, Real dt_limit_s) override;

  Real last_density_error() const { return last_density_error_; }
  int last_density_iterations() const { return last_density_iterations_; }
  int last_divergence_iterations() const { return last_divergence_iterations_; }
  std::size_t heap_bytes() const override {
    return vslsph::heap_bytes(v_) + vslsph::heap_bytes(grad_) + vslsph::heap_bytes(alpha_) +
           vslsph::heap_bytes(kappa_) + vslsph::heap_bytes(source_) + vslsph::heap_bytes(total_) +
           vslsph::heap_bytes(neighbor_count_);
  }

 private:
  /// One solve (density or divergence). Returns the iteration count.
  int solve(World<D>& w, Real dt, bool divergence);
  void compute_source(World<D>& w, Real dt, bool divergence, Real scale);

  IterationControl density_, divergence_;
  bool divergence_solver_ = true, warm_start_ = false;
  Real warm_fraction_ = Real(0.25);  ///< share of the last kappa a warm start re-applies
  Real last_density_error_ = 0;
  int last_density_iterations_ = 0, last_divergence_iterations_ = 0;
  // Scratch.
  VecArray<D> v_;
  /// m_j gradW_ij per entry of world.fluid_neighbors (kg/m^(D+1)), filled with alpha once per step
  /// and read by every iteration of both solves; single precision, as the pair factors it is made
  /// from (PairFactor, sim/world.h): the largest array of a DFSPH step.
  std::vector<PairVec<D>> grad_;
  std::vector<Real> alpha_, kappa_, source_, total_;
  std::vector<Index> neighbor_count_;
};

}  // namespace vslsph
