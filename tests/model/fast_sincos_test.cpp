#include "model/detail/fast_sincos.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "reachcast/core/random.hpp"

namespace reachcast {
namespace {

TEST(FastSincos, AgreesWithLibmOverWideRange) {
  constexpr double kTol = 5e-16;
  RandomStream rng(11);
  double worst = 0;
  for (int i = 0; i < 1000000; ++i) {
    const double scale = i % 3 == 0 ? 4.0 : (i % 3 == 1 ? 40.0 : 4000.0);
    const double x = scale * (2 * rng.uniform() - 1);
    double s, c;
    detail::fast_sincos(x, &s, &c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  }
  EXPECT_LT(worst, kTol);
  // Octant boundaries and exact values.
  for (double x : {0.0, M_PI / 4, M_PI / 2, M_PI, -M_PI, 3 * M_PI / 2, -M_PI / 2}) {
    double s, c;
    detail::fast_sincos(x, &s, &c);
    EXPECT_NEAR(s, std::sin(x), kTol);
    EXPECT_NEAR(c, std::cos(x), kTol);
  }
}

// The branch-free lane version must give the scalar version's bits in every quadrant.
TEST(FastSincos, LanesEqualScalarBitForBit) {
  RandomStream rng(12);
  constexpr int kLanes = 8;
  for (int i = 0; i < 20000; ++i) {
    double x[kLanes], s[kLanes], c[kLanes];
    for (int b = 0; b < kLanes; ++b) {
      x[b] = (i % 2 == 0 ? 10.0 : 1000.0) * (2 * rng.uniform() - 1);
    }
    if (i == 0) {
      const double special[kLanes] = {0.0, -0.0, M_PI / 4, M_PI / 2, -M_PI / 2, M_PI, -M_PI, 7.0};
      for (int b = 0; b < kLanes; ++b) x[b] = special[b];
    }
    detail::fast_sincos_lanes<kLanes>(x, s, c);
    for (int b = 0; b < kLanes; ++b) {
      double s1, c1;
      detail::fast_sincos(x[b], &s1, &c1);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(s[b]), std::bit_cast<std::uint64_t>(s1)) << x[b];
      ASSERT_EQ(std::bit_cast<std::uint64_t>(c[b]), std::bit_cast<std::uint64_t>(c1)) << x[b];
    }
  }
}

}  // namespace
}  // namespace reachcast
