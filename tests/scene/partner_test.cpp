// The partner seam: the recorded human through the Partner interface is its forward kinematics
// and body capsules, and gives the features of the direct computation bit for bit.

#include "reachcast/scene/partner.hpp"

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/io/recording.hpp"
#include "support/pairs.hpp"

namespace reachcast {
namespace {

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

const LoadedPair& pair() {
  static const LoadedPair p = testing::tro_training_pair(3, model());
  return p;
}

// The partner as the features used it before the seam: forward kinematics of the configuration,
// its joint centres in the distance features' order and the capsules of partner_body().
PartnerState direct_state(const Configuration& q) {
  KinematicsData fk;
  forward_kinematics(model(), q, &fk);
  PartnerState state;
  const Point order[4] = {Point::pelvis, Point::wrist, Point::elbow, Point::shoulder};
  for (int k = 0; k < 4; ++k) state.points[std::size_t(k)] = fk.point(order[k]);
  const PartnerBody body = partner_body(model(), fk);
  state.capsules.assign(body.begin(), body.end());
  return state;
}

bool same_bits(const Vector3& a, const Vector3& b) { return (a.array() == b.array()).all(); }

void expect_same_state(const PartnerState& a, const PartnerState& b) {
  for (int k = 0; k < kNumDistancePoints; ++k) {
    EXPECT_TRUE(same_bits(a.points[std::size_t(k)], b.points[std::size_t(k)])) << "point " << k;
  }
  ASSERT_EQ(a.capsules.size(), b.capsules.size());
  for (std::size_t c = 0; c < a.capsules.size(); ++c) {
    EXPECT_TRUE(same_bits(a.capsules[c].a, b.capsules[c].a)) << "capsule " << c;
    EXPECT_TRUE(same_bits(a.capsules[c].b, b.capsules[c].b)) << "capsule " << c;
    EXPECT_EQ(a.capsules[c].radius, b.capsules[c].radius) << "capsule " << c;
  }
  EXPECT_EQ(a.shapes.size(), b.shapes.size());
}

TEST(DistancePoints, ArePelvisWristElbowShoulder) {
  const std::array<Point, 4> expected = {Point::pelvis, Point::wrist, Point::elbow,
                                         Point::shoulder};
  EXPECT_EQ(distance_points(), expected);
}

TEST(HumanPartnerState, IsForwardKinematicsAndBodyCapsules) {
  REACHCAST_REQUIRE_DATA();
  const Configuration q = pair().partner.positions.col(pair().partner.num_frames() / 2);
  const PartnerState state = human_partner_state(model(), q);
  EXPECT_EQ(state.capsules.size(), std::size_t(kNumPartnerCapsules));
  expect_same_state(state, direct_state(q));
}

// At the recorded frames the interpolation is exact; between them it is linear in time.
TEST(RecordedHumanPartner, StateAtAFrameIsThatFrame) {
  REACHCAST_REQUIRE_DATA();
  const Motion motion = to_motion(pair().partner);
  const RecordedHumanPartner partner(model(), motion);
  for (Index f : {Index(0), motion.num_frames() / 3, motion.num_frames() - 1}) {
    SCOPED_TRACE(f);
    expect_same_state(partner.state_at(motion.times[f]), direct_state(motion.positions.col(f)));
  }
  // Before the first and after the last frame the state is held.
  expect_same_state(partner.state_at(-1.0), direct_state(motion.positions.col(0)));
  expect_same_state(partner.state_at(motion.duration() + 1.0),
                    direct_state(motion.positions.rightCols<1>()));
  const Index f = motion.num_frames() / 2;
  const double t = 0.25 * motion.times[f] + 0.75 * motion.times[f + 1];
  const double a = (t - motion.times[f]) / (motion.times[f + 1] - motion.times[f]);
  const Configuration q = (1 - a) * motion.positions.col(f) + a * motion.positions.col(f + 1);
  const PartnerState between = partner.state_at(t), expected = direct_state(q);
  for (int k = 0; k < kNumDistancePoints; ++k) {
    EXPECT_LT((between.points[std::size_t(k)] - expected.points[std::size_t(k)]).norm(), 1e-12);
  }
}

TEST(RecordedHumanPartner, RejectsAnEmptyMotion) {
  EXPECT_THROW(RecordedHumanPartner(model(), Motion{}), InputError);
}

// Every feature, through the interface and from the direct computation: the same bits.
TEST(RecordedHumanPartner, GivesTheFeaturesOfTheDirectComputationBitForBit) {
  REACHCAST_REQUIRE_DATA();
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  const Trajectory trajectory = to_trajectory(pair().active, 100);
  const RecordedHumanPartner partner(model(), to_motion(pair().partner));
  const FeatureSet set;
  FeatureWorkspace ws = set.make_workspace(100);
  const Vector weights = Vector::LinSpaced(set.size(), 0.5, 2.0);
  for (double t : {0.0, 0.4, 0.9}) {
    SCOPED_TRACE(t);
    FeatureContext through, direct;
    through.model = direct.model = &model();
    through.scene = direct.scene = &scene;
    through.goal_obstacle = direct.goal_obstacle = 0;
    through.partner = partner.state_at(t);
    direct.partner = direct_state(sample_motion_at(partner.motion(), t));
    Vector phi_a(set.size()), phi_b(set.size()), per_a(100), per_b(100);
    const double total_a = set.evaluate_weighted(trajectory, through, weights, &ws, per_a, phi_a);
    const double total_b = set.evaluate_weighted(trajectory, direct, weights, &ws, per_b, phi_b);
    EXPECT_TRUE((phi_a.array() == phi_b.array()).all());
    EXPECT_TRUE((per_a.array() == per_b.array()).all());
    EXPECT_EQ(total_a, total_b);
    // The partner is near enough to matter.
    const int distance = set.find_group("distance");
    EXPECT_GT(phi_a.segment(set.offset(distance), set.terms()[std::size_t(distance)]->size()).sum(),
              0.0);
  }
}

}  // namespace
}  // namespace reachcast
