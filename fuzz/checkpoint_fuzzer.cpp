// libFuzzer target: any bytes as a checkpoint of fuzz_util.h's scene, read by
// Simulation<2>::load_checkpoint into a fresh simulation (as `simulate`
// resumes). Contract: std::runtime_error, or a state that passed every check.
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>

#include "fuzz/fuzz_util.h"
#include "sim/scene.h"
#include "sim/simulation.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const vslsph::Scene scene = vslsph::parse_scene(vslsph::fuzz::kCheckpointScene, "ckpt.json");
  // A refused checkpoint leaves the simulation as it was (Checkpoint.* tests
  // that), so one seeded simulation serves until a file is accepted.
  static auto sim = std::make_unique<vslsph::Simulation<2>>(scene);
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    sim->load_checkpoint(in);
    sim = std::make_unique<vslsph::Simulation<2>>(scene);
  } catch (const std::runtime_error&) {
  } catch (const std::exception& e) {
    vslsph::fuzz::unexpected(e.what());
  }
  return 0;
}
