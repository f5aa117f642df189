// The OpenVDB translation unit of the surface stage: ParticlesToLevelSet,
// LevelSetFilter, LevelSetMeasure, volumeToMesh and VDB writing, behind
// surface/level_set.h. Keep OpenVDB out of every other file of surface/
// except surface/vdb_info.cpp (it compiles slowly and needs ~2 GB).
#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Filter.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/ChangeBackground.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <openvdb/tree/LeafManager.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sim/io/atomic_file.h"
#include "sim/io/vdb_archive.h"
#include "sim/mesh/mesh_query.h"
#include "surface/colour_field.h"
#include "surface/level_set.h"
#include "surface/vdb_blur.h"

namespace vslsph {

void gaussian_blur(openvdb::FloatGrid& grid, int w, int iterations) {
  using FloatGrid = openvdb::FloatGrid;
  using FloatLeaf = FloatGrid::TreeType::LeafNodeType;
  constexpr int kDim = int(FloatLeaf::DIM);
  if (iterations <= 0) return;  // OpenVDB's guards
  w = std::max(1, w);
  if (w > kDim) {
    openvdb::tools::Filter<FloatGrid> blur(grid);
    blur.gaussian(w, iterations);
    return;
  }
  openvdb::tree::LeafManager<FloatGrid::TreeType> leaves(grid.tree(), 1);
  const float frac = 1.f / float(2 * w + 1);
  const FloatGrid::TreeType& tree = grid.tree();
  // Voxel (t, k) of a pass: t along the pass's axis, k = 8 a + b over the other two in leaf order.
  auto voxel = [](int axis, int t, int k) {
    const int a = k >> 3, b = k & 7;
    return axis == 0 ? (t << 6) | k : axis == 1 ? (a << 6) | (t << 3) | b : (a << 6) | (b << 3) | t;
  };
  auto pass = [&](int axis) {
    leaves.foreach([&](FloatLeaf& leaf, std::size_t n) {
      // planes[t + w] = the 64 values at coordinate t along the axis, t in [-w, 8 + w): this leaf's,
      // then the neighbours' next to it, or the uniform value where there is no leaf.
      float planes[(kDim + 2 * kDim) * kDim * kDim];
      auto acc = grid.getConstAccessor();
      auto load = [&](const float* data, int t_from, int t, float fill) {
        float* dst = planes + (t + w) * 64;
        if (!data) {
          std::fill(dst, dst + 64, fill);
          return;
        }
        for (int k = 0; k < 64; ++k) dst[k] = data[voxel(axis, t_from, k)];
      };
      for (int t = 0; t < kDim; ++t) load(leaf.buffer().data(), t, t, 0.f);
      for (int k = 0; k < 2; ++k) {
        openvdb::Coord o = leaf.origin();
        o[axis] += k ? kDim : -kDim;
        const FloatLeaf* side = tree.probeConstLeaf(o);
        const float* data = side ? side->buffer().data() : nullptr;
        const float fill = side ? 0.f : acc.getValue(o);
        for (int t = 1; t <= w; ++t) {
          if (k == 0) load(data, kDim - t, -t, fill);
          else load(data, t - 1, kDim - 1 + t, fill);
        }
      }
      const auto& mask = leaf.getValueMask();
      float* out = leaves.getBuffer(n, 1).data();
      for (int t = 0; t < kDim; ++t) {
        float sum[64] = {};
        for (int q = 0; q <= 2 * w; ++q) {
          const float* plane = planes + (t + q) * 64;
          for (int k = 0; k < 64; ++k) sum[k] += plane[k];  // the taps in OpenVDB's order, 64 lanes
        }
        for (int k = 0; k < 64; ++k) {
          const int m = voxel(axis, t, k);
          if (mask.isOn(openvdb::Index(m))) out[m] = sum[k] * frac;
        }
      }
    });
    leaves.swapLeafBuffer(1);
  };
  for (int i = 0; i < iterations; ++i)
    for (int round = 0; round < 4; ++round) {
      pass(0);
      pass(2);  // OpenVDB's order: x, z, y
      pass(1);
    }
}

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

// A subset of a frame's particles as balls of one radius, for
// ParticlesToLevelSet (the density method's droplets).
class DropletParticles {
 public:
  using PosType = Vec3R;
  DropletParticles(const ParticleFrame& frame, const std::vector<std::size_t>& index, double radius_m)
      : f_(frame), index_(index), radius_(radius_m) {}
  std::size_t size() const { return index_.size(); }
  void getPos(std::size_t n, Vec3R& xyz) const {
    const auto& p = f_.position[index_[n]];
    xyz = Vec3R(p[0], p[1], p[2]);
  }
  void getPosRad(std::size_t n, Vec3R& xyz, openvdb::Real& radius) const {
    getPos(n, xyz);
    radius = radius_;
  }
  void getAtt(std::size_t n, Vec3s& att) const {
    if (f_.velocity.empty()) {
      att = Vec3s(0.f);
    } else {
      const auto& v = f_.velocity[index_[n]];
      att = Vec3s(v[0], v[1], v[2]);
    }
  }

