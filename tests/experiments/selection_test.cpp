// Which motions the protocols test on: the held-out goal region and the interference selection.
#include "reachcast/experiments/selection.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"
#include "support/data.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::vector<std::string> kNames = {"table_top", "box_a", "box_b", "box_c"};

TEST(HeldOutRegion, DefaultIsTheSmallestRegionWithAtLeastTwoMotions) {
  // box_a: 4, box_b: 1 (too few), box_c: 2, table_top: 3.
  const std::vector<int> regions = {1, 1, 2, 3, 0, 1, 3, 0, 1, 0};
  const RegionChoice c = choose_held_out_region(regions, kNames, "");
  EXPECT_EQ(c.region, 3);
  EXPECT_EQ(c.name, "box_c");
  EXPECT_EQ(c.count, 2);
}

TEST(HeldOutRegion, TiesGoToTheLowestIndex) {
  const std::vector<int> regions = {2, 1, 2, 1, 0, 0, 0};
  EXPECT_EQ(choose_held_out_region(regions, kNames, "").name, "box_a");
}

TEST(HeldOutRegion, RequestedByNameEvenWithOneMotion) {
  const std::vector<int> regions = {1, 1, 2, 3, 3};
  const RegionChoice c = choose_held_out_region(regions, kNames, "box_b");
  EXPECT_EQ(c.region, 2);
  EXPECT_EQ(c.count, 1);
}

TEST(HeldOutRegion, ErrorsNameTheRegions) {
  const std::vector<int> regions = {1, 1, 2};
  try {
    choose_held_out_region(regions, kNames, "shelf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("shelf"));
    EXPECT_THAT(e.what(), HasSubstr("box_a (2)"));
  }
  EXPECT_THROW(choose_held_out_region(regions, kNames, "box_c"), InputError);  // no motion
  EXPECT_THROW(choose_held_out_region({1, 2, 3}, kNames, ""), InputError);     // none with 2
  EXPECT_THROW(choose_held_out_region({1, 1, 1}, kNames, ""), InputError);     // nothing to train
}

/// Joint centres (18 × F) with every point at `p(f)` except those set explicitly.
Matrix points_at(const std::vector<Vector3>& frames) {
  Matrix m(3 * kNumPoints, Index(frames.size()));
  for (size_t f = 0; f < frames.size(); ++f) {
    for (int k = 0; k < kNumPoints; ++k) m.block<3, 1>(3 * k, Index(f)) = frames[f];
  }
  return m;
}

TEST(Interference, SameFrameDistanceOfPartnerBodyToActiveHand) {
  // Active hand moves along x; the partner stands still at (1, 1, 0).
  Matrix active = points_at({{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}});
  Matrix partner = points_at({{1, 1, 0}, {1, 1, 0}, {1, 1, 0}});
  EXPECT_NEAR(partner_hand_distance(active, partner), 1.0, testing::kRoundoff);
  // Only the active wrist and palm count: an active elbow next to the partner does not.
  active.block<3, 1>(3 * int(Point::elbow), 1) = Vector3(1, 1, 0);
  EXPECT_NEAR(partner_hand_distance(active, partner), 1.0, testing::kRoundoff);
  // The partner's torso does not count either (pelvis, shoulder, elbow, wrist, palm do).
  partner.block<3, 1>(3 * int(Point::torso), 0) = Vector3(0, 0, 0.01);
  EXPECT_NEAR(partner_hand_distance(active, partner), 1.0, testing::kRoundoff);
  partner.block<3, 1>(3 * int(Point::elbow), 0) = Vector3(0, 0, 0.2);
  EXPECT_NEAR(partner_hand_distance(active, partner), 0.2, testing::kRoundoff);
  // Same frame only: the partner's palm at frame 2 where the active palm was at frame 0.
  Matrix later = points_at({{5, 5, 5}, {5, 5, 5}, {0, 0, 0.05}});
  EXPECT_GT(partner_hand_distance(points_at({{0, 0, 0}, {3, 0, 0}, {6, 0, 0}}), later), 1.0);
  EXPECT_THROW(partner_hand_distance(active, Matrix(18, 2)), InputError);
}

TEST(Interference, SelectionIsStrictlyBelowTheThresholdAndSkipsMissingPartners) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(select_interfering({0.5, 0.1, nan, 0.3, 0.29}, 0.3), ElementsAre(1, 4));
  EXPECT_TRUE(select_interfering({}, 0.3).empty());
}

TEST(Interference, RecordedPairs) {
  REACHCAST_REQUIRE_DATA();
  const auto dir = testing::tro_training();
  const HumanModel model = HumanModel::load_default();
  const auto pairs = pair_folders((dir / "human_one").string(), (dir / "human_two").string());
  const LoadedPair p = load_pair(pairs.front());
  // Against itself the distance is 0 (the hand is where the hand is).
  EXPECT_NEAR(partner_hand_distance(model, p.active, p.active), 0.0, testing::kRoundoff);
  // A partner moved 5 m away is far.
  Recording far = p.partner;
  far.positions.row(0).array() += 5.0;  // PelvisTransX
  EXPECT_GT(partner_hand_distance(model, p.active, far), 4.0);
  const double d = partner_hand_distance(model, p.active, p.partner);
  EXPECT_GT(d, 0.0);
  EXPECT_LT(d, 2.0);
}

}  // namespace
}  // namespace reachcast
