#include "reachcast/planning/joint_limit_projection.hpp"

#include <cmath>

#include <LBFGSB.h>  // LBFGSpp (header-only, installed at the include root)
#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/planning/metric.hpp"

namespace reachcast {
namespace {

constexpr int kNumTrials = 200;

// A random symmetric positive definite band matrix: a finite-difference metric plus a random
// diagonally dominated band perturbation.
BandMatrix random_metric(RandomStream& rng, int n) {
  const SmoothnessOrder order =
      rng.uniform() < 0.5 ? SmoothnessOrder::acceleration : SmoothnessOrder::jerk;
  BandMatrix a = finite_difference_precision(n, order);
  for (int j = 0; j < n; ++j) {
    a.lower(0, j) += 0.01 + 0.1 * rng.uniform();
    if (j + 1 < n) a.lower(1, j) += 0.02 * (rng.uniform() - 0.5);
  }
  return a;
}

struct Instance {
  BandMatrix a;
  Vector target, lower, upper;
};

// A smooth target that crosses randomly placed bounds, with some bounds tight and some equal.
Instance random_instance(RandomStream& rng) {
  const int n = 5 + int(rng.uniform() * 120);
  Instance p{random_metric(rng, n), Vector(n), Vector(n), Vector(n)};
  const double phase = 6.3 * rng.uniform(), freq = 1 + 8 * rng.uniform();
  for (int i = 0; i < n; ++i) {
    p.target[i] = std::sin(phase + freq * i / n) + 0.05 * rng.normal();
  }
  const double lo = -0.9 + 0.8 * rng.uniform(), hi = lo + 0.1 + 1.2 * rng.uniform();
  p.lower.setConstant(lo);
  p.upper.setConstant(hi);
  if (rng.uniform() < 0.2) {  // per-variable bounds, a few of them pinned
    for (int i = 0; i < n; ++i) {
      p.lower[i] = lo + 0.2 * rng.uniform();
      p.upper[i] = std::max(p.lower[i], hi - 0.2 * rng.uniform());
      if (rng.uniform() < 0.05) p.upper[i] = p.lower[i];
    }
  }
  return p;
}

// KKT certificate of min ½(x−t)ᵀA(x−t), l ≤ x ≤ u: feasibility, stationarity g = A(x−t) = μ_l − μ_u
// with μ ≥ 0, and complementarity (g = 0 where x is strictly inside).
struct Kkt {
  double infeasibility = 0, stationarity = 0, wrong_sign = 0;
};

Kkt kkt(const Instance& p, const Vector& x) {
  const Matrix a = p.a.dense();
  const Vector g = a * (x - p.target);
  Kkt r;
  const double tight = 1e-12;
  for (int i = 0; i < x.size(); ++i) {
    r.infeasibility = std::max({r.infeasibility, p.lower[i] - x[i], x[i] - p.upper[i]});
    const bool at_lower = x[i] <= p.lower[i] + tight, at_upper = x[i] >= p.upper[i] - tight;
    if (at_lower && at_upper) continue;  // pinned: any multiplier
    if (at_lower) {
      r.wrong_sign = std::max(r.wrong_sign, -g[i]);
    } else if (at_upper) {
      r.wrong_sign = std::max(r.wrong_sign, g[i]);
    } else {
      r.stationarity = std::max(r.stationarity, std::abs(g[i]));
    }
  }
  return r;
}

TEST(BoxQp, SatisfiesKktOnRandomInstances) {
  RandomStream rng(2024);
  BoxQpWorkspace ws;
  int with_active = 0;
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const Instance p = random_instance(rng);
    Vector x(p.target.size());
    const BoxQpResult r = solve_box_qp(p.a, p.target, p.lower, p.upper, x, &ws);
    ASSERT_EQ(r.status, BoxQpStatus::optimal) << "trial " << trial;
    const Kkt c = kkt(p, x);
    const double scale = p.a.dense().cwiseAbs().maxCoeff();
    EXPECT_LE(c.infeasibility, 0.0) << "trial " << trial;
    EXPECT_LT(c.stationarity, 1e-9 * scale) << "trial " << trial;
    EXPECT_LT(c.wrong_sign, 1e-9 * scale) << "trial " << trial;
    with_active += r.num_active > 0;
  }
  EXPECT_GT(with_active, kNumTrials / 2);  // the instances do exercise the bounds
}

// The first factorisation taken from full_band_factor gives the same minimiser, to the bit, with
// the same count of factorisations.
TEST(BoxQp, PrecomputedFirstFactorGivesTheSameSolution) {
  RandomStream rng(31);
  BoxQpWorkspace ws, ws_factored;
  int used = 0;
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const Instance p = random_instance(rng);
    const Matrix factor = full_band_factor(p.a);
    ASSERT_EQ(factor.cols(), p.a.size());
    Vector x(p.target.size()), y(p.target.size());
    const BoxQpResult r = solve_box_qp(p.a, p.target, p.lower, p.upper, x, &ws);
    const BoxQpResult q =
        solve_box_qp(p.a, p.target, p.lower, p.upper, y, &ws_factored, 0, &factor);
    ASSERT_EQ(r.status, q.status) << "trial " << trial;
    ASSERT_EQ(r.iterations, q.iterations) << "trial " << trial;
    ASSERT_EQ(r.num_active, q.num_active) << "trial " << trial;
    ASSERT_EQ(x, y) << "trial " << trial;
    used += r.iterations > 0 && (p.lower.array() < p.upper.array()).all();
  }
  EXPECT_GT(used, kNumTrials / 2);  // most instances took the shortcut
}

