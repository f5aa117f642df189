#pragma once
// Images of the render and preview stages: linear-light float RGB (what the
// integrator produces), tone mapping to display values, sRGB encoding, and
// 8-bit RGB PNG files written atomically through stb_image_write.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace vslsph::render {

/// Linear RGB (radiance in W/(m^2 sr) per channel, or reflectance): no gamma.
using Rgb = Eigen::Array3f;

/// A linear-light RGB image, row 0 at the top.
struct Image {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;  ///< width * height, row-major

  Image() = default;
  Image(int w, int h, Rgb fill = Rgb::Zero()) : width(w), height(h), pixels(std::size_t(w) * h, fill) {}
  Rgb& at(int x, int y) { return pixels[std::size_t(y) * width + x]; }
  const Rgb& at(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
  /// Mean over all pixels and channels.
  double mean() const;
};

/// 8-bit sRGB RGB pixels, row 0 at the top (the PNG layout).
struct Image8 {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 * width * height
  std::uint8_t* px(int x, int y) { return &rgb[3 * (std::size_t(y) * width + x)]; }
  const std::uint8_t* px(int x, int y) const { return &rgb[3 * (std::size_t(y) * width + x)]; }
};

enum class ToneMap {
  kClamp,     ///< exposure, then clip to [0, 1]
  kReinhard,  ///< x / (1 + x) per channel after exposure (Reinhard et al. 2002, eq. 3)
  kAces,      ///< Narkowicz 2015 fit of the ACES filmic curve, after exposure
};

/// The sRGB opto-electronic transfer function (IEC 61966-2-1): linear [0,1] -> encoded [0,1].
float srgb_encode(float linear);
/// Its inverse: encoded [0,1] -> linear [0,1].
float srgb_decode(float encoded);
/// Applies exposure (a factor on radiance), the tone curve, sRGB, and rounds to 8 bits.
Image8 tone_map(const Image& image, float exposure, ToneMap curve);
/// Tone curve alone on one linear value already scaled by exposure.
float tone_curve(float x, ToneMap curve);

/// Writes an RGB PNG atomically (temporary name, then rename). Throws
/// std::runtime_error naming the file.
void write_png(const std::string& path, const Image8& image);
/// Reads a PNG as 8-bit RGB (for tests and video checks). Throws std::runtime_error naming the file.
Image8 read_png(const std::string& path);

}  // namespace vslsph::render
