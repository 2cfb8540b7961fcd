#pragma once
// Tests whose problem size makes them slow choose a smaller size in a sanitizer build (the
// asan-ubsan preset runs the whole suite, several times slower than a release build).

namespace reachcast::testing {

/// True when the test is compiled with AddressSanitizer (GCC or clang).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitizerBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif
#else
inline constexpr bool kSanitizerBuild = false;
#endif

/// `normal` in a regular build, `sanitizer` in a sanitizer build.
template <typename T>
constexpr T sanitizer_size(T normal, T sanitizer) {
  return kSanitizerBuild ? sanitizer : normal;
}

}  // namespace reachcast::testing