 private:
  const ParticleFrame& f_;
  const std::vector<std::size_t>& index_;
  double radius_;
};

// The density method (LevelSetParams::kDensity): iso - C in the surface
// blocks of surface/colour_field.h (one OpenVDB leaf each, built in
// parallel), iso - 1 as inactive tiles in the interior blocks; from it a
// first-order narrow-band signed distance (below; tools::levelSetRebuild,
// which meshes and re-rasterises, was 20x slower on 131k particles); the
// SPH-averaged velocity sum_j V_j W v_j / C in the surface blocks; then the
// droplets.
// `frame` plus the mirror image of every particle in each wall of the box
// [lo, hi] that its support reaches (two or three images near an edge or a
// corner), velocity mirrored too. The colour field of a liquid against a wall
// is then what it would be in the bulk, so its iso surface crosses the wall at
// a right angle, where without images C falls to 1/2 at a wall's face (the
// liquid's face lies on the wall's) and to about 1/4 along an edge.
ParticleFrame with_wall_images(const ParticleFrame& frame, const openvdb::Vec3d& lo, const openvdb::Vec3d& hi) {
  ParticleFrame out = frame;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const auto& p = frame.position[i];
    const double h = frame.h[i];
    // Per axis: the reflections this particle's support reaches (none, or the low or the high face).
    std::array<std::array<double, 2>, 3> planes{};
    std::array<int, 3> count{};
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      inside = inside && p[a] >= lo[a] && p[a] <= hi[a];
      if (p[a] - lo[a] < h) planes[a][count[a]++] = lo[a];
      if (hi[a] - p[a] < h) planes[a][count[a]++] = hi[a];
    }
    if (!inside || count[0] + count[1] + count[2] == 0) continue;
    for (int ix = -1; ix < count[0]; ++ix)
      for (int iy = -1; iy < count[1]; ++iy)
        for (int iz = -1; iz < count[2]; ++iz) {
          if (ix < 0 && iy < 0 && iz < 0) continue;  // the particle itself
          const int pick[3] = {ix, iy, iz};
          const bool moving = !frame.velocity.empty();
          std::array<float, 3> q = p, v = moving ? frame.velocity[i] : std::array<float, 3>{};
          for (int a = 0; a < 3; ++a)
            if (pick[a] >= 0) q[a] = float(2 * planes[a][pick[a]] - p[a]), v[a] = -v[a];
          out.position.push_back(q);
          if (moving) out.velocity.push_back(v);
          out.pscale.push_back(frame.pscale[i]);
          out.h.push_back(frame.h[i]);
          if (!frame.density.empty()) out.density.push_back(frame.density[i]);
          if (!frame.neighbors.empty()) out.neighbors.push_back(frame.neighbors[i]);
          if (!frame.id.empty()) out.id.push_back(frame.id[i]);
        }
  }
  return out;
}

