#pragma once
// The interface every pressure solver implements (sim/solvers/<method>/), and
// the one table that maps a scene's "solver.method" to its creator.

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/json_reader.h"
#include "sim/smoothing_length/smoothing_length.h"
#include "sim/world.h"

namespace vslsph {

/// What one step did, for stats.csv.
struct StepReport {
  Real dt_s = 0;
  int iterations = 0;  ///< pressure-solver iterations (0 for non-iterative solvers)
  /// The density solve stopped at max_iterations with the error above its
  /// target: the step left the fluid compressed (the time loop retries it).
  bool hit_iteration_cap = false;
  int cap_hits = 0;  ///< attempts of this step that hit the cap (set by the time loop)
  int retries = 0;   ///< attempts taken again at half the step (set by the time loop)
};

/// Convergence control of an iterative pressure solver (PCISPH, IISPH, DFSPH):
/// iterate until the mean compression error mean_i max(rho*_i/rho0 - 1, 0) of
/// the predicted densities is at most max_error, and at least min_iterations,
/// at most max_iterations times. Scene keys (in the "solver" object):
///   <prefix>max_error_percent  default `percent` (0.1 % for density: docs/solvers.md)
///   <prefix>min_iterations     default `min_iterations`
///   <prefix>max_iterations     default 100
struct IterationControl {
  Real max_error = 1e-4;  ///< fraction of rho0
  int min_iterations = 2;
  int max_iterations = 100;

  static IterationControl read(JsonObject& params, const std::string& prefix, Real percent, int min_iterations) {
    IterationControl c;
    c.max_error = params.positive(prefix + "max_error_percent", percent) / 100;
    c.min_iterations = int(params.integer(prefix + "min_iterations", min_iterations, 0, 10000));
    c.max_iterations = int(params.integer(prefix + "max_iterations", 100, 1, 100000));
    if (c.max_iterations < c.min_iterations)
      params.fail(prefix + "max_iterations", "must be at least " + prefix + "min_iterations");
    return c;
  }
  /// True when the loop ended at the cap without reaching the target.
  bool capped(int iterations_done, Real error) const {
    return iterations_done >= max_iterations && error > max_error;
  }
  /// True when iteration number `done` (1-based, just finished) may end the loop.
  bool done(int iterations_done, Real error) const {
    return iterations_done >= max_iterations || (iterations_done >= min_iterations && error <= max_error);
  }
};

template <int D>
class Solver {
 public:
  virtual ~Solver() = default;
  virtual const char* name() const = 0;
  /// Iterative solvers can hit their iteration cap; the time loop then keeps
  /// a copy of the state before each step to retry it with a shorter step.
  virtual bool iterative() const { return false; }

  /// Called once before the first step of a run (fresh or resumed).
  virtual void initialize(World<D>& world) {}
  /// Advances world by one step of at most dt_limit_s (s) and returns it.
  /// Each solver runs its own sequence of the shared ops in sim/sph_ops.h.
  virtual StepReport step(World<D>& world, Real dt_limit_s) = 0;

  // Per-particle state a solver keeps across steps lives with the particles
  // (FluidParticles::carry), so that sorting, removal and emission move it.
  /// Other solver state kept across steps (counters), for exact checkpoints.
  virtual void save_state(std::ostream& out) const {
    if (variable_h_) variable_h_->save_state(out);
  }
  virtual void load_state(std::istream& in) {
    if (variable_h_) variable_h_->load_state(in);
  }
  /// Heap bytes of the solver's own per-step arrays (Simulation::memory_use).
  virtual std::size_t heap_bytes() const { return 0; }

  /// The variable-h policy the solver runs, or nullptr with fixed h (sim/smoothing_length/).
  const VariableSmoothingLength<D>* variable_h() const { return variable_h_ ? &*variable_h_ : nullptr; }

 protected:
  /// Set by the constructor: always for VSLSPH, from "smoothing_length" for the others. A
  /// solver runs its update first in every step and its density prediction just before
  /// the integration.
  std::optional<VariableSmoothingLength<D>> variable_h_;
};

/// Creates the solver a scene names, reading and checking its parameters
/// (scene.solver.params). Throws InputError for an unknown method or a bad
/// parameter. `method_override` (CLI --solver) replaces the scene's method.
template <int D>
std::unique_ptr<Solver<D>> make_solver(const Scene& scene, const std::string& method_override = "");

/// Names of every registered solver, for messages and --help.
std::vector<std::string> solver_names();

/// Creates the effects a scene names under "effects". Throws InputError for an
/// unknown effect or a bad parameter.
template <int D>
std::vector<std::unique_ptr<Effect<D>>> make_effects(const Scene& scene);

}  // namespace vslsph