// The dual phase on the held variables with the dense inverse: a KKT point, the band path's
// minimiser to rounding and its active set, on instances holding from one variable to more than
// the dense phase takes (which then gives way to the band path).
TEST(BoxQp, DenseInverseGivesTheBandPathsSolution) {
  RandomStream rng(57);
  BoxQpWorkspace ws, ws_dense;
  int dense = 0, many_held = 0;
  for (int trial = 0; trial < kNumTrials; ++trial) {
    Instance p = random_instance(rng);
    if (trial % 10 == 9) {  // a fast oscillation: the optimum holds many variables
      const int n = int(p.target.size());
      for (int i = 0; i < n; ++i) p.target[i] = 3.0 * std::sin(0.9 * i);
    }
    const Matrix factor = full_band_factor(p.a), inverse = box_qp_inverse(p.a);
    ASSERT_EQ(inverse.rows(), p.a.size());
    const double scale = p.a.dense().cwiseAbs().maxCoeff();
    EXPECT_LT(
        (p.a.dense() * inverse - Matrix::Identity(p.a.size(), p.a.size())).cwiseAbs().maxCoeff(),
        1e-6);
    Vector x(p.target.size()), y(p.target.size());
    const BoxQpResult r = solve_box_qp(p.a, p.target, p.lower, p.upper, x, &ws, 0, &factor);
    const BoxQpResult q =
        solve_box_qp(p.a, p.target, p.lower, p.upper, y, &ws_dense, 0, &factor, &inverse);
    ASSERT_EQ(q.status, BoxQpStatus::optimal) << "trial " << trial;
    const Kkt c = kkt(p, y);
    EXPECT_LE(c.infeasibility, 0.0) << "trial " << trial;
    EXPECT_LT(c.stationarity, 1e-9 * scale) << "trial " << trial;
    EXPECT_LT(c.wrong_sign, 1e-9 * scale) << "trial " << trial;
    EXPECT_EQ(r.num_active, q.num_active) << "trial " << trial;
    EXPECT_LT((x - y).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + p.target.cwiseAbs().maxCoeff()))
        << "trial " << trial;
    const bool none_fixed = (p.lower.array() < p.upper.array()).all();
    dense += none_fixed && r.num_active > 0 && r.num_active <= 24;
    many_held += none_fixed && r.num_active > 24;
  }
  EXPECT_GT(dense, kNumTrials / 3);  // the instances exercise the dense phase ...
  EXPECT_GT(many_held, 5);           // ... and its hand-over to the band path
}

