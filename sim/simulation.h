#pragma once
// Phase two of scene loading (build particles, boundary, effects and solver
// from a Scene) and the time loop: steps to exact frame times, per-frame
// statistics, particle removal at the domain box, spatial re-sorting, and
// exact checkpoints.

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "sim/emitters/emitter.h"
#include "sim/memory_use.h"
#include "sim/mesh/obstacle_set.h"
#include "sim/progress.h"
#include "sim/solver.h"
#include "sim/world.h"

namespace vslsph {

/// Accumulates the per-step figures of one frame.
struct FrameAccumulator {
  long steps = 0;
  double dt_sum_s = 0, dt_max_s = 0;
  double neighbor_search_s = 0;  ///< wall time in neighbour search, s
  long neighbor_rebuilds = 0;    ///< grid searches (the other steps filtered their candidate lists)
  double wall_s = 0;             ///< wall time of the frame's steps, s
  long iterations = 0;           ///< pressure-solver iterations, summed
  long cap_hits = 0;             ///< step attempts whose density solve stopped at the iteration cap
  long retries = 0;              ///< step attempts taken again at half the step
  std::vector<double> effect_s;  ///< wall time per effect (world.effects order), s
};

/// One row of stats.csv (docs/outputs.md lists the columns and their units).
struct FrameStats {
  int frame = 0;
  double time_s = 0;
  long steps = 0;
  double dt_mean_s = 0, dt_max_s = 0, wall_s = 0, ns_s = 0;
  double neighbors_mean = 0, neighbors_var = 0;
  long neighbors_min = 0, neighbors_max = 0;
  double density_err_mean = 0, density_err_max = 0;  ///< compression error max(rho/rho0 - 1, 0)
  double h_min = 0, h_mean = 0, h_max = 0;          ///< m
  long particles = 0;
  double kinetic_energy = 0;                        ///< J (J/m in 2D)
  double solver_iterations = 0;                     ///< mean per step
  long removed = 0;                                 ///< particles that left the domain, total so far
  long iteration_cap_hits = 0;                      ///< step attempts that stopped at the iteration cap
  long step_retries = 0;                            ///< steps retried at half the length after a cap hit
  std::vector<double> effect_s;                     ///< wall time per effect (world.effects order), s
  double potential_energy = 0;                      ///< J (J/m in 2D): sum m (-g).(x - domain min)
  double heap_bytes = 0;                            ///< the simulation's heap at the frame's end (memory_use)
  long neighbor_rebuilds = 0;                       ///< steps whose neighbour lists came from a grid search
};

/// Where the wall time of Simulation::step went, accumulated over the
/// simulation's life, s. Neighbour search (world.neighbor_search_s), the
/// density passes (world.density_s) and the effects (world.effect_s) are parts
/// of solver_s.
struct StepTimes {
  double sort_s = 0;    ///< spatial re-sorting of particle storage
  double solver_s = 0;  ///< Solver::step
  double post_s = 0;    ///< obstacle and wall safety nets, removal, divergence check, emitters
  double total() const { return sort_s + solver_s + post_s; }
};

template <int D>
class Simulation {
 public:
  /// Builds the world and the solver. Throws InputError for bad parameters.
  explicit Simulation(const Scene& scene, const std::string& solver_override = "");

  World<D>& world() { return world_; }
  const World<D>& world() const { return world_; }
  Solver<D>& solver() { return *solver_; }
  const Scene& scene() const { return scene_; }
  long removed() const { return removed_; }
  /// How many leading fluid particles world()'s neighbour lists describe: all of
  /// them after a step, fewer once emitters have appended particles since the
  /// search, 0 after a removal re-indexed the storage or before the first step.
  std::size_t listed_particles() const {
    const World<D>& w = world_;
    return w.fluid_neighbors.size() == listed_ && w.boundary_neighbors.size() == listed_ && listed_ <= w.fluid.size()
               ? listed_
               : 0;
  }
  const std::vector<Emitter<D>>& emitters() const { return emitters_; }
  /// Particles the emitters have added so far.
  std::size_t emitted() const;
  /// Particle moves of the mesh collision safety net so far (ObstacleSet::constrain).
  long obstacle_corrections() const { return obstacle_corrections_; }
  /// Particles put back on a domain wall face so far (walled domains only).
  long wall_corrections() const { return wall_corrections_; }
  /// Wall time of the steps so far, by stage.
  const StepTimes& step_times() const { return step_times_; }
  /// Heap bytes held now, by part.
  MemoryUse memory_use() const;
  /// Called at the end of every step() with the world and the step's dt (s):
  /// the simulate stage samples its probes here (sim/probes/probes.h).
  void set_step_observer(std::function<void(const World<D>&, Real)> observer) { observer_ = std::move(observer); }

  /// One solver step of at most dt_limit_s; then removes particles that left
  /// the domain and checks for non-finite state (throws std::runtime_error).
  StepReport step(Real dt_limit_s);
  /// Steps until world().time_s == t_end_s exactly.
  void advance_to(Real t_end_s, FrameAccumulator* acc, Progress* progress = nullptr);
  FrameStats frame_stats(int frame, const FrameAccumulator& acc) const;

  /// Exact state (particles, time, step count, solver state) for resuming.
  void save_checkpoint(std::ostream& out, int frame) const;
  /// Returns the frame stored. Throws std::runtime_error for a checkpoint of
  /// another scene, dimension or format, and for a truncated or corrupt one:
  /// every count is checked against the bytes left and the scene before it
  /// allocates, and the state is replaced only after the whole file checks out.
  int load_checkpoint(std::istream& in);

 private:
  Scene scene_;
  World<D> world_;
  std::unique_ptr<Solver<D>> solver_;
  Vec<D> domain_min_, domain_max_;
  long removed_ = 0;
  std::size_t listed_ = 0;  ///< see listed_particles()
  bool initialized_ = false;
  std::vector<Emitter<D>> emitters_;
  Index next_id_ = 0;  ///< id of the next emitted particle
  FluidParticles<D> state_before_;  ///< iterative solvers: the state before the step, for a retry
  Index seeded_ = 0;   ///< particles seeded at construction (bounds a checkpoint)
  long max_neighbors_ = 0;  ///< the guard's neighbour bound (sim/guard.h)
  std::unique_ptr<ObstacleSet> obstacles_;  ///< 3D scenes with mesh obstacles
  VecArray<D> x_before_;                    ///< positions before the step (safety net)
  long obstacle_corrections_ = 0;
  long wall_corrections_ = 0;
  StepTimes step_times_;
  std::function<void(const World<D>&, Real)> observer_;
};

/// Counts and estimates that `vslsph check` prints, without simulating.
struct SceneSummary {
  std::size_t fluid_particles = 0, boundary_particles = 0;
  int frames = 0;
  std::string solver;
  std::vector<std::string> effects;
  double support_m = 0, spacing_m = 0;
  double memory_bytes = 0;  ///< estimated heap of the run, as Simulation::memory_use counts it
};

/// Validates everything the simulation will build (solver and effect
/// parameters included). Throws InputError.
SceneSummary summarize_scene(const Scene& scene, const std::string& solver_override = "");

}  // namespace vslsph
