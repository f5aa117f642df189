// The liquid carried into the solids (surface/level_set.h, SolidContact): a
// pool resting on a wall must not end in a face a fraction of a voxel from
// the wall's face (the renderer cannot tell the two apart: black specks,
// issue 9). It reaches `depth` into the solid and meets it at a right angle;
// the free surface away from the solid is untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../mesh/mesh_test_util.h"
#include "surface/level_set.h"
#include "surface/surface_params.h"
#include "surface_test_util.h"

namespace vslsph {
namespace {

constexpr float kR = 0.01f;
constexpr double kVoxel = 0.5 * kR;

LevelSetParams density_params() {
  LevelSetParams p;
  p.method = LevelSetParams::Method::kDensity;
  p.voxel_size_m = kVoxel;
  p.droplet_radius_m = default_droplet_radii() * kR;
  return p;
}

// The surface stage's contact: offset 1.5 voxels, depth two; the solids' distance grids reach
// offset + depth + 2 voxels (surface/surface_stage.cpp).
constexpr double kOffset = 1.5 * kVoxel, kDepth = 2 * kVoxel, kReach = kOffset + kDepth + 2 * kVoxel;

SolidContact contact_with(const SolidField& solids) {
  SolidContact c;
  c.solids = &solids;
  c.offset_m = kOffset;
  c.depth_m = kDepth;
  return c;
}

ObstacleDesc box_obstacle(const Vec3& lo, const Vec3& hi, ObstacleMode mode) {
  ObstacleDesc o;
  o.mesh.mesh = std::make_shared<const TriMesh>(test::box_mesh(lo, hi));
  o.mode = mode;
  return o;
}

// A pool of 16 x 6 x 16 particles on the floor (y = 0) of a walled domain
// whose side walls are far from it.
struct PoolOnTheFloor : ::testing::Test {
  const ParticleFrame pool = test::lattice_block({16, 6, 16}, kR);
  const double lx = 32 * kR, top = 12 * kR;
  const SolidField walls{{-0.2, 0.0, -0.2}, {0.52, 1.0, 0.52}, {}, kVoxel, kReach};
};

TEST_F(PoolOnTheFloor, WithoutContactTheBottomFaceLiesOnTheFloor) {
  // What the renderer was given before: the pool's bottom face within half a voxel of the floor's face.
  const SurfaceVolume s = build_surface(pool, density_params());
  const double bottom = 0.5 * top - test::zero_crossing(s, {0.5 * lx, 0.5 * top, 0.5 * lx}, {0, -1, 0}, top);
  EXPECT_LT(std::abs(bottom), 0.5 * kVoxel) << "bottom face at y = " << bottom << " m";
}

TEST_F(PoolOnTheFloor, ReachesDepthIntoTheFloorWithNoFaceAtIt) {
  const SolidContact c = contact_with(walls);
  const SurfaceVolume s = build_surface(pool, density_params(), c);
  for (double x : {0.25 * lx, 0.5 * lx, 0.75 * lx}) {
    // From the middle of the pool down: the first zero crossing is the cap, depth into the floor.
    const double bottom = 0.5 * top - test::zero_crossing(s, {x, 0.5 * top, 0.5 * lx}, {0, -1, 0}, top);
    EXPECT_NEAR(bottom, -c.depth_m, 0.5 * kVoxel) << "x = " << x;
    for (double y = 0.5 * top; y > -0.75 * c.depth_m; y -= 0.3 * kVoxel)
      EXPECT_LT(s.signed_distance({x, y, 0.5 * lx}), 0.0) << "outside the liquid at x = " << x << ", y = " << y;
  }
}

TEST_F(PoolOnTheFloor, SideFacesMeetTheFloorAtARightAngleAndStayPutAbove) {
  const SurfaceVolume plain = build_surface(pool, density_params());
  const SolidContact c = contact_with(walls);
  const SurfaceVolume s = build_surface(pool, density_params(), c);
  // The side face x = 0 from inside, at heights above the offset (unchanged) and below it (the face
  // at the offset, carried down into the floor).
  auto side = [&](const SurfaceVolume& v, double y) {
    return 0.5 * lx - test::zero_crossing(v, {0.5 * lx, y, 0.5 * lx}, {-1, 0, 0}, lx);
  };
  for (double y : {0.3 * top, 0.5 * top, 0.7 * top})
    EXPECT_NEAR(side(s, y), side(plain, y), 0.05 * kVoxel) << "y = " << y;
  // Below the offset every voxel row holds the liquid's values at the offset: a vertical face, within a
  // voxel's interpolation of the face at the offset.
  const double at_floor = side(s, 0.0);
  EXPECT_NEAR(at_floor, side(s, c.offset_m), 0.25 * kVoxel);
  for (double y : {0.5 * c.offset_m, -0.5 * c.depth_m})
    EXPECT_NEAR(side(s, y), at_floor, 0.01 * kVoxel) << "y = " << y;
  // The top face is the free surface: untouched.
  const double t = 0.5 * top + test::zero_crossing(s, {0.5 * lx, 0.5 * top, 0.5 * lx}, {0, 1, 0}, top);
  const double tp = 0.5 * top + test::zero_crossing(plain, {0.5 * lx, 0.5 * top, 0.5 * lx}, {0, 1, 0}, top);
  EXPECT_NEAR(t, tp, 0.01 * kVoxel);
}

TEST(SolidContact, PoolOnAMeshObstacleReachesIntoIt) {
  // The same pool on the top face (y = 0.2 m) of a cube obstacle, no domain walls.
  const ParticleFrame pool = test::lattice_block({16, 6, 16}, kR, {0.0f, 0.2f, 0.0f});
  const std::vector<ObstacleDesc> cube = {box_obstacle(Vec3(-0.1, -0.1, -0.1), Vec3(0.42, 0.2, 0.42),
                                                       ObstacleMode::kObstacle)};
  const SolidField solids({}, {}, cube, kVoxel, kReach);
  const SurfaceVolume s = build_surface(pool, density_params(), contact_with(solids));
  const double mid = 0.2 + 6 * kR;
  const double bottom = mid - test::zero_crossing(s, {0.16, mid, 0.16}, {0, -1, 0}, 0.12);
  EXPECT_NEAR(bottom, 0.2 - kDepth, 0.5 * kVoxel);
  EXPECT_LT(s.signed_distance({0.16, 0.2, 0.16}), 0.0);
}

TEST(SolidContact, DepthBeyondTheBandOnAMeshFloorOffTheLeafGrid) {
  // A cube obstacle's top face at y = 0.013 m (not on a leaf boundary: leaves are 8 voxels = 0.04 m) and a
  // depth of 8 voxels, deeper than the 3-voxel band the liquid brings: the leaves it needs are added.
  const ParticleFrame pool = test::lattice_block({16, 6, 16}, kR, {0.0f, 0.013f, 0.0f});
  const std::vector<ObstacleDesc> cube = {box_obstacle(Vec3(-0.1, -0.2, -0.1), Vec3(0.42, 0.013, 0.42),
                                                       ObstacleMode::kObstacle)};
  SolidContact probe_depth;
  probe_depth.depth_m = 8 * kVoxel;
  const SolidField solids({}, {}, cube, kVoxel, kOffset + probe_depth.depth_m + 2 * kVoxel);
  SolidContact c = contact_with(solids);
  c.depth_m = probe_depth.depth_m;
  const SurfaceVolume s = build_surface(pool, density_params(), c);
  const double mid = 0.013 + 6 * kR;
  for (double x : {0.08, 0.16, 0.24}) {
    const double bottom = mid - test::zero_crossing(s, {x, mid, 0.16}, {0, -1, 0}, 0.2);
    EXPECT_NEAR(bottom, 0.013 - c.depth_m, 0.5 * kVoxel) << "x = " << x;
  }
  EXPECT_GT(s.signed_distance({0.16, 0.013 - c.depth_m - 2 * kVoxel, 0.16}), 0.0) << "no cap";
}

TEST(SolidContact, ThickPoolOnAWalledFloorOffTheLeafGridIsCappedEverywhere) {
  // The walls' mirror images make the colour field's interior blocks reach into the floor; blocks that
  // straddle the floor's face (at y = 0.013 m, off the 8-voxel grid) must be capped like the rest.
  const ParticleFrame pool = test::lattice_block({16, 12, 16}, kR, {0.0f, 0.013f, 0.0f});
  const SolidField walls({-0.2, 0.013, -0.2}, {0.52, 1.0, 0.52}, {}, kVoxel, kReach);
  const SurfaceVolume s = build_surface(pool, density_params(), contact_with(walls));
  const double mid = 0.013 + 12 * kR;
  for (double x = 0.05; x < 0.28; x += 0.037)
    for (double z : {0.07, 0.16, 0.25}) {
      const double bottom = mid - test::zero_crossing(s, {x, mid, z}, {0, -1, 0}, 0.3);
      EXPECT_NEAR(bottom, 0.013 - kDepth, 0.5 * kVoxel) << "x = " << x << ", z = " << z;
    }
}

TEST(SolidContact, PoolInACornerFillsTheEdge) {
  // The pool against the wall x = 0 and on the floor y = 0. Without the contact, the colour field rounds
  // the pool's corner (C is about 1/4 on the edge) and the liquid ends 1.5 voxels short of the edge on the
  // diagonal. With the walls' mirror images (the density method) the edge is bulk: the liquid goes on
  // past it into both walls, to the caps (printed).
  const ParticleFrame pool = test::lattice_block({16, 6, 16}, kR);
  const SolidField walls({0.0, 0.0, -0.2}, {1.0, 1.0, 0.52}, {}, kVoxel, kReach);
  const SurfaceVolume plain = build_surface(pool, density_params());
  const SurfaceVolume s = build_surface(pool, density_params(), contact_with(walls));
  EXPECT_NEAR(6 * kR - test::zero_crossing(s, {6 * kR, 3 * kR, 0.16}, {-1, 0, 0}, 0.1), -kDepth, 0.5 * kVoxel);
  EXPECT_NEAR(3 * kR - test::zero_crossing(s, {16 * kR, 3 * kR, 0.16}, {0, -1, 0}, 0.1), -kDepth, 0.5 * kVoxel);
  const std::array<double, 3> diagonal = {-std::sqrt(0.5), -std::sqrt(0.5), 0};
  const double to_edge = 6 * kR * std::sqrt(2.0);
  const double edge_plain = to_edge - test::zero_crossing(plain, {6 * kR, 6 * kR, 0.16}, diagonal, 0.2);
  const double edge = to_edge - test::zero_crossing(s, {6 * kR, 6 * kR, 0.16}, diagonal, 0.2);
  std::printf("  on the diagonal the liquid ends %.2f voxels from the edge (%.2f without the contact; "
              "negative: past it, inside the walls)\n", edge / kVoxel, edge_plain / kVoxel);
  EXPECT_GT(edge_plain, kVoxel);
  EXPECT_LT(edge, -1.5 * kVoxel);
}

TEST(SolidContact, LiquidDeepInsideAnObstacleIsRemoved) {
  // Particles that leaked deep into a cube: no liquid drawn there (the cube is 0.4 m across).
  const ParticleFrame leaked = test::lattice_block({4, 4, 4}, kR, {0.26f, 0.26f, 0.26f});
  const std::vector<ObstacleDesc> cube = {box_obstacle(Vec3(0.1, 0.1, 0.1), Vec3(0.5, 0.5, 0.5),
                                                       ObstacleMode::kObstacle)};
  const SolidField solids({}, {}, cube, kVoxel, kReach);
  EXPECT_LT(build_surface(leaked, density_params()).signed_distance({0.3, 0.3, 0.3}), 0.0);
  const SurfaceVolume s = build_surface(leaked, density_params(), contact_with(solids));
  EXPECT_GT(s.signed_distance({0.3, 0.3, 0.3}), 0.0);
}

TEST(SolidContact, PoolInOneOfTwoContainersIsKept) {
  // The fluid may be inside any container (sim/mesh/obstacle_set.h): a pool in the first of two
  // vessels stays, and reaches into that vessel's floor.
  const ParticleFrame pool = test::lattice_block({8, 4, 8}, kR, {0.04f, 0.1f, 0.04f});
  const std::vector<ObstacleDesc> vessels = {
      box_obstacle(Vec3(0.0, 0.1, 0.0), Vec3(0.24, 0.4, 0.24), ObstacleMode::kContainer),
      box_obstacle(Vec3(0.5, 0.1, 0.0), Vec3(0.74, 0.4, 0.24), ObstacleMode::kContainer)};
  const SolidField solids({}, {}, vessels, kVoxel, kReach);
  const SurfaceVolume s = build_surface(pool, density_params(), contact_with(solids));
  EXPECT_LT(s.signed_distance({0.12, 0.14, 0.12}), 0.0) << "the pool is gone";
  const double bottom = 0.14 - test::zero_crossing(s, {0.12, 0.14, 0.12}, {0, -1, 0}, 0.1);
  EXPECT_NEAR(bottom, 0.1 - kDepth, 0.5 * kVoxel);
}

TEST(SolidContact, WallImagesOfAFrameWithoutVelocities) {
  // A particle file may have no velocities ("vel" is then not built): the wall images must not read them.
  ParticleFrame pool = test::lattice_block({8, 4, 8}, kR);
  pool.velocity.clear();
  const SolidField walls({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, {}, kVoxel, kReach);
  LevelSetParams p = density_params();
  p.velocity = false;
  const SurfaceVolume s = build_surface(pool, p, contact_with(walls));
  EXPECT_LT(s.signed_distance({0.08, 0.0, 0.08}), 0.0);
}

TEST(SolidContact, CoarseVelocityHoldsAcrossTheBand) {
  // "vel" at 2 and 4 voxels: trilinear sampling within a voxel of the surface (where motion blur reads it)
  // gets the particles' velocity, not zeros from dropped nodes (a node is kept when the band reaches it
  // from either side). Towards the band's edge, as on the fine grid, the kept nodes end.
  ParticleFrame pool = test::lattice_block({12, 12, 12}, kR);
  for (auto& v : pool.velocity) v = {0.5f, -1.f, 0.25f};
  for (int f : {2, 4}) {
    LevelSetParams p = density_params();
    p.velocity_voxels = f;
    const SurfaceVolume s = build_surface(pool, p);
    for (double above : {-1.0, -0.5, 0.0, 0.5, 1.0}) {  // voxels from the top face (y = 0.24 m)
      const auto v = s.velocity({0.12, 0.24 + above * kVoxel, 0.12});
      EXPECT_NEAR(v[1], -1.0, 1e-3) << "velocity_voxels " << f << ", " << above << " voxels from the top";
    }
  }
}

TEST(SolidField, AMeshWithAHoleKeepsItsInside) {
  // A cube with one triangle missing: OpenVDB's flood fill would see its inside as outside; the
  // simulation's inside test (three ray parities) decides.
  TriMesh open = test::box_mesh(Vec3(0.3, 0.3, 0.3), Vec3(0.7, 0.7, 0.7));
  open.triangles.pop_back();
  ObstacleDesc o;
  o.mesh.mesh = std::make_shared<const TriMesh>(open);
  const SolidField f({}, {}, {o}, kVoxel, kReach);
  std::array<double, 3> n{};
  // In the band, and deep inside (the inactive values and tiles follow the band's signs).
  for (const std::array<double, 3>& p :
       {std::array<double, 3>{0.5, 0.69, 0.5}, {0.31, 0.5, 0.5}, {0.5, 0.5, 0.68}, {0.5, 0.5, 0.5}})
    EXPECT_LT(f.distance(p, &n), 0.0) << p[0] << " " << p[1] << " " << p[2];
  EXPECT_GT(f.distance({0.5, 0.71, 0.5}, &n), 0.0);
}

TEST(SolidField, DistancesAndNormalsOfTheDomainAndOfMeshes) {
  std::array<double, 3> n{};
  // The walled domain: positive inside, the normal into it from the nearest face.
  const SolidField box({0, 0, 0}, {1, 1, 1}, {}, kVoxel, kReach);
  EXPECT_NEAR(box.distance({0.5, 0.02, 0.5}, &n), 0.02, 1e-12);
  EXPECT_EQ(n, (std::array<double, 3>{0, 1, 0}));
  EXPECT_NEAR(box.distance({0.5, 0.5, 0.97}, &n), 0.03, 1e-12);
  EXPECT_EQ(n, (std::array<double, 3>{0, 0, -1}));
  EXPECT_NEAR(box.distance({0.5, -0.01, 0.5}, &n), -0.01, 1e-12);
  EXPECT_EQ(n, (std::array<double, 3>{0, 1, 0}));
  // An obstacle: positive outside the mesh, the normal out of it; within a voxel of the exact distance
  // (OpenVDB's narrow band). A container: the opposite sign.
  const Vec3 lo(0.3, 0.3, 0.3), hi(0.7, 0.7, 0.7);
  const SolidField ob({}, {}, {box_obstacle(lo, hi, ObstacleMode::kObstacle)}, kVoxel, kReach);
  EXPECT_NEAR(ob.distance({0.5, 0.71, 0.5}, &n), 0.01, 0.2 * kVoxel);
  EXPECT_NEAR(n[1], 1.0, 0.02);
  EXPECT_NEAR(ob.distance({0.5, 0.69, 0.5}, &n), -0.01, 0.2 * kVoxel);
  EXPECT_NEAR(n[1], 1.0, 0.02);
  EXPECT_NEAR(ob.distance({0.31, 0.5, 0.5}, &n), -0.01, 0.2 * kVoxel);
  EXPECT_NEAR(n[0], -1.0, 0.02);
  const SolidField vessel({}, {}, {box_obstacle(lo, hi, ObstacleMode::kContainer)}, kVoxel, kReach);
  EXPECT_NEAR(vessel.distance({0.5, 0.69, 0.5}, &n), 0.01, 0.2 * kVoxel);
  EXPECT_NEAR(n[1], -1.0, 0.02);
  // Both: the nearer solid wins.
  const SolidField both({0, 0, 0}, {1, 1, 1}, {box_obstacle(lo, hi, ObstacleMode::kObstacle)}, kVoxel,
                        kReach);
  EXPECT_NEAR(both.distance({0.5, 0.72, 0.5}, &n), 0.02, 0.2 * kVoxel);
  EXPECT_NEAR(n[1], 1.0, 0.02);
  // Beyond its reach a mesh's distance is the reach.
  EXPECT_NEAR(ob.distance({0.5, 0.75, 0.5}, &n), kReach, 1e-6);
  EXPECT_NEAR(both.distance({0.5, 0.98, 0.5}, &n), 0.02, 1e-9);
  EXPECT_EQ(n, (std::array<double, 3>{0, -1, 0}));
}

TEST(SolidContact, RejectsAContactWithoutOffsetOrDepthOrAtAnotherVoxel) {
  const SolidField walls({0, 0, 0}, {1, 1, 1}, {}, kVoxel, kReach);
  SolidContact c;
  c.solids = &walls;
  EXPECT_THROW(build_surface(test::lattice_block({2, 2, 2}, kR), density_params(), c), std::invalid_argument);
  const SolidField coarse({0, 0, 0}, {1, 1, 1}, {}, 2 * kVoxel, kReach);
  EXPECT_THROW(build_surface(test::lattice_block({2, 2, 2}, kR), density_params(), contact_with(coarse)),
               std::invalid_argument);
}

}  // namespace
}  // namespace vslsph
