// Per-particle level sets: spheres of each particle's own radius, boxes from
// lattice blocks, the volume of a resting tank, velocities, too-small counts.
#include <gtest/gtest.h>

#include <cmath>

#include "surface/level_set.h"
#include "surface/surface_params.h"
#include "surface_test_util.h"

namespace vslsph {
namespace {

constexpr double kVolumeScale = 1.2407009817988;  // (6/pi)^(1/3), docs/scene-format.md

LevelSetParams defaults(double r, double voxel) {
  LevelSetParams p;
  p.voxel_size_m = voxel;
  p.radius_scale = default_radius_scale();
  p.filters = default_filters(r);
  return p;
}

// The narrow band's half width, m (the value deep inside is minus it).
double p_half_width(const SurfaceVolume& s) { return 3.0 * s.voxel_size_m(); }

// Largest deviation of the zero crossing from `expected` along 26 directions.
double sphere_radius_error(const SurfaceVolume& s, std::array<double, 3> c, double expected) {
  double worst = 0;
  for (const auto& d : test::directions26())
    worst = std::max(worst, std::abs(test::zero_crossing(s, c, d, 3 * expected) - expected));
  return worst;
}

TEST(LevelSet, DefaultRadiusScaleIsTheVolumeEquivalentSphere) {
  // A sphere of radius scale * r holds the particle's cell volume (2 r)^3.
  const double r = 0.01;
  EXPECT_NEAR(4.0 / 3.0 * M_PI * std::pow(default_radius_scale() * r, 3), std::pow(2 * r, 3), 1e-12);
}

TEST(LevelSet, SingleParticleRawRasterIsASphereOfItsRadius) {
  ParticleFrame f;
  test::add_particle(&f, {0.1f, 0.2f, 0.3f}, 0.02f, 0.08f, 0.08f);  // pscale 0.02 m
  LevelSetParams p;
  p.voxel_size_m = 0.004;  // 5 voxels per radius
  p.radius_scale = 1.0;
  const SurfaceVolume s = build_surface(f, p);
  const double err = sphere_radius_error(s, {0.1, 0.2, 0.3}, 0.02);
  EXPECT_LT(err, p.voxel_size_m) << "raw sphere radius off by " << err << " m";
  EXPECT_EQ(s.stats().too_small, 0u);
  EXPECT_NEAR(s.volume_m3(), 4.0 / 3.0 * M_PI * std::pow(0.02, 3), 0.03 * 4.0 / 3.0 * M_PI * std::pow(0.02, 3));
}

TEST(LevelSet, SingleParticleWithDefaultFiltersKeepsItsVolumeEquivalentRadius) {
  // The default closing (dilate r, mean curvature, erode r) leaves a lone sphere's radius.
  const float r = 0.01f;
  ParticleFrame f;
  test::add_particle(&f, {0.f, 0.f, 0.f}, r, 4 * r, 4 * r);
  const SurfaceVolume s = build_surface(f, defaults(r, 0.5 * r));
  const double expected = kVolumeScale * r;
  const double err = sphere_radius_error(s, {0, 0, 0}, expected);
  EXPECT_LT(err, 0.5 * r) << "filtered sphere radius off by " << err << " m (one voxel = " << 0.5 * r << " m)";
}

TEST(LevelSet, TwoParticlesWithDifferentSupportRadiiGetTheirOwnRadii) {
  // Same rest radius r and h0, support radii h0 and 2 h0: pscale r and 2 r.
  const float r = 0.01f, h0 = 0.04f;
  ParticleFrame f;
  test::add_particle(&f, {0.f, 0.f, 0.f}, r, h0, h0);
  test::add_particle(&f, {0.2f, 0.f, 0.f}, r, 2 * h0, h0);
  const double voxel = 0.5 * r;
  const SurfaceVolume s = build_surface(f, defaults(r, voxel));
  const double small = sphere_radius_error(s, {0, 0, 0}, kVolumeScale * r);
  const double large = sphere_radius_error(s, {0.2, 0, 0}, kVolumeScale * 2 * r);
  EXPECT_LT(small, voxel) << "h = h0 sphere off by " << small << " m";
  EXPECT_LT(large, voxel) << "h = 2 h0 sphere off by " << large << " m";
  // A single global radius would make them equal: the large one must be twice the small one.
  const double rs = test::zero_crossing(s, {0, 0, 0}, {0, 1, 0}, 0.1);
  const double rl = test::zero_crossing(s, {0.2, 0, 0}, {0, 1, 0}, 0.1);
  EXPECT_NEAR(rl / rs, 2.0, 0.1) << "radii " << rs << " and " << rl << " m";
  EXPECT_GT(s.signed_distance({0.1, 0, 0}), 0) << "the two spheres must stay apart";
}

TEST(LevelSet, BoxOfParticlesGivesABox) {
  const float r = 0.01f;
  const std::array<int, 3> n = {12, 8, 10};
  const ParticleFrame f = test::lattice_block(n, r, {0.1f, 0.2f, 0.3f});
  const double voxel = 0.5 * r;
  const SurfaceVolume s = build_surface(f, defaults(r, voxel));
  const std::array<double, 3> lo = {0.1, 0.2, 0.3};
  const std::array<double, 3> hi = {0.1 + 2 * r * n[0], 0.2 + 2 * r * n[1], 0.3 + 2 * r * n[2]};
  const std::array<double, 3> c = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      // Zero crossings over the middle of each face: flat, and at the box face.
      double worst = 0;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (double a = 0.3; a <= 0.7; a += 0.05)
        for (double b = 0.3; b <= 0.7; b += 0.05) {
          std::array<double, 3> p = c, dir = {0, 0, 0};
          p[u] = lo[u] + a * (hi[u] - lo[u]);
          p[v] = lo[v] + b * (hi[v] - lo[v]);
          dir[axis] = side ? 1 : -1;
          const double face = side ? hi[axis] : lo[axis];
          const double t = test::zero_crossing(s, p, dir, 2 * std::abs(face - p[axis]));
          worst = std::max(worst, std::abs(p[axis] + dir[axis] * t - face));
        }
      EXPECT_LT(worst, voxel) << "axis " << axis << " side " << side << ": face off the box by up to " << worst
                              << " m";
    }
  }
  std::array<double, 3> blo, bhi;
  s.interior_bounds(&blo, &bhi);
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(blo[d], lo[d], 1.5 * voxel) << "axis " << d;
    EXPECT_NEAR(bhi[d], hi[d], 1.5 * voxel) << "axis " << d;
  }
  const double band = p_half_width(s);
  EXPECT_LT(s.signed_distance(c), -0.99 * band) << "the block must be solid inside (pores closed)";
  // Between two interior particles (a body-centre pore of the raw union) it is inside too.
  EXPECT_LT(s.signed_distance({0.1 + 6 * r, 0.2 + 6 * r, 0.3 + 6 * r}), 0);
}

