// libFuzzer target: any bytes as a particle frame (.vdb), read by
// read_particle_frame_vdb as the surface and preview stages do.
// Contract: std::runtime_error naming the file, or a frame.
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "sim/io/particle_frame.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vslsph::fuzz::scratch_file(data, size, ".vdb");
  try {
    vslsph::read_particle_frame_vdb(path);
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).find(path) == std::string::npos) vslsph::fuzz::unexpected(e.what());
  } catch (const std::exception& e) {
    vslsph::fuzz::unexpected(e.what());
  }
  return 0;
}
