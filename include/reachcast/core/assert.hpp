#pragma once
/// Internal invariants: REACHCAST_ASSERT(condition, message) aborts with the file, line, condition
/// and message when the condition fails. It is a bug in reachcast or in a caller of an internal
/// interface, never bad input (that throws InputError). Checked in builds without NDEBUG (Debug,
/// the sanitizer suite) or with REACHCAST_ENABLE_ASSERTIONS; compiled out otherwise, so hot loops
/// pay nothing in release.

#include <cstdio>
#include <cstdlib>

namespace reachcast::detail {

[[noreturn]] inline void assertion_failed(const char* condition,
                                          const char* message,
                                          const char* file,
                                          int line) {
  std::fprintf(stderr, "reachcast: internal error at %s:%d: %s (%s)\n", file, line, message,
               condition);
  std::abort();
}

}  // namespace reachcast::detail

#if !defined(NDEBUG) || defined(REACHCAST_ENABLE_ASSERTIONS)
#define REACHCAST_ASSERTIONS_ENABLED 1
#define REACHCAST_ASSERT(condition, message) \
  ((condition) ? void(0)                     \
               : ::reachcast::detail::assertion_failed(#condition, message, __FILE__, __LINE__))
#else
#define REACHCAST_ASSERTIONS_ENABLED 0
// sizeof: the condition is compiled (its names count as used) but never evaluated.
#define REACHCAST_ASSERT(condition, message) ((void)sizeof((condition) ? 1 : 0))
#endif
