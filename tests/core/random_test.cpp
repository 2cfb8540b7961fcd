#include "reachcast/core/random.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "reachcast/core/parallel.hpp"

namespace reachcast {
namespace {

TEST(RandomStream, SameIndicesGiveSameNumbersAndDifferentIndicesDiffer) {
  RandomStream a(42, 3, 7), b(42, 3, 7), c(42, 7, 3), d(43, 3, 7);
  bool differ_c = false, differ_d = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differ_c |= x != c.normal();
    differ_d |= x != d.normal();
  }
  EXPECT_TRUE(differ_c);
  EXPECT_TRUE(differ_d);
}

TEST(RandomStream, NormalHasUnitMomentsAndUniformIsInRange) {
  constexpr int kSamples = 200000;
  RandomStream r(1);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double x = r.normal();
    sum += x;
    sum2 += x * x;
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
  // Standard errors: 1/sqrt(n) ≈ 0.0022 for the mean, sqrt(2/n) ≈ 0.0032 for the variance.
  EXPECT_NEAR(sum / kSamples, 0.0, 0.01);
  EXPECT_NEAR(sum2 / kSamples, 1.0, 0.015);
}

TEST(ParallelFor, VisitsEveryItemOnceAndRethrows) {
  std::vector<int> visits(1000, 0);
  parallel_for(1000, 2, [&](int i, int worker) {
    EXPECT_GE(worker, 0);
    EXPECT_LT(worker, 2);
    ++visits[i];
  });
  for (int v : visits) EXPECT_EQ(v, 1);
  EXPECT_THROW(parallel_for(10, 2, [](int i, int) { if (i == 5) throw std::runtime_error("x"); }),
               std::runtime_error);
}

}  // namespace
}  // namespace reachcast
