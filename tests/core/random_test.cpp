#include "reachcast/core/random.hpp"

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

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

// The ziggurat's higher moments, its tails and its distribution function against Φ.
TEST(RandomStream, NormalMatchesTheStandardNormalDistribution) {
  constexpr int kSamples = 1000000;
  RandomStream r(7, 1, 2);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  int beyond2 = 0, beyond3 = 0, beyond_r = 0;
  constexpr int kBins = 40;  // equiprobable-free histogram on [−4, 4] against Φ
  std::vector<int> histogram(kBins, 0);
  for (int i = 0; i < kSamples; ++i) {
    const double x = r.normal();
    ASSERT_TRUE(std::isfinite(x));
    const double x2 = x * x;
    m1 += x, m2 += x2, m3 += x2 * x, m4 += x2 * x2;
    beyond2 += std::abs(x) > 2.0;
    beyond3 += std::abs(x) > 3.0;
    beyond_r += std::abs(x) > 3.442619855899;  // the ziggurat's tail
    if (std::abs(x) < 4.0) ++histogram[int((x + 4.0) / 8.0 * kBins)];
  }
  const double n = kSamples;
  EXPECT_NEAR(m1 / n, 0.0, 0.005);             // SE 0.001
  EXPECT_NEAR(m2 / n, 1.0, 0.007);             // SE 0.0014
  EXPECT_NEAR(m3 / n, 0.0, 0.015);             // SE 0.0039
  EXPECT_NEAR(m4 / n, 3.0, 0.05);              // SE 0.0098
  EXPECT_NEAR(beyond2 / n, 0.0455, 0.0012);    // 2·Φ(−2), SE 0.0002
  EXPECT_NEAR(beyond3 / n, 0.0027, 0.0003);    // SE 0.00005
  EXPECT_NEAR(beyond_r / n, 5.76e-4, 1.2e-4);  // SE 0.000024
  // Pearson's χ² over the bins (39 degrees of freedom: mean 39, sd 8.8).
  auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  double chi2 = 0;
  for (int b = 0; b < kBins; ++b) {
    const double lo = -4.0 + 8.0 * b / kBins, hi = lo + 8.0 / kBins;
    const double expected = n * (phi(hi) - phi(lo));
    chi2 += (histogram[b] - expected) * (histogram[b] - expected) / expected;
  }
  EXPECT_LT(chi2, 39 + 6 * 8.8);
}

// The stream is defined by integer arithmetic and exact tables (exp/log only decide the rare
// wedge and tail draws): these values are the same on every platform.
TEST(RandomStream, NormalIsReproducible) {
  RandomStream r(2024, 3);
  EXPECT_EQ(r.normal(), 0x1.5fb7625b69be3p-1);
  EXPECT_EQ(r.normal(), -0x1.e8ae9110454b5p-4);
  EXPECT_EQ(r.normal(), -0x1.1ceb8293f9ff2p-3);
  EXPECT_EQ(r.normal(), 0x1.21ea758e5e18cp+0);
  RandomStream golden(1);
  double sum = 0;
  for (int i = 0; i < 1000; ++i) sum += golden.normal();
  EXPECT_EQ(sum, 0x1.845efc4fb165p+3);
}

// The batch draw is the same stream: 100,000 numbers cover the wedges and the tail (about 1.2 %
// and 0.06 % of draws), and the streams stay in step afterwards.
TEST(RandomStream, NormalsEqualRepeatedNormalCalls) {
  RandomStream one(7, 1, 2, 3), batch(7, 1, 2, 3);
  std::vector<double> drawn(100000);
  batch.normals(drawn.data(), std::ptrdiff_t(drawn.size()));
  int tail = 0;
  for (const double x : drawn) {
    ASSERT_EQ(x, one.normal());
    tail += std::abs(x) > 3.442619855899;  // beyond the ziggurat's R: drawn by the tail path
  }
  EXPECT_GT(tail, 0);
  EXPECT_EQ(one.next_u64(), batch.next_u64());
  batch.normals(drawn.data(), 0);
  EXPECT_EQ(one.normal(), batch.normal());
}

TEST(ParallelFor, VisitsEveryItemOnceAndRethrows) {
  std::vector<int> visits(1000, 0);
  parallel_for(1000, 2, [&](int i, int worker) {
    EXPECT_GE(worker, 0);
    EXPECT_LT(worker, 2);
    ++visits[i];
  });
  for (int v : visits) EXPECT_EQ(v, 1);
  EXPECT_THROW(parallel_for(10, 2,
                            [](int i, int) {
                              if (i == 5) throw std::runtime_error("x");
                            }),
               std::runtime_error);
}

}  // namespace
}  // namespace reachcast

namespace reachcast {
namespace {

// The persistent pool: repeated calls with varying thread counts, workers in range and each item
// once; a nested call (from a body) runs on threads of its own instead of deadlocking.
TEST(ParallelFor, ReusesItsThreadsAndAllowsNestedCalls) {
  for (int round = 0; round < 200; ++round) {
    const int threads = 1 + round % 4, count = round % 7;
    std::vector<std::atomic<int>> visits(count);
    std::atomic<bool> worker_ok{true};
    parallel_for(count, threads, [&](int i, int worker) {
      if (worker < 0 || worker >= threads) worker_ok = false;
      ++visits[i];
    });
    EXPECT_TRUE(worker_ok);
    for (auto& v : visits) EXPECT_EQ(v.load(), 1);
  }
  std::vector<std::atomic<int>> inner(8 * 8);
  parallel_for(8, 2,
               [&](int i, int) { parallel_for(8, 2, [&](int j, int) { ++inner[8 * i + j]; }); });
  for (auto& v : inner) EXPECT_EQ(v.load(), 1);
  // Concurrent callers.
  std::vector<std::atomic<int>> sums(4);
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&, c] {
      for (int k = 0; k < 50; ++k) parallel_for(10, 2, [&](int i, int) { sums[c] += i; });
    });
  }
  for (auto& t : callers) t.join();
  for (auto& s : sums) EXPECT_EQ(s.load(), 50 * 45);
}

}  // namespace
}  // namespace reachcast