// `field_frame`: the particles of the colour field (frame with its wall
// images, or frame); the droplets are frame's own.
FloatGrid::Ptr density_level_set(const ParticleFrame& frame, const ParticleFrame& field_frame,
                                 const LevelSetParams& params, Vec3SGrid::Ptr* vel, RasterStats* stats,
                                 SprayPoints* spray) {
  using FloatLeaf = FloatGrid::TreeType::LeafNodeType;
  using VecLeaf = Vec3SGrid::TreeType::LeafNodeType;
  const double dx = params.voxel_size_m;
  const float iso = float(params.iso_fraction);
  const ColourField field(field_frame, dx);
  const auto& blocks = field.blocks();
  std::vector<ColourField::BlockKind> kind(blocks.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size(), 64), [&](const auto& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b)
      kind[b] = field.classify(blocks[b], params.iso_fraction, params.density_margin);
  });
  std::vector<std::size_t> surface_blocks;
  const auto xf = openvdb::math::Transform::createLinearTransform(dx);
  FloatGrid::Ptr c = FloatGrid::create(iso);
  c->setTransform(xf);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (kind[b] == ColourField::BlockKind::kSurface) surface_blocks.push_back(b);
    if (kind[b] == ColourField::BlockKind::kInterior) {
      c->tree().addTile(1, openvdb::Coord(blocks[b][0], blocks[b][1], blocks[b][2]), iso - 1.f, false);
      ++stats->interior_blocks;
    }
  }
  stats->surface_blocks = surface_blocks.size();
  std::vector<FloatLeaf*> leaves(surface_blocks.size(), nullptr);
  std::vector<VecLeaf*> vleaves(vel ? surface_blocks.size() : 0, nullptr);
  constexpr int kVoxels = FloatLeaf::SIZE;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, surface_blocks.size(), 4), [&](const auto& r) {
    std::vector<float> cb(kVoxels), cvb(vel ? 3 * kVoxels : 0);
    for (std::size_t s = r.begin(); s != r.end(); ++s) {
      const auto& o = blocks[surface_blocks[s]];
      field.evaluate(o, cb.data(), vel ? cvb.data() : nullptr, params.velocity_voxels);
      const openvdb::Coord origin(o[0], o[1], o[2]);
      auto* leaf = new FloatLeaf(origin, iso, true);
      for (int n = 0; n < kVoxels; ++n) leaf->setValueOnly(openvdb::Index(n), iso - cb[n]);
      leaves[s] = leaf;
      if (vel) {
        auto* vleaf = new VecLeaf(origin, Vec3s(0.f), false);
        const int m = params.velocity_voxels - 1;  // the stride's multiples: a power of two, leaf-aligned
        for (int n = 0; n < kVoxels; ++n)
          if (cb[n] > 0 && ((n >> 6) & m) == 0 && ((n >> 3) & m) == 0 && (n & m) == 0)
            vleaf->setValueOn(openvdb::Index(n),
                              Vec3s(cvb[3 * n] / cb[n], cvb[3 * n + 1] / cb[n], cvb[3 * n + 2] / cb[n]));
        vleaves[s] = vleaf;
      }
    }
  });
  for (FloatLeaf* leaf : leaves) c->tree().addLeaf(leaf);
  if (vel) {
    *vel = Vec3SGrid::create(Vec3s(0.f));
    (*vel)->setTransform(xf->copy());
    for (VecLeaf* leaf : vleaves) (*vel)->tree().addLeaf(leaf);
  }
  const float hw = float(params.half_width_voxels), band_m = hw * float(dx);
  auto t0 = std::chrono::steady_clock::now();
  // Signed distance to first order, phi = (iso - C) / |grad C| (central
  // differences; interior tiles read C = 1, the background C = 0), kept where
  // |phi| < the band and +/- band elsewhere; the zero crossings are C's.
  FloatGrid::Ptr sdf = c->deepCopy();
  openvdb::tree::LeafManager<FloatGrid::TreeType> leaf_manager(sdf->tree());
  leaf_manager.foreach([&](FloatLeaf& leaf, std::size_t) {
    // The leaf with a one-voxel halo on its six faces (central differences need no edges or corners),
    // each face from the neighbouring leaf, or the tile or background value where there is none: a
    // voxel on a leaf's face (58 % of them) then reads like any other, with no accessor walk.
    constexpr int kN = 10;
    float pad[kN * kN * kN];
    auto at = [](int x, int y, int z) { return (x * kN + y) * kN + z; };
    const FloatLeaf* src = c->tree().probeConstLeaf(leaf.origin());  // same topology as the copy
    const float* in = src->buffer().data();
    for (int x = 0; x < 8; ++x)
      for (int y = 0; y < 8; ++y) std::copy(in + x * 64 + y * 8, in + x * 64 + y * 8 + 8, pad + at(x + 1, y + 1, 1));
    auto acc = c->getConstAccessor();
    for (int d = 0; d < 3; ++d)
      for (int side = 0; side < 2; ++side) {
        openvdb::Coord o = leaf.origin();
        o[d] += side ? 8 : -8;
        const FloatLeaf* nb = c->tree().probeConstLeaf(o);
        const float fill = nb ? 0.f : acc.getValue(o);
        const int layer = side ? 0 : 7;  // the neighbour's voxels next to this leaf
        for (int u = 0; u < 8; ++u)
          for (int v = 0; v < 8; ++v) {
            int ijk[3];
            ijk[d] = layer;
            ijk[(d + 1) % 3] = u;
            ijk[(d + 2) % 3] = v;
            const float value = nb ? nb->buffer().data()[(ijk[0] << 6) | (ijk[1] << 3) | ijk[2]] : fill;
            ijk[d] = side ? 9 : 0;
            ijk[(d + 1) % 3] = u + 1;
            ijk[(d + 2) % 3] = v + 1;
            pad[at(ijk[0], ijk[1], ijk[2])] = value;
          }
      }
    const float inv_2dx = float(0.5 / dx);
    for (openvdb::Index n = 0; n < FloatLeaf::SIZE; ++n) {
      const int m = at(int(n >> 6) + 1, int((n >> 3) & 7) + 1, int(n & 7) + 1);
      const float v = pad[m];
      const float g[3] = {pad[m + kN * kN] - pad[m - kN * kN], pad[m + kN] - pad[m - kN], pad[m + 1] - pad[m - 1]};
      const float g2 = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) * inv_2dx * inv_2dx;
      const float phi = g2 > 0 ? v / std::sqrt(g2) : (v < 0 ? -band_m : band_m);
      if (std::abs(phi) < band_m) {
        leaf.setValueOn(n, phi);
      } else {
        leaf.setValueOff(n, phi < 0 ? -band_m : band_m);
      }
    }
  });
  openvdb::tools::changeLevelSetBackground(sdf->tree(), band_m);
  openvdb::tools::pruneLevelSet(sdf->tree());
  stats->rebuild_s = seconds_since(t0);
  if (!(params.droplet_radius_m > 0)) return sdf;
  t0 = std::chrono::steady_clock::now();

  // Droplets: the particles outside the colour-field surface
  // with its centre: a particle inside it is drawn by the colour field already (balls for every surface
  // particle that pokes out a little make a pool look bubbly: seen in the demo's frames).
  const double rd = params.droplet_radius_m;
  std::vector<std::size_t> drops;
  {
    openvdb::tools::GridSampler<FloatGrid, openvdb::tools::BoxSampler> sampler(*sdf);
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const auto& p = frame.position[i];
      if (sampler.wsSample(Vec3R(p[0], p[1], p[2])) > 0) drops.push_back(i);
    }
  }
  stats->droplets = drops.size();
  if (params.spray == LevelSetParams::Spray::kPoints) {
    // The isolated ones are spray; the others (a sheet one or two particles thick) stay water, as balls.
    std::vector<std::size_t> balls;
    for (std::size_t i : drops) {
      if (!frame.neighbors.empty() && frame.neighbors[i] >= params.spray_max_neighbors) {
        balls.push_back(i);
        continue;
      }
      spray->position.push_back(frame.position[i]);
      spray->radius.push_back(float(rd));
      spray->velocity.push_back(frame.velocity.empty() ? std::array<float, 3>{0, 0, 0} : frame.velocity[i]);
    }
    drops.swap(balls);
  }
  if (drops.empty()) {
    stats->droplets_s = seconds_since(t0);
    return sdf;
  }
  FloatGrid::Ptr balls = openvdb::createLevelSet<FloatGrid>(dx, hw);
  balls->setTransform(sdf->transform().copy());
  const DropletParticles particles(frame, drops, rd);
  openvdb::tools::ParticlesToLevelSet<FloatGrid, Vec3s> raster(*balls);
  raster.setRmin(1e-6);
  raster.rasterizeSpheres(particles);
  raster.finalize(true);
  if (vel) {
    // Velocities of the balls where the colour field left none.
    auto vacc = (*vel)->getAccessor();
    for (auto it = raster.attributeGrid()->cbeginValueOn(); it; ++it)
      if (!vacc.isValueOn(it.getCoord())) vacc.setValueOn(it.getCoord(), *it);
  }
  if (rd > band_m) {
    openvdb::tools::csgUnion(*sdf, *balls);  // balls with interior tiles
  } else {
    // The union where the balls are (a full csgUnion visits the whole surface): every ball voxel is in
    // the balls' band, active or (inside) inactive in a leaf.
    auto acc = sdf->getAccessor();
    for (auto leaf = balls->tree().cbeginLeaf(); leaf; ++leaf)
      for (auto it = leaf->cbeginValueAll(); it; ++it) {
        if (!it.isValueOn() && *it > 0) continue;
        const openvdb::Coord ijk = it.getCoord();
        if (*it < acc.getValue(ijk)) acc.setValue(ijk, *it);
      }
  }
  stats->droplets_s = seconds_since(t0);
  return sdf;
}

}  // namespace

