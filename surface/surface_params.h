#pragma once
// The scene's "surface" section, parsed and checked (the scene loader passes
// it through unparsed). Every key and default is documented in
// docs/scene-format.md, section "surface"; keep the two in step.

#include <string>

#include "sim/scene.h"
#include "surface/level_set.h"

namespace vslsph {

struct SurfaceParams {
  /// Surface reconstruction method: "density" (the default: iso surface of
  /// the SPH colour field with droplet balls, no filters by default) or
  /// "spheres" (per-particle union of spheres + filters),
  /// surface/level_set.h LevelSetParams::Method.
  std::string method = "density";
  LevelSetParams level_set;     ///< voxel size resolved to metres
  bool mesh = false;            ///< also write mesh/mesh_NNNN.ply
  double mesh_adaptivity = 0;   ///< volumeToMesh adaptivity in [0, 1]
  VdbWriteOptions vdb;          ///< half_float, compression of surface_NNNN.vdb
  /// How far the liquid is carried into the walls and obstacles, m (scene
  /// key into_solids, in particle radii; 0: not at all). The surface stage
  /// makes it at least two voxels and samples the liquid 1.5 voxels out of
  /// the solid (surface/level_set.h, SolidContact).
  double into_solids_m = 0;
};

/// Default sphere radius / pscale and filter list (see docs/scene-format.md).
double default_radius_scale();
std::vector<FilterStep> default_filters(double particle_radius_m);
/// Default radius of the density method's droplet balls, in particle radii:
/// a lone particle drawn as a ball of its own radius r (surface/level_set.h).
double default_droplet_radii();

/// Reads scene.json["surface"] (absent: all defaults). Throws InputError
/// naming the scene file and the field ("surface.filters[1].op: ...").
SurfaceParams parse_surface_params(const Scene& scene);

}  // namespace vslsph