TEST(LevelSet, RestingTankVolumeMatchesParticleVolume) {
  // A tank at rest: N particles of volume (2 r)^3 each. Both default voxel
  // sizes the benchmark uses (r / 2 and r) must hold 3%.
  const float r = 0.01f;
  const ParticleFrame f = test::lattice_block({20, 12, 16}, r);
  const double fluid = double(f.size()) * std::pow(2.0 * r, 3);
  for (double voxel : {0.5 * r, 1.0 * r}) {
    LevelSetParams p = defaults(r, voxel);
    p.min_radius_voxels = 1.0;  // at voxel = r the spheres (1.24 voxels) are under OpenVDB's 1.5
    const SurfaceVolume s = build_surface(f, p);
    EXPECT_NEAR(s.volume_m3() / fluid, 1.0, 0.03) << "voxel " << voxel << " m: level-set volume " << s.volume_m3()
                                                  << " m^3 vs N (2r)^3 = " << fluid << " m^3";
    EXPECT_EQ(s.stats().too_small, 0u);
  }
}

TEST(LevelSet, VelocityGridHoldsTheClosestParticlesVelocity) {
  const float r = 0.01f;
  ParticleFrame f;
  test::add_particle(&f, {0.f, 0.f, 0.f}, r, 4 * r, 4 * r, {1.f, 0.f, 0.f});
  test::add_particle(&f, {0.1f, 0.f, 0.f}, r, 4 * r, 4 * r, {0.f, -2.f, 0.5f});
  const SurfaceVolume s = build_surface(f, defaults(r, 0.5 * r));
  // Just inside each surface (|x - p| = 0.9 R), where renderers sample it.
  // (Deep inside, beyond the rasterised band, "vel" holds no values.)
  const double R = kVolumeScale * r;
  const auto v0 = s.velocity({0.9 * R, 0, 0});
  const auto v1 = s.velocity({0.1, -0.9 * R, 0});
  const auto far = s.velocity({0.05, 0.1, 0});
  EXPECT_EQ(far[0], 0.0) << "no velocity outside the surface's band";
  EXPECT_NEAR(v0[0], 1.0, 1e-5);
  EXPECT_NEAR(v0[1], 0.0, 1e-5);
  EXPECT_NEAR(v1[1], -2.0, 1e-5);
  EXPECT_NEAR(v1[2], 0.5, 1e-5);
}

