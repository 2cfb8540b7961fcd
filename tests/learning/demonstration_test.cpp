// Demonstrations: cutting into sub-motions, history, goal and partner context.

#include "reachcast/learning/demonstration.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"
#include "support/data.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

/// Configuration at time t of the synthetic reach: the elbow and shoulder move linearly from the
/// resting posture, so the palm travels tens of centimetres.
Configuration reach_at(double t, double duration, double amplitude) {
  const double s = std::clamp(t / duration, 0.0, 1.0);
  Configuration q = model().resting_posture();
  q[dof::kPelvisTransZ] = 1.1;
  q[dof::kShoulderX] += amplitude * s;
  q[dof::kElbowZ] += amplitude * s;
  return q;
}

/// The context's partner is the demonstration's partner configuration: its joint centres.
void expect_same_partner(const PartnerState& state, const Configuration& partner) {
  KinematicsData fk;
  forward_kinematics(model(), partner, &fk);
  EXPECT_EQ(state.points[0], fk.point(Point::pelvis));
  EXPECT_EQ(state.points[1], fk.point(Point::wrist));
  EXPECT_EQ(state.points[2], fk.point(Point::elbow));
  EXPECT_EQ(state.points[3], fk.point(Point::shoulder));
  EXPECT_EQ(state.capsules.size(), std::size_t(kNumPartnerCapsules));
}

/// The reach of `duration` s recorded at 100 Hz.
Motion synthetic_motion(double duration, const std::string& name, double amplitude = 0.6) {
  const Index frames = Index(std::llround(duration / 0.01)) + 1;
  Motion m;
  m.name = name;
  m.times = Vector::LinSpaced(frames, 0.0, duration);
  m.positions.resize(kNumDof, frames);
  for (Index f = 0; f < frames; ++f) m.positions.col(f) = reach_at(m.times[f], duration, amplitude);
  return m;
}

TEST(DemonstrationTest, StartTimesFollowTheCutRule) {
  DemonstrationOptions options;
  EXPECT_EQ(demonstration_start_times(1.25, options), std::vector<double>{0.0});
  options.cut = true;
  const auto starts = demonstration_start_times(1.25, options);
  ASSERT_EQ(starts.size(), 5u);
  for (std::size_t k = 0; k < starts.size(); ++k)
    EXPECT_NEAR(starts[k], 0.1 * double(k), testing::kRoundoff);
  // The boundary counts: with 1.2 s the cut at 0.4 s leaves exactly 0.8 s.
  EXPECT_EQ(demonstration_start_times(1.2, options).size(), 5u);
  // A motion shorter than min_remaining is still one demonstration (the whole motion).
  EXPECT_EQ(demonstration_start_times(0.71, options).size(), 1u);
  options.cut_step = 0.0;
  EXPECT_THROW(demonstration_start_times(1.0, options), OptionError);
}

TEST(DemonstrationTest, CutsASyntheticRecordingOfKnownDuration) {
  const Motion active = synthetic_motion(1.25, "[0001-0126]_human1_.csv");
  Motion partner = synthetic_motion(1.25, "[0001-0126]_human2_.csv", -0.4);
  partner.positions.row(dof::kPelvisTransX).array() += 1.0;
  DemonstrationOptions options;
  options.cut = true;
  const auto demos = make_demonstrations(active, &partner, model(), nullptr, options, 7);
  ASSERT_EQ(demos.size(), 5u);

  KinematicsData fk;
  forward_kinematics(model(), active.positions.col(active.num_frames() - 1), &fk);
  for (std::size_t k = 0; k < demos.size(); ++k) {
    const Demonstration& d = demos[k];
    SCOPED_TRACE(d.name);
    EXPECT_EQ(d.group, 7);
    EXPECT_NEAR(d.start_time, 0.1 * double(k), testing::kRoundoff);
    EXPECT_NEAR(d.duration, 1.25 - d.start_time, testing::kRoundoff);
    ASSERT_EQ(d.trajectory.num_waypoints(), 100);
    EXPECT_NEAR(d.trajectory.duration(), d.duration, testing::kRoundoff);
    // Same goal for every sub-motion: the palm at the motion's last frame.
    EXPECT_LT((d.goal - fk.point(Point::palm)).norm(), 1e-12);
    // Waypoints are the recording at their times.
    EXPECT_LT((d.trajectory.positions.col(0) - reach_at(d.start_time, 1.25, 0.6))
                  .lpNorm<Eigen::Infinity>(),
              1e-12);
    EXPECT_LT((d.trajectory.positions.col(99) - active.positions.col(active.num_frames() - 1))
                  .lpNorm<Eigen::Infinity>(),
              1e-12);
    // History: 7 columns at the trajectory's dt before the start, clamped at the first frame.
    ASSERT_EQ(d.history.cols(), 7);
    for (int j = 0; j < 7; ++j) {
      const double t = std::max(0.0, d.start_time - double(7 - j) * d.trajectory.dt);
      EXPECT_LT((d.history.col(j) - reach_at(t, 1.25, 0.6)).lpNorm<Eigen::Infinity>(), 1e-12);
    }
    ASSERT_TRUE(d.has_partner);
    Configuration partner_expected = reach_at(d.start_time, 1.25, -0.4);
    partner_expected[dof::kPelvisTransX] += 1.0;
    EXPECT_LT((d.partner - partner_expected).lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_EQ(d.goal_obstacle, -1);
  }
  // The whole motion starts at rest: its history repeats the first frame.
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(demos[0].history.col(j), active.positions.col(0));
  }
  EXPECT_EQ(demos[0].name, "[0001-0126]@0.00");
  EXPECT_EQ(demos[3].name, "[0001-0126]@0.30");

  const FeatureContext context = feature_context(demos[2], model(), nullptr);
  EXPECT_EQ(context.model, &model());
  ASSERT_TRUE(context.partner.has_value());
  expect_same_partner(*context.partner, demos[2].partner);
  EXPECT_EQ(context.history, demos[2].history);
}

