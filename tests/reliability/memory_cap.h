#pragma once
// The memory cap of the hostile-input corpus tests (issue 16): an allocation
// sized from an absurd input fails inside the test instead of swapping the
// shared machine.
#include <sys/resource.h>

#include <string>

#if defined(__SANITIZE_ADDRESS__)
#define VSLSPH_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VSLSPH_TEST_ASAN 1
#endif
#endif

namespace vslsph::test {

/// Caps this process's address space at `bytes` (RLIMIT_AS) and returns ""
/// or why it could not. Under AddressSanitizer no cap is set: ASan reserves
/// terabytes of address space for its shadow and allocator at start-up, so any
/// RLIMIT_AS would fail every later mmap and abort ASan itself. There the cap
/// is ASan's own `max_allocation_size_mb` (the sanitizer run's ASAN_OPTIONS,
/// docs/reliability.md): a larger request is reported by ASan and fails the test.
inline std::string cap_address_space(rlim_t bytes) {
#ifdef VSLSPH_TEST_ASAN
  (void)bytes;
  return "";
#else
  const rlimit limit{bytes, bytes};
  return ::setrlimit(RLIMIT_AS, &limit) == 0 ? std::string() : std::string("setrlimit(RLIMIT_AS) failed");
#endif
}

}  // namespace vslsph::test
