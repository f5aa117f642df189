// surface/colour_field.h: the block-by-block colour field equals the direct
// sum, and sorting the blocks into interior / exterior / surface changes no
// zero crossing of the density level set (checked on a splash-like frame:
// a block of fluid, a tilted one-particle sheet, a filament and loose
// particles, with h varying from 1 to 1.5 h0 as VSLSPH grows it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "surface/colour_field.h"
#include "surface/level_set.h"
#include "surface_test_util.h"

namespace vslsph {
namespace {

ParticleFrame splash_frame(float r) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> grow(1.f, 1.5f), jitter(-0.2f, 0.2f), where(0.f, 0.6f);
  const float h0 = 4 * r;
  ParticleFrame f = test::lattice_block({10, 6, 10}, r);
  // A one-particle sheet tilted about z, above the block.
  for (int i = 0; i < 14; ++i)
    for (int k = 0; k < 10; ++k) {
      const float s = 2 * r * i;
      test::add_particle(&f, {0.02f + 0.8f * s, 0.2f + 0.6f * s, (2 * k + 1) * r}, r, h0, h0);
    }
  // A filament and loose particles with grown h.
  for (int i = 0; i < 12; ++i) {
    const float h = h0 * grow(rng);
    test::add_particle(&f, {0.3f + 2.2f * r * i, 0.05f + jitter(rng) * r, 0.3f}, r, h, h0);
  }
  for (int i = 0; i < 40; ++i) {
    const float h = h0 * grow(rng);
    test::add_particle(&f, {where(rng), 0.25f + where(rng) * 0.5f, where(rng)}, r, h, h0);
  }
  return f;
}

TEST(ColourField, BlocksEqualTheDirectSum) {
  const float r = 0.01f;
  const double dx = 0.5 * r;
  const ParticleFrame f = splash_frame(r);
  const ColourField field(f, dx);
  ASSERT_FALSE(field.blocks().empty());
  std::vector<float> c(512), cv(3 * 512);
  double worst = 0;
  int checked = 0;
  for (std::size_t b = 0; b < field.blocks().size(); b += 7) {
    const auto& o = field.blocks()[b];
    field.evaluate(o, c.data(), cv.data());
    for (int n = 0; n < 512; n += 37) {
      const int i = o[0] + (n >> 6), j = o[1] + ((n >> 3) & 7), k = o[2] + (n & 7);
      worst = std::max(worst, std::abs(double(c[n]) - field.value({i * dx, j * dx, k * dx})));
      ++checked;
    }
  }
  std::printf("  %d voxels checked, largest difference %.2e\n", checked, worst);
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst, 1e-5);
}

TEST(ColourField, BlockSortingKeepsEveryZeroCrossing) {
  const float r = 0.01f;
  const double dx = 0.5 * r;
  const ParticleFrame f = splash_frame(r);
  LevelSetParams p;
  p.method = LevelSetParams::Method::kDensity;
  p.voxel_size_m = dx;
  p.velocity = false;
  LevelSetParams every = p;
  every.density_margin = 1;  // no block is interior or exterior: C everywhere the supports reach
  const SurfaceVolume banded = build_surface(f, p), full = build_surface(f, every);
  EXPECT_GT(banded.stats().interior_blocks, 0u);
  EXPECT_EQ(full.stats().interior_blocks, 0u);
  EXPECT_LT(banded.stats().surface_blocks, full.stats().surface_blocks);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.05, 0.65);
  int near = 0, sign_mismatch = 0;
  double worst = 0;
  for (int n = 0; n < 200000; ++n) {
    const std::array<double, 3> x = {u(rng), u(rng), u(rng)};
    const double a = banded.signed_distance(x), b = full.signed_distance(x);
    if (std::abs(b) < dx) {
      ++near;
      worst = std::max(worst, std::abs(a - b));
    }
    if (std::abs(b) > 0.1 * dx && (a < 0) != (b < 0)) ++sign_mismatch;
  }
  std::printf("  blocks: %zu surface + %zu interior against %zu; %d samples within a voxel of the surface, "
              "largest difference %.4f voxel; %d sign mismatches\n",
              banded.stats().surface_blocks, banded.stats().interior_blocks, full.stats().surface_blocks, near,
              worst / dx, sign_mismatch);
  EXPECT_GT(near, 1000);
  EXPECT_LT(worst, 0.02 * dx);
  EXPECT_EQ(sign_mismatch, 0);
}

}  // namespace
}  // namespace vslsph
