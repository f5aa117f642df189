// libFuzzer target: any bytes as a scene file, through what `vslsph check`
// runs (parse_scene + summarize_scene) and the surface stage's section.
// Contract: an InputError naming the file, or a scene; nothing else.
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "sim/json_reader.h"
#include "sim/scene.h"
#include "sim/simulation.h"
#include "surface/surface_params.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const vslsph::Scene scene = vslsph::parse_scene(text, "fuzz.json");
    vslsph::summarize_scene(scene);
    vslsph::parse_surface_params(scene);
  } catch (const vslsph::InputError& e) {
    if (e.file() != "fuzz.json") vslsph::fuzz::unexpected(e.what());
  } catch (const std::exception& e) {
    vslsph::fuzz::unexpected(e.what());
  }
  return 0;
}
