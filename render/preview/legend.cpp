#include "render/preview/legend.h"

#include <fmt/format.h>
#include <stb_easy_font.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace vslsph::render {

void fill_rect(Image8* img, int x0, int y0, int x1, int y1, const Rgb8& color, float opacity) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, img->width), y1 = std::min(y1, img->height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = img->px(x, y);
      for (int c = 0; c < 3; ++c) p[c] = std::uint8_t(std::lround((1 - opacity) * p[c] + opacity * color[c]));
    }
}

void draw_text(Image8* img, int x, int y, const std::string& text, int scale, const Rgb8& color) {
  // stb_easy_font emits quads of 4 vertices (x, y, z, rgba) = 16 bytes each.
  std::vector<char> buffer(std::max<std::size_t>(1024, text.size() * 300));
  const int quads = stb_easy_font_print(0, 0, const_cast<char*>(text.c_str()), nullptr, buffer.data(),
                                        int(buffer.size()));
  for (int q = 0; q < quads; ++q) {
    const float* v = reinterpret_cast<const float*>(buffer.data() + q * 64);
    const float qx0 = std::min(v[0], v[8]), qx1 = std::max(v[0], v[8]);
    const float qy0 = std::min(v[1], v[9]), qy1 = std::max(v[1], v[9]);
    fill_rect(img, x + int(qx0 * scale), y + int(qy0 * scale), x + int(qx1 * scale), y + int(qy1 * scale), color, 1);
  }
}

int text_width(const std::string& text, int scale) {
  return stb_easy_font_width(const_cast<char*>(text.c_str())) * scale;
}

std::string legend_number(double v) {
  if (v == 0) return "0";
  const double a = std::fabs(v);
  if (a >= 1e-3 && a < 1e5) return fmt::format("{:.4g}", v);
  return fmt::format("{:.3e}", v);
}

void draw_legend(Image8* img, ColorMapKind map, const std::string& title, double low, double high,
                 const std::string& caption) {
  const int scale = img->width >= 960 ? 2 : 1;
  const int pad = 6 * scale, bar_w = std::min(img->width / 3, 128 * scale), bar_h = 8 * scale;
  const int line = 9 * scale;
  const std::string lo = legend_number(low), hi = legend_number(high);
  const int panel_w = std::max({bar_w, text_width(title, scale), text_width(caption, scale)}) + 2 * pad;
  const int panel_h = pad + line + bar_h + 3 * scale + line + (caption.empty() ? 0 : line) + pad;
  const int x0 = img->width - panel_w - pad, y0 = pad;
  fill_rect(img, x0, y0, x0 + panel_w, y0 + panel_h, {255, 255, 255}, 0.85f);
  const Rgb8 ink = {20, 20, 20};
  int y = y0 + pad;
  draw_text(img, x0 + pad, y, title, scale, ink);
  y += line;
  for (int i = 0; i < bar_w; ++i) {
    const Rgb8 c = color_map(map, float(i) / float(bar_w - 1));
    fill_rect(img, x0 + pad + i, y, x0 + pad + i + 1, y + bar_h, c, 1);
  }
  y += bar_h + 3 * scale;
  draw_text(img, x0 + pad, y, lo, scale, ink);
  draw_text(img, x0 + pad + bar_w - text_width(hi, scale), y, hi, scale, ink);
  y += line;
  if (!caption.empty()) draw_text(img, x0 + pad, y, caption, scale, ink);
}

Image8 downsample(const Image8& in, int f) {
  if (f <= 1) return in;
  std::array<float, 256> to_linear;
  for (int i = 0; i < 256; ++i) to_linear[i] = srgb_decode(float(i) / 255.0f);
  Image8 out;
  out.width = in.width / f;
  out.height = in.height / f;
  out.rgb.resize(3 * std::size_t(out.width) * out.height);
  const float inv = 1.0f / float(f * f);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        float sum = 0;
        for (int j = 0; j < f; ++j)
          for (int i = 0; i < f; ++i) sum += to_linear[in.px(x * f + i, y * f + j)[c]];
        out.px(x, y)[c] = std::uint8_t(std::lround(255.0f * srgb_encode(sum * inv)));
      }
  return out;
}

}  // namespace vslsph::render