struct SolidField::Impl {
  struct MeshSolid {
    FloatGrid::Ptr sdf;      // tools::meshToLevelSet: negative inside the mesh
    bool container = false;  // the fluid is inside (else outside)
  };
  bool walls = false;
  openvdb::Vec3d lo, hi;  // the walled domain, m
  std::vector<MeshSolid> meshes;
  bool containers = false;  // some mesh is a container
  double voxel_m = 0, reach_m = 0;
};

namespace {

using FloatLeaf = FloatGrid::TreeType::LeafNodeType;

// SolidField::distance with one accessor per mesh grid (accessors are not
// thread-safe: one probe per task).
class SolidProbe {
 public:
  // walls_mirrored: the domain's walls take no part in distance() (the colour
  // field has the particles' mirror images there already); wall_distance()
  // still gives them.
  explicit SolidProbe(const SolidField::Impl& s, bool walls_mirrored = false)
      : s_(s), walls_(s.walls && !walls_mirrored) {
    for (const auto& m : s.meshes) acc_.push_back(m.sdf->getConstAccessor());
  }

  // The walled domain's distance alone (+infinity without walls).
  double wall_distance(const openvdb::Vec3d& x) const {
    openvdb::Vec3d n;
    return s_.walls ? box_distance(x, &n) : std::numeric_limits<double>::infinity();
  }

  // The signed distance (positive in the fluid's region) and, when it is below
  // `need_normal_below`, the normal into the fluid (zero if unknown).
  double distance(const openvdb::Vec3d& x, openvdb::Vec3d* n, double need_normal_below) {
    return distance_with(x, n, need_normal_below, [&](std::size_t k, const openvdb::Coord& step) {
      const double h = s_.meshes[k].sdf->voxelSize()[0];
      return mesh_distance(k, x + step.asVec3d() * h);
    });
  }

  // distance() at the centre x of voxel ijk of a grid with the solids'
  // transform: the mesh grids are read at their voxels, with no interpolation
  // (the carry's passes visit every voxel near a mesh: a third of the time).
  double distance_at_voxel(const openvdb::Coord& ijk, const openvdb::Vec3d& x, openvdb::Vec3d* n,
                           double need_normal_below) {
    return distance_with(x, n, need_normal_below, [&](std::size_t k, const openvdb::Coord& step) {
      const double d = acc_[k].getValue(ijk + step);
      return s_.meshes[k].container ? -d : d;
    });
  }

 private:
  // mesh_at(k, step): mesh k's signed distance (positive in the fluid's
  // region) at x + step voxels, step in {-1, 0, 1}^3.
  template <class MeshAt>
  double distance_with(const openvdb::Vec3d& x, openvdb::Vec3d* n, double need_normal_below, MeshAt mesh_at) {
    // The fluid's region: inside the walls, outside every obstacle, inside some container (the
    // simulation's rule, sim/mesh/obstacle_set.h): the minimum over the walls, the obstacles and the
    // containers' maximum.
    const openvdb::Coord here(0, 0, 0);
    double best = std::numeric_limits<double>::infinity();
    int which = -2;  // -1: the domain box; k >= 0: mesh k
    openvdb::Vec3d box_normal(0);
    if (walls_) best = box_distance(x, &box_normal), which = -1;
    double in_container = -std::numeric_limits<double>::infinity();
    int container = -2;
    for (std::size_t k = 0; k < acc_.size(); ++k) {
      const double d = mesh_at(k, here);
      if (s_.meshes[k].container) {
        if (d > in_container) in_container = d, container = int(k);
      } else if (d < best) {
        best = d, which = int(k);
      }
    }
    if (container >= 0 && in_container < best) best = in_container, which = container;
    *n = openvdb::Vec3d(0);
    if (!(best < need_normal_below)) return best;
    if (which == -1) {
      *n = box_normal;
    } else if (which >= 0) {
      if (std::abs(best) >= s_.reach_m * (1 - 1e-3)) return best;  // beyond the band: no normal
      openvdb::Vec3d g;
      for (int a = 0; a < 3; ++a) {
        openvdb::Coord e(0, 0, 0);
        e[a] = 1;
        g[a] = mesh_at(std::size_t(which), e) - mesh_at(std::size_t(which), -e);
      }
      if (g.length() > 0) *n = g / g.length();
    }
    return best;
  }

