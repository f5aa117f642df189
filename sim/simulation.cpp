#include "sim/simulation.h"

#include <chrono>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "sim/guard.h"
#include "sim/seeding.h"
#include "sim/solvers/wcsph/wcsph.h"
#include "sim/sph_ops.h"

namespace vslsph {
namespace {

constexpr char kCheckpointMagic[8] = {'V', 'S', 'L', 'S', 'P', 'H', 'C', 'K'};
// Version 2: emitter state (next particle id, layers emitted) after the solver state.
// 3: carried per-particle attributes; 4: the step growth reference before the solver state;
// 5: each emitter's count of blocked nozzle points after its layer count.
constexpr std::uint32_t kCheckpointVersion = 5;

template <typename T>
void put(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <typename T>
void put_array(std::ostream& out, const std::vector<T>& values) {
  out.write(reinterpret_cast<const char*>(values.data()), std::streamsize(values.size() * sizeof(T)));
}
/// Reads a checkpoint and knows how many bytes are left (for a seekable
/// stream), so that no count read from the file allocates more than it holds.
class CheckpointReader {
 public:
  explicit CheckpointReader(std::istream& in) : in_(in) {
    const auto here = in.tellg();
    if (here != std::streampos(-1) && in.seekg(0, std::ios::end)) {
      const auto end = in.tellg();
      in.seekg(here);
      if (end != std::streampos(-1) && end >= here) {
        left_ = std::uint64_t(end - here);
        known_ = true;
      }
    }
    in.clear();
    in.seekg(here);
  }
  bool left_known() const { return known_; }
  std::uint64_t left() const { return left_; }
  void need(std::uint64_t bytes, const std::string& what) const {
    if (known_ && bytes > left_)
      throw std::runtime_error("checkpoint is truncated: " + std::to_string(bytes) + " bytes expected for " + what +
                               ", " + std::to_string(left_) + " left in the file");
  }
  void bytes(char* out, std::uint64_t size, const std::string& what) {
    need(size, what);
    in_.read(out, std::streamsize(size));
    if (!in_) throw std::runtime_error("checkpoint is truncated in " + what);
    left_ -= known_ ? size : 0;
  }
  template <typename T>
  void get(T& value, const std::string& what) {
    bytes(reinterpret_cast<char*>(&value), sizeof(T), what);
  }
  template <typename T>
  void array(std::vector<T>& values, std::uint64_t n, const std::string& what) {
    if (n > std::numeric_limits<std::uint64_t>::max() / sizeof(T)) need(~std::uint64_t(0), what);
    need(n * sizeof(T), what);
    values.resize(n);
    bytes(reinterpret_cast<char*>(values.data()), n * sizeof(T), what);
  }
  template <typename V>
  [[noreturn]] void corrupt(const std::string& field, const V& value, const std::string& expected) const {
    std::ostringstream s;
    s << "checkpoint is corrupt: " << field << " is " << value << ", expected " << expected;
    throw std::runtime_error(s.str());
  }

 private:
  std::istream& in_;
  std::uint64_t left_ = 0;
  bool known_ = false;
};

/// Largest |a| over the particles, m/s^2 (a: the total acceleration of the last step).
template <int D>
Real max_acceleration(const FluidParticles<D>& f) {
  Real a2 = 0;
  for (const Vec<D>& a : f.a) a2 = std::max(a2, a.squaredNorm());
  return std::sqrt(a2);
}

}  // namespace

template <int D>
Simulation<D>::Simulation(const Scene& scene, const std::string& solver_override) : scene_(scene) {
  // A checkpoint belongs to one scene file under one solver.
  if (!solver_override.empty()) scene_.hash += ":" + solver_override;
  if (scene.dimension != D) throw std::logic_error("Simulation<D> built for a scene of another dimension");
  World<D>& w = world_;
  w.rest_density = scene.rest_density;
  w.particle_radius = scene.particle_radius;
  w.gravity = to_vec<D>(scene.gravity);
  w.time = scene.time;
  // The first step: the CFL step of the fastest flow the scene can produce
  // (free fall from its highest fluid, or its fastest inflow), which the
  // step from rest cannot see yet; then kStepGrowth per step (sph_ops.h).
  if (w.time.dt_first_s <= 0) {
    const Real v_ref = reference_speed(scene);
    w.time.dt_first_s = v_ref > 0 ? std::min(w.time.dt_max_s, w.time.cfl * scene.spacing() / v_ref) : w.time.dt_max_s;
    w.time.dt_first_s = std::max(w.time.dt_first_s, w.time.dt_min_s);
  }
  w.kernel = Kernel<D>(scene.kernel);
  solver_ = make_solver<D>(scene, solver_override);
  w.effects = make_effects<D>(scene);
  w.fluid = seed_fluid<D>(scene);
  w.boundary = build_boundary<D>(scene, w.kernel);
  w.boundary_grid.build(w.boundary.x, w.boundary.h);
  w.boundary_grid.count_boxes();
  const BoxDesc keep_box = wall_layer_box(scene);
  domain_min_ = to_vec<D>(keep_box.min);
  domain_max_ = to_vec<D>(keep_box.max);
  for (const EmitterDesc& e : scene.emitters) emitters_.emplace_back(e, scene.spacing());
  next_id_ = Index(w.fluid.size());
  seeded_ = next_id_;
  if (!scene.obstacles.empty()) obstacles_ = std::make_unique<ObstacleSet>(scene.obstacles);
  max_neighbors_ = neighbor_bound(scene.guard, D, scene.support(), scene.spacing());
}

template <int D>
std::size_t Simulation<D>::emitted() const {
  std::size_t n = 0;
  for (const Emitter<D>& e : emitters_) n += std::size_t(e.particles_emitted());
  return n;
}

template <int D>
StepReport Simulation<D>::step(Real dt_limit_s) {
  World<D>& w = world_;
  if (!initialized_) {
    solver_->initialize(w);
    initialized_ = true;
  }
  using Clock = std::chrono::steady_clock;
  const auto seconds_since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  auto stage_start = Clock::now();
  // Re-sort storage by grid cell now and then, so neighbours sit close in memory.
  if (scene_.sort_interval > 0 && w.step % std::uint64_t(scene_.sort_interval) == 0 && w.fluid.size() > 0) {
    w.fluid_grid.build(w.fluid.x, w.fluid.h);
    const std::vector<Index> order = w.fluid_grid.sorted();
    w.fluid.permute(order);
    ++w.storage_generation;
  }
  if constexpr (D == 3)
    if (obstacles_) x_before_ = w.fluid.x;
  step_times_.sort_s += seconds_since(stage_start);
  stage_start = Clock::now();
  // An iterative solver that stopped at its iteration cap left the fluid
  // compressed beyond its target: take the step again from the same state at
  // half the length, up to kMaxRetries times; then accept it (counted).
  constexpr int kMaxRetries = 3;
  const bool can_retry = solver_->iterative();
  // The solver's own counters go back too (as a checkpoint saves them), so that a retried step counts once.
  std::string solver_state_before;
  if (can_retry) {
    state_before_ = w.fluid;
    std::ostringstream saved;
    solver_->save_state(saved);
    solver_state_before = saved.str();
  }
  StepReport report = solver_->step(w, dt_limit_s);
  int cap_hits = report.hit_iteration_cap ? 1 : 0, retries = 0;
  while (can_retry && report.hit_iteration_cap && retries < kMaxRetries) {
    w.fluid = state_before_;
    std::istringstream saved(solver_state_before);
    solver_->load_state(saved);
    report = solver_->step(w, report.dt_s / 2);
    ++retries;
    cap_hits += report.hit_iteration_cap ? 1 : 0;
  }
  report.cap_hits = cap_hits;
  report.retries = retries;
  w.time_s += report.dt_s;
  w.last_dt_s = report.dt_s;
  // A step cut short by the frame end does not lower the growth reference; a retried
  // one does (the cap hit says the longer step was too long). Cut: the limit itself, or,
  // at a frame end, exactly half of it (cfl_time_step splits a remainder of one to two
  // steps in two).
  const bool cut = report.dt_s == dt_limit_s || (w.limit_is_frame_end && 2 * report.dt_s == dt_limit_s);
  if (retries > 0 || !cut) w.dt_growth_ref_s = report.dt_s;
  ++w.step;
  step_times_.solver_s += seconds_since(stage_start);
  check_guard(w, scene_.guard, max_neighbors_, solver_->name());
  stage_start = Clock::now();

  // Mesh obstacles: a particle whose step crossed a surface is stopped there
  // (sim/mesh/obstacle_set.h), so that none is ever inside an obstacle.
  if constexpr (D == 3) {
    if (obstacles_) {
      long corrected = 0;
      const std::ptrdiff_t count = std::ptrdiff_t(w.fluid.size());
#pragma omp parallel for reduction(+ : corrected) schedule(dynamic, 256)
      for (std::ptrdiff_t i = 0; i < count; ++i)
        if (obstacles_->constrain(x_before_[i], &w.fluid.x[i], &w.fluid.v[i], w.particle_radius)) ++corrected;
      obstacle_corrections_ += corrected;
    }
  }

  // Domain walls: one layer of boundary particles stops a dense flow, but a
  // lone particle has no pressure (p = max(p, 0)), hence no wall force, and a
  // fast one crosses the layer in one step. Such a particle is put back on the
  // wall face (the domain box) with its outward velocity removed, so that no
  // fluid leaves a walled domain (measured before: 97 of 5476 particles lost
  // through the walls of the 2D dam break by 2 s).
  if (scene_.domain_walls) {
    const Vec<D> lo = to_vec<D>(scene_.domain.min), hi = to_vec<D>(scene_.domain.max);
    long corrected = 0;
    const std::ptrdiff_t count = std::ptrdiff_t(w.fluid.size());
#pragma omp parallel for reduction(+ : corrected) schedule(static)
    for (std::ptrdiff_t i = 0; i < count; ++i) {
      Vec<D>& x = w.fluid.x[i];
      Vec<D>& v = w.fluid.v[i];
      bool moved = false;
      for (int d = 0; d < D; ++d) {
        if (x[d] < lo[d]) {
          x[d] = lo[d];
          v[d] = std::max(v[d], Real(0));
          moved = true;
        } else if (x[d] > hi[d]) {
          x[d] = hi[d];
          v[d] = std::min(v[d], Real(0));
          moved = true;
        }
      }
      corrected += moved;
    }
    wall_corrections_ += corrected;
  }

  // Particles outside the domain box have left the simulation: remove them.
  // (Non-finite state was already stopped by the guard after the solver step.)
  const std::size_t n = w.fluid.size();
  listed_ = n;  // the solver's lists describe every particle; emitters append after them
  std::vector<char> keep(n, 1);
  long outside = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool inside = (w.fluid.x[i].array() >= domain_min_.array()).all() &&
                        (w.fluid.x[i].array() <= domain_max_.array()).all();
    if (!inside) {
      keep[i] = 0;
      ++outside;
    }
  }
  if (outside > 0) {
    w.fluid.compact(keep);
    ++w.storage_generation;
    removed_ += outside;
    listed_ = 0;
  }

