// libFuzzer target: any bytes as a particle frame (.vdb), read by
// read_particle_frame_vdb as the surface and preview stages do.
// Contract: std::runtime_error naming the file, or a frame.
#include <cstdint>
#include <cstdlib>
#include <new>
#include <string>

#include "fuzz/fuzz_util.h"
#include "sim/io/particle_frame.h"

// A corrupt block size makes OpenVDB ask operator new for petabytes. ASan's
// operator new then aborts (it cannot throw std::bad_alloc), which ended every
// run of this target at once (docs/reliability.md). Here, for this binary only,
// the plain, array and nothrow forms of operator new are malloc, which returns
// null for an impossible size under allocator_may_return_null=1 (set below, and
// by the ctest), and a null becomes std::bad_alloc as without ASan: the reader's
// own handling of it is what is fuzzed. ASan still catches overflows and uses
// after free in these blocks, not new/delete mismatches. (The aligned forms
// stay ASan's, paired with each other: nothing here allocates aligned.)
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }
void* operator new(std::size_t size) {
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return std::malloc(size ? size : 1); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return std::malloc(size ? size : 1); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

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