 private:
  // The walled domain: the distance to the nearest face inside (the normal
  // into the box from that face), minus the distance to the box outside.
  double box_distance(const openvdb::Vec3d& x, openvdb::Vec3d* n) const {
    const openvdb::Vec3d below = s_.lo - x, above = x - s_.hi;  // > 0 on the outer side of a face
    openvdb::Vec3d back(0);                                        // from x back to the box
    for (int a = 0; a < 3; ++a) back[a] = below[a] > 0 ? below[a] : above[a] > 0 ? -above[a] : 0;
    if (back.length() > 0) {
      *n = back / back.length();
      return -back.length();
    }
    double gap = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (-below[a] < gap) gap = -below[a], *n = openvdb::Vec3d(0), (*n)[a] = 1;
      if (-above[a] < gap) gap = -above[a], *n = openvdb::Vec3d(0), (*n)[a] = -1;
    }
    return gap;
  }

  double mesh_distance(std::size_t k, const openvdb::Vec3d& x) {
    const FloatGrid& g = *s_.meshes[k].sdf;
    const double d = openvdb::tools::BoxSampler::sample(acc_[k], g.transform().worldToIndex(x));
    return s_.meshes[k].container ? -d : d;
  }

  const SolidField::Impl& s_;
  bool walls_;
  std::vector<FloatGrid::ConstAccessor> acc_;
};

// Whether a leaf of the liquid's grid (8^3 voxels at `origin`) may hold a
// voxel within `reach_m` of a solid, or deep inside one. The grids share the
// transform, so a mesh's band has a leaf at the same origin wherever a voxel is
// within its reach; without one, the leaf is all far outside or all deep inside.
bool near_solid(const SolidField::Impl& s, const openvdb::Coord& origin, double reach_m) {
  if (s.walls) {
    const openvdb::Vec3d centre = (origin.asVec3d() + 0.5 * (FloatLeaf::DIM - 1)) * s.voxel_m;
    const openvdb::Vec3d a = centre - s.lo, b = s.hi - centre;
    if (std::min({a[0], a[1], a[2], b[0], b[1], b[2]}) < reach_m + std::sqrt(3.0) * 0.5 * FloatLeaf::DIM * s.voxel_m)
      return true;
  }
  bool outside_every_container = s.containers;
  for (const auto& m : s.meshes) {
    const auto& tree = m.sdf->tree();
    if (tree.probeConstLeaf(origin)) return true;
    const bool inside_mesh = tree.getValue(origin) < 0;
    if (!m.container && inside_mesh) return true;
    if (m.container && inside_mesh) outside_every_container = false;
  }
  return outside_every_container;
}