  // Emitters add the layers due by the step's end (sim/emitters/emitter.h).
  if (!emitters_.empty()) {
    const std::size_t before = w.fluid.size();
    const Real mass = lattice_particle_mass<D>(scene_);
    for (Emitter<D>& e : emitters_) e.emit(w.time_s, mass, scene_.support(), w.rest_density, &w.fluid, &next_id_);
    if (w.fluid.size() > before) ++w.storage_generation;
  }
  w.last_accel_max = max_acceleration(w.fluid);
  step_times_.post_s += seconds_since(stage_start);
  if (observer_) observer_(w, report.dt_s);
  return report;
}

template <int D>
void Simulation<D>::advance_to(Real t_end_s, FrameAccumulator* acc, Progress* progress) {
  // Candidate neighbour lists restart at every frame, so that a run resumed
  // from a frame's checkpoint builds the same lists (in the same order) as
  // the uninterrupted run: the results then agree bit for bit.
  ++world_.storage_generation;
  World<D>& w = world_;
  const auto start = std::chrono::steady_clock::now();
  const Real ns_before = w.neighbor_search_s;
  const std::uint64_t rebuilds_before = w.neighbor_rebuilds;
  const std::vector<Real> effect_before = w.effect_s;
  // Relative tolerance so that frame times are hit exactly without a sliver step.
  const Real eps = Real(1e-12) * std::max(Real(1), t_end_s);
  while (w.time_s < t_end_s - eps) {
    // The frame end: cfl_time_step splits its last stretch rather than cutting a sliver.
    struct FrameEnd {  // set for this step only, whatever way it ends
      World<D>& w;
      explicit FrameEnd(World<D>& world) : w(world) { w.limit_is_frame_end = true; }
      ~FrameEnd() { w.limit_is_frame_end = false; }
    };
    StepReport r;
    {
      const FrameEnd frame_end(w);
      r = step(t_end_s - w.time_s);
    }
    acc->steps += 1;
    acc->dt_sum_s += r.dt_s;
    acc->dt_max_s = std::max(acc->dt_max_s, double(r.dt_s));
    acc->iterations += r.iterations;
    acc->cap_hits += r.cap_hits;
    acc->retries += r.retries;
    if (progress && progress->cancelled()) break;
  }
  if (std::abs(w.time_s - t_end_s) <= eps) w.time_s = t_end_s;
  acc->wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  acc->neighbor_search_s += w.neighbor_search_s - ns_before;
  acc->neighbor_rebuilds += long(w.neighbor_rebuilds - rebuilds_before);
  acc->effect_s.resize(w.effects.size(), 0.0);
  for (std::size_t k = 0; k < w.effects.size() && k < w.effect_s.size(); ++k)
    acc->effect_s[k] += w.effect_s[k] - (k < effect_before.size() ? effect_before[k] : Real(0));
}

template <int D>
FrameStats Simulation<D>::frame_stats(int frame, const FrameAccumulator& acc) const {
  const World<D>& w = world_;
  const FluidParticles<D>& f = w.fluid;
  FrameStats s;
  s.frame = frame;
  s.time_s = w.time_s;
  s.steps = acc.steps;
  s.dt_mean_s = acc.steps ? acc.dt_sum_s / double(acc.steps) : 0;
  s.dt_max_s = acc.dt_max_s;
  s.wall_s = acc.wall_s;
  s.ns_s = acc.neighbor_search_s;
  s.neighbor_rebuilds = acc.neighbor_rebuilds;
  s.solver_iterations = acc.steps ? double(acc.iterations) / double(acc.steps) : 0;
  s.particles = long(f.size());
  s.heap_bytes = double(memory_use().total());
  s.removed = removed_;
  s.iteration_cap_hits = acc.cap_hits;
  s.step_retries = acc.retries;
  s.effect_s = acc.effect_s;
  s.effect_s.resize(w.effects.size(), 0.0);
  const std::size_t n = f.size();
  if (n == 0) return s;
  // Neighbour counts over the particles the last search saw (an emitter's new layers come after them).
  const std::size_t listed = listed_particles();
  const bool have_lists = listed > 0;
  double nb_sum = 0, nb_sq = 0, err_sum = 0, h_sum = 0, ke = 0;
  long nb_min = std::numeric_limits<long>::max(), nb_max = 0;
  double err_max = 0, h_min = std::numeric_limits<double>::max(), h_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i < listed) {
      const long nb = long(w.fluid_neighbors.count(i) + w.boundary_neighbors.count(i));
      nb_sum += double(nb);
      nb_sq += double(nb) * double(nb);
      nb_min = std::min(nb_min, nb);
      nb_max = std::max(nb_max, nb);
    }
    const double err = std::max(0.0, double(f.rho[i] / w.rest_density) - 1.0);
    err_sum += err;
    err_max = std::max(err_max, err);
    h_sum += f.h[i];
    h_min = std::min(h_min, double(f.h[i]));
    h_max = std::max(h_max, double(f.h[i]));
    ke += 0.5 * f.mass[i] * f.v[i].squaredNorm();
    for (int d = 0; d < D; ++d)
      s.potential_energy -= double(f.mass[i]) * double(scene_.gravity[d]) * double(f.x[i][d] - scene_.domain.min[d]);
  }
  if (have_lists) {
    s.neighbors_mean = nb_sum / double(listed);
    s.neighbors_var = std::max(0.0, nb_sq / double(listed) - s.neighbors_mean * s.neighbors_mean);
    s.neighbors_min = nb_min;
    s.neighbors_max = nb_max;
  }
  s.density_err_mean = err_sum / double(n);
  s.density_err_max = err_max;
  s.h_min = h_min;
  s.h_mean = h_sum / double(n);
  s.h_max = h_max;
  s.kinetic_energy = ke;
  return s;
}

