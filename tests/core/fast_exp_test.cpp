// The branch-free exponential against std::exp (glibc, correctly rounded in nearly all cases),
// in units in the last place.

#include "core/detail/fast_exp.hpp"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "reachcast/core/random.hpp"

namespace reachcast {
namespace {

// Distance in representable doubles between two positive finite values.
std::int64_t ulps(double a, double b) {
  const auto ia = std::bit_cast<std::int64_t>(a), ib = std::bit_cast<std::int64_t>(b);
  return ia > ib ? ia - ib : ib - ia;
}

TEST(FastExp, WithinOneUlpOfStdExpOnItsDomain) {
  RandomStream rng(11);
  int exact = 0;
  constexpr int kTrials = 400000;
  for (int t = 0; t < kTrials; ++t) {
    // Both the whole domain and the range the distance map uses (x in (−9, 0]).
    const double x = t % 2 == 0 ? -708.0 * rng.uniform() : -9.0 * rng.uniform();
    const double want = std::exp(x), got = detail::exp_nonpositive(x);
    const std::int64_t e = ulps(got, want);
    exact += e == 0;
    ASSERT_LE(e, 1) << "x = " << x;
  }
  // Most values are the correctly rounded ones: an accuracy, not only a bound.
  EXPECT_GT(exact, 8 * kTrials / 10);
}

TEST(FastExp, EndsAndReductionBoundaries) {
  EXPECT_EQ(detail::exp_nonpositive(0.0), 1.0);
  EXPECT_EQ(detail::exp_nonpositive(-0.0), 1.0);
  // Around multiples of ln 2 / 2, where the reduction switches n.
  for (int m = 1; m < 2000; ++m) {
    const double x = -0.5 * m * std::log(2.0);
    for (const double dx : {-1e-12, 0.0, 1e-12}) {
      if (x + dx > 0.0) continue;
      EXPECT_LE(ulps(detail::exp_nonpositive(x + dx), std::exp(x + dx)), 1) << x + dx;
    }
  }
  EXPECT_LE(ulps(detail::exp_nonpositive(-708.0), std::exp(-708.0)), 1);
}

}  // namespace
}  // namespace reachcast
