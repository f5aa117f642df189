#pragma once
// Particle frame -> narrow-band level set (signed distance, negative inside)
// with each particle's own radius, then smoothing filters. This is the only
// header of surface/ in front of OpenVDB: surface/level_set_vdb.cpp is the
// translation unit that includes it (with surface/vdb_info.cpp for `info`).
//
// Two methods (LevelSetParams::Method): the SPH colour field's iso surface
// with droplet balls ("density", the scenes' default; surface/colour_field.h),
// or the union of spheres and filters below ("spheres").
//
// Spheres pipeline (see docs/dcc.md and docs/scene-format.md, section "surface"):
//  1. Rasterise: the union of spheres, one per particle, of radius
//       R_i = radius_scale * pscale_i,   pscale_i = r h_i / h0,
//     with OpenVDB's ParticlesToLevelSet (Museth, "VDB", ACM TOG 32(3), 2013;
//     the particle-union signed distance of Zhu & Bridson 2005 without their
//     kernel-weighted centre, i.e. their eq. 1 with one particle at a time).
//     h_i is the SUPPORT radius; h_i / h0 is the particle's own length scale
//     (VSLSPH grows h where the fluid thins out), so pscale_i is the radius
//     of the particle as the simulation sees it: half its spacing at its own
//     h, r at rest. Particles with R_i below min_radius_voxels (OpenVDB's
//     Rmin) are skipped: they are COUNTED (RasterStats::too_small) and reported.
//  2. Filter: the scene's list of LevelSetFilter steps in order (dilate /
//     erode by a distance, Gaussian / mean / median by a voxel width, mean
//     curvature / Laplacian flow by iterations). A dilation followed by an
//     equal erosion is a morphological closing: it fills the pores and the
//     grooves between neighbouring spheres without moving flat faces.
//  3. The velocity grid "vel" holds the velocity of the closest particle per
//     voxel of the rasterised band (ParticlesToLevelSet's attribute transfer),
//     restricted to the final band's topology; voxels that only the filters
//     added carry zero. It is stored at LevelSetParams::velocity_voxels times
//     the voxel (the density method's too).

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "sim/io/particle_frame.h"
#include "sim/mesh/mesh_desc.h"
#include "surface/box_cut.h"
#include "surface/spray_points.h"
#include "surface/triangle_mesh.h"

