#include "reachcast/baselines/nearest_neighbour.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "planning/planning_data.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

using testing::training_limits;

Vector3 palm(const HumanModel& model, const Configuration& q) {
  KinematicsData fk;
  forward_kinematics(model, q, &fk);
  return fk.point(Point::palm);
}

class NearestNeighbourTest : public ::testing::Test {
 protected:
  void SetUp() override { REACHCAST_REQUIRE_DATA(); }
  static void SetUpTestSuite() {
    REACHCAST_REQUIRE_DATA();
    model_ = new HumanModel(HumanModel::load_default());
    const JointLimits& limits = training_limits(*model_);
    const auto dir = testing::tro_training();
    const auto pairs = pair_folders((dir / "human_one").string(), (dir / "human_two").string());
    RecordingOptions options;
    options.model = model_;
    std::vector<LoadedPair> loaded;
    for (size_t k = 0; k < pairs.size(); k += 6) {  // 13 of the 73 motions
      LoadedPair p = load_pair(pairs[k], options);
      p.active = wrap_into_limits(p.active, limits);
      loaded.push_back(std::move(p));
    }
    motions_ = new std::vector<TrainingMotion>(training_motions(loaded));
  }
  static void TearDownTestSuite() {
    delete motions_;
    delete model_;
  }

  /// The request a recorded motion answers: its start, its final palm, its duration.
  PredictionRequest request_for(const TrainingMotion& m) const {
    PredictionRequest r;
    r.start = m.active.positions.col(0);
    r.goal = palm(*model_, m.active.positions.col(m.active.num_frames() - 1));
    r.duration = m.active.duration();
    r.partner = std::make_shared<const RecordedHumanPartner>(*model_, to_motion(m.partner));
    r.limits = training_limits(*model_);
    return r;
  }

  static HumanModel* model_;
  static std::vector<TrainingMotion>* motions_;
};
HumanModel* NearestNeighbourTest::model_ = nullptr;
std::vector<TrainingMotion>* NearestNeighbourTest::motions_ = nullptr;

TEST_F(NearestNeighbourTest, IdenticalMotionComesBackUnchanged) {
  REACHCAST_REQUIRE_DATA();
  const NearestNeighbourPredictor predictor(*model_, *motions_);
  for (const TrainingMotion& m : *motions_) {
    const PredictionRequest request = request_for(m);
    const NeighbourMatch match = predictor.nearest(request);
    EXPECT_EQ(match.name, m.name);
    EXPECT_EQ(match.start_distance, 0.0);
    EXPECT_EQ(match.goal_distance, 0.0);
    const Prediction r = predictor.predict(request);
    ASSERT_TRUE(r.usable()) << r.brief_report();
    const Trajectory expected = to_trajectory(m.active, request.num_waypoints);
    EXPECT_EQ(r.trajectory.positions, expected.positions) << m.name;  // no retargeting at all
    EXPECT_NEAR(r.trajectory.dt, expected.dt, testing::kUlps);
    EXPECT_EQ(r.goal_error, 0.0);
  }
}

TEST_F(NearestNeighbourTest, UniformTimeScalingKeepsTheWaypoints) {
  REACHCAST_REQUIRE_DATA();
  const NearestNeighbourPredictor predictor(*model_, *motions_);
  const TrainingMotion& m = motions_->at(2);
  PredictionRequest request = request_for(m);
  request.duration *= 1.5;
  request.num_waypoints = 60;
  const Prediction r = predictor.predict(request);
  EXPECT_EQ(r.trajectory.positions, to_trajectory(m.active, 60).positions);
  EXPECT_NEAR(r.trajectory.duration(), request.duration, testing::kRoundoff);
}

TEST_F(NearestNeighbourTest, LeaveOneOutExcludesTheNamedMotionAndRetargets) {
  REACHCAST_REQUIRE_DATA();
  const NearestNeighbourPredictor predictor(*model_, *motions_);
  const JointLimits& limits = training_limits(*model_);
  for (const TrainingMotion& m : *motions_) {
    const PredictionRequest request = request_for(m);
    const NeighbourMatch match = predictor.nearest(request, m.name);
    EXPECT_NE(match.name, m.name);
    // It is the best of the others.
    for (const TrainingMotion& other : *motions_) {
      if (other.name == m.name) continue;
      const double score =
          (palm(*model_, other.active.positions.col(0)) - palm(*model_, request.start)).norm() +
          (palm(*model_, other.active.positions.col(other.active.num_frames() - 1)) - request.goal)
              .norm();
      EXPECT_LE(match.score, score + 1e-12);
    }
    const Prediction r = predictor.predict_excluding(request, m.name);
    ASSERT_TRUE(r.usable()) << m.name << ": " << r.brief_report();
    EXPECT_NE(r.message.find(match.name), std::string::npos);
    const Matrix& xi = r.trajectory.positions;
    ASSERT_EQ(xi.cols(), request.num_waypoints);
    EXPECT_EQ(Configuration(xi.col(0)), request.start);
    EXPECT_LE((palm(*model_, xi.col(xi.cols() - 1)) - request.goal).norm(), 0.01);
    for (Index i = 0; i < xi.cols(); ++i) {
      EXPECT_TRUE(limits.contains(xi.col(i), 1e-9)) << m.name << " waypoint " << i;
    }
    // Smooth: no waypoint-to-waypoint jump bigger than in the neighbour itself plus the
    // retargeting spread over the motion.
    const Matrix nn = to_trajectory(motions_->at(size_t(match.index)).active, 100).positions;
    const double jump_nn = (nn.rightCols(99) - nn.leftCols(99)).cwiseAbs().maxCoeff();
    const double jump = (xi.rightCols(99) - xi.leftCols(99)).cwiseAbs().maxCoeff();
    EXPECT_LT(jump, jump_nn + 0.1) << m.name;
  }
}