TEST(LevelSet, ParticlesTooSmallForTheVoxelAreCountedNotSilentlyDropped) {
  const float r = 0.01f;
  ParticleFrame f;
  test::add_particle(&f, {0.f, 0.f, 0.f}, r, 4 * r, 4 * r);              // R = 1.24 r = 2.5 voxels
  test::add_particle(&f, {0.2f, 0.f, 0.f}, r, 4 * r, 4 * r);
  test::add_particle(&f, {0.1f, 0.1f, 0.f}, r, 0.5f * r, 4 * r);         // R = 0.155 r: below 1.5 voxels
  const SurfaceVolume s = build_surface(f, defaults(r, 0.5 * r));
  EXPECT_EQ(s.stats().too_small, 1u);
  EXPECT_EQ(s.stats().particles, 3u);
  EXPECT_GT(s.signed_distance({0.1, 0.1, 0}), 0) << "the skipped particle leaves no surface";
  EXPECT_LT(s.signed_distance({0.2, 0, 0}), 0);
  // With Rmin lowered to 0 it is rasterised (its raw sphere shows up in the unfiltered grid).
  LevelSetParams raw;
  raw.voxel_size_m = 0.0005;
  raw.min_radius_voxels = 0;
  const SurfaceVolume s0 = build_surface(f, raw);
  EXPECT_EQ(s0.stats().too_small, 0u);
  EXPECT_LT(s0.signed_distance({0.1, 0.1, 0}), 0);
}

TEST(LevelSet, EmptyFrameGivesAnEmptySurface) {
  const SurfaceVolume s = build_surface(ParticleFrame{}, defaults(0.01, 0.005));
  EXPECT_EQ(s.active_voxels(), 0u);
  EXPECT_EQ(s.volume_m3(), 0.0);
  EXPECT_GT(s.signed_distance({0, 0, 0}), 0);
}

TEST(LevelSet, RejectsBadParameters) {
  ParticleFrame f;
  test::add_particle(&f, {0.f, 0.f, 0.f}, 0.01f, 0.04f, 0.04f);
  LevelSetParams p;
  p.voxel_size_m = 0;
  EXPECT_THROW(build_surface(f, p), std::invalid_argument);
  f.pscale.clear();
  EXPECT_THROW(build_surface(f, defaults(0.01, 0.005)), std::runtime_error);
}

}  // namespace
}  // namespace vslsph
