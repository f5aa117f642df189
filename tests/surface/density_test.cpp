// surface.method "density": the iso surface of the SPH colour field with each
// particle's own h. A resting pool is flat, a ball of particles is a sphere,
// volumes match N (2 r)^3, velocities are the particles'.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "surface/level_set.h"
#include "surface/surface_params.h"
#include "surface_test_util.h"

namespace vslsph {
namespace {

LevelSetParams density_params(double voxel) {
  LevelSetParams p;
  p.method = LevelSetParams::Method::kDensity;
  p.voxel_size_m = voxel;
  p.droplet_radius_m = default_droplet_radii() * 2 * voxel;  // voxel = r / 2
  return p;
}

LevelSetParams sphere_params(double r, double voxel) {
  LevelSetParams p;
  p.voxel_size_m = voxel;
  p.radius_scale = default_radius_scale();
  p.filters = default_filters(r);
  return p;
}

// Zero crossings of the top face of a pool (fluid 0 .. top_m in y) over the
// middle of the face, on a sampling grid not aligned with the lattice; returns
// the RMS about their mean and writes the mean.
double top_rms(const SurfaceVolume& s, double lx, double lz, double top_m, double step, double* mean) {
  std::vector<double> ys;
  for (double x = 0.3 * lx; x <= 0.7 * lx; x += step)
    for (double z = 0.3 * lz; z <= 0.7 * lz; z += step)
      ys.push_back(top_m - 0.1 + test::zero_crossing(s, {x, top_m - 0.1, z}, {0, 1, 0}, 0.2));
  double m = 0, v = 0;
  for (double y : ys) m += y;
  m /= double(ys.size());
  for (double y : ys) v += (y - m) * (y - m);
  *mean = m;
  return std::sqrt(v / double(ys.size()));
}

TEST(DensitySurface, RestingPoolIsFlatAndHoldsItsVolume) {
  const float r = 0.01f;
  const std::array<int, 3> n = {24, 12, 24};
  const ParticleFrame f = test::lattice_block(n, r);
  const double lx = 2 * r * n[0], top = 2 * r * n[1], lz = 2 * r * n[2];
  const double fluid = double(f.size()) * std::pow(2.0 * r, 3);
  const SurfaceVolume d = build_surface(f, density_params(0.5 * r));
  double mean = 0;
  const double rms = top_rms(d, lx, lz, top, 0.37 * r, &mean);
  std::printf("  density: top face RMS %.4f r, mean offset %+.4f r, volume / N(2r)^3 = %.4f (mesh %.4f)\n",
              rms / r, (mean - top) / r, d.volume_m3() / fluid, mesh_signed_volume(d.mesh(0)) / fluid);
  EXPECT_LT(rms, 0.1 * r) << "top face RMS " << rms / r << " r";
  EXPECT_NEAR(mean, top, 0.5 * r) << "the surface must sit where the particles' cells end";
  // The volume inside the zero iso surface, from its mesh (exact for the polyhedron). LevelSetMeasure's
  // figure (printed) reads 2-3 % high on the density method's first-order distance, whose |grad phi| is 1
  // only at the surface; the zero set is the same as levelSetRebuild's (mesh volume 0.9927 then).
  EXPECT_NEAR(mesh_signed_volume(d.mesh(0)) / fluid, 1.0, 0.03);
  EXPECT_EQ(d.stats().too_small, 0u);
  // The same pool with the spheres method, for the comparison in docs/scene-format.md.
  const SurfaceVolume s = build_surface(f, sphere_params(r, 0.5 * r));
  double smean = 0;
  const double srms = top_rms(s, lx, lz, top, 0.37 * r, &smean);
  std::printf("  spheres: top face RMS %.4f r, mean offset %+.4f r, volume / N(2r)^3 = %.4f\n", srms / r,
              (smean - top) / r, s.volume_m3() / fluid);
}

// BoxCut: a mesh cut at a face through the middle of a pool (interior tiles on
// both sides of it) ends at the face, closed by a cap: half the volume, no
// vertex past the face. Uncut, the same mesh goes on to the pool's end.
TEST(DensitySurface, MeshCutAtABoxFaceEndsThereClosed) {
  const float r = 0.01f;
  const std::array<int, 3> n = {24, 12, 24};
  const ParticleFrame f = test::lattice_block(n, r);
  const double lx = 2 * r * n[0];
  const SurfaceVolume d = build_surface(f, density_params(0.5 * r));
  BoxCut cut;
  cut.lo_m = {-1, -1, -1};
  cut.hi_m = {0.5 * lx, 1, 1};
  cut.faces[1] = true;  // +x
  const TriangleMesh whole = d.mesh(0), part = d.mesh(0, 0, cut);
  double x_max_whole = -1, x_max_part = -1;
  for (const auto& v : whole.vertices) x_max_whole = std::max(x_max_whole, double(v[0]));
  for (const auto& v : part.vertices) x_max_part = std::max(x_max_part, double(v[0]));
  EXPECT_GT(x_max_whole, lx - r);
  EXPECT_LT(x_max_part, 0.5 * lx + 0.01 * r) << "the cut mesh reaches past its face";
  EXPECT_GT(x_max_part, 0.5 * lx - 0.01 * r) << "the cap is not on the face";
  const double ratio = mesh_signed_volume(part) / mesh_signed_volume(whole);
  std::printf("  cut at mid-length: volume %.4f of the whole\n", ratio);
  EXPECT_NEAR(ratio, 0.5, 0.01) << "the cut mesh is not closed, or not at the face";
  // Beside a pane (outset_m), the cut lies that far outside its face.
  cut.outset_m[1] = 0.002;
  double x_max_outset = -1;
  for (const auto& v : d.mesh(0, 0, cut).vertices) x_max_outset = std::max(x_max_outset, double(v[0]));
  EXPECT_NEAR(x_max_outset, 0.5 * lx + 0.002, 0.01 * r);
}

// surface.filters apply to the density method too (they used to stop the stage: OpenVDB's filters refused
// the colour field's grid, which had no level-set class). Mean-curvature flow keeps a flat pool flat.
TEST(DensitySurface, FiltersRunOnTheColourField) {
  const float r = 0.01f;
  const std::array<int, 3> n = {12, 6, 12};
  const ParticleFrame f = test::lattice_block(n, r);
  LevelSetParams p = density_params(0.5 * r);
  FilterStep mc;
  mc.kind = FilterStep::Kind::kMeanCurvature;
  mc.iterations = 3;
  p.filters = {mc};
  const SurfaceVolume d = build_surface(f, p);
  double mean = 0;
  const double rms = top_rms(d, 2 * r * n[0], 2 * r * n[2], 2 * r * n[1], 0.37 * r, &mean);
  EXPECT_LT(rms, 0.1 * r);
  EXPECT_NEAR(mesh_signed_volume(d.mesh(0)) / (double(f.size()) * std::pow(2.0 * r, 3)), 1.0, 0.05);
}

TEST(DensitySurface, BallOfParticlesIsASphereOfItsVolume) {
  const float r = 0.01f;
  const double R = 14 * r;
  ParticleFrame f;
  const std::array<double, 3> c = {0.3, 0.3, 0.3};
  for (int i = -8; i <= 8; ++i)
    for (int j = -8; j <= 8; ++j)
      for (int k = -8; k <= 8; ++k) {
        const double x = c[0] + 2 * r * i, y = c[1] + 2 * r * j, z = c[2] + 2 * r * k;
        if ((x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]) < R * R)
          test::add_particle(&f, {float(x), float(y), float(z)}, r, 4 * r, 4 * r);
      }
  const double fluid = double(f.size()) * std::pow(2.0 * r, 3);
  const double r_eq = std::cbrt(3 * fluid / (4 * M_PI));
  const SurfaceVolume s = build_surface(f, density_params(0.5 * r));
  double worst = 0, lo = 1e9, hi = 0;
  for (const auto& d : test::directions26()) {
    const double t = test::zero_crossing(s, c, d, 2 * R);
    worst = std::max(worst, std::abs(t - r_eq));
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  const double mesh_volume = mesh_signed_volume(s.mesh(0));
  std::printf("  ball of %zu particles: radius %.4f-%.4f r against %.4f r, volume / N(2r)^3 = %.4f (mesh %.4f)\n",
              f.size(), lo / r, hi / r, r_eq / r, s.volume_m3() / fluid, mesh_volume / fluid);
  // The ball is a cubic lattice clipped by a sphere: its outer cells themselves end between R_eq - r and
  // R_eq + r depending on the direction (along an axis the last cell ends at 13 r), so one r is the bound.
  EXPECT_LT(worst, 1.0 * r) << "radius off the volume-equivalent sphere by up to " << worst / r << " r";
  EXPECT_NEAR(mesh_volume / fluid, 1.0, 0.03);
}

TEST(DensitySurface, VelocityIsTheParticles) {
  const float r = 0.01f;
  ParticleFrame f = test::lattice_block({8, 8, 8}, r);
  for (auto& v : f.velocity) v = {0.5f, -1.f, 0.25f};
  const SurfaceVolume s = build_surface(f, density_params(0.5 * r));
  const auto v = s.velocity({8 * r, 16 * r - 0.5 * r, 8 * r});  // just under the top face
  EXPECT_NEAR(v[0], 0.5, 1e-4);
  EXPECT_NEAR(v[1], -1.0, 1e-4);
  EXPECT_NEAR(v[2], 0.25, 1e-4);
}

// A lone particle: C peaks at (2 pscale)^3 W(0, h) = 1 / pi < 0.5 at any h (scale-free), so the colour
// field alone has no surface there (splash droplets would vanish); the droplet ball gives it one of the
// particle radius r, also when VSLSPH has grown its h (and pscale) by 1.5.
// surface.spray "points": an isolated particle the colour field leaves outside goes to the spray points, with
// its position, the droplet radius and its velocity, and stays out of the level set; the pool is unchanged.
TEST(DensitySurface, SprayPointsTakeTheDropletsOutOfTheLevelSet) {
  const float r = 0.01f;
  ParticleFrame pool = test::lattice_block({8, 4, 8}, r);
  ParticleFrame with_drop = pool;
  test::add_particle(&with_drop, {0.08f, 0.3f, 0.08f}, r, 4 * r, 4 * r, {0.5f, 2.f, -1.f});
  LevelSetParams p = density_params(0.5 * r);
  p.spray = LevelSetParams::Spray::kPoints;
  const SurfaceVolume s = build_surface(with_drop, p);
  ASSERT_EQ(s.spray().size(), 1u);
  EXPECT_EQ(s.stats().droplets, 1u);
  EXPECT_EQ(s.spray().position[0], (std::array<float, 3>{0.08f, 0.3f, 0.08f}));
  EXPECT_EQ(s.spray().velocity[0], (std::array<float, 3>{0.5f, 2.f, -1.f}));
  EXPECT_FLOAT_EQ(s.spray().radius[0], float(p.droplet_radius_m));
  EXPECT_GT(s.signed_distance({0.08, 0.3, 0.08}), 0) << "a spray point must not be drawn into the level set";
  EXPECT_NEAR(s.volume_m3(), build_surface(pool, p).volume_m3(), 1e-9);
  EXPECT_TRUE(build_surface(pool, p).spray().position.empty()) << "a pool has no spray";
  // With as many neighbours as the bound (a particle of a thin sheet, not spray) it stays a ball of water.
  ParticleFrame sheet = with_drop;
  sheet.neighbors.back() = p.spray_max_neighbors;
  const SurfaceVolume w = build_surface(sheet, p);
  EXPECT_TRUE(w.spray().position.empty());
  EXPECT_LT(w.signed_distance({0.08, 0.3, 0.08}), 0);
  p.spray = LevelSetParams::Spray::kBalls;
  const SurfaceVolume b = build_surface(with_drop, p);
  EXPECT_TRUE(b.spray().position.empty());
  EXPECT_LT(b.signed_distance({0.08, 0.3, 0.08}), 0) << "balls: the droplet is in the level set";
}

TEST(DensitySurface, LoneParticleIsADropletOfItsOwnRadius) {
  const float r = 0.01f;
  for (const float grow : {1.f, 1.5f}) {
    ParticleFrame g;
    test::add_particle(&g, {0.1f, 0.1f, 0.1f}, r, grow * 4 * r, 4 * r);
    LevelSetParams p = density_params(0.5 * r);
    p.droplet_radius_m = 0;
    EXPECT_GT(build_surface(g, p).signed_distance({0.1, 0.1, 0.1}), 0) << "the colour field alone has no surface";
    p.droplet_radius_m = default_droplet_radii() * r;
    const SurfaceVolume s = build_surface(g, p);
    EXPECT_EQ(s.stats().droplets, 1u);
    double lo = 1e9, hi = 0;
    for (const auto& d : test::directions26()) {
      const double t = test::zero_crossing(s, {0.1, 0.1, 0.1}, d, 4 * r);
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    std::printf("  lone particle, h = %.1f h0: droplet radius %.3f-%.3f r\n", grow, lo / r, hi / r);
    EXPECT_GT(lo, 0.9 * r);
    EXPECT_LT(hi, 1.1 * r);
  }
}

// A sheet one particle thick, spacing s in its plane, tilted (normal (0.6, 0.8, 0) in x-y), with h and
// pscale grown in proportion to s as VSLSPH grows them: the surface is connected between particles
// and as thick as a particle (the colour field is scale-free), neither gone nor ballooned.
TEST(DensitySurface, OneParticleSheetStaysConnected) {
  const float r = 0.01f;
  const std::array<double, 3> t1 = {0.8, -0.6, 0}, t2 = {0, 0, 1}, nrm = {0.6, 0.8, 0}, c = {0.2, 0.2, 0.2};
  for (const double spacing : {2.0, 3.0}) {
    ParticleFrame f;
    const float h = float(4 * r * spacing / 2);
    for (int a = -8; a <= 8; ++a)
      for (int b = -8; b <= 8; ++b) {
        const double u = a * spacing * r, w = b * spacing * r;
        test::add_particle(&f, {float(c[0] + u * t1[0] + w * t2[0]), float(c[1] + u * t1[1] + w * t2[1]),
                                float(c[2] + u * t1[2] + w * t2[2])},
                           r, h, 4 * r);
      }
    const SurfaceVolume s = build_surface(f, density_params(0.5 * r));
    // Inside at particles and at the midpoints of the lattice's edges and cells, near the middle.
    int outside = 0;
    for (int a = -3; a <= 3; ++a)
      for (int b = -3; b <= 3; ++b)
        for (const auto& m : {std::array<double, 2>{0, 0}, {0.5, 0}, {0, 0.5}, {0.5, 0.5}}) {
          const double u = (a + m[0]) * spacing * r, w = (b + m[1]) * spacing * r;
          if (s.signed_distance({c[0] + u * t1[0] + w * t2[0], c[1] + u * t1[1] + w * t2[1],
                                 c[2] + u * t1[2] + w * t2[2]}) >= 0)
            ++outside;
        }
    // Half thickness along the normal, at a particle and at a cell centre.
    const double at_particle = test::zero_crossing(s, c, nrm, 4 * spacing * r);
    const std::array<double, 3> mid = {c[0] + 0.5 * spacing * r * (t1[0] + t2[0]),
                                       c[1] + 0.5 * spacing * r * (t1[1] + t2[1]), c[2] + 0.5 * spacing * r};
    const double at_mid = test::zero_crossing(s, mid, nrm, 4 * spacing * r);
    std::printf("  sheet, spacing %.0f r: %d of 196 points outside; half thickness %.3f r at a particle, %.3f r "
                "between, %zu droplets\n",
                spacing, outside, at_particle / r, at_mid / r, s.stats().droplets);
    EXPECT_EQ(outside, 0);
    EXPECT_GT(at_mid, 0.25 * spacing * r);
    EXPECT_LT(at_particle, 0.75 * spacing * r);
  }
}

TEST(DensitySurface, SceneKeys) {
  EXPECT_THROW(build_surface(test::lattice_block({2, 2, 2}, 0.01f), [] {
    LevelSetParams p = density_params(0.005);
    p.iso_fraction = 1.5;
    return p;
  }()), std::invalid_argument);
}

}  // namespace
}  // namespace vslsph
