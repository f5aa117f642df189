#pragma once
// Predictive-corrective incompressible SPH (Solenthaler & Pajarola 2009,
// Algorithm 2), with fixed h (or variable: smoothing_length below) and Akinci boundaries as in SPlisHSPlasH's
// TimeStepPCISPH. One step:
//   a_i = g + effects; dt from the CFL condition (no acoustic limit);
//   p_i = 0, a^p_i = 0; repeat
//     v*_i = v_i + dt (a_i + a^p_i),  x*_i = x_i + dt v*_i
//     rho*_i = m_i W(0) + sum_j m_j W(x*_i - x*_j) + rho0 sum_b V_b W(x*_i - x_b)
//     p_i = max(p_i + delta (rho*_i - rho0), 0)                         (Eq. 8 of the paper)
//     a^p_i = -sum_j m_j (p_i + p_j)/rho0^2 gradW_ij - rho0 sum_b V_b p_i/rho0^2 gradW_ib
//   until mean_i max(rho*_i/rho0 - 1, 0) <= max_error (after min_iterations);
//   then symplectic Euler with a_i + a^p_i.
// delta = 1 / (beta (|sum_j gradW_ij|^2 + sum_j |gradW_ij|^2)), beta = 2 (dt m / rho0)^2,
// from a prototype particle with a full lattice neighbourhood (Eq. 8, Sec. 4).
// Pressure forces use the current positions (as SPlisHSPlasH does). Unlike
// SPlisHSPlasH, the density error is not clamped at zero before the pressure
// update (Solenthaler & Pajarola's rule): a pressure that overshoots can come
// down again; the pressure itself is clamped at zero (no tensile forces).
//
// Scene parameters ("solver": {"method": "pcisph", ...}):
//   max_error_percent  mean compression error target, % of rho0, default 0.1 (docs/solvers.md)
//   min_iterations     default 3 (the paper's minimum)
//   max_iterations     default 100
//   smoothing_length {"mode": "variable", ...}: VSLSPH's variable h under this solver
//                    (sim/smoothing_length/smoothing_length.h); default fixed h = h0

#include <vector>

#include "sim/json_reader.h"
#include "sim/solver.h"

namespace vslsph {

template <int D>
class Pcisph final : public Solver<D> {
 public:
  Pcisph(JsonObject& params, const Scene& scene);
  explicit Pcisph(const IterationControl& control) : control_(control) {}
  const char* name() const override { return "pcisph"; }
  bool iterative() const override { return true; }
  StepReport step(World<D>& world, Real dt_limit_s) override;
  const IterationControl& control() const { return control_; }
  /// Mean compression error of the last iteration's predicted densities.
  Real last_error() const { return last_error_; }
  std::size_t heap_bytes() const override {
    return vslsph::heap_bytes(x_pred_) + vslsph::heap_bytes(v_pred_) + vslsph::heap_bytes(a_pressure_) +
           vslsph::heap_bytes(rho_pred_);
  }

 private:
  IterationControl control_;
  Real last_error_ = 0;
  // Scratch, rebuilt every step (no state across steps).
  VecArray<D> x_pred_, v_pred_, a_pressure_;
  std::vector<Real> rho_pred_;
};

}  // namespace vslsph