namespace {

template <int D>
std::size_t fluid_heap_bytes(const FluidParticles<D>& f) {
  std::size_t bytes = heap_bytes(f.x) + heap_bytes(f.v) + heap_bytes(f.a) + heap_bytes(f.mass) + heap_bytes(f.h) +
                      heap_bytes(f.h0) + heap_bytes(f.rho) + heap_bytes(f.p) + heap_bytes(f.id) + heap_bytes(f.carried);
  for (const auto& c : f.carried) bytes += heap_bytes(c.values);
  return bytes;
}

}  // namespace

template <int D>
MemoryUse Simulation<D>::memory_use() const {
  const World<D>& w = world_;
  MemoryUse m;
  m.particles = fluid_heap_bytes(w.fluid) + fluid_heap_bytes(state_before_) + heap_bytes(x_before_) +
                heap_bytes(w.scratch) + heap_bytes(w.near_spacing_m);
  m.boundary = heap_bytes(w.boundary.x) + heap_bytes(w.boundary.h) + heap_bytes(w.boundary.volume) +
               w.boundary_grid.heap_bytes();
  m.neighbor_lists = w.fluid_neighbors.heap_bytes() + w.boundary_neighbors.heap_bytes();
  m.candidate_lists = w.candidates.fluid.heap_bytes() + w.candidates.boundary.heap_bytes() +
                      heap_bytes(w.candidates.x_ref) + heap_bytes(w.candidates.h_ref) +
                      heap_bytes(w.candidates.skin);
  m.pair_factors = heap_bytes(w.fluid_grad_factor) + heap_bytes(w.fluid_own_factor) + heap_bytes(w.fluid_other_factor) +
                   heap_bytes(w.boundary_grad_factor) +
                   heap_bytes(w.boundary_gradient) + heap_bytes(w.kernel_radius);
  m.search = w.fluid_grid.heap_bytes() + w.search.heap_bytes();
  m.solver = solver_->heap_bytes();
  for (const auto& e : w.effects) m.effects += e->heap_bytes();
  return m;
}