// Carries the liquid into the solids (SolidContact in surface/level_set.h):
// within offset of a solid, phi(x) = max(phi(y), -(d + depth)), d the solid
// distance at x and y the point `offset` out of the solids along their normals
// (stepped again where y is still near another face: an edge or a corner).
// Leaves the liquid will need below its face (depth + the band) are added
// first; then only leaves near a solid are visited. With walls_mirrored (the
// density method: the colour field holds the particles' mirror images in the
// domain's walls, so the liquid already crosses them at a right angle, edges
// and corners included) the walls only get the cap.
void carry_into_solids(FloatGrid& grid, const SolidContact& c, bool walls_mirrored) {
  const SolidField::Impl& s = c.solids->impl();
  const double dx = grid.voxelSize()[0];
  if (std::abs(s.voxel_m - dx) > 1e-6 * dx)  // the level set's voxel is a float
    throw std::invalid_argument("the solids' voxel size differs from the surface's");
  const FloatGrid::ConstPtr source = grid.deepCopy();
  const openvdb::math::Transform& xform = grid.transform();
  const float bg = grid.background();
  // Where x lies within the offset and the liquid is there, the point sampled for it.
  auto sample_point = [&](SolidProbe& probe, const openvdb::Vec3d& x, double d, openvdb::Vec3d n) {
    openvdb::Vec3d y = x + (c.offset_m - d) * n;
    for (int step = 0; step < 3; ++step) {
      const double dy = probe.distance(y, &n, c.offset_m - 1e-3 * dx);
      if (!(dy < c.offset_m - 1e-3 * dx) || n.length() == 0) break;
      y += (c.offset_m - dy) * n;
    }
    return y;
  };

  // 0. Liquid tiles (inactive, negative: the colour field's interior blocks, the wall images' too) that
  // reach out of the walled box become leaves there, so that the cap below reaches every voxel.
  if (s.walls) {
    std::vector<openvdb::Coord> split;
    auto it = grid.tree().cbeginValueAll();
    it.setMaxDepth(FloatGrid::TreeType::ValueAllCIter::LEAF_DEPTH - 1);  // the tiles, not the leaves' voxels
    for (; it; ++it) {
      if (!it.isTileValue() || *it >= 0) continue;
      openvdb::CoordBBox b;
      it.getBoundingBox(b);
      constexpr int kLeaf = int(FloatLeaf::DIM);
      for (int i = b.min().x(); i <= b.max().x(); i += kLeaf)
        for (int j = b.min().y(); j <= b.max().y(); j += kLeaf)
          for (int k = b.min().z(); k <= b.max().z(); k += kLeaf) {
            const openvdb::Vec3d lo = openvdb::Vec3d(i, j, k) * dx, hi = lo + openvdb::Vec3d(kLeaf - 1) * dx;
            const bool inside_box = lo[0] >= s.lo[0] && lo[1] >= s.lo[1] && lo[2] >= s.lo[2] && hi[0] <= s.hi[0] &&
                                    hi[1] <= s.hi[1] && hi[2] <= s.hi[2];
            if (!inside_box) split.emplace_back(i, j, k);
          }
    }
    for (const openvdb::Coord& ijk : split) grid.tree().touchLeaf(ijk);
  }

  // 1. The leaves down to depth + band under every wetted face voxel.
  {
    openvdb::tree::LeafManager<const FloatGrid::TreeType> leaves(source->tree());
    std::vector<std::vector<openvdb::Coord>> touch(leaves.leafCount());
    const double down = c.depth_m + double(bg);
    leaves.foreach([&](const FloatLeaf& leaf, std::size_t idx) {
      if (!near_solid(s, leaf.origin(), c.offset_m)) return;
      SolidProbe probe(s, walls_mirrored);
      auto src = source->getConstAccessor();
      for (auto it = leaf.cbeginValueAll(); it; ++it) {
        const openvdb::Vec3d x = xform.indexToWorld(it.getCoord());
        openvdb::Vec3d n;
        const double d = probe.distance_at_voxel(it.getCoord(), x, &n, 0.5 * dx);
        if (!(std::abs(d) < 0.5 * dx) || n.length() == 0) continue;
        const openvdb::Vec3d y = sample_point(probe, x, d, n);
        if (openvdb::tools::BoxSampler::sample(src, xform.worldToIndex(y)) >= 0) continue;
        for (double t = 4 * dx; t < down + 4 * dx; t += 4 * dx)
          touch[idx].push_back(xform.worldToIndexCellCentered(x - std::min(t, down) * n));
      }
    });
    for (const auto& coords : touch)
      for (const openvdb::Coord& ijk : coords) grid.tree().touchLeaf(ijk);
  }

  // 2. The values.
  openvdb::tree::LeafManager<FloatGrid::TreeType> leaves(grid.tree());
  leaves.foreach([&](FloatLeaf& leaf, std::size_t) {
    if (!near_solid(s, leaf.origin(), c.offset_m)) return;
    SolidProbe probe(s, walls_mirrored);
    auto src = source->getConstAccessor();
    for (auto it = leaf.beginValueAll(); it; ++it) {
      const openvdb::Vec3d x = xform.indexToWorld(it.getCoord());
      openvdb::Vec3d n;
      const double d = probe.distance_at_voxel(it.getCoord(), x, &n, c.offset_m);
      const double wall = walls_mirrored ? probe.wall_distance(x) : d;
      if (!(d < c.offset_m) && !(wall < 0)) continue;
      double v = *it;  // in a mirrored wall: the liquid as the colour field has it
      if (d < c.offset_m) {
        v = bg;  // deep inside a solid, where no normal is known: no liquid
        if (n.length() > 0) v = openvdb::tools::BoxSampler::sample(src, xform.worldToIndex(sample_point(probe, x, d, n)));
      }
      v = std::max(v, -(std::min(d, wall) + c.depth_m));
      const float f = float(std::clamp(v, -double(bg), double(bg)));
      it.setValue(f);
      it.setValueOn(std::abs(f) < bg);
    }
  });
}

// meshToLevelSet signs its band by flood fill from outside, so a mesh with a
// hole (assets/dragon has 6 open edges) can come out inside-out; the
// simulation decides inside by a majority of three ray parities
// (sim/mesh/mesh_query.h), which a small hole does not fool. Every 61st band
// voxel is checked against that test; on any disagreement every band voxel
// takes the test's sign.
void agree_with_inside_test(FloatGrid* sdf, const MeshQuery& query) {
  const openvdb::math::Transform& xform = sdf->transform();
  auto inside = [&](const openvdb::Coord& ijk) {
    const openvdb::Vec3d p = xform.indexToWorld(ijk);
    return query.inside(Vec3(p[0], p[1], p[2]));
  };
  std::size_t seen = 0;
  bool agree = true;
  for (auto it = sdf->cbeginValueOn(); it && agree; ++it)
    if (seen++ % 61 == 0 && std::abs(*it) > 0.5f * float(sdf->voxelSize()[0])) agree = (*it < 0) == inside(it.getCoord());
  if (agree) return;
  openvdb::tree::LeafManager<FloatGrid::TreeType> leaves(sdf->tree());
  leaves.foreach([&](FloatLeaf& leaf, std::size_t) {
    for (auto it = leaf.beginValueOn(); it; ++it) it.setValue(std::abs(*it) * (inside(it.getCoord()) ? -1.f : 1.f));
  });
  openvdb::tools::signedFloodFill(sdf->tree());  // the inactive values and tiles inside, from the band's signs
}

}  // namespace

