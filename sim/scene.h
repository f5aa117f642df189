#pragma once
// The scene description: what the user's scene file says, parsed and checked
// (phase one of loading). Building particles and solvers from it is phase two
// (sim/simulation.h). SI units, Y up. Every default is documented in
// docs/scene-format.md; keep the two in step.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/emitters/emitter.h"
#include "sim/kernels.h"
#include "sim/mesh/mesh_desc.h"
#include "sim/probes/probe_desc.h"
#include "sim/types.h"

namespace vslsph {

struct BoxDesc {
  std::vector<Real> min, max;  ///< D numbers each, m
};

struct FluidBlockDesc {
  BoxDesc box;                 ///< for a mesh block: the mesh's bounding box
  std::shared_ptr<const MeshRef> mesh;  ///< non-null: fill the inside of this closed mesh (3D)
  std::vector<Real> velocity;  ///< initial velocity, m/s (D numbers)
  std::string field;           ///< where it was given, e.g. "fluid[1]"
};

struct TimeDesc {
  Real end_s = 0;             ///< simulated duration, s
  Real fps = 25;              ///< frames per simulated second
  Real cfl = 0.4;             ///< CFL number: dt <= cfl * particle diameter / max speed
  Real dt_min_s = 1e-6;       ///< smallest step, s: a CFL step below it stops the run with an error
  Real dt_max_s = 5e-3;       ///< largest step, s
  /// Largest first step, s ("dt_first"); 0: derived when the simulation is
  /// built (cfl * spacing / the scene's reference speed, see cfl_time_step).
  Real dt_first_s = 0;
};

/// Bounds the run-time guard checks after every step (sim/guard.h): crossing
/// one stops the run with a diagnosis; the frames written before it stay.
struct GuardDesc {
  Real max_density_ratio = 2;  ///< rho / rho0 of any fluid particle
  long max_neighbors = 0;      ///< fluid + boundary neighbours of a particle; 0: 10x the rest count at h0
};

/// The solver's name and its own parameter block, checked by the solver's factory.
struct SolverDesc {
  std::string method = "wcsph";
  nlohmann::json params = nlohmann::json::object();  ///< the "solver" object minus "method"
};

/// An optional effect (viscosity, ...) named by the scene: absent means not simulated.
struct EffectDesc {
  std::string name;  ///< key under "effects", e.g. "viscosity"
  nlohmann::json params;
};

struct Scene {
  std::string file;       ///< the scene file, for messages
  std::string name;       ///< output folder name; default: the file's stem
  std::string hash;       ///< hex digest of the file's canonical JSON (checkpoint guard)
  nlohmann::json json;    ///< the whole parsed file (later stages read their sections)
  int dimension = 3;
  Real particle_radius = 0;   ///< m; fluid spacing is 2 r
  Real rest_density = 1000;   ///< kg/m^D
  Real support_factor = 4;    ///< h0 = support_factor * particle_radius
  KernelKind kernel = KernelKind::kCubicSpline;
  std::vector<Real> gravity;  ///< m/s^2
  BoxDesc domain;             ///< simulation box, m; particles leaving it are removed
  bool domain_walls = true;   ///< sample the domain box's faces as boundary particles
  std::vector<FluidBlockDesc> fluid;
  std::vector<ObstacleDesc> obstacles;  ///< meshes sampled as boundary particles (3D only)
  std::vector<EmitterDesc> emitters;
  TimeDesc time;
  SolverDesc solver;
  std::vector<EffectDesc> effects;
  int sort_interval = 16;     ///< steps between spatial re-sorts of particle storage
  GuardDesc guard;
  ProbesDesc probes;          ///< pressure sensors and height gauges written to probes.csv (none by default)

  Real spacing() const { return 2 * particle_radius; }
  Real support() const { return support_factor * particle_radius; }
  /// Frames are numbered 1..frame_count(); frame k ends at t = k / fps.
  int frame_count() const;
};

/// Reads and checks a scene file. Throws InputError naming the file and field.
Scene load_scene(const std::string& path);
/// Same, from text (for tests); `file` is used in messages.
Scene parse_scene(const std::string& text, const std::string& file);

}  // namespace vslsph