template <int D>
void Simulation<D>::save_checkpoint(std::ostream& out, int frame) const {
  const World<D>& w = world_;
  const FluidParticles<D>& f = w.fluid;
  out.write(kCheckpointMagic, 8);
  put(out, kCheckpointVersion);
  put(out, std::int32_t(D));
  put(out, std::uint32_t(scene_.hash.size()));
  out.write(scene_.hash.data(), std::streamsize(scene_.hash.size()));
  put(out, std::int32_t(frame));
  put(out, double(w.time_s));
  put(out, std::uint64_t(w.step));
  put(out, std::int64_t(removed_));
  put(out, std::uint64_t(f.size()));
  put_array(out, f.x);
  put_array(out, f.v);
  put_array(out, f.a);
  put_array(out, f.mass);
  put_array(out, f.h);
  put_array(out, f.h0);
  put_array(out, f.rho);
  put_array(out, f.p);
  put_array(out, f.id);
  put(out, std::uint32_t(f.carried.size()));
  for (const auto& c : f.carried) {
    put(out, std::uint32_t(c.name.size()));
    out.write(c.name.data(), std::streamsize(c.name.size()));
    put(out, c.fill);
    put_array(out, c.values);
  }
  put(out, double(w.dt_growth_ref_s));
  std::ostringstream solver_state;
  solver_->save_state(solver_state);
  const std::string blob = solver_state.str();
  put(out, std::uint64_t(blob.size()));
  out.write(blob.data(), std::streamsize(blob.size()));
  put(out, std::uint64_t(next_id_));
  put(out, std::uint32_t(emitters_.size()));
  for (const Emitter<D>& e : emitters_) {
    put(out, std::uint64_t(e.layers_emitted()));
    put(out, std::uint64_t(e.blocked()));
  }
}

