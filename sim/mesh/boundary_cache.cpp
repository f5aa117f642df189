#include "sim/mesh/boundary_cache.h"

#include <fmt/format.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "sim/io/atomic_file.h"
#include "sim/mesh/surface_sampling.h"

namespace vslsph {
namespace {

// Bump when the sampler's output changes, so that old cache files are not reused.
constexpr int kSamplerVersion = 1;
constexpr char kMagic[8] = {'V', 'S', 'B', 'N', 'D', 'R', 'Y', '1'};

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

std::string boundary_cache_dir() {
  if (const char* env = std::getenv("VSLSPH_CACHE_DIR")) return env;
  return (std::filesystem::path("out") / "cache").string();
}

std::vector<Vec3> obstacle_boundary_samples(const MeshRef& mesh, Real spacing, const std::string& cache_dir,
                                            bool* from_cache) {
  if (from_cache) *from_cache = false;
  SurfaceSamplingOptions opt;
  opt.spacing = spacing;
  const std::string key_text = fmt::format("v{} {} spacing {:.17g} angle {:.17g} r {:.17g} relax {}", kSamplerVersion,
                                           mesh_ref_key(mesh), spacing, opt.feature_angle_deg,
                                           opt.min_distance_factor, opt.relax_iterations);
  const std::uint64_t key = fnv1a(key_text);
  const std::string path =
      cache_dir.empty() ? "" : (std::filesystem::path(cache_dir) / fmt::format("boundary_{:016x}.bin", key)).string();
  if (!path.empty()) {
    std::ifstream in(path, std::ios::binary);
    char magic[8];
    std::uint64_t stored_key = 0, n = 0;
    if (in.read(magic, 8) && std::memcmp(magic, kMagic, 8) == 0 &&
        in.read(reinterpret_cast<char*>(&stored_key), 8) && stored_key == key &&
        in.read(reinterpret_cast<char*>(&n), 8) && n < (std::uint64_t(1) << 32)) {
      std::vector<Vec3> pts(n);
      if (in.read(reinterpret_cast<char*>(pts.data()), std::streamsize(n * sizeof(Vec3)))) {
        if (from_cache) *from_cache = true;
        return pts;
      }
    }
  }
  std::vector<Vec3> pts = sample_surface(*mesh.mesh, opt).points;
  if (!path.empty()) {
    try {
      write_file_atomically(path, [&](std::ostream& out) {
        out.write(kMagic, 8);
        out.write(reinterpret_cast<const char*>(&key), 8);
        const std::uint64_t n = pts.size();
        out.write(reinterpret_cast<const char*>(&n), 8);
        out.write(reinterpret_cast<const char*>(pts.data()), std::streamsize(n * sizeof(Vec3)));
      });
    } catch (const std::runtime_error&) {
      // A read-only working directory only costs resampling next time.
    }
  }
  return pts;
}

}  // namespace vslsph