SolidField::SolidField(const std::vector<double>& domain_min, const std::vector<double>& domain_max,
                       const std::vector<ObstacleDesc>& obstacles, double voxel_size_m, double reach_m)
    : impl_(std::make_unique<Impl>()) {
  init_openvdb();
  if (!(voxel_size_m > 0) || !(reach_m > 0))
    throw std::invalid_argument("SolidField: voxel size and reach must be positive lengths in metres");
  impl_->reach_m = reach_m;
  impl_->voxel_m = voxel_size_m;
  if (domain_min.size() == 3 && domain_max.size() == 3) {
    impl_->walls = true;
    impl_->lo = openvdb::Vec3d(domain_min[0], domain_min[1], domain_min[2]);
    impl_->hi = openvdb::Vec3d(domain_max[0], domain_max[1], domain_max[2]);
  }
  const auto xform = openvdb::math::Transform::createLinearTransform(voxel_size_m);
  for (const ObstacleDesc& o : obstacles) {
    if (!o.mesh.mesh) continue;
    std::vector<Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    points.reserve(o.mesh.mesh->vertices.size());
    for (const auto& v : o.mesh.mesh->vertices) points.emplace_back(float(v.x()), float(v.y()), float(v.z()));
    triangles.reserve(o.mesh.mesh->triangles.size());
    for (const auto& t : o.mesh.mesh->triangles) triangles.emplace_back(t[0], t[1], t[2]);
    Impl::MeshSolid m;
    m.sdf = openvdb::tools::meshToLevelSet<FloatGrid>(*xform, points, triangles, float(reach_m / voxel_size_m));
    m.container = o.mode == ObstacleMode::kContainer;
    impl_->containers = impl_->containers || m.container;
    agree_with_inside_test(m.sdf.get(), MeshQuery(*o.mesh.mesh));
    impl_->meshes.push_back(std::move(m));
  }
}
SolidField::~SolidField() = default;
SolidField::SolidField(SolidField&&) noexcept = default;
SolidField& SolidField::operator=(SolidField&&) noexcept = default;

double SolidField::distance(const std::array<double, 3>& p, std::array<double, 3>* normal) const {
  SolidProbe probe(*impl_);
  openvdb::Vec3d n;
  const double d = probe.distance(openvdb::Vec3d(p[0], p[1], p[2]), &n, std::numeric_limits<double>::infinity());
  if (normal) *normal = {n[0], n[1], n[2]};
  return d;
}

struct SurfaceVolume::Impl {
  FloatGrid::Ptr surface;
  Vec3SGrid::Ptr vel;  // null without velocity
  RasterStats stats;
  SprayPoints spray;
  double radius_scale = 1;
};

SurfaceVolume::SurfaceVolume(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SurfaceVolume::~SurfaceVolume() = default;
SurfaceVolume::SurfaceVolume(SurfaceVolume&&) noexcept = default;
SurfaceVolume& SurfaceVolume::operator=(SurfaceVolume&&) noexcept = default;

double SurfaceVolume::voxel_size_m() const { return impl_->surface->voxelSize()[0]; }
const RasterStats& SurfaceVolume::stats() const { return impl_->stats; }
const SprayPoints& SurfaceVolume::spray() const { return impl_->spray; }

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

namespace {

// max(phi, distance past the cut faces): the liquid ends at each cut face, and
// its level set takes the face's distance there (the CSG intersection with the
// half-spaces). Interior tiles within a band of a cut face, or past one, are
// voxelised first, so that the cap lies on the face and not where a tile ends.
FloatGrid::Ptr cut_at_faces(const FloatGrid& surface, const BoxCut& cut) {
  FloatGrid::Ptr g = surface.deepCopy();
  const float bg = g->background();
  const openvdb::math::Transform& xform = g->transform();
  const double dx = g->voxelSize()[0];
  // Signed distance past the nearest cut face (negative inside the box), m.
  auto past = [&](const openvdb::Vec3d& x) {
    double d = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (cut.faces[2 * a]) d = std::max(d, (cut.lo_m[a] - cut.outset_m[2 * a]) - x[a]);
      if (cut.faces[2 * a + 1]) d = std::max(d, x[a] - (cut.hi_m[a] + cut.outset_m[2 * a + 1]));
    }
    return d;
  };
  // The largest `past` over an index box (past is convex: its largest value is at a corner).
  auto reaches = [&](const openvdb::CoordBBox& b) {
    double d = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < 8; ++c) {
      const openvdb::Coord ijk((c & 1) ? b.max().x() : b.min().x(), (c & 2) ? b.max().y() : b.min().y(),
                               (c & 4) ? b.max().z() : b.min().z());
      d = std::max(d, past(xform.indexToWorld(ijk)));
    }
    return d > -double(bg) - dx;
  };
  std::vector<openvdb::Coord> touch;
  auto tiles = g->tree().cbeginValueAll();
  tiles.setMaxDepth(FloatGrid::TreeType::ValueAllCIter::LEAF_DEPTH - 1);  // the tiles, not the leaves' voxels
  for (auto& it = tiles; it; ++it) {
    if (it.isVoxelValue() || !(*it < 0)) continue;
    const openvdb::CoordBBox tile = it.getBoundingBox();
    if (!reaches(tile)) continue;
    for (int i = tile.min().x(); i <= tile.max().x(); i += 8)
      for (int j = tile.min().y(); j <= tile.max().y(); j += 8)
        for (int k = tile.min().z(); k <= tile.max().z(); k += 8) {
          const openvdb::Coord o(i, j, k);
          if (reaches(openvdb::CoordBBox(o, o.offsetBy(7)))) touch.push_back(o);
        }
  }
  for (const openvdb::Coord& o : touch) g->tree().touchLeaf(o);
  openvdb::tree::LeafManager<FloatGrid::TreeType> leaves(g->tree());
  leaves.foreach([&](FloatLeaf& leaf, std::size_t) {
    if (!reaches(leaf.getNodeBoundingBox())) return;
    for (auto it = leaf.beginValueAll(); it; ++it) {
      const double d = past(xform.indexToWorld(it.getCoord()));
      const float v = std::min(std::max(*it, float(d)), bg);
      it.setValue(v);
      it.setValueOn(std::abs(v) < bg);
    }
  });
  return g;
}

}  // namespace

