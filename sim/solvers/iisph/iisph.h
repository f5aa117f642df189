#pragma once
// Implicit incompressible SPH (Ihmsen, Cornelis, Solenthaler, Horvath &
// Teschner 2014, Algorithm 1), relaxed Jacobi on the pressure Poisson
// equation, with Akinci boundaries as in SPlisHSPlasH's TimeStepIISPH.
// Fixed h unless the scene asks for variable h (smoothing_length below). With dt from the CFL condition (no acoustic limit):
//   v_adv = v + dt (g + effects)
//   d_ii = -dt^2 [sum_j m_j/rho_i^2 gradW_ij + rho0 sum_b V_b/rho_i^2 gradW_ib]      (Eq. 9)
//   rho_adv = rho_i + dt [sum_j m_j v_adv_ij . gradW_ij + rho0 sum_b V_b v_adv_i . gradW_ib]  (Eq. 4)
//   a_ii = sum_j m_j (d_ii - d_ji) . gradW_ij + rho0 sum_b V_b d_ii . gradW_ib,
//          d_ji = -dt^2 m_i/rho_i^2 gradW_ji                                       (Eq. 12)
//   p^0 = 0.5 p of the last step (warm start, Sec. 3.3), then per iteration l:
//     s_i = sum_j d_ij p_j = -dt^2 sum_j m_j p_j/rho_j^2 gradW_ij
//     q_i = sum_j m_j (s_i - d_jj p_j - (s_j - d_ji p_i)) . gradW_ij + rho0 sum_b V_b s_i . gradW_ib
//     p_i <- max((1 - omega) p_i + omega/a_ii (rho0 - rho_adv_i - q_i), 0)        (Eq. 14)
//     predicted density rho_adv_i + a_ii p_i + q_i
//   until mean_i max(rho_pred_i/rho0 - 1, 0) <= max_error (after min_iterations);
//   then a = g + effects - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) gradW_ij - rho0 sum_b V_b p_i/rho_i^2 gradW_ib
//   and symplectic Euler. The pressure persists in world.fluid.p (checkpointed).
//
// Scene parameters ("solver": {"method": "iisph", ...}):
//   max_error_percent  mean compression error target, % of rho0, default 0.1 (Ihmsen et al. 2014)
//   min_iterations     default 2 (the paper stops after at least 2)
//   max_iterations     default 100
//   omega              relaxation factor, default 0.3; the paper's 0.5 diverged at the wall impact of
//                      the tiny 2D dam break with our single-layer Akinci walls (docs/solvers.md)
//   warm_start         p^0 as a fraction of the last step's pressure, default 0.5 (Sec. 3.3)
//   smoothing_length {"mode": "variable", ...}: VSLSPH's variable h under this solver
//                    (sim/smoothing_length/smoothing_length.h); default fixed h = h0

#include <vector>

#include "sim/json_reader.h"
#include "sim/solver.h"

namespace vslsph {

template <int D>
class Iisph final : public Solver<D> {
 public:
  Iisph(JsonObject& params, const Scene& scene);
  Iisph(const IterationControl& control, Real omega) : control_(control), omega_(omega) {}
  const char* name() const override { return "iisph"; }
  bool iterative() const override { return true; }
  StepReport step(World<D>& world, Real dt_limit_s) override;
  const IterationControl& control() const { return control_; }
  Real last_error() const { return last_error_; }
  std::size_t heap_bytes() const override {
    return vslsph::heap_bytes(v_adv_) + vslsph::heap_bytes(d_ii_) + vslsph::heap_bytes(s_) +
           vslsph::heap_bytes(rho_adv_) + vslsph::heap_bytes(a_ii_) + vslsph::heap_bytes(p_next_) +
           vslsph::heap_bytes(rho_pred_);
  }

 private:
  IterationControl control_;
  Real omega_ = Real(0.3);
  Real warm_start_ = Real(0.5);  ///< p^0 = warm_start_ * p of the last step
  Real last_error_ = 0;
  // Scratch, rebuilt every step (the warm start lives in world.fluid.p).
  VecArray<D> v_adv_, d_ii_, s_;
  std::vector<Real> rho_adv_, a_ii_, p_next_, rho_pred_;
};

}  // namespace vslsph
