#include "reachcast/evaluation/dtw.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/model/kinematics.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

// Random samples: points and palm positions in a 1 m box, random unit quaternions.
MotionSamples random_samples(Index frames, std::uint64_t seed) {
  RandomStream rng(seed);
  MotionSamples s;
  s.points.resize(3 * kNumEvaluatedPoints, frames);
  s.palm_pose.resize(7, frames);
  for (Index i = 0; i < frames; ++i) {
    for (Index r = 0; r < s.points.rows(); ++r) s.points(r, i) = rng.uniform();
    Eigen::Vector4d q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    q.normalize();
    s.palm_pose.col(i) << rng.uniform(), rng.uniform(), rng.uniform(), q;
    s.time.push_back(0.01 * double(i));
  }
  return s;
}

// Straightforward full-matrix DTW, independent of the library's rolling rows.
double full_matrix_dtw(const MotionSamples& a, const MotionSamples& b, MotionMetric metric) {
  const Index n = a.num_frames(), m = b.num_frames();
  Matrix d = Matrix::Constant(n + 1, m + 1, std::numeric_limits<double>::infinity());
  d(0, 0) = 0;
  for (Index i = 1; i <= n; ++i) {
    for (Index j = 1; j <= m; ++j) {
      double c = 0;
      if (metric == MotionMetric::joint_centres) {
        for (int k = 0; k < kNumEvaluatedPoints; ++k) {
          c += (a.points.block<3, 1>(3 * k, i - 1) - b.points.block<3, 1>(3 * k, j - 1)).norm();
        }
      } else {
        const Quaternion qa(a.palm_pose(3, i - 1), a.palm_pose(4, i - 1), a.palm_pose(5, i - 1),
                            a.palm_pose(6, i - 1));
        const Quaternion qb(b.palm_pose(3, j - 1), b.palm_pose(4, j - 1), b.palm_pose(5, j - 1),
                            b.palm_pose(6, j - 1));
        // Angle of the relative rotation θ; the metric's term is 0.1·acos(|⟨qa,qb⟩|) = 0.05·θ.
        c = (a.palm_pose.block<3, 1>(0, i - 1) - b.palm_pose.block<3, 1>(0, j - 1)).norm() +
            0.05 * qa.angularDistance(qb);
      }
      d(i, j) = c + std::min({d(i - 1, j), d(i, j - 1), d(i - 1, j - 1)});
    }
  }
  return d(n, m);
}

TEST(Dtw, HandComputedScalarCase) {
  // a = (0, 1, 2), b = (0, 2, 3): cost rows |a_i − b_j| = [0 2 3; 1 1 2; 2 0 1],
  // D = [0 2 5; 1 1 3; 3 1 2] ⇒ D(3,3) = 2.
  Matrix a(1, 3), b(1, 3);
  a << 0, 1, 2;
  b << 0, 2, 3;
  EXPECT_DOUBLE_EQ(dtw_euclidean(a, b), 2.0);
  EXPECT_DOUBLE_EQ(dtw_euclidean(b, a), 2.0);
  // One sample against three: every sample of b is matched to it: |1−0| + |1−1| + |1−3| = 3.
  Matrix c(1, 1), d(1, 3);
  c << 1;
  d << 0, 1, 3;
  EXPECT_DOUBLE_EQ(dtw_euclidean(c, d), 3.0);
}

TEST(Dtw, IdenticalSequencesGiveZero) {
  const MotionSamples a = random_samples(40, 1);
  EXPECT_EQ(dtw_joint_centres(a, a), 0.0);
  EXPECT_EQ(dtw_task_space(a, a), 0.0);
}

TEST(Dtw, IsSymmetric) {
  const MotionSamples a = random_samples(37, 2), b = random_samples(52, 3);
  for (const MotionMetric metric : {MotionMetric::joint_centres, MotionMetric::task_space}) {
    const double ab = dtw(a, b, metric), ba = dtw(b, a, metric);
    EXPECT_GT(ab, 0);
    EXPECT_NEAR(ab, ba, 1e-12 * ab);
  }
}

