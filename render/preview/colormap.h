#pragma once
// Perceptual colour maps for the particle previews: viridis (van der Walt &
// Smith 2015, matplotlib's default), sampled at 33 points and interpolated
// linearly in display (sRGB) space. Values are display colours, not linear.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vslsph::render {

using Rgb8 = std::array<std::uint8_t, 3>;

enum class ColorMapKind { kViridis, kMagma };

/// Parses "viridis" or "magma"; throws std::invalid_argument otherwise.
ColorMapKind color_map_from_name(const std::string& name);
std::vector<std::string> color_map_names();

/// The colour for t in [0, 1] (clamped): t = 0 the map's dark end, t = 1 its bright end.
Rgb8 color_map(ColorMapKind kind, float t);

}  // namespace vslsph::render