TriangleMesh SurfaceVolume::mesh(double adaptivity, double isovalue_m, const BoxCut& cut) const {
  std::vector<Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  const FloatGrid::Ptr grid = cut.any() ? cut_at_faces(*impl_->surface, cut) : impl_->surface;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, isovalue_m, adaptivity);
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
  // A reader measuring the liquid's volume should know that it reaches this far into the walls and obstacles.
  surface->insertMeta("into_solids_m", openvdb::DoubleMetadata(s.into_solids_m));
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

SurfaceVolume build_surface(const ParticleFrame& frame, const LevelSetParams& params, const SolidContact& contact) {
  init_openvdb();
  if (!(params.voxel_size_m > 0) || !std::isfinite(params.voxel_size_m))
    throw std::invalid_argument("voxel size must be a positive length in metres");
  if (!(params.radius_scale > 0)) throw std::invalid_argument("radius_scale must be > 0");
  if (!(params.half_width_voxels >= 1)) throw std::invalid_argument("half_width_voxels must be >= 1");
  if (frame.size() > 0 && frame.pscale.size() != frame.size())
    throw std::runtime_error("the particle frame has no pscale attribute (one radius per particle)");
  if (contact.solids && !(contact.offset_m > 0 && contact.depth_m > 0))
    throw std::invalid_argument("the solid contact's offset and depth must be positive lengths in metres");
  const bool density = params.method == LevelSetParams::Method::kDensity;
  if (density && !(params.iso_fraction > 0 && params.iso_fraction < 1))
    throw std::invalid_argument("iso_fraction must be in (0, 1)");
  if (density && !(params.density_margin > 0)) throw std::invalid_argument("density_margin must be > 0");
  if (params.velocity_voxels != 1 && params.velocity_voxels != 2 && params.velocity_voxels != 4)
    throw std::invalid_argument("velocity_voxels must be 1, 2 or 4");
  if (density && !(params.droplet_radius_m >= 0)) throw std::invalid_argument("droplet_radius_m must be >= 0");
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
    // With walls, the colour field also has the particles' mirror images in them (with_wall_images).
    const bool images = contact.solids && contact.solids->impl().walls;
    const ParticleFrame imaged =
        images ? with_wall_images(frame, contact.solids->impl().lo, contact.solids->impl().hi) : ParticleFrame();
    impl->surface = density_level_set(frame, images ? imaged : frame, params, params.velocity ? &impl->vel : nullptr,
                                      &stats, &impl->spray);
    impl->surface->setGridClass(openvdb::GRID_LEVEL_SET);  // the filters' LevelSetTracker insists
    if (params.blur_iterations > 0) {
      // A Gaussian blur of the distance band, droplet balls included, as a plain grid filter: one pass per
      // iteration, where LevelSetFilter's would renormalise and rebuild the band after every pass.
      gaussian_blur(*impl->surface, std::max(1, int(std::lround(params.blur_radius_m / params.voxel_size_m))),
                    params.blur_iterations);
    }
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
  if (contact.solids && frame.size() > 0) {
    carry_into_solids(*impl->surface, contact, density && contact.solids->impl().walls);
    stats.into_solids_m = contact.depth_m;
  }
  openvdb::tools::pruneLevelSet(impl->surface->tree());
  if (impl->vel) {
    // Drop velocities outside the final surface's band (the raster's dilated
    // footprint reaches further out); keep the band and, for the spheres, the
    // interior near it. The density method's velocities fill whole surface
    // blocks: keep only its band (a third of the voxels, what motion blur reads).
    const float outside = impl->surface->background() * (1.f - 1e-4f);
    auto acc = impl->surface->getConstAccessor();
    auto in_band = [&](const openvdb::Coord& ijk) {
      return density ? acc.isValueOn(ijk) : acc.getValue(ijk) < outside;
    };
    // Then onto the coarser lattice (LevelSetParams::velocity_voxels): fine voxel (fI, fJ, fK) becomes
    // coarse voxel (I, J, K) when a voxel of its f^3 cell is in the band.
    const int f = params.velocity_voxels;
    auto coarse = Vec3SGrid::create(Vec3s(0.f));
    coarse->setTransform(openvdb::math::Transform::createLinearTransform(f * params.voxel_size_m));
    auto cacc = coarse->getAccessor();
    for (auto it = impl->vel->cbeginValueOn(); it; ++it) {
      const openvdb::Coord ijk = it.getCoord();
      if (((ijk.x() | ijk.y() | ijk.z()) & (f - 1)) != 0) continue;
      // Trilinear sampling anywhere between coarse nodes I - 1 and I + 1 reads node I: keep it when a fine
      // voxel of that span is in the band.
      bool keep = false;
      for (int a = 1 - f; a < f && !keep; ++a)
        for (int b = 1 - f; b < f && !keep; ++b)
          for (int c = 1 - f; c < f && !keep; ++c) keep = in_band(ijk.offsetBy(a, b, c));
      if (keep) cacc.setValueOn(openvdb::Coord(ijk.x() / f, ijk.y() / f, ijk.z() / f), *it);
    }
    impl->vel = coarse;
    impl->vel->setName("vel");
    impl->vel->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);
    impl->vel->setGridClass(openvdb::GRID_UNKNOWN);
  }
  stats.filter_s = seconds_since(t1);
  return SurfaceVolume(std::move(impl));
}

}  // namespace vslsph