TEST(Dtw, RepeatingSamplesCostsNothing) {
  const MotionSamples x = random_samples(30, 4);
  // warp(x): every third sample repeated twice more, the last one four times.
  MotionSamples w;
  std::vector<Index> source;
  for (Index i = 0; i < x.num_frames(); ++i) {
    const int copies = i % 3 == 0 ? 3 : (i + 1 == x.num_frames() ? 4 : 1);
    for (int c = 0; c < copies; ++c) source.push_back(i);
  }
  w.points.resize(x.points.rows(), Index(source.size()));
  w.palm_pose.resize(7, Index(source.size()));
  for (size_t k = 0; k < source.size(); ++k) {
    w.points.col(Index(k)) = x.points.col(source[k]);
    w.palm_pose.col(Index(k)) = x.palm_pose.col(source[k]);
  }
  EXPECT_EQ(dtw_joint_centres(x, w), 0.0);
  EXPECT_EQ(dtw_task_space(w, x), 0.0);
}

TEST(Dtw, AgreesWithFullMatrixImplementation) {
  for (std::uint64_t seed = 10; seed < 16; ++seed) {
    const MotionSamples a = random_samples(5 + Index(seed) * 3, seed);
    const MotionSamples b = random_samples(70 - Index(seed) * 4, seed + 100);
    for (const MotionMetric metric : {MotionMetric::joint_centres, MotionMetric::task_space}) {
      const double expected = full_matrix_dtw(a, b, metric);
      EXPECT_NEAR(dtw(a, b, metric), expected, 1e-11 * expected) << "seed " << seed;
    }
  }
}

TEST(Dtw, EuclideanOnOnePointMatchesJointMetric) {
  // Only the torso moves: the joint metric reduces to the Euclidean distance of one point.
  MotionSamples a = random_samples(20, 30), b = random_samples(25, 31);
  a.points.bottomRows(12).setZero();
  b.points.bottomRows(12).setZero();
  EXPECT_NEAR(dtw_euclidean(a.points.topRows(3), b.points.topRows(3)), dtw_joint_centres(a, b),
              1e-12);
}

TEST(Dtw, TaskCostRotationTermOnKnownQuaternions) {
  MotionSamples a, b;
  a.points = b.points = Matrix::Zero(15, 1);
  a.palm_pose.resize(7, 1);
  b.palm_pose.resize(7, 1);
  a.palm_pose.col(0) << 0, 0, 0, 1, 0, 0, 0;
  // 90° about z: q = (cos 45°, 0, 0, sin 45°), |⟨q₁,q₂⟩| = cos 45° ⇒ term 0.1·π/4.
  const double half = std::numbers::pi / 4;
  b.palm_pose.col(0) << 0.3, 0.4, 0, std::cos(half), 0, 0, std::sin(half);
  EXPECT_NEAR(task_space_distance(a, 0, b, 0), 0.5 + 0.1 * std::numbers::pi / 4, testing::kUlps);
  // q and −q are the same rotation.
  b.palm_pose.bottomRows(4) *= -1;
  EXPECT_NEAR(task_space_distance(a, 0, b, 0), 0.5 + 0.1 * std::numbers::pi / 4, testing::kUlps);
  // 180° about x: |⟨q₁,q₂⟩| = 0 ⇒ term 0.1·π/2.
  b.palm_pose.col(0) << 0, 0, 0, 0, 1, 0, 0;
  EXPECT_NEAR(task_space_distance(a, 0, b, 0), 0.1 * std::numbers::pi / 2, testing::kUlps);
  // A product slightly above 1 from rounding gives ~0, not NaN.
  b.palm_pose.col(0) << 0, 0, 0, 1 + 1e-15, 0, 0, 0;
  EXPECT_NEAR(task_space_distance(a, 0, b, 0), 0.0, testing::kUlps);
  // Nearly equal rotations keep their digits: 1e-7 rad about y costs 0.05e-7.
  b.palm_pose.col(0) << 0, 0, 0, std::cos(0.5e-7), 0, std::sin(0.5e-7), 0;
  EXPECT_NEAR(task_space_distance(a, 0, b, 0), 0.05e-7, 1e-20);
}

