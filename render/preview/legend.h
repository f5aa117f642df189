#pragma once
// 2D overlays drawn on the CPU into an 8-bit image after the OpenGL pass:
// text (stb_easy_font's vector font, scaled), the colour-bar legend with its
// title and value range, and box-filter downsampling of supersampled frames.

#include <string>

#include "render/image.h"
#include "render/preview/colormap.h"

namespace vslsph::render {

/// Draws `text` with its top-left corner at (x, y) pixels; `scale` multiplies
/// stb_easy_font's ~7 pixel glyph height.
void draw_text(Image8* image, int x, int y, const std::string& text, int scale, const Rgb8& color);
/// Width in pixels of `text` at `scale`.
int text_width(const std::string& text, int scale);
/// Fills a rectangle, blending with `opacity` in [0, 1].
void fill_rect(Image8* image, int x0, int y0, int x1, int y1, const Rgb8& color, float opacity);

/// A legend panel in the top-right corner: title (e.g. "h [m]"), a colour bar
/// from the map's t = 0 (left) to t = 1 (right) with `low` and `high` printed
/// under its ends, and an optional line of `caption` text (e.g. the time).
void draw_legend(Image8* image, ColorMapKind map, const std::string& title, double low, double high,
                 const std::string& caption);

/// Averages factor x factor blocks in linear light (sRGB decoded, re-encoded).
Image8 downsample(const Image8& image, int factor);

/// Formats a legend value with 4 significant digits ("0.02", "1003", "1.2e-05").
std::string legend_number(double value);

}  // namespace vslsph::render
