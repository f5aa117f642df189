// libFuzzer target: any bytes as an obstacle mesh file, through our wrapper
// load_mesh (our PLY reader; assimp for the rest). The first byte picks the
// file's extension (obj, stl, ply, off), which decides assimp's reader.
// Contract: an InputError naming the scene file and field, or a valid mesh.
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "sim/json_reader.h"
#include "sim/mesh/mesh_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExtensions[] = {".obj", ".stl", ".ply", ".off"};
  const std::string path = vslsph::fuzz::scratch_file(data + 1, size - 1, kExtensions[data[0] % 4]);
  try {
    const vslsph::TriMesh m = vslsph::load_mesh(path, "fuzz.json", "obstacles[0].mesh");
    for (const auto& v : m.vertices)
      if (!v.allFinite()) vslsph::fuzz::unexpected("a non-finite vertex was accepted");
    for (const auto& t : m.triangles)
      for (vslsph::Index i : t)
        if (i >= m.vertex_count()) vslsph::fuzz::unexpected("an out-of-range index was accepted");
  } catch (const vslsph::InputError& e) {
    if (e.file() != "fuzz.json" || e.field() != "obstacles[0].mesh") vslsph::fuzz::unexpected(e.what());
  } catch (const std::exception& e) {
    vslsph::fuzz::unexpected(e.what());
  }
  return 0;
}
