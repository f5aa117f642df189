#include "render/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "sim/io/atomic_file.h"

namespace vslsph::render {

double Image::mean() const {
  double sum = 0;
  for (const Rgb& p : pixels) sum += double(p[0]) + p[1] + p[2];
  return pixels.empty() ? 0 : sum / (3.0 * pixels.size());
}

float srgb_encode(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

float srgb_decode(float e) {
  e = std::clamp(e, 0.0f, 1.0f);
  return e <= 0.04045f ? e / 12.92f : std::pow((e + 0.055f) / 1.055f, 2.4f);
}

float tone_curve(float x, ToneMap curve) {
  x = std::max(x, 0.0f);
  switch (curve) {
    case ToneMap::kReinhard: return x / (1 + x);
    case ToneMap::kAces: {
      const float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
      return std::clamp((x * (a * x + b)) / (x * (c * x + d) + e), 0.0f, 1.0f);
    }
    case ToneMap::kClamp:
    default: return std::min(x, 1.0f);
  }
}

Image8 tone_map(const Image& image, float exposure, ToneMap curve) {
  Image8 out;
  out.width = image.width;
  out.height = image.height;
  out.rgb.resize(3 * image.pixels.size());
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const float v = srgb_encode(tone_curve(exposure * image.pixels[i][c], curve));
      out.rgb[3 * i + c] = std::uint8_t(std::lround(v * 255.0f));
    }
  return out;
}

namespace {
void append_bytes(void* context, void* data, int size) {
  auto* buffer = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  buffer->insert(buffer->end(), bytes, bytes + size);
}
}  // namespace

void write_png(const std::string& path, const Image8& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != 3u * image.width * image.height)
    throw std::runtime_error(path + ": cannot write an empty or inconsistent image");
  std::vector<unsigned char> encoded;
  if (!stbi_write_png_to_func(append_bytes, &encoded, image.width, image.height, 3, image.rgb.data(),
                              3 * image.width))
    throw std::runtime_error(path + ": PNG encoding failed");
  write_file_atomically(path, [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(encoded.data()), std::streamsize(encoded.size()));
  });
}

Image8 read_png(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (!data) throw std::runtime_error(path + ": cannot read image (" + std::string(stbi_failure_reason()) + ")");
  Image8 out;
  out.width = w;
  out.height = h;
  out.rgb.assign(data, data + 3 * std::size_t(w) * h);
  stbi_image_free(data);
  return out;
}

}  // namespace vslsph::render
