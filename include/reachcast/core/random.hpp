#pragma once
/// Seeded random streams. Every stochastic call draws from its own stream derived from
/// (seed, indices), so results do not depend on the order in which threads run.

#include <cstdint>

namespace reachcast {

/// xoshiro256** generator with a portable standard-normal draw (Box–Muller), so that a seed gives
/// the same numbers with any standard library.
class RandomStream {
 public:
  /// Stream for (seed, a, b, c): the indices name the consumer, e.g. (seed, iteration, rollout).
  explicit RandomStream(std::uint64_t seed, std::uint64_t a = 0, std::uint64_t b = 0,
                        std::uint64_t c = 0);

  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Standard normal.
  double normal();

 private:
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace reachcast
