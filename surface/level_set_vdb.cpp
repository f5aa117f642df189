// The OpenVDB translation unit of the surface stage: ParticlesToLevelSet,
// LevelSetFilter, LevelSetMeasure, volumeToMesh and VDB writing, behind
// surface/level_set.h. Keep OpenVDB out of every other file of surface/
// except surface/vdb_info.cpp (it compiles slowly and needs ~2 GB).
#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "sim/io/atomic_file.h"
#include "sim/io/vdb_archive.h"
#include "sim/kernels.h"
#include "surface/level_set.h"

namespace vslsph {
namespace {

using openvdb::FloatGrid;
using openvdb::Vec3R;
using openvdb::Vec3s;
using openvdb::Vec3SGrid;

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ParticlesToLevelSet's particle-list concept over a ParticleFrame (no copy).
// Sphere radius R_i = scale * pscale_i, grown by `grow_m` (leading dilations
// folded into the raster: the union of balls dilated by d is exactly the
// union of balls of radius R_i + d). Spheres with R_i < rmin_m get radius 0,
// so that OpenVDB skips them (they are counted in build_surface).
class FrameParticles {
 public:
  using PosType = Vec3R;
  FrameParticles(const ParticleFrame& frame, double radius_scale, double grow_m, double rmin_m)
      : f_(frame), scale_(radius_scale), grow_(grow_m), rmin_(rmin_m) {}
  std::size_t size() const { return f_.size(); }
  void getPos(std::size_t n, Vec3R& xyz) const {
    const auto& p = f_.position[n];
    xyz = Vec3R(p[0], p[1], p[2]);
  }
  void getPosRad(std::size_t n, Vec3R& xyz, openvdb::Real& radius) const {
    getPos(n, xyz);
    const double r = scale_ * double(f_.pscale[n]);
    radius = r < rmin_ ? 0.0 : r + grow_;
  }
  void getAtt(std::size_t n, Vec3s& att) const {
    if (f_.velocity.empty()) {
      att = Vec3s(0.f);
    } else {
      const auto& v = f_.velocity[n];
      att = Vec3s(v[0], v[1], v[2]);
    }
  }

 private:
  const ParticleFrame& f_;
  double scale_, grow_, rmin_;
};

// Applies the filter steps in order. Dilate / erode use LevelSetFilter::offset
// (advection at unit speed in half-voxel steps, renormalised after each):
// slower than re-extracting an isosurface (tools::levelSetRebuild) but exact
// on curved surfaces, where a rebuild loses 0.1-0.3 voxel per pass (measured
// on a sphere of 2.5-4.5 voxels). The raw union from ParticlesToLevelSet is
// not a distance field inside (its values are the depth into the deepest
// single sphere); offset's renormalisation repairs that near the surface.
FloatGrid::Ptr apply_filters(FloatGrid::Ptr grid, const std::vector<FilterStep>& steps) {
  if (steps.empty() || grid->activeVoxelCount() == 0) return grid;
  openvdb::tools::LevelSetFilter<FloatGrid> filter(*grid);
  for (const FilterStep& step : steps) {
    for (int k = 0; k < step.iterations; ++k) {
      switch (step.kind) {
        case FilterStep::Kind::kDilate: filter.offset(-float(step.distance_m)); break;  // phi - d: outward
        case FilterStep::Kind::kErode: filter.offset(float(step.distance_m)); break;
        case FilterStep::Kind::kGaussian: filter.gaussian(step.width_voxels); break;
        case FilterStep::Kind::kMean: filter.mean(step.width_voxels); break;
        case FilterStep::Kind::kMedian: filter.median(step.width_voxels); break;
        case FilterStep::Kind::kMeanCurvature: filter.meanCurvature(); break;
        case FilterStep::Kind::kLaplacian: filter.laplacian(); break;
      }
    }
  }
  return grid;
}

// Splats C = sum_j V_j W(|x - x_j|, h_j) (and sum_j V_j W v_j) onto the voxel
// centres, one pair of grids per TBB task, summed when tasks join.
struct ColourSplat {
  const ParticleFrame* f;
  double dx;
  bool with_velocity;
  FloatGrid::Ptr c = FloatGrid::create(0.f);
  Vec3SGrid::Ptr cv = Vec3SGrid::create(Vec3s(0.f));

  ColourSplat(const ParticleFrame* frame, double voxel, bool vel) : f(frame), dx(voxel), with_velocity(vel) {}
  ColourSplat(ColourSplat& o, tbb::split) : f(o.f), dx(o.dx), with_velocity(o.with_velocity) {}