template <int D>
int Simulation<D>::load_checkpoint(std::istream& in) {
  // Every count is checked against the bytes left in the file and against the
  // scene before anything is allocated from it; the state is only replaced
  // once the whole file has been read and checked.
  CheckpointReader r(in);
  char magic[8];
  if (r.left_known() && r.left() < 8)
    throw std::runtime_error("not a vslsph checkpoint (" + std::to_string(r.left()) + " bytes)");
  r.bytes(magic, 8, "the magic number");
  if (std::string(magic, 8) != std::string(kCheckpointMagic, 8)) throw std::runtime_error("not a vslsph checkpoint");
  std::uint32_t version = 0, hash_len = 0;
  std::int32_t dim = 0, frame = 0;
  r.get(version, "the format version");
  if (version != kCheckpointVersion)
    throw std::runtime_error("checkpoint format version " + std::to_string(version) + ", expected " +
                             std::to_string(kCheckpointVersion));
  r.get(dim, "the dimension");
  if (dim != D) throw std::runtime_error("checkpoint of a " + std::to_string(dim) + "D scene");
  r.get(hash_len, "the scene hash length");
  if (hash_len > 64) r.corrupt("scene hash length", hash_len, "at most 64");
  std::string hash(hash_len, '\0');
  r.bytes(hash.data(), hash_len, "the scene hash");
  if (hash != scene_.hash)
    throw std::runtime_error("the checkpoint was written for another version of the scene file, or of vslsph's defaults");
  double time = 0;
  std::uint64_t step = 0, n = 0;
  std::int64_t removed = 0;
  r.get(frame, "the frame");
  if (frame < 0) r.corrupt("frame", frame, "0 or more");
  r.get(time, "the time");
  // 1e9 s keeps the emitter arithmetic below exact; no scene runs that long.
  if (!(time >= 0 && time <= 1e9)) r.corrupt("time", time, "a finite time in 0-1e9 s");
  r.get(step, "the step count");
  r.get(removed, "the removed-particle count");
  if (removed < 0) r.corrupt("removed-particle count", removed, "0 or more");
  // The scene bounds the particle count: the seeded particles plus every
  // layer the emitters can have added by `time`.
  double most = double(seeded_);
  for (const Emitter<D>& e : emitters_) most += double(e.layers_due(Real(time))) * double(e.layer_size());
  r.get(n, "the particle count");
  if (n > std::numeric_limits<Index>::max()) r.corrupt("particle count", n, "fewer than 2^32 (32-bit ids)");
  if (double(n) > most)
    r.corrupt("particle count", n, "at most " + std::to_string(std::uint64_t(most)) + " (the scene's " +
                                       std::to_string(seeded_) + " seeded particles plus what its emitters add)");
  const std::uint64_t per_particle = 3 * sizeof(Vec<D>) + 5 * sizeof(Real) + sizeof(Index);
  r.need(n * per_particle, "the particle arrays");  // n < 2^32 here: no overflow
  FluidParticles<D> f;
  r.array(f.x, n, "positions");
  r.array(f.v, n, "velocities");
  r.array(f.a, n, "accelerations");
  r.array(f.mass, n, "masses");
  r.array(f.h, n, "support radii");
  r.array(f.h0, n, "seeding support radii");
  r.array(f.rho, n, "densities");
  r.array(f.p, n, "pressures");
  r.array(f.id, n, "particle ids");
  for (std::uint64_t i = 0; i < n; ++i)
    if (!f.x[i].allFinite() || !f.v[i].allFinite() || !f.a[i].allFinite() || !(f.mass[i] > 0) ||
        !(f.h[i] > 0) || !(f.h0[i] > 0) || !std::isfinite(f.mass[i]) || !std::isfinite(f.h[i]) ||
        !std::isfinite(f.h0[i]) || !std::isfinite(f.rho[i]) || !std::isfinite(f.p[i]))
      throw std::runtime_error("checkpoint is corrupt: particle " + std::to_string(i) +
                               " has a non-finite value or a mass or support radius not above 0");
  std::uint32_t carried_count = 0;
  r.get(carried_count, "the carried-attribute count");
  if (carried_count > 64) r.corrupt("carried-attribute count", carried_count, "at most 64");
  f.carried.assign(carried_count, {});
  for (std::size_t k = 0; k < f.carried.size(); ++k) {
    auto& c = f.carried[k];
    std::uint32_t name_len = 0;
    r.get(name_len, "a carried-attribute name length");
    if (name_len == 0 || name_len > 256) r.corrupt("carried-attribute name length", name_len, "1-256");
    c.name.assign(name_len, '\0');
    r.bytes(c.name.data(), name_len, "a carried-attribute name");
    for (char ch : c.name)
      if (ch < 0x21 || ch > 0x7e) r.corrupt("carried-attribute name", "(unprintable)", "printable ASCII");
    for (std::size_t j = 0; j < k; ++j)
      if (f.carried[j].name == c.name) r.corrupt("carried-attribute name", c.name, "a name used once");
    r.get(c.fill, "a carried-attribute fill value");
    r.array(c.values, n, "carried attribute " + c.name);
  }
  double growth_ref = 0;
  r.get(growth_ref, "the step growth reference");
  if (!(growth_ref >= 0 && growth_ref <= 1e9)) r.corrupt("step growth reference", growth_ref, "a step of 0-1e9 s");
  std::uint64_t blob_size = 0;
  r.get(blob_size, "the solver state size");
  r.need(blob_size, "the solver state");
  std::string blob(blob_size, '\0');
  r.bytes(blob.data(), blob_size, "the solver state");
  std::uint64_t next_id = 0;
  std::uint32_t emitter_count = 0;
  r.get(next_id, "the next particle id");
  if (next_id > std::numeric_limits<Index>::max()) r.corrupt("next particle id", next_id, "below 2^32 (32-bit ids)");
  r.get(emitter_count, "the emitter count");
  if (emitter_count != emitters_.size())
    throw std::runtime_error("checkpoint has " + std::to_string(emitter_count) + " emitters, the scene " +
                             std::to_string(emitters_.size()));
  std::vector<std::uint64_t> layers(emitters_.size()), blocked(emitters_.size());
  std::uint64_t ids = seeded_;
  for (std::size_t k = 0; k < emitters_.size(); ++k) {
    r.get(layers[k], "an emitter's layer count");
    if (layers[k] > emitters_[k].layers_due(Real(time)))
      r.corrupt("emitter layer count", layers[k],
                "at most the " + std::to_string(emitters_[k].layers_due(Real(time))) + " layers due by its time");
    // Ids are 32-bit, and no run emits 2^32 layers: such a count is not a state, it is damage.
    if (layers[k] > std::numeric_limits<Index>::max())
      r.corrupt("emitter layer count", layers[k], "below 2^32");
    r.get(blocked[k], "an emitter's blocked count");
    const std::uint64_t points = layers[k] * emitters_[k].layer_size();
    if (blocked[k] > points)
      r.corrupt("emitter blocked count", blocked[k], "at most the " + std::to_string(points) + " points of its layers");
    ids += points - blocked[k];  // a blocked point took no id
  }
  if (r.left_known() && r.left() != 0)
    throw std::runtime_error("checkpoint is corrupt: " + std::to_string(r.left()) + " bytes after its end");
  // Each particle seeded or emitted got the next id; it is still here or was removed.
  if (next_id != ids || n + std::uint64_t(removed) != next_id)
    throw std::runtime_error("checkpoint is corrupt: " + std::to_string(n) + " particles + " +
                             std::to_string(removed) + " removed, next id " + std::to_string(next_id) +
                             ", but the scene seeds and emits " + std::to_string(ids));
  std::vector<char> seen(next_id, 0);
  for (std::uint64_t i = 0; i < n; ++i) {
    if (f.id[i] >= next_id || seen[f.id[i]])
      throw std::runtime_error("checkpoint is corrupt: particle " + std::to_string(i) + " has id " +
                               std::to_string(f.id[i]) + ", expected a unique id below " + std::to_string(next_id));
    seen[f.id[i]] = 1;
  }
  std::istringstream solver_state(blob);
  solver_->load_state(solver_state);
  for (std::size_t k = 0; k < emitters_.size(); ++k) emitters_[k].set_counts(layers[k], blocked[k]);
  world_.fluid = std::move(f);
  world_.dt_growth_ref_s = Real(growth_ref);
  world_.last_accel_max = max_acceleration(world_.fluid);
  next_id_ = Index(next_id);
  world_.time_s = time;
  world_.step = step;
  removed_ = removed;
  return frame;
}