namespace vslsph {

/// One smoothing step on the level set (OpenVDB tools::LevelSetFilter).
struct FilterStep {
  enum class Kind { kDilate, kErode, kGaussian, kMean, kMedian, kMeanCurvature, kLaplacian };
  Kind kind = Kind::kGaussian;
  double distance_m = 0;  ///< dilate / erode: offset of the surface, m (>= 0)
  int width_voxels = 1;   ///< gaussian / mean / median: stencil half width, voxels
  int iterations = 1;     ///< how many times the step is applied
};

/// Parameters of the rasterise-and-filter stage (all lengths in metres).
struct LevelSetParams {
  /// kSpheres: the union of spheres above. kDensity: the level set
  ///   C(x) = iso_fraction, C(x) = sum_j V_j W(|x - x_j|, h_j),  V_j = (2 pscale_j)^3,
  /// the SPH colour field (Muller et al. 2003, eq. 15; the "colour field" of
  /// Zhu & Bridson 2005, section 3) with each particle's own support radius
  /// h_j and its cell volume, W the cubic spline of sim/kernels.h. C is 1 in
  /// the bulk of a lattice at rest and falls to 1/2 on a flat free surface
  /// (half the kernel's support is empty), so iso 0.5 puts the surface where
  /// the particles' cells end. radius_scale and min_radius_voxels are unused.
  enum class Method { kSpheres, kDensity };
  Method method = Method::kSpheres;
  double iso_fraction = 0.5;        ///< kDensity: iso value of C, in (0, 1)
  /// kDensity: C is evaluated voxel by voxel only in the blocks whose coarse
  /// samples are not all above iso + margin (interior) or all below
  /// iso - margin (nothing), surface/colour_field.h. >= 1: every block.
  double density_margin = 0.4;
  /// kDensity: Gaussian blur of the signed distance band, droplet balls
  /// included (OpenVDB tools::Filter::gaussian, half width blur_radius_m
  /// rounded to whole voxels, at least one), not renormalised: it moves the
  /// zero crossing by about curvature x width^2, which is what smooths a
  /// churned surface. 0 iterations: none.
  double blur_radius_m = 0;
  int blur_iterations = 0;
  /// kDensity: a lone particle or a filament has C < iso (a lone particle's
  /// peak is 1 / pi) and would vanish, so every particle whose centre lies
  /// outside the colour-field surface adds a ball of this radius (m), a CSG
  /// union. 0: no droplets.
  double droplet_radius_m = 0;
  /// kDensity: where those droplets go. kBalls: into the level set (above).
  /// kPoints: the isolated ones, with fewer than spray_max_neighbors fluid +
  /// boundary neighbours (the frame's `neighbors`), go not into the level set
  /// but into SurfaceVolume::spray(), points of radius droplet_radius_m for
  /// the renderer's spray (surface/spray_points.h); the others stay balls.
  /// Ihmsen et al. 2012 ("Unified spray, foam and bubbles for particle-based
  /// fluids", CGI) call a diffuse particle with fewer than 6 neighbours spray.
  enum class Spray { kBalls, kPoints };
  Spray spray = Spray::kBalls;
  int spray_max_neighbors = 6;
  double voxel_size_m = 0.01;       ///< fixed for a whole sequence
  double radius_scale = 1.0;        ///< sphere radius = radius_scale * pscale
  double half_width_voxels = 3.0;   ///< narrow-band half width (OpenVDB's default)
  double min_radius_voxels = 1.5;   ///< OpenVDB's Rmin: smaller spheres are skipped and counted
  std::vector<FilterStep> filters;  ///< applied in order after rasterising
  bool velocity = true;             ///< also build the "vel" grid
  /// "vel"'s voxel, in surface voxels (1, 2 or 4): the SPH velocity has no
  /// detail finer than the particles' spacing (2 r, four voxels at the default
  /// r / 2), so a grid of twice the voxel holds what the particles carry in an
  /// eighth of the voxels. Its voxel (I, J, K) is the surface's voxel
  /// (2I, 2J, 2K), kept where a surface voxel within one coarse voxel of it
  /// is in the final band, so that sampling within a voxel of the surface
  /// reads no dropped node.
  int velocity_voxels = 2;
};

/// How write_vdb stores the grids (scene keys surface.half_float and
/// surface.compression, docs/scene-format.md section "surface").
struct VdbWriteOptions {
  enum class Compression { kBlosc, kZip, kNone };
  /// OpenVDB io::COMPRESS_BLOSC or io::COMPRESS_ZIP, each with
  /// COMPRESS_ACTIVE_MASK (inactive values are not stored); kNone: neither.
  Compression compression = Compression::kBlosc;
  /// Grid::setSaveFloatAsHalf on "surface" and "vel": values stored as IEEE
  /// half (11-bit mantissa, relative error <= 2^-11) and read back as float.
  bool half_float = true;
};

/// What rasterising and filtering did, for reports and VDB metadata.
struct RasterStats {
  std::size_t particles = 0;   ///< particles in the frame
  std::size_t too_small = 0;   ///< spheres: skipped, R_i < min_radius_voxels * voxel (OpenVDB's Rmin
                               ///< test); density: support h_i under one voxel (may touch no voxel)
  double min_sphere_radius_m = 0, max_sphere_radius_m = 0;  ///< over all particles, m
  double rasterise_s = 0, filter_s = 0;                     ///< wall time, s
  std::size_t surface_blocks = 0, interior_blocks = 0;      ///< density: 8^3 blocks evaluated / filled
  std::size_t droplets = 0;  ///< density: particles outside the colour-field surface (balls and spray points)
  double rebuild_s = 0, droplets_s = 0;  ///< density: of rasterise_s, the distance from C and the droplets, s
  double into_solids_m = 0;  ///< how far the liquid was carried into the solids (SolidContact::depth_m), m; 0: not
};

/// A finished surface: the level set "surface" and optionally "vel". Opaque:
/// the OpenVDB grids live behind it.
class SurfaceVolume {
 public:
  struct Impl;
  explicit SurfaceVolume(std::unique_ptr<Impl> impl);
  ~SurfaceVolume();
  SurfaceVolume(SurfaceVolume&&) noexcept;
  SurfaceVolume& operator=(SurfaceVolume&&) noexcept;