  void operator()(const tbb::blocked_range<std::size_t>& range) {
    const Kernel<3> kernel(KernelKind::kCubicSpline);
    auto acc = c->getAccessor();
    auto vacc = cv->getAccessor();
    for (std::size_t n = range.begin(); n != range.end(); ++n) {
      const double h = f->h[n], volume = std::pow(2.0 * double(f->pscale[n]), 3);
      const auto& x = f->position[n];
      const double xi[3] = {x[0] / dx, x[1] / dx, x[2] / dx}, hi = h / dx;
      const Vec3s v = f->velocity.empty() ? Vec3s(0.f) : Vec3s(f->velocity[n][0], f->velocity[n][1], f->velocity[n][2]);
      openvdb::Coord lo, up;
      for (int d = 0; d < 3; ++d) {
        lo[d] = int(std::ceil(xi[d] - hi));
        up[d] = int(std::floor(xi[d] + hi));
      }
      for (int i = lo[0]; i <= up[0]; ++i)
        for (int j = lo[1]; j <= up[1]; ++j)
          for (int k = lo[2]; k <= up[2]; ++k) {
            const double a = i - xi[0], b = j - xi[1], e = k - xi[2];
            const double r2 = a * a + b * b + e * e;
            if (r2 >= hi * hi) continue;
            const float w = float(volume * kernel.value(std::sqrt(r2) * dx, h));
            const openvdb::Coord ijk(i, j, k);
            acc.setValue(ijk, acc.getValue(ijk) + w);
            if (with_velocity) vacc.setValue(ijk, vacc.getValue(ijk) + w * v);
          }
    }
  }
  void join(ColourSplat& o) {
    openvdb::tools::compSum(c->tree(), o.c->tree());
    if (with_velocity) openvdb::tools::compSum(cv->tree(), o.cv->tree());
  }
};

// The density method (LevelSetParams::kDensity): the colour field, its iso
// surface rebuilt as a narrow-band signed distance (levelSetRebuild meshes
// iso - C at 0 and re-rasterises the mesh), and the SPH-averaged velocity
// sum_j V_j W v_j / C on the colour field's support.
FloatGrid::Ptr density_level_set(const ParticleFrame& frame, const LevelSetParams& params, Vec3SGrid::Ptr* vel) {
  const double dx = params.voxel_size_m;
  ColourSplat splat(&frame, dx, vel != nullptr);
  tbb::parallel_reduce(tbb::blocked_range<std::size_t>(0, frame.size(), 256), splat);
  const auto xf = openvdb::math::Transform::createLinearTransform(dx);
  FloatGrid::Ptr c = splat.c;
  c->setTransform(xf);
  if (vel) {
    auto cacc = c->getConstAccessor();
    for (auto it = splat.cv->tree().beginValueOn(); it; ++it) {
      const float w = cacc.getValue(it.getCoord());
      it.setValue(w > 0 ? *it / w : Vec3s(0.f));
    }
    splat.cv->setTransform(xf->copy());
    *vel = splat.cv;
  }
  const float iso = float(params.iso_fraction);
  for (auto it = c->tree().beginValueOn(); it; ++it) it.setValue(iso - *it);
  openvdb::tools::changeBackground(c->tree(), iso);
  const float hw = float(params.half_width_voxels);
  FloatGrid::Ptr sdf = openvdb::tools::levelSetRebuild(*c, 0.f, hw, hw, xf.get());
  return sdf;
}

}  // namespace

struct SurfaceVolume::Impl {
  FloatGrid::Ptr surface;
  Vec3SGrid::Ptr vel;  // null without velocity
  RasterStats stats;
  double radius_scale = 1;
};

SurfaceVolume::SurfaceVolume(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SurfaceVolume::~SurfaceVolume() = default;
SurfaceVolume::SurfaceVolume(SurfaceVolume&&) noexcept = default;
SurfaceVolume& SurfaceVolume::operator=(SurfaceVolume&&) noexcept = default;

double SurfaceVolume::voxel_size_m() const { return impl_->surface->voxelSize()[0]; }
const RasterStats& SurfaceVolume::stats() const { return impl_->stats; }

double SurfaceVolume::signed_distance(const std::array<double, 3>& p) const {
  openvdb::tools::GridSampler<FloatGrid, openvdb::tools::BoxSampler> sampler(*impl_->surface);
  return sampler.wsSample(Vec3R(p[0], p[1], p[2]));
}

std::array<double, 3> SurfaceVolume::velocity(const std::array<double, 3>& p) const {
  if (!impl_->vel) return {0, 0, 0};
  openvdb::tools::GridSampler<Vec3SGrid, openvdb::tools::BoxSampler> sampler(*impl_->vel);
  const Vec3s v = sampler.wsSample(Vec3R(p[0], p[1], p[2]));
  return {v[0], v[1], v[2]};
}

double SurfaceVolume::volume_m3() const {
  if (impl_->surface->tree().activeVoxelCount() == 0) return 0;
  return openvdb::tools::levelSetVolume(*impl_->surface, true);
}

double SurfaceVolume::area_m2() const {
  if (impl_->surface->tree().activeVoxelCount() == 0) return 0;
  return openvdb::tools::levelSetArea(*impl_->surface, true);
}

std::size_t SurfaceVolume::active_voxels() const { return std::size_t(impl_->surface->activeVoxelCount()); }

void SurfaceVolume::interior_bounds(std::array<double, 3>* lo, std::array<double, 3>* hi) const {
  const double inf = std::numeric_limits<double>::infinity();
  *lo = {inf, inf, inf};
  *hi = {-inf, -inf, -inf};
  const openvdb::math::Transform& xf = impl_->surface->transform();
  // Interior tiles are enclosed by the band, so the band's negative voxels bound the interior.
  for (auto it = impl_->surface->cbeginValueOn(); it; ++it) {
    if (*it >= 0) continue;
    const openvdb::CoordBBox box = it.getBoundingBox();
    for (const openvdb::Coord& c : {box.min(), box.max()}) {
      const Vec3R w = xf.indexToWorld(c);
      for (int d = 0; d < 3; ++d) {
        (*lo)[d] = std::min((*lo)[d], w[d]);
        (*hi)[d] = std::max((*hi)[d], w[d]);
      }
    }
  }
}

TriangleMesh SurfaceVolume::mesh(double adaptivity, double isovalue_m) const {
  std::vector<Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*impl_->surface, points, triangles, quads, isovalue_m, adaptivity);
  TriangleMesh mesh;
  mesh.vertices.reserve(points.size());
  for (const Vec3s& p : points) mesh.vertices.push_back({p[0], p[1], p[2]});
  mesh.faces.reserve(triangles.size() + 2 * quads.size());
  // volumeToMesh winds its polygons clockwise seen from outside (Houdini's
  // convention): reverse them into the counter-clockwise convention of PLY
  // readers and assimp (checked by mesh_signed_volume in the tests).
  auto idx = [](openvdb::Index i) { return std::int32_t(i); };
  for (const openvdb::Vec3I& t : triangles) mesh.faces.push_back({idx(t[0]), idx(t[2]), idx(t[1])});
  for (const openvdb::Vec4I& q : quads) {
    mesh.faces.push_back({idx(q[0]), idx(q[2]), idx(q[1])});
    mesh.faces.push_back({idx(q[0]), idx(q[3]), idx(q[2])});
  }
  return mesh;
}

void SurfaceVolume::write_vdb(const std::string& path, int frame, double time_s,
                              const VdbWriteOptions& options) const {
  FloatGrid::Ptr surface = impl_->surface;
  surface->setSaveFloatAsHalf(options.half_float);
  if (impl_->vel) impl_->vel->setSaveFloatAsHalf(options.half_float);
  openvdb::Index32 compression = openvdb::io::COMPRESS_NONE;
  switch (options.compression) {
    case VdbWriteOptions::Compression::kBlosc:
      if (!openvdb::io::Archive::hasBloscCompression())
        throw std::runtime_error(path + ": surface.compression \"blosc\" asked for, but this OpenVDB library was "
                                 "built without Blosc (use \"zip\" or \"none\")");
      compression = openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK;
      break;
    case VdbWriteOptions::Compression::kZip:
      compression = openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK;
      break;
    case VdbWriteOptions::Compression::kNone: break;
  }
  const RasterStats& s = impl_->stats;
  surface->insertMeta("frame", openvdb::Int32Metadata(frame));
  surface->insertMeta("time_s", openvdb::DoubleMetadata(time_s));
  surface->insertMeta("particles", openvdb::Int64Metadata(openvdb::Int64(s.particles)));
  surface->insertMeta("too_small_particles", openvdb::Int64Metadata(openvdb::Int64(s.too_small)));
  surface->insertMeta("radius_scale", openvdb::DoubleMetadata(impl_->radius_scale));
  openvdb::GridCPtrVec grids{surface};
  if (impl_->vel) grids.push_back(impl_->vel);
  openvdb::MetaMap file_meta;
  file_meta.insertMeta("creator", openvdb::StringMetadata("vslsph surface"));

  try {
    // Through our own stream, so that a failed write throws (sim/io/vdb_archive.h).
    write_file_atomically(path, [&](std::ostream& out) { write_vdb_archive(out, grids, file_meta, compression); });
  } catch (const openvdb::Exception& e) {
    throw std::runtime_error(path + ": cannot write the VDB file: " + e.what());
  }
}

SurfaceVolume build_surface(const ParticleFrame& frame, const LevelSetParams& params) {
  init_openvdb();
  if (!(params.voxel_size_m > 0) || !std::isfinite(params.voxel_size_m))
    throw std::invalid_argument("voxel size must be a positive length in metres");
  if (!(params.radius_scale > 0)) throw std::invalid_argument("radius_scale must be > 0");
  if (!(params.half_width_voxels >= 1)) throw std::invalid_argument("half_width_voxels must be >= 1");
  if (frame.size() > 0 && frame.pscale.size() != frame.size())
    throw std::runtime_error("the particle frame has no pscale attribute (one radius per particle)");
  const bool density = params.method == LevelSetParams::Method::kDensity;
  if (density && !(params.iso_fraction > 0 && params.iso_fraction < 1))
    throw std::invalid_argument("iso_fraction must be in (0, 1)");
  if (density && frame.size() > 0 && frame.h.size() != frame.size())
    throw std::runtime_error("the particle frame has no h attribute (support radius), which the density method needs");

  auto impl = std::make_unique<SurfaceVolume::Impl>();
  impl->radius_scale = params.radius_scale;
  RasterStats& stats = impl->stats;
  stats.particles = frame.size();
  const double rmin_m = params.min_radius_voxels * params.voxel_size_m;
  if (frame.size() > 0) {
    const auto [lo, hi] = std::minmax_element(frame.pscale.begin(), frame.pscale.end());
    stats.min_sphere_radius_m = params.radius_scale * double(*lo);
    stats.max_sphere_radius_m = params.radius_scale * double(*hi);
    // Counted here, not with ParticlesToLevelSet::getMinCount(): in OpenVDB 10
    // that counter is assigned per TBB range in Raster::operator() and not
    // summed after the parallel_reduce joins, so it under-reports (seen: 0 of
    // 1 too-small particle counted).
    if (density) {
      for (float h : frame.h)
        if (double(h) < params.voxel_size_m) ++stats.too_small;
    } else {
      for (float ps : frame.pscale)
        if (params.radius_scale * double(ps) < rmin_m) ++stats.too_small;
    }
  }

  const auto t0 = std::chrono::steady_clock::now();
  const float dx = float(params.voxel_size_m);
  impl->surface = openvdb::createLevelSet<FloatGrid>(dx, float(params.half_width_voxels));
  impl->surface->setName("surface");
  // Leading dilations are folded into the sphere radii: exact, and it spares
  // advecting the pore-riddled raw union (every pore has its own band).
  std::size_t first_filter = 0;
  double grow_m = 0;
  while (!density && first_filter < params.filters.size() && params.filters[first_filter].kind == FilterStep::Kind::kDilate) {
    grow_m += params.filters[first_filter].distance_m * params.filters[first_filter].iterations;
    ++first_filter;
  }
  if (density && frame.size() > 0) {
    impl->surface = density_level_set(frame, params, params.velocity ? &impl->vel : nullptr);
  } else if (frame.size() > 0) {
    FrameParticles particles(frame, params.radius_scale, grow_m, rmin_m);
    if (params.velocity) {
      openvdb::tools::ParticlesToLevelSet<FloatGrid, Vec3s> raster(*impl->surface);
      raster.setRmin(1e-6);  // our own Rmin test: too-small spheres arrive with radius 0
      raster.rasterizeSpheres(particles);
      raster.finalize(true);
      impl->vel = raster.attributeGrid();
    } else {
      openvdb::tools::ParticlesToLevelSet<FloatGrid> raster(*impl->surface);
      raster.setRmin(1e-6);
      raster.rasterizeSpheres(particles);
      raster.finalize(true);
    }
  } else if (params.velocity) {
    impl->vel = Vec3SGrid::create(Vec3s(0.f));
    impl->vel->setTransform(impl->surface->transform().copy());
  }
  stats.rasterise_s = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  impl->surface = apply_filters(
      impl->surface, std::vector<FilterStep>(params.filters.begin() + long(first_filter), params.filters.end()));
  impl->surface->setName("surface");
  impl->surface->setGridClass(openvdb::GRID_LEVEL_SET);
  openvdb::tools::pruneLevelSet(impl->surface->tree());
  if (impl->vel) {
    // Drop velocities outside the final surface's band (the raster's dilated
    // footprint reaches further out); keep the band and the interior.
    const float outside = impl->surface->background() * (1.f - 1e-4f);
    auto acc = impl->surface->getConstAccessor();
    for (auto it = impl->vel->tree().beginValueOn(); it; ++it)
      if (acc.getValue(it.getCoord()) >= outside) it.setValueOff();
    openvdb::tools::pruneInactive(impl->vel->tree());
    impl->vel->setName("vel");
    impl->vel->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);
    impl->vel->setGridClass(openvdb::GRID_UNKNOWN);
  }
  stats.filter_s = seconds_since(t1);
  return SurfaceVolume(std::move(impl));
}

}  // namespace vslsph
