#include "model/detail/fast_sincos.hpp"

#include <cmath>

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

}  // namespace
}  // namespace reachcast
