#pragma once
// Shared by the fuzz harnesses: the input bytes as text, and the rule that the readers may only
// fail with InputError. Any other exception escapes to libFuzzer (a crash); a broken invariant of
// an accepted input aborts.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "reachcast/core/error.hpp"

namespace reachcast::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Aborts (a crash for libFuzzer) when an accepted input broke an invariant of the reader.
inline void require(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "invariant broken by an accepted input: %s\n", what);
  std::abort();
}

/// Runs `read` on the input; InputError is the expected refusal, with a one-line message of
/// bounded length.
template <typename Read>
void run(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    const std::string message = e.what();
    require(!message.empty(), "an empty error message");
    require(message.find('\n') == std::string::npos, "an error message of more than one line");
    require(message.size() < 1000, "an error message longer than 1000 characters");
  }
}

}  // namespace reachcast::fuzz