TEST(DemonstrationTest, RecordingWithoutMotionIsAnInputErrorNamingTheFile) {
  Motion still = synthetic_motion(1.0, "still.csv", 0.0);
  try {
    make_demonstrations(still, nullptr, model(), nullptr, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("still.csv"), std::string::npos) << e.what();
  }
  Motion single = synthetic_motion(1.0, "single.csv");
  single.positions = single.positions.leftCols(1).eval();
  single.times = Vector::Zero(1);
  try {
    make_demonstrations(single, nullptr, model(), nullptr, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("single.csv"), std::string::npos) << e.what();
  }
}

TEST(DemonstrationTest, TrainingFolderCounts) {
  REACHCAST_REQUIRE_DATA();
  const auto root = testing::tro_training();
  std::vector<LoadedPair> pairs;
  for (const auto& files :
       pair_folders((root / "human_one").string(), (root / "human_two").string())) {
    pairs.push_back(load_pair(files));
  }
  ASSERT_EQ(pairs.size(), 73u);
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());

  const auto whole = make_demonstrations(pairs, model(), &scene, {});
  EXPECT_EQ(whole.size(), pairs.size());
  DemonstrationOptions options;
  options.cut = true;
  const auto cut = make_demonstrations(pairs, model(), &scene, options);

  // Independent count: 1 + ⌊(T − 0.8)/0.1⌋ sub-motions for T ≥ 0.8 s, 1 otherwise.
  std::size_t expected = 0;
  // The original's frame rule (reference §2): cuts every 10 frames of the 100 Hz resampled motion
  // while ≥ 80 frames remain, F = round(T / 0.01) + 1 frames.
  std::size_t frame_rule = 0;
  for (const auto& p : pairs) {
    const double t = p.active.duration();
    expected += t >= 0.8 ? 1 + std::size_t(std::floor((t - 0.8) / 0.1 + 1e-9)) : 1;
    const long frames = std::lround(t / 0.01) + 1;
    frame_rule += 1;
    for (long k = 10; frames - k >= 80; k += 10) ++frame_rule;
  }
  EXPECT_EQ(cut.size(), expected);
  for (const auto& d : cut) {
    EXPECT_TRUE(d.start_time == 0.0 || d.duration >= 0.8 - 1e-9) << d.name;
    EXPECT_GE(d.goal_obstacle, 0) << d.name;
    EXPECT_TRUE(d.has_partner);
    EXPECT_TRUE(d.trajectory.positions.allFinite());
  }
  options.min_remaining = 0.7;
  const std::size_t cut_07 = make_demonstrations(pairs, model(), &scene, options).size();
  std::cout << "[ counts   ] " << pairs.size() << " recordings: " << whole.size()
            << " demonstrations without cutting, " << cut.size()
            << " with cutting (0.1 s, ≥ 0.8 s remaining); the original's frame rule gives "
            << frame_rule << ", min_remaining 0.7 s gives " << cut_07 << " (paper: 461)\n";
  ::testing::Test::RecordProperty("demonstrations_cut", int(cut.size()));
}

}  // namespace
}  // namespace reachcast
