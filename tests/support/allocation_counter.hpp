#pragma once
// Allocation counter for tests: with glibc and no sanitizer, malloc is interposed for the test
// executable that includes this header (include it from one source file only), so that heap use
// inside the code under test is seen.

#include <atomic>
#include <cstdlib>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#if defined(__has_feature)
#if !__has_feature(address_sanitizer) && !__has_feature(thread_sanitizer) && \
    !__has_feature(memory_sanitizer)
#define REACHCAST_COUNT_MALLOC 1
#endif
#else
#define REACHCAST_COUNT_MALLOC 1
#endif
#endif

namespace reachcast::testing {
inline std::atomic<bool> g_count_allocations{false};
inline std::atomic<long> g_allocations{0};

/// Number of heap allocations made by f() (-1 if they cannot be counted in this build).
template <typename F>
long allocations_of(F&& f) {
#if REACHCAST_COUNT_MALLOC
  g_allocations = 0;
  g_count_allocations = true;
  f();
  g_count_allocations = false;
  return g_allocations.load();
#else
  f();
  return -1;
#endif
}
}  // namespace reachcast::testing

#if REACHCAST_COUNT_MALLOC
extern "C" void* __libc_malloc(size_t size);
extern "C" void* malloc(size_t size) noexcept {
  if (reachcast::testing::g_count_allocations.load(std::memory_order_relaxed)) {
    ++reachcast::testing::g_allocations;
  }
  return __libc_malloc(size);
}
#endif