  double voxel_size_m() const;
  const RasterStats& stats() const;
  /// The spray points (LevelSetParams::Spray::kPoints); empty otherwise.
  const SprayPoints& spray() const;
  /// Trilinearly interpolated signed distance at a world point, m (negative
  /// inside; +/- half width far away).
  double signed_distance(const std::array<double, 3>& p_m) const;
  /// Interpolated velocity at a world point, m/s (zero outside "vel").
  std::array<double, 3> velocity(const std::array<double, 3>& p_m) const;
  /// Enclosed volume (m^3) and surface area (m^2), OpenVDB LevelSetMeasure.
  double volume_m3() const;
  double area_m2() const;
  std::size_t active_voxels() const;
  /// World bounds of the interior (voxels with negative distance), m; empty
  /// surface: min > max.
  void interior_bounds(std::array<double, 3>* min_m, std::array<double, 3>* max_m) const;
  /// Isosurface (OpenVDB volumeToMesh), triangles wound counter-clockwise
  /// seen from outside. adaptivity in [0, 1]; isovalue in metres. With `cut`,
  /// the liquid beyond its faces is left out and closed at them (BoxCut).
  TriangleMesh mesh(double adaptivity, double isovalue_m = 0, const BoxCut& cut = {}) const;
  /// Writes "surface" (and "vel") to a VDB file atomically, with metadata
  /// time_s, frame and the RasterStats counts, stored as `options` say.
  /// Throws std::runtime_error (also when Blosc is asked for and the OpenVDB
  /// library was built without it).
  void write_vdb(const std::string& path, int frame, double time_s, const VdbWriteOptions& options = {}) const;

 private:
  std::unique_ptr<Impl> impl_;
};

/// The scene's solids as one signed distance, positive where fluid may be:
/// the walled domain box (fluid inside) and the obstacle meshes (fluid outside
/// an "obstacle", inside a "container"), the mesh ones as OpenVDB narrow-band
/// distance grids (tools::meshToLevelSet) `reach_m` deep on either side of
/// each surface. Built once for a sequence: the solids do not move.
class SolidField {
 public:
  struct Impl;
  /// domain_min / domain_max: the walled domain box, m (empty: no walls).
  SolidField(const std::vector<double>& domain_min, const std::vector<double>& domain_max,
             const std::vector<ObstacleDesc>& obstacles, double voxel_size_m, double reach_m);
  ~SolidField();
  SolidField(SolidField&&) noexcept;
  SolidField& operator=(SolidField&&) noexcept;

  /// Signed distance to the nearest solid surface at a world point, m
  /// (positive in the fluid's region; +/- reach far from the meshes), and that
  /// surface's unit normal pointing into the fluid's region (zero where the
  /// distance is unknown, beyond the reach of a mesh).
  double distance(const std::array<double, 3>& p_m, std::array<double, 3>* normal) const;

  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// How the liquid meets the solids (LevelSetParams::solids, scene key
/// surface.into_solids). A liquid resting on a wall ends, in its level set,
/// within a fraction of a voxel of the wall's face: two surfaces that a ray
/// cannot tell apart, and the renderer's secondary rays that start between
/// them escape into the wall (black specks in the water, issue 9). So the
/// liquid is carried INTO the solid instead: within `offset_m` of a solid the
/// level set is replaced by its value at `offset_m` out along the solid's
/// normal (the liquid meets the wall at a right angle), down to `depth_m`
/// inside the solid, where a cap closes it. What a renderer sees is the solid's
/// face with the liquid on it. The density method does better at the walled
/// domain: its colour field also has each particle's mirror images in the
/// walls its support reaches, so the liquid crosses a wall at a right angle
/// (edges and corners too, where the colour field would otherwise round the
/// liquid off), and the walls only get the cap.
struct SolidContact {
  const SolidField* solids = nullptr;  ///< null: the level set is left as rasterised
  double offset_m = 0;                 ///< > 0: sampling distance out of the solid, m
  double depth_m = 0;                  ///< > 0: how far the liquid reaches into the solid, m
};

/// Rasterises and filters one frame, then carries the liquid into the solids
/// when `contact.solids` is given. Throws std::invalid_argument on bad
/// parameters, std::runtime_error on frames without pscale.
SurfaceVolume build_surface(const ParticleFrame& frame, const LevelSetParams& params,
                            const SolidContact& contact = {});

}  // namespace vslsph