TEST_F(NearestNeighbourTest, CircularDofsAreBroughtIntoTheLiftOfTheStart) {
  REACHCAST_REQUIRE_DATA();
  const TrainingMotion& m = motions_->at(4);
  const NearestNeighbourPredictor predictor(*model_, {m});
  PredictionRequest request = request_for(m);
  request.limits = JointLimits{};  // the lifted start lies outside the limits' lift
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  request.start[dof::kShoulderY1] += kTwoPi;
  request.start[dof::kElbowZ] -= 2.0 * kTwoPi;
  const Prediction r = predictor.predict(request);
  ASSERT_TRUE(r.usable()) << r.brief_report();
  Matrix expected = to_trajectory(m.active, request.num_waypoints).positions;
  expected.row(dof::kShoulderY1).array() += kTwoPi;
  expected.row(dof::kElbowZ).array() -= 2.0 * kTwoPi;
  EXPECT_LT((r.trajectory.positions - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(Configuration(r.trajectory.positions.col(0)), request.start);
}

TEST_F(NearestNeighbourTest, StartOffsetFadesOnArmDofsAndStaysOnHeldDofs) {
  REACHCAST_REQUIRE_DATA();
  const TrainingMotion& m = motions_->at(5);
  const NearestNeighbourPredictor predictor(*model_, {m});
  PredictionRequest request = request_for(m);
  request.limits = JointLimits{};
  request.start[dof::kElbowX] += 0.05;
  request.start[dof::kPelvisTransX] += 0.03;
  const Vector3 shift(0.03, 0.0, 0.0);
  request.goal += shift;  // the pelvis shift moves the recorded end palm by the same amount
  const Prediction r = predictor.predict(request);
  ASSERT_TRUE(r.usable()) << r.brief_report();
  const Matrix& xi = r.trajectory.positions;
  const Matrix original = to_trajectory(m.active, request.num_waypoints).positions;
  EXPECT_EQ(Configuration(xi.col(0)), request.start);
  // Held DoF: the whole motion translated.
  EXPECT_LT((xi.row(dof::kPelvisTransX).array() - original.row(dof::kPelvisTransX).array() - 0.03)
                .abs()
                .maxCoeff(),
            1e-12);
  // Arm DoF: the offset fades; the goal was already met, so nothing else moves the arm much.
  const Index n = xi.cols();
  EXPECT_NEAR(xi(dof::kElbowX, n / 2) - original(dof::kElbowX, n / 2), 0.025, 0.01);
  EXPECT_LE(r.goal_error, 0.01);
}

TEST_F(NearestNeighbourTest, PartnerWeightMakesThePartnerStartDecide) {
  REACHCAST_REQUIRE_DATA();
  NearestNeighbourOptions options;
  options.partner_weight = 1e6;
  const NearestNeighbourPredictor predictor(*model_, *motions_, options);
  const TrainingMotion& query = motions_->at(3);
  const NeighbourMatch match = predictor.nearest(request_for(query), query.name);
  // The score compares the partners' start wrists (a point every partner supplies).
  auto wrist = [&](const Recording& r) {
    KinematicsData fk;
    forward_kinematics(*model_, r.positions.col(0), &fk);
    return Vector3(fk.point(Point::wrist));
  };
  const Vector3 partner = wrist(query.partner);
  EXPECT_GT(match.partner_distance, 0.0);
  for (const TrainingMotion& other : *motions_) {
    if (other.name == query.name) continue;
    EXPECT_LE(match.partner_distance, (wrist(other.partner) - partner).norm() + 1e-9);
  }
}

TEST_F(NearestNeighbourTest, RejectsEmptySetsAndExcludingEverything) {
  REACHCAST_REQUIRE_DATA();
  EXPECT_THROW(NearestNeighbourPredictor(*model_, {}), InputError);
  const TrainingMotion& m = motions_->at(0);
  const NearestNeighbourPredictor predictor(*model_, {m});
  EXPECT_THROW(predictor.nearest(request_for(m), m.name), InputError);
  TrainingMotion broken = m;
  broken.partner.positions.conservativeResize(Eigen::NoChange, 3);
  EXPECT_THROW(NearestNeighbourPredictor(*model_, {broken}), InputError);
  NearestNeighbourOptions options;
  options.partner_weight = -1.0;
  EXPECT_THROW(NearestNeighbourPredictor(*model_, {m}, options), OptionError);
}

// A training pair without a partner (single-person recordings) is a motion without a partner, and
// an identical request still comes back unchanged.
TEST_F(NearestNeighbourTest, SinglePersonTrainingMotionsHaveNoPartner) {
  REACHCAST_REQUIRE_DATA();
  const TrainingMotion& m = motions_->at(0);
  const std::vector<TrainingMotion> single = training_motions({LoadedPair{m.name, m.active, {}}});
  ASSERT_EQ(single.size(), 1u);
  EXPECT_FALSE(single[0].has_partner);
  const NearestNeighbourPredictor predictor(*model_, single);
  PredictionRequest request = request_for(m);
  request.partner.reset();
  const Prediction p = predictor.predict(request);
  ASSERT_TRUE(p.usable()) << p.message;
  EXPECT_LT((p.trajectory.positions.col(0) - m.active.positions.col(0)).cwiseAbs().maxCoeff(),
            1e-9);
}

}  // namespace
}  // namespace reachcast
