#pragma once
/// Seeded random streams. Every stochastic call draws from its own stream derived from
/// (seed, indices), so results do not depend on the order in which threads run.

#include <cstddef>
#include <cstdint>

namespace reachcast {

/// xoshiro256** generator with a portable standard-normal draw (a 128-layer ziggurat with exact
/// tables, see random.cpp), so that a seed gives the same numbers with any standard library.
class RandomStream {
 public:
  /// Stream for (seed, a, b, c): the indices name the consumer, e.g. (seed, iteration, rollout).
  explicit RandomStream(std::uint64_t seed,
                        std::uint64_t a = 0,
                        std::uint64_t b = 0,
                        std::uint64_t c = 0);

  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Standard normal (ziggurat: about one 64-bit draw per number).
  double normal();
  /// `count` standard normals into out[0 … count − 1]: the numbers `count` calls of normal()
  /// would give, without a call per number.
  void normals(double* out, std::ptrdiff_t count);

 private:
  double open_uniform();  // in (0, 1)
  double normal_tail(bool negative);
  double normal_outside_core(int layer, double u);

  std::uint64_t s_[4];
};

}  // namespace reachcast
