#include "reachcast/planning/metric.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "reachcast/core/random.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

constexpr double kTol = 1e-9;

TEST(Metric, PrecisionIsKtKAndPositiveDefinite) {
  for (SmoothnessOrder order : {SmoothnessOrder::acceleration, SmoothnessOrder::jerk}) {
    const Matrix k = finite_difference_matrix(40, order);
    const Matrix r = finite_difference_precision(40, order).dense();
    EXPECT_LT((k.transpose() * k - r).cwiseAbs().maxCoeff(), kTol) << to_string(order);
    EXPECT_LT((r - r.transpose()).cwiseAbs().maxCoeff(), 0.0 + 1e-15);
    const Eigen::SelfAdjointEigenSolver<Matrix> eig(r);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << to_string(order);
    // Stencils are consistent: they annihilate constants (rows away from the padding).
    const Vector ones = Vector::Ones(40);
    const Vector kx = k * ones;
    const int taps = int(finite_difference_stencil(order).size());
    EXPECT_LT(kx.segment(taps - 1, 40 - taps + 1).cwiseAbs().maxCoeff(), kTol);
  }
  // The second-difference band of the paper (1 −4 6 −4 1) is R for K = (1 −2 1); our stencils
  // are the original's, whose autocorrelation is a different band of the same structure.
  const BandMatrix acc = finite_difference_precision(10, SmoothnessOrder::acceleration);
  EXPECT_EQ(acc.bandwidth, 4);
  EXPECT_EQ(finite_difference_precision(10, SmoothnessOrder::jerk).bandwidth, 5);
}

TEST(Metric, BandCholeskyMatchesDense) {
  const BandMatrix r = finite_difference_precision(30, SmoothnessOrder::jerk);
  BandMatrix factor = r;
  ASSERT_TRUE(band_cholesky(&factor));
  RandomStream rng(3);
  Vector b(30);
  for (int i = 0; i < 30; ++i) b[i] = rng.normal();
  Vector x = b;
  band_cholesky_solve(factor, x.data());
  EXPECT_LT((r.dense() * x - b).norm(), 1e-8 * b.norm());
  Vector y(30);
  r.multiply(x.data(), y.data());
  EXPECT_LT((y - b).norm(), 1e-8 * b.norm());
}