TEST(BoxQp, FeasibleTargetIsReturnedUnchanged) {
  const BandMatrix a = finite_difference_precision(50, SmoothnessOrder::acceleration);
  Vector t = Vector::LinSpaced(50, -0.5, 0.5), x(50);
  BoxQpWorkspace ws;
  const BoxQpResult r =
      solve_box_qp(a, t, Vector::Constant(50, -1), Vector::Constant(50, 1), x, &ws);
  EXPECT_EQ(r.status, BoxQpStatus::optimal);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(x, t);
  EXPECT_EQ(solve_box_qp(a, t, Vector::Constant(50, 1), Vector::Constant(50, -1), x, &ws).status,
            BoxQpStatus::infeasible);
}

// L-BFGS-B (LBFGSpp) on the same problems: an independent solver finds the same minimiser.
TEST(BoxQp, AgreesWithLbfgsb) {
  RandomStream rng(77);
  BoxQpWorkspace ws;
  for (int trial = 0; trial < 30; ++trial) {
    const Instance p = random_instance(rng);
    const int n = int(p.target.size());
    const Matrix a = p.a.dense();
    Vector x(n);
    ASSERT_EQ(solve_box_qp(p.a, p.target, p.lower, p.upper, x, &ws).status, BoxQpStatus::optimal);

    LBFGSpp::LBFGSBParam<double> param;
    param.epsilon = 1e-12;
    param.epsilon_rel = 1e-12;
    param.max_iterations = 5000;
    param.m = 20;
    LBFGSpp::LBFGSBSolver<double> solver(param);
    auto f = [&](const Vector& y, Vector& grad) {
      const Vector d = y - p.target;
      grad = a * d;
      return 0.5 * d.dot(grad);
    };
    Vector y = p.target.cwiseMax(p.lower).cwiseMin(p.upper);
    double fy;
    try {
      solver.minimize(f, y, fy, p.lower, p.upper);
    } catch (const std::exception&) {
      // LBFGSpp throws when its line search cannot improve further; y is then its best point.
    }
    Vector g;
    const double fx = f(x, g);
    const double fl = f(y, g);
    // Ours is never worse, and both reach the same point (strictly convex problem).
    EXPECT_LE(fx, fl + 1e-12 * (1 + std::abs(fl))) << "trial " << trial;
    // The metrics are ill-conditioned (cond ~ n⁴), so L-BFGS-B's point is only close to ~1e−3.
    EXPECT_LT((x - y).cwiseAbs().maxCoeff(), 2e-3) << "trial " << trial << ", n = " << n;
    EXPECT_LT(fl - fx, 1e-8 * (1 + fx)) << "trial " << trial;
  }
}

TEST(JointLimitProjection, ProjectsOnlyViolatingDofsAndKeepsStart) {
  const TrajectoryMetric metric = TrajectoryMetric::stomp(60);
  const JointLimitProjection projection(metric.fixed_end_precision());
  auto ws = projection.make_workspace();
  JointLimits limits;
  limits.lower.setConstant(-1.0);
  limits.upper.setConstant(1.0);
  limits.bounded.fill(true);
  limits.bounded[3] = false;  // unbounded DoF
  Matrix positions(kNumDof, 60);
  for (int d = 0; d < kNumDof; ++d) {
    for (int i = 0; i < 60; ++i) positions(d, i) = 0.5 * std::sin(0.1 * i + d);
  }
  positions.row(5) = Vector::LinSpaced(60, 0.0, 1.6).transpose();  // crosses the upper bound
  positions.row(3) = Vector::LinSpaced(60, 0.0, 5.0).transpose();  // unbounded: untouched
  positions(7, 0) = 1.5;  // the fixed start may lie outside; it is not a variable
  const Matrix before = positions;

  JointLimitResult r = projection.project(positions, limits, &ws);
  EXPECT_EQ(r.status, JointLimitStatus::projected) << r.brief_report();
  EXPECT_EQ(r.dofs_projected, 1);
  EXPECT_TRUE(projection.within_limits(positions, limits));
  EXPECT_EQ(positions.col(0), before.col(0));
  for (int d = 0; d < kNumDof; ++d) {
    if (d != 5) {
      EXPECT_EQ(positions.row(d), before.row(d)) << "DoF " << d;
    }
  }
  // Idempotent: a projected trajectory is within limits and is returned unchanged.
  const Matrix once = positions;
  r = projection.project(positions, limits, &ws);
  EXPECT_EQ(r.status, JointLimitStatus::within_limits);
  EXPECT_EQ(positions, once);
}