namespace {

// The heap Simulation::memory_use will count, part by part, per particle. List
// entries per fluid particle: the rest-state count, pi (h/dx)^2 or
// 4/3 pi (h/dx)^3, boundary neighbours included (the 3D dam break at rest
// measures 28 of the 33 this gives: its free surface and corners have fewer).
// Every array sized by that count keeps an eighth of slack (resize_with_slack).
double estimate_heap_bytes(const Scene& scene, const std::string& solver, double fluid, double boundary) {
  const double vec = double(scene.dimension) * sizeof(Real);  // one Vec<D>
  const double real = sizeof(Real), index = sizeof(Index), factor = sizeof(PairFactor);
  const double ratio = scene.support() / scene.spacing();
  const double entries = scene.dimension == 2 ? kPi * ratio * ratio : 4.0 / 3.0 * kPi * ratio * ratio * ratio;
  const double listed = 1.125 * entries;
  // Candidates per exact entry with update_neighbors' skins (a skin per
  // particle, at most 0.1 max h each): 1.22-1.30 measured over the 3D dam
  // break's first 0.6 s (a bound: less at rest); the 2D figure is not measured.
  const double candidates = 1.3;
  const double state = 3 * vec + 5 * real + index + 2 * real;  // x v a, mass h h0 rho p, id, carried values
  const bool iterative = solver == "dfsph" || solver == "iisph" || solver == "pcisph";
  double per_fluid = state + (iterative ? state : 0);          // the copy a retry restarts from
  per_fluid += listed * index + 2 * index;                     // exact lists, fluid and boundary
  per_fluid += candidates * listed * index + 2 * index + vec + 2 * real;  // candidates, their x, h and skin
  per_fluid += listed * factor + vec + 4 * real;               // pair factors, boundary gradient, kernel constants
  const double grid = 5 * index + 2 * vec + 3 * real;          // per point: sort, cells, sorted x, h, max h
  per_fluid += grid + real;                                    // and the fluid grid's sorted skins
  // VSLSPH's grad-h form (its default) stores the own-h and other-h factors, whose mean is the averaged
  // one: one array per entry more than the others; Omega, the slope of the h update, the force coefficient.
  if (solver == "vslsph") per_fluid += listed * factor + 3 * real;
  else if (solver == "dfsph") per_fluid += listed * double(scene.dimension) * factor + 2 * vec + 4 * real + index;
  else if (solver == "iisph") per_fluid += 3 * vec + 4 * real;
  else if (solver == "pcisph") per_fluid += 3 * vec + real;
  const double per_boundary = vec + 2 * real + grid;  // x h V, and its grid
  return fluid * per_fluid + boundary * per_boundary;
}

}  // namespace

SceneSummary summarize_scene(const Scene& scene, const std::string& solver_override) {
  SceneSummary s;
  s.fluid_particles = count_fluid_particles(scene);
  // Emitters: everything they can emit by the scene's end time (points found occupied are skipped then).
  for (const EmitterDesc& e : scene.emitters)
    s.fluid_particles += scene.dimension == 2 ? Emitter<2>(e, scene.spacing()).particles_due(scene.time.end_s)
                                              : Emitter<3>(e, scene.spacing()).particles_due(scene.time.end_s);
  s.boundary_particles = count_boundary_particles(scene);
  s.frames = scene.frame_count();
  s.support_m = scene.support();
  s.spacing_m = scene.spacing();
  if (scene.dimension == 2) {
    s.solver = make_solver<2>(scene, solver_override)->name();
    for (const auto& e : make_effects<2>(scene)) s.effects.push_back(e->name());
  } else {
    s.solver = make_solver<3>(scene, solver_override)->name();
    for (const auto& e : make_effects<3>(scene)) s.effects.push_back(e->name());
  }
  s.memory_bytes = estimate_heap_bytes(scene, s.solver, double(s.fluid_particles), double(s.boundary_particles));
  return s;
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace vslsph