TEST(Dtw, JointCentreCostSumsEuclideanDistances) {
  MotionSamples a, b;
  a.points = Matrix::Zero(15, 1);
  b.points = Matrix::Zero(15, 1);
  b.points.block<3, 1>(6, 0) << 0.3, 0, 0.4;  // elbow 0.5 m away
  EXPECT_DOUBLE_EQ(joint_centre_distance(a, 0, b, 0), 0.5);
  for (int k = 0; k < 5; ++k) b.points.block<3, 1>(3 * k, 0) << 0, 0.3, 0.4;
  EXPECT_DOUBLE_EQ(joint_centre_distance(a, 0, b, 0), 2.5);  // not squared, not averaged
}

TEST(Dtw, RejectsInvalidInput) {
  const MotionSamples a = random_samples(5, 40);
  MotionSamples empty;
  empty.points.resize(15, 0);
  empty.palm_pose.resize(7, 0);
  EXPECT_THROW(dtw_joint_centres(a, empty), InputError);
  EXPECT_THROW(dtw_task_space(empty, a), InputError);
  MotionSamples bad = a;
  bad.points(4, 2) = std::nan("");
  EXPECT_THROW(dtw_joint_centres(a, bad), InputError);
  bad = a;
  bad.palm_pose(5, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(dtw_task_space(bad, a), InputError);
  bad = a;
  bad.points.conservativeResize(12, Eigen::NoChange);
  EXPECT_THROW(dtw_joint_centres(bad, a), InputError);
  EXPECT_THROW(dtw_euclidean(Matrix::Zero(2, 3), Matrix::Zero(3, 3)), InputError);
  EXPECT_THROW(dtw_euclidean(Matrix::Zero(2, 0), Matrix::Zero(2, 3)), InputError);
}

TEST(SampleMotion, MatchesBatchForwardKinematics) {
  const HumanModel model = HumanModel::load_default();
  Matrix positions(kNumDof, 4);
  RandomStream rng(7);
  for (Index i = 0; i < positions.cols(); ++i) {
    positions.col(i) = model.resting_posture();
    for (int d = dof::kTorsoX; d <= dof::kWristY; ++d) {
      if (d != dof::kArmTrans && d != dof::kForeArmTrans && model.is_circular(d)) {
        positions(d, i) += 0.3 * rng.normal();
      }
    }
  }
  const MotionSamples s = sample_motion(model, positions, {0.0, 0.004, 0.02, 0.03});
  Matrix points, quats;
  forward_kinematics_batch(model, positions, &points, &quats);
  for (int k = 0; k < kNumEvaluatedPoints; ++k) {
    // Evaluated points are torso..palm, i.e. model points 1..5 (the pelvis is left out).
    EXPECT_TRUE(s.points.middleRows(3 * k, 3).isApprox(points.middleRows(3 * (k + 1), 3), 1e-15));
  }
  EXPECT_TRUE(s.palm_pose.topRows(3).isApprox(points.middleRows(3 * int(Point::palm), 3), 1e-15));
  EXPECT_TRUE(s.palm_pose.bottomRows(4).isApprox(quats, 1e-15));
  EXPECT_EQ(s.time[1], 0.004);
}

TEST(SampleMotion, RejectsInvalidInput) {
  const HumanModel model = HumanModel::load_default();
  const Matrix q = model.resting_posture().replicate(1, 3);
  EXPECT_THROW(sample_motion(model, Matrix::Zero(22, 3), {0, 1, 2}), InputError);
  EXPECT_THROW(sample_motion(model, q, {0, 1}), InputError);
  EXPECT_THROW(sample_motion(model, q, {0, 1, 1}), InputError);
  EXPECT_THROW(sample_motion(model, Matrix(kNumDof, 0), {}), InputError);
  Matrix nan = q;
  nan(3, 1) = std::nan("");
  EXPECT_THROW(sample_motion(model, nan, {0, 1, 2}), InputError);
}

}  // namespace
}  // namespace reachcast