// A violation at the free end. In STOMP's sampling metric (Σ⁻¹, the end free to move) the nearest
// feasible trajectory moves no waypoint much more than the violation. The original's metric treats
// the end as resting beyond it, and its nearest point bulges the interior by several times the
// violation (1.86 rad for 0.2 here), which is what made STOMP's plans drift.
TEST(JointLimitProjection, SamplingMetricCorrectsAnEndViolationWithoutOvershoot) {
  const TrajectoryMetric metric = TrajectoryMetric::stomp(100);
  JointLimits limits;
  limits.lower.setConstant(-1.0);
  limits.upper.setConstant(1.0);
  limits.bounded.fill(true);
  Matrix positions = Matrix::Zero(kNumDof, 100);
  constexpr double kViolation = 0.2;
  positions.row(8) = Vector::LinSpaced(100, 0.0, 1.0 + kViolation).transpose();
  auto largest_move = [&](const BandMatrix& m) {
    const JointLimitProjection projection(m);
    auto ws = projection.make_workspace();
    Matrix p = positions;
    EXPECT_TRUE(projection.project(p, limits, &ws).usable());
    EXPECT_TRUE(projection.within_limits(p, limits));
    EXPECT_NEAR(p(8, 99), 1.0, 1e-6);  // the end lands on the bound
    return (p - positions).cwiseAbs().maxCoeff();
  };
  EXPECT_LT(largest_move(metric.precision()), 1.3 * kViolation);
  EXPECT_GT(largest_move(metric.fixed_end_precision()), 3.0 * kViolation);
}

TEST(JointLimitProjection, RowIsTheBoxQpSolution) {
  const TrajectoryMetric metric = TrajectoryMetric::ioc(40);
  const JointLimitProjection projection(metric.fixed_end_precision());
  auto ws = projection.make_workspace();
  JointLimits limits;
  limits.lower.setConstant(-0.3);
  limits.upper.setConstant(0.3);
  limits.bounded.fill(true);
  Matrix positions = Matrix::Zero(kNumDof, 40);
  for (int i = 0; i < 40; ++i) positions(12, i) = 0.6 * std::sin(0.2 * i);
  const Vector target = positions.row(12).segment(1, 39).transpose();
  ASSERT_TRUE(projection.project(positions, limits, &ws).usable());
  Instance p{metric.fixed_end_precision(), target,
             Vector::Constant(39, -0.3 + projection.options().margin),
             Vector::Constant(39, 0.3 - projection.options().margin)};
  const Kkt c = kkt(p, positions.row(12).segment(1, 39).transpose());
  EXPECT_LE(c.infeasibility, 0.0);
  EXPECT_LT(c.stationarity, 1e-10);
  EXPECT_LT(c.wrong_sign, 1e-10);
}

TEST(JointLimitProjection, ReportsInfeasibleLimitsAndValidatesOptions) {
  const JointLimitProjection projection(finite_difference_precision(9, SmoothnessOrder::jerk),
                                        JointLimitProjectionOptions{0.1, 0});
  auto ws = projection.make_workspace();
  JointLimits limits;
  limits.lower.setConstant(-1.0);
  limits.upper.setConstant(1.0);
  limits.bounded.fill(true);
  limits.lower[2] = 0.0;
  limits.upper[2] = 0.1;  // narrower than twice the margin
  Matrix positions = Matrix::Constant(kNumDof, 10, 0.5);
  const JointLimitResult r = projection.project(positions, limits, &ws);
  EXPECT_EQ(r.status, JointLimitStatus::infeasible);
  EXPECT_FALSE(r.usable());
  EXPECT_NE(r.brief_report().find("infeasible"), std::string::npos);
  EXPECT_THROW(JointLimitProjectionOptions({-1.0, 0}).validate(), OptionError);
}

}  // namespace
}  // namespace reachcast
