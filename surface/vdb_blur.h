#pragma once
// The density method's blur of a distance band (surface/level_set_vdb.cpp),
// apart so that a test can hold it against OpenVDB's own filter. OpenVDB's
// types: include it only from files that include OpenVDB already.

#include <openvdb/openvdb.h>

namespace vslsph {

/// openvdb::tools::Filter<FloatGrid>(grid).gaussian(w, iterations), the same
/// values bit for bit: per iteration four rounds of box passes along x, z and
/// y; each active voxel becomes the mean of the 2w + 1 values around it along
/// the axis (summed in order, times 1 / (2w + 1)); inactive voxels, tiles and
/// the background keep their values. OpenVDB reads every tap through an
/// accessor (a quarter of the surface stage's time at w = 2); this reads each
/// line of a leaf once, with its w-voxel halo from the two leaves beside it.
/// w > 8 (a halo past the next leaf) falls back to OpenVDB's filter.
void gaussian_blur(openvdb::FloatGrid& grid, int w, int iterations);

}  // namespace vslsph
