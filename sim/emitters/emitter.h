#pragma once
// Emitters ("emitters": [...]): a nozzle that injects fluid particles at a
// given speed, on a regular pattern, between a start and a stop time.
//
// The nozzle is a disc ("circle", radius R) or a rectangle ("rectangle",
// size [w, h]) in 3D, a segment of half-width R in 2D, centred on `position`
// and normal to `direction`. Its pattern is a square lattice of spacing
// s = 2 r in the nozzle plane (points with |p| <= R for a disc; a w x h grid
// centred on the nozzle for a rectangle). A layer leaves every s / speed
// seconds: layer k is due at t_k = start + k s / speed (t_k < stop) and is
// placed at position + direction speed (t - t_k) when the step that ends at
// t emits it, so consecutive layers are exactly one spacing apart. The rate is
// N_layer speed / s particles per second, i.e. speed A / s^D for a nozzle of
// area A (length in 2D) up to the lattice's discretisation of A.
// Emitted particles get velocity speed * direction, the fluid's mass
// rho0 s^D and support h0, and ids continuing after the largest id so far.

#include <limits>
#include <string>
#include <vector>

#include "sim/particles.h"

namespace vslsph {

class JsonObject;

struct EmitterDesc {
  std::string field;             ///< e.g. "emitters[0]"
  std::string shape = "circle";  ///< "circle" or "rectangle" (3D); 2D emitters are segments
  std::vector<Real> position;    ///< nozzle centre, m (D numbers)
  std::vector<Real> direction;   ///< unit vector (D numbers), normalised on load
  Real speed_m_s = 1;            ///< m/s
  Real radius_m = 0;             ///< disc radius / segment half-width, m
  std::vector<Real> size_m;      ///< rectangle [w, h], m
  std::vector<Real> up;          ///< 3D: orients the rectangle's h side, default world Y (or X if parallel)
  Real start_s = 0;              ///< s
  Real stop_s = std::numeric_limits<Real>::infinity();  ///< s
};

/// Reads one entry of "emitters" and finishes it. Throws InputError.
EmitterDesc read_emitter(JsonObject obj, int dimension);

template <int D>
class Emitter {
 public:
  Emitter(const EmitterDesc& desc, Real spacing);

  const EmitterDesc& desc() const { return desc_; }
  /// Particles per layer, and the layer's offsets from the nozzle centre, m.
  std::size_t layer_size() const { return pattern_.size(); }
  const VecArray<D>& pattern() const { return pattern_; }
  Real layer_interval_s() const { return interval_s_; }
  /// Layers due by time t (those with t_k <= t and t_k < stop).
  std::uint64_t layers_due(Real t) const;
  /// Total particles emitted by time t.
  std::size_t particles_due(Real t) const { return std::size_t(layers_due(t)) * layer_size(); }

  /// Appends every layer due by t that was not emitted yet; returns the
  /// number of particles added. `next_id` is advanced.
  std::size_t emit(Real t, Real mass, Real support, Real rest_density, FluidParticles<D>* fluid, Index* next_id);

  std::uint64_t layers_emitted() const { return layers_emitted_; }
  void set_layers_emitted(std::uint64_t n) { layers_emitted_ = n; }

 private:
  EmitterDesc desc_;
  Vec<D> position_, direction_;
  VecArray<D> pattern_;
  Real interval_s_ = 0;
  std::uint64_t layers_emitted_ = 0;
};

}  // namespace vslsph
