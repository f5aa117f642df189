// gaussian_blur (surface/vdb_blur.h) against OpenVDB's Filter::gaussian, which
// it replaces in the density method: the same values bit for bit, active and
// inactive, on a band with tiles inside, leaves with no neighbour beside them
// and half widths from 1 voxel to past a leaf (the fallback).
#include <gtest/gtest.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Filter.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <cstdint>
#include <cstring>
#include <random>

#include "surface/vdb_blur.h"

namespace vslsph {
namespace {

// Two spheres' level sets (interior tiles, a band 3 voxels wide), every active
// value perturbed so that no two taps agree by symmetry.
openvdb::FloatGrid::Ptr bumpy_band() {
  openvdb::initialize();
  auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(1.0f, openvdb::Vec3f(0.1f, 0.2f, 0.3f), 0.05f, 3.f);
  auto other = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(0.4f, openvdb::Vec3f(1.9f, 0.2f, 0.3f), 0.05f, 3.f);
  grid->tree().merge(other->tree());
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-0.02f, 0.02f);
  for (auto it = grid->beginValueOn(); it; ++it) it.setValue(*it + noise(rng));
  return grid;
}

std::uint32_t bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Counts the voxels of a's leaves whose value or state differ from b's (same topology).
std::size_t differences(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b) {
  std::size_t n = 0;
  auto acc = b.getConstAccessor();
  for (auto leaf = a.tree().cbeginLeaf(); leaf; ++leaf)
    for (auto it = leaf->cbeginValueAll(); it; ++it) {
      const openvdb::Coord ijk = it.getCoord();
      n += bits(*it) != bits(acc.getValue(ijk)) || it.isValueOn() != acc.isValueOn(ijk);
    }
  return n;
}

TEST(GaussianBlur, EqualsOpenVdbsFilterBitForBit) {
  for (int w : {1, 2, 3, 8, 9}) {
    for (int iterations : {1, 2}) {
      const auto source = bumpy_band();
      auto ours = source->deepCopy(), reference = source->deepCopy();
      gaussian_blur(*ours, w, iterations);
      openvdb::tools::Filter<openvdb::FloatGrid>(*reference).gaussian(w, iterations);
      ASSERT_EQ(ours->tree().leafCount(), reference->tree().leafCount());
      EXPECT_EQ(differences(*ours, *reference), 0u) << "w " << w << ", iterations " << iterations;
      EXPECT_GT(differences(*ours, *source), 1000u) << "the blur changed nothing (w " << w << ")";
    }
  }
}

}  // namespace
}  // namespace vslsph
