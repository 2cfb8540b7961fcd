#include "reachcast/model/kinematics.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "model/detail/joint_centres_batch.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

using testing::read_numbers;
using testing::shared_data;

Configuration config_from_row(const std::vector<double>& row) {
  Configuration q;
  for (int i = 0; i < kNumDof; ++i) q[i] = row.at(dof_csv_columns()[i]);
  return q;
}

// The oracle files hold joint centres computed by an independent implementation of the reference
// model. A wrong axis, sign or offset anywhere in the chain moves these points by centimetres.
TEST(Kinematics, JointCentresMatchIndependentOracle) {
  REACHCAST_REQUIRE_DATA();
  const HumanModel model = HumanModel::load_default();
  const auto oracle_root = shared_data() / "tro2016" / "joint-centres";
  int files = 0;
  for (const char* who : {"human_one", "human_two"}) {
    for (const auto& oracle_file : testing::csv_files(oracle_root / who)) {
      const auto recording = shared_data() / "tro2016" / "training" / who / oracle_file.filename();
      const auto rows = read_numbers(recording);
      const auto expected = read_numbers(oracle_file);
      ASSERT_EQ(rows.size(), expected.size()) << oracle_file;
      KinematicsData data;
      double worst = 0, worst_quat = 0;
      for (size_t f = 0; f < rows.size(); ++f) {
        forward_kinematics(model, config_from_row(rows[f]), &data);
        for (int k = 0; k < kNumPoints; ++k) {
          const Vector3 e(expected[f][1 + 3 * k], expected[f][2 + 3 * k], expected[f][3 + 3 * k]);
          worst = std::max(worst, (data.points[k] - e).norm());
        }
        const Quaternion q = data.palm_orientation();
        const Eigen::Vector4d e(expected[f][19], expected[f][20], expected[f][21], expected[f][22]);
        worst_quat = std::max(worst_quat, (Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()) - e).norm());
      }
      EXPECT_LT(worst, 1e-6) << oracle_file;
      EXPECT_LT(worst_quat, 1e-6) << oracle_file;
      ++files;
    }
  }
  EXPECT_EQ(files, 4);
}

// Central differences of the palm position: an analytic Jacobian with a wrong column fails here.
TEST(Kinematics, PalmJacobianMatchesFiniteDifferences) {
  const HumanModel model = HumanModel::load_default();
  RandomStream rng(7);
  constexpr double kStep = 1e-6, kTol = 1e-7;
  for (int trial = 0; trial < 50; ++trial) {
    Configuration q = model.resting_posture();
    for (int i = 0; i < kNumDof; ++i) q[i] += 0.8 * (rng.uniform() - 0.5);
    KinematicsData data;
    forward_kinematics(model, q, &data);
    Eigen::Matrix<double, 3, kNumDof> jacobian;
    palm_jacobian(model, data, &jacobian);
    for (int i = 0; i < kNumDof; ++i) {
      Configuration qp = q, qm = q;
      qp[i] += kStep;
      qm[i] -= kStep;
      KinematicsData dp, dm;
      forward_kinematics(model, qp, &dp);
      forward_kinematics(model, qm, &dm);
      const Vector3 numeric = (dp.point(Point::palm) - dm.point(Point::palm)) / (2 * kStep);
      EXPECT_LT((numeric - jacobian.col(i)).norm(), kTol) << "DoF " << dof_names()[i];
    }
  }
}

TEST(Kinematics, BatchAgreesWithSingleAndRestingPostureHangsArm) {
  const HumanModel model = HumanModel::load_default();
  Matrix positions(kNumDof, 3);
  for (int c = 0; c < 3; ++c) positions.col(c) = model.resting_posture().array() + 0.1 * c;
  Matrix points, quats;
  forward_kinematics_batch(model, positions, &points, &quats);
  for (int c = 0; c < 3; ++c) {
    KinematicsData data;
    forward_kinematics(model, positions.col(c), &data);
    for (int k = 0; k < kNumPoints; ++k) {
      EXPECT_EQ((points.block<3, 1>(3 * k, c) - data.points[k]).norm(), 0.0);
    }
  }
  // The reference says the resting wrist is about 0.28 m below the pelvis origin.
  KinematicsData rest;
  forward_kinematics(model, model.resting_posture(), &rest);
  EXPECT_NEAR(rest.point(Point::wrist).z() - rest.point(Point::pelvis).z(), -0.28, 0.05);
}

// The batched joint centres (structure of arrays, no frames) must reproduce the per-configuration
// chain value for value, for any count (blocks with a remainder), for angles in all quadrants
// and with every kernel variant this CPU runs.
TEST(Kinematics, BatchedJointCentresEqualSingleExactly) {
  using detail::SimdKernel;
  const HumanModel model = HumanModel::load_default();
  RandomStream rng(5);
  int kernels_run = 0;
  for (const SimdKernel kernel :
       {SimdKernel::best, SimdKernel::baseline, SimdKernel::avx, SimdKernel::avx512}) {
    if (!detail::simd_supported(kernel)) continue;
    ++kernels_run;
    for (const Index n : {Index(1), Index(7), Index(8), Index(37)}) {
      Matrix positions(kNumDof, n);
      for (Index c = 0; c < n; ++c) {
        for (int d = 0; d < kNumDof; ++d) {
          positions(d, c) = model.resting_posture()[d] + 8.0 * (rng.uniform() - 0.5);
        }
      }
      Matrix points(3 * kNumPoints, n);
      detail::joint_centres_batch(model, positions.data(), kNumDof, n, points.data(),
                                  3 * kNumPoints, kernel);
      for (Index c = 0; c < n; ++c) {
        KinematicsData data;
        forward_kinematics(model, positions.col(c), &data);
        for (int k = 0; k < kNumPoints; ++k) {
          for (int e = 0; e < 3; ++e) {
            EXPECT_EQ(points(3 * k + e, c), data.points[k][e]) << "kernel " << int(kernel);
          }
        }
      }
    }
  }
  EXPECT_GE(kernels_run, 2);  // best and baseline run everywhere
}

// The public batch goes through the same kernels.
TEST(Kinematics, ForwardKinematicsBatchGivesTheJointCentres) {
  const HumanModel model = HumanModel::load_default();
  Matrix positions(kNumDof, 11);
  for (Index c = 0; c < 11; ++c) {
    positions.col(c) = model.resting_posture() + 0.05 * double(c) * Vector::Ones(kNumDof);
  }
  Matrix points;
  forward_kinematics_batch(model, positions, &points);
  ASSERT_EQ(points.rows(), 3 * kNumPoints);
  ASSERT_EQ(points.cols(), 11);
  for (Index c = 0; c < 11; ++c) {
    KinematicsData data;
    forward_kinematics(model, positions.col(c), &data);
    for (int k = 0; k < kNumPoints; ++k) {
      for (int e = 0; e < 3; ++e) EXPECT_EQ(points(3 * k + e, c), data.points[k][e]);
    }
  }
}

TEST(HumanModel, RejectsMissingFileAndUnknownDof) {
  EXPECT_THROW(HumanModel::load("/nonexistent/model.urdf"), InputError);
  const HumanModel model = HumanModel::load_default();
  EXPECT_EQ(model.dof_index("rElbowZ"), dof::kElbowZ);
  EXPECT_THROW(model.dof_index("rKnee"), InputError);
}

}  // namespace
}  // namespace reachcast