// Σ is the waypoint block of the inverse of the free-end precision (original §4.1), and the
// stored metric Σ⁻¹ is the Schur complement of the free-offset block.
TEST(Metric, CovarianceIsWaypointBlockOfFreeEndInverse) {
  for (const TrajectoryMetric& m :
       {TrajectoryMetric::stomp(100), TrajectoryMetric::ioc(60),
        TrajectoryMetric(50, SmoothnessOrder::acceleration, EndCondition::fixed),
        TrajectoryMetric::stomp(100, 2.7, HeldEnd::free_velocity),
        TrajectoryMetric(50, SmoothnessOrder::acceleration, EndCondition::fixed, 0,
                         HeldEnd::free_velocity)}) {
    const int n1 = m.num_free(), n = n1 + m.free_offset(), N = m.num_waypoints();
    const HeldEnd last = m.end() == EndCondition::fixed ? m.held_end() : HeldEnd::at_rest;
    const Matrix r_free = finite_difference_precision(n, m.order(), m.held_end(), last).dense();
    const Matrix r_inv = r_free.inverse();
    const Matrix sigma = m.covariance();
    ASSERT_EQ(sigma.rows(), N);
    const double scale = r_inv.cwiseAbs().maxCoeff();
    // (The dense inverse of the jerk metric is itself only accurate to ~1e−8: cond ~ n⁶.)
    EXPECT_LT((sigma.block(1, 1, n1, n1) - r_inv.topLeftCorner(n1, n1)).cwiseAbs().maxCoeff(),
              1e-6 * scale);
    // Held waypoints carry no variance.
    EXPECT_EQ(sigma.row(0).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(sigma.col(0).cwiseAbs().maxCoeff(), 0.0);
    if (m.end() == EndCondition::fixed) {
      EXPECT_EQ(sigma.row(N - 1).cwiseAbs().maxCoeff(), 0.0);
    }
    // Σ · Σ⁻¹ = I on the free waypoints, with Σ⁻¹ = A − B C⁻¹ Bᵀ.
    const Matrix p = m.precision().dense();
    EXPECT_LT((sigma.block(1, 1, n1, n1) * p - Matrix::Identity(n1, n1)).cwiseAbs().maxCoeff(),
              1e-6);
    if (m.free_offset() > 0) {
      const int o = m.free_offset();
      const Matrix schur = r_free.topLeftCorner(n1, n1) -
                           r_free.topRightCorner(n1, o) * r_free.bottomRightCorner(o, o).inverse() *
                               r_free.bottomLeftCorner(o, n1);
      EXPECT_LT((schur - p).cwiseAbs().maxCoeff(), 1e-9);
    }
    // The goal-set column is Σ e_N.
    EXPECT_LT((m.last_column() - sigma.col(N - 1)).cwiseAbs().maxCoeff(), 1e-12 * scale);
    // The joint-limit metric is the fixed-end block without the offset.
    EXPECT_LT(
        (m.fixed_end_precision().dense() - r_free.topLeftCorner(n1, n1)).cwiseAbs().maxCoeff(),
        kTol);
  }
}

// A free-velocity end: K has one acceleration per interior waypoint, the original's five-point
// stencil where it fits between the held values and the three-point one next to them.
TEST(Metric, FreeVelocityPrecisionIsKtKOfInteriorAccelerations) {
  const int n = 30;  // free variables = waypoints 1 … n; waypoints 0 and n + 1 held
  const Vector s5 = finite_difference_stencil(SmoothnessOrder::acceleration);
  Matrix k = Matrix::Zero(n, n);
  for (int row = 0; row < n; ++row) {  // acceleration at waypoint row + 1 = variable row
    if (row == 0 || row == n - 1) {
      const Vector s3 = (Vector(3) << 1.0, -2.0, 1.0).finished();
      for (int j = 0; j < 3; ++j) {
        const int c = row - 1 + j;
        if (c >= 0 && c < n) k(row, c) = s3[j];
      }
    } else {
      for (int j = 0; j < 5; ++j) {
        const int c = row - 2 + j;
        if (c >= 0 && c < n) k(row, c) = s5[j];
      }
    }
  }
  const Matrix r = finite_difference_precision(n, SmoothnessOrder::acceleration,
                                               HeldEnd::free_velocity, HeldEnd::free_velocity)
                       .dense();
  EXPECT_LT((k.transpose() * k - r).cwiseAbs().maxCoeff(), kTol);
  // One side only: the other side keeps the original's padding rows.
  const Matrix k_full = finite_difference_matrix(n, SmoothnessOrder::acceleration);
  Matrix k_first(k_full.rows() - 3 + 1, n);
  k_first.row(0) = k.row(0);
  k_first.bottomRows(k_full.rows() - 3) = k_full.bottomRows(k_full.rows() - 3);
  const Matrix r_first = finite_difference_precision(n, SmoothnessOrder::acceleration,
                                                     HeldEnd::free_velocity, HeldEnd::at_rest)
                             .dense();
  EXPECT_LT((k_first.transpose() * k_first - r_first).cwiseAbs().maxCoeff(), kTol);
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(r);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  EXPECT_THROW(finite_difference_precision(n, SmoothnessOrder::jerk, HeldEnd::free_velocity),
               std::invalid_argument);
}

// The original's padding holds the trajectory at rest beyond a held end, so the noise hardly
// changes the velocity there (STOMP keeps its seed's end velocities); a free-velocity end lets
// the first step vary at least as much as a step in the middle.
TEST(Metric, FreeVelocityEndLetsTheNoiseChangeTheEndVelocity) {
  for (EndCondition end : {EndCondition::fixed, EndCondition::free}) {
    const int offset = end == EndCondition::free ? 37 : 0;
    const auto velocity_variance = [](const Matrix& sigma, int i) {
      return sigma(i + 1, i + 1) - 2 * sigma(i, i + 1) + sigma(i, i);
    };
    const Matrix at_rest =
        TrajectoryMetric(100, SmoothnessOrder::acceleration, end, offset).covariance();
    const Matrix free =
        TrajectoryMetric(100, SmoothnessOrder::acceleration, end, offset, HeldEnd::free_velocity)
            .covariance();
    EXPECT_LT(velocity_variance(at_rest, 0), 0.25 * velocity_variance(at_rest, 49))
        << to_string(end);
    EXPECT_GT(velocity_variance(free, 0), velocity_variance(free, 49)) << to_string(end);
    if (end == EndCondition::fixed) {
      EXPECT_GT(velocity_variance(free, 98), velocity_variance(free, 49));
    }
  }
}

// Reference §4.1 quotes √diag Σ of the original's STOMP metric (acceleration, free_end_ratio 2.7,
// N = 100) at waypoints 25/50/75/99: 57/106/116/84. Ours holds waypoint 0 exactly (the original
// left it nearly held, √Σ₀₀ = 0.85), which changes the rest by far less than the tolerance.
// A free end at rest: R is the acceleration energy of the waypoints extended by the held start
// before and by copies of the last waypoint after (built here by explicit padding, independently
// of the library's construction); the noise then ends with zero slope while its end still moves.
TEST(Metric, RestingEndPrecisionIsKtKOfTheRestingExtension) {
  const int n = 30, pad = 6;
  for (SmoothnessOrder order : {SmoothnessOrder::acceleration, SmoothnessOrder::jerk}) {
    // Extension E: (pad zeros | variables | pad copies of the last) from the n variables.
    Matrix e = Matrix::Zero(pad + n + pad, n);
    for (int i = 0; i < n; ++i) e(pad + i, i) = 1.0;
    for (int i = 0; i < pad; ++i) e(pad + n + i, n - 1) = 1.0;
    // Placements past the extension would see zeros there, not rest: keep those inside it.
    const Matrix k = finite_difference_matrix(int(e.rows()), order).topRows(e.rows()) * e;
    const Matrix r = resting_end_precision(n, order).dense();
    EXPECT_LT((k.transpose() * k - r).cwiseAbs().maxCoeff(), kTol) << to_string(order);
    const Eigen::SelfAdjointEigenSolver<Matrix> eig(r);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << to_string(order);
  }
  const TrajectoryMetric rest(100, SmoothnessOrder::acceleration, EndCondition::free_at_rest);
  const TrajectoryMetric stomp = TrajectoryMetric::stomp(100);
  for (const TrajectoryMetric* m : {&rest, &stomp}) {
    const Matrix sigma = m->covariance();
    // Standard deviation of the last step relative to that of the end position.
    const double last_step = std::sqrt(sigma(99, 99) - 2 * sigma(98, 99) + sigma(98, 98));
    const double end = std::sqrt(sigma(99, 99));
    if (m == &rest) {
      EXPECT_LT(last_step, 0.01 * end);
      EXPECT_GT(end, 0.5 * std::sqrt(sigma(50, 50)));  // the end still moves
    } else {
      EXPECT_GT(last_step, 0.01 * end);  // the original's free end keeps a slope
    }
  }
  EXPECT_THROW(TrajectoryMetric(100, SmoothnessOrder::acceleration, EndCondition::free_at_rest, 5),
               std::invalid_argument);
}

TEST(Metric, StompMagnitudesAgreeWithReference) {
  const TrajectoryMetric m = TrajectoryMetric::stomp(100);
  EXPECT_EQ(m.free_offset(), 37);
  const Matrix sigma = m.covariance();
  const std::pair<int, double> expected[] = {{25, 57}, {50, 106}, {75, 116}, {99, 84}};
  for (const auto& [i, value] : expected) {
    EXPECT_NEAR(std::sqrt(sigma(i, i)), value, 0.05 * value) << "waypoint " << i;
  }
}

TEST(Metric, SampledNoiseHasCovarianceSigma) {
  const TrajectoryMetric m = TrajectoryMetric::stomp(40);
  const Matrix sigma = m.covariance();
  constexpr int kSamples = 6000;
  const int N = m.num_waypoints();
  Matrix noise(2, N);
  Vector scale(2);
  scale << 1.0, 0.5;
  Matrix sum = Matrix::Zero(N, N);
  for (int s = 0; s < kSamples; ++s) {
    RandomStream rng(11, 0, s);
    m.sample(rng, scale, noise);
    ASSERT_EQ(noise(0, 0), 0.0);
    ASSERT_EQ(noise(1, 0), 0.0);
    sum += noise.row(0).transpose() * noise.row(0);
  }
  const Matrix empirical = sum / kSamples;
  for (const auto& [i, j] : {std::pair{10, 10}, {20, 39}, {39, 39}, {5, 30}, {1, 1}}) {
    const double se = std::sqrt((sigma(i, i) * sigma(j, j) + sigma(i, j) * sigma(i, j)) / kSamples);
    EXPECT_NEAR(empirical(i, j), sigma(i, j), 5 * se) << "(" << i << ", " << j << ")";
  }
  // Each row is scaled by its sigma: the same stream with other sigmas gives scaled rows.
  RandomStream a(5), b(5);
  Matrix unit(2, N), scaled(2, N);
  m.sample(a, Vector::Ones(2), unit);
  Vector scales(2);
  scales << 2.0, 3.0;
  m.sample(b, scales, scaled);
  EXPECT_LT((scaled.row(0) - 2.0 * unit.row(0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((scaled.row(1) - 3.0 * unit.row(1)).cwiseAbs().maxCoeff(), 1e-12);
}

// Rows with σ = 0 take no draws: they are exactly zero, and the other rows are the noise the same
// stream gives when only those rows are sampled.
TEST(Metric, RowsWithZeroSigmaAreZeroAndTakeNoDraws) {
  const TrajectoryMetric m = TrajectoryMetric::stomp(30);
  const int N = m.num_waypoints();
  Vector sigma(5);
  sigma << 0.0, 2.0, 0.0, 0.0, 0.5;
  Vector drawn_only(2);
  drawn_only << 2.0, 0.5;
  RandomStream a(9, 4), b(9, 4);
  Matrix noise = Matrix::Constant(5, N, 7.0), compact(2, N);
  m.sample(a, sigma, noise);
  m.sample(b, drawn_only, compact);
  for (const int r : {0, 2, 3}) EXPECT_EQ(noise.row(r).cwiseAbs().maxCoeff(), 0.0) << r;
  EXPECT_EQ(noise.row(1), compact.row(0));
  EXPECT_EQ(noise.row(4), compact.row(1));
  EXPECT_GT(noise.row(1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.next_u64(), b.next_u64());  // the same number of draws
}

TEST(Metric, SmoothingMatrixColumnsPeakAtOneOverN) {
  const TrajectoryMetric m = TrajectoryMetric::stomp(100);
  const Matrix mm = m.smoothing_matrix();
  const int N = m.num_waypoints();
  for (int p = 1; p < N; ++p) EXPECT_NEAR(mm.col(p).cwiseAbs().maxCoeff(), 1.0 / N, testing::kUlps);
  EXPECT_EQ(mm.col(0).cwiseAbs().maxCoeff(), 0.0);
  // smooth() applies M to each row.
  RandomStream rng(2);
  Matrix update(3, N);
  for (Index i = 0; i < update.size(); ++i) update.data()[i] = rng.normal();
  Matrix expected = update * mm.transpose();
  m.smooth(update);
  EXPECT_LT((update - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Metric, RejectsBadArguments) {
  EXPECT_THROW(TrajectoryMetric(2, SmoothnessOrder::acceleration), std::invalid_argument);
  EXPECT_THROW(TrajectoryMetric(10, SmoothnessOrder::acceleration, EndCondition::fixed, 3),
               std::invalid_argument);
  const TrajectoryMetric m(10, SmoothnessOrder::jerk);
  Matrix wrong(2, 9);
  RandomStream rng(1);
  EXPECT_THROW(m.sample(rng, Vector::Ones(2), wrong), std::invalid_argument);
}

}  // namespace
}  // namespace reachcast
