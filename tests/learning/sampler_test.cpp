// Goalset-PIIRL sampler: determinism, the properties of every accepted sample, the counts, and a
// demonstration whose every sample collides.

#include "reachcast/learning/sampler.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "planning/planning_data.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast {
namespace {

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

const Scene& scene() {
  static const Scene s = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  return s;
}

/// Demonstrations (whole motions) of the first `count` training pairs, in the limits' lift.
std::vector<Demonstration> training_demonstrations(int count) {
  const auto root = testing::tro_training();
  const auto pairs = pair_folders((root / "human_one").string(), (root / "human_two").string());
  RecordingOptions reading;
  reading.model = &model();
  std::vector<Demonstration> demos;
  for (int p = 0; p < count; ++p) {
    LoadedPair pair = load_pair(pairs.at(std::size_t(p)), reading);
    pair.active = wrap_into_limits(pair.active, testing::training_limits(model()));
    for (auto& d : make_demonstrations(pair, model(), &scene(), DemonstrationOptions{}, p)) {
      demos.push_back(std::move(d));
    }
  }
  return demos;
}

/// Deepest penetration of the arm spheres at q into the scene or the partner (test oracle, brute
/// force over every obstacle and capsule), the hand skipping the goal obstacle in the contact
/// window.
double penetration(const Demonstration& demo, const Configuration& q, bool in_window) {
  const ArmSphereLayout layout = arm_sphere_layout(model());
  std::vector<Sphere> spheres(std::size_t(layout.total()));
  KinematicsData fk, partner_fk;
  forward_kinematics(model(), q, &fk);
  arm_spheres(model(), layout, fk, spheres.data());
  forward_kinematics(model(), demo.partner, &partner_fk);
  const PartnerBody body = partner_body(model(), partner_fk);
  double depth = 0.0;
  for (int j = 0; j < layout.total(); ++j) {
    const Sphere& sphere = spheres[std::size_t(j)];
    double d = demo.has_partner ? signed_distance(body, sphere.centre) : 1e9;
    for (int o = 0; o < int(scene().obstacles().size()); ++o) {
      if (in_window && j >= layout.first_hand() && o == demo.goal_obstacle) continue;
      d = std::min(d, scene().obstacles()[std::size_t(o)].signed_distance(sphere.centre));
    }
    depth = std::max(depth, sphere.radius - d);
  }
  return depth;
}

SamplerOptions small_options(int threads) {
  SamplerOptions options;
  options.samples = 10;
  options.threads = threads;
  options.keep_trajectories = true;
  return options;
}

class SamplerTest : public ::testing::Test {
 protected:
  void SetUp() override { REACHCAST_REQUIRE_DATA(); }
  static void SetUpTestSuite() {
    REACHCAST_REQUIRE_DATA();
    demos_ = new std::vector<Demonstration>(training_demonstrations(2));
    result_ = new SamplerResult(sample_demonstrations(*demos_, model(), &scene(),
                                                      testing::training_limits(model()),
                                                      FeatureSet{}, small_options(1)));
  }
  static void TearDownTestSuite() {
    delete demos_;
    delete result_;
  }
  static std::vector<Demonstration>* demos_;
  static SamplerResult* result_;
};
std::vector<Demonstration>* SamplerTest::demos_ = nullptr;
SamplerResult* SamplerTest::result_ = nullptr;

TEST_F(SamplerTest, BitIdenticalForAnyThreadCount) {
  REACHCAST_REQUIRE_DATA();
  const SamplerResult two =
      sample_demonstrations(*demos_, model(), &scene(), testing::training_limits(model()),
                            FeatureSet{}, small_options(2));
  EXPECT_EQ(two.threads, 2);
  ASSERT_EQ(two.data.phi.rows(), result_->data.phi.rows());
  ASSERT_EQ(two.data.phi.cols(), result_->data.phi.cols());
  EXPECT_TRUE((two.data.phi.array() == result_->data.phi.array()).all());
  EXPECT_EQ(two.data.offsets, result_->data.offsets);
  EXPECT_EQ(two.total.attempts, result_->total.attempts);
  EXPECT_EQ(two.total.rejected_collision, result_->total.rejected_collision);
  for (std::size_t d = 0; d < demos_->size(); ++d) {
    ASSERT_EQ(two.trajectories[d].size(), result_->trajectories[d].size());
    for (std::size_t s = 0; s < two.trajectories[d].size(); ++s) {
      EXPECT_TRUE((two.trajectories[d][s].positions.array() ==
                   result_->trajectories[d][s].positions.array())
                      .all());
    }
  }
}

TEST_F(SamplerTest, AcceptedSamplesStartAtTheDemoEndOnTheGoalWithinLimitsCollisionFree) {
  REACHCAST_REQUIRE_DATA();
  const JointLimits& limits = testing::training_limits(model());
  const FeatureSet set;
  FeatureWorkspace ws = set.make_workspace(100);
  Vector phi(set.size());
  KinematicsData fk;
  ASSERT_EQ(result_->status, SamplerResult::Status::ok) << result_->brief_report();
  for (std::size_t d = 0; d < demos_->size(); ++d) {
    const Demonstration& demo = (*demos_)[d];
    const DemonstrationSampling& report = result_->demonstrations[d];
    SCOPED_TRACE(demo.name);
    ASSERT_GE(report.data_index, 0);
    const auto& samples = result_->trajectories[d];
    ASSERT_EQ(Index(samples.size()), result_->data.num_samples(report.data_index));
    const FeatureContext context = feature_context(demo, model(), &scene());
    for (std::size_t s = 0; s < samples.size(); ++s) {
      const Matrix& q = samples[s].positions;
      EXPECT_TRUE((q.col(0).array() == demo.trajectory.positions.col(0).array()).all());
      for (Index i = 0; i < q.cols(); ++i) {
        EXPECT_TRUE(limits.contains(q.col(i), 1e-9)) << "waypoint " << i;
      }
      forward_kinematics(model(), q.col(q.cols() - 1), &fk);
      EXPECT_LT((fk.point(Point::palm) - demo.goal).norm(), 0.01);
      // Features recomputed from the kept trajectory: collision-free and the stored Φ.
      set.evaluate(samples[s], context, &ws, phi);
      if (!report.demonstration_in_collision) {
        EXPECT_FALSE(ws.in_collision);
      } else {
        // Relative rule: nowhere deeper than the demonstration at the same waypoint.
        const Index n = q.cols();
        for (Index i = 0; i < n; ++i) {
          const bool window = double(n - 1 - i) * demo.trajectory.dt <= 0.2 + 1e-9;
          EXPECT_LE(penetration(demo, q.col(i), window),
                    penetration(demo, demo.trajectory.positions.col(i), window) +
                        small_options(1).penetration_tolerance + 1e-12)
              << "waypoint " << i;
        }
      }
      EXPECT_TRUE(
          (phi.array() == result_->data.samples(report.data_index).col(Index(s)).array()).all());
      // A sample is not the demonstration.
      EXPECT_GT((q - demo.trajectory.positions).cwiseAbs().maxCoeff(), 1e-3);
    }
    // The demonstration's own Φ comes first.
    set.evaluate(demo.trajectory, context, &ws, phi);
    EXPECT_TRUE((phi.array() == result_->data.demonstration(report.data_index).array()).all());
    EXPECT_EQ(result_->data.group(report.data_index), demo.group);
  }
}

// The original's limit metric (an option): accepted samples still lie within the limits and end on
// the goal, and the result is still independent of the thread count.
TEST_F(SamplerTest, OriginalLimitMetricKeepsTheGuarantees) {
  REACHCAST_REQUIRE_DATA();
  const JointLimits& limits = testing::training_limits(model());
  SamplerOptions options = small_options(1);
  options.limits_in_sampling_metric = false;
  const SamplerResult one =
      sample_demonstrations(*demos_, model(), &scene(), limits, FeatureSet{}, options);
  options.threads = 2;
  const SamplerResult two =
      sample_demonstrations(*demos_, model(), &scene(), limits, FeatureSet{}, options);
  ASSERT_EQ(one.status, SamplerResult::Status::ok) << one.brief_report();
  EXPECT_TRUE((one.data.phi.array() == two.data.phi.array()).all());
  KinematicsData fk;
  for (std::size_t d = 0; d < demos_->size(); ++d) {
    for (const Trajectory& t : one.trajectories[d]) {
      for (Index i = 0; i < t.positions.cols(); ++i) {
        EXPECT_TRUE(limits.contains(t.positions.col(i), 1e-9)) << "waypoint " << i;
      }
      forward_kinematics(model(), t.positions.col(t.positions.cols() - 1), &fk);
      EXPECT_LT((fk.point(Point::palm) - (*demos_)[d].goal).norm(), 0.01);
    }
  }
}

TEST_F(SamplerTest, CountsAddUp) {
  SamplingCounts sum;
  const int samples = small_options(1).samples;
  for (std::size_t d = 0; d < demos_->size(); ++d) {
    const SamplingCounts& c = result_->demonstrations[d].counts;
    EXPECT_EQ(c.attempts, c.accepted + c.rejected_collision + c.rejected_projection);
    EXPECT_EQ(c.accepted + c.empty_slots, samples);
    EXPECT_LE(c.attempts, Index(samples) * small_options(1).max_attempts);
    EXPECT_EQ(Index(result_->trajectories[d].size()), c.accepted);
    sum += c;
  }
  EXPECT_EQ(sum.attempts, result_->total.attempts);
  EXPECT_EQ(sum.accepted, result_->total.accepted);
  EXPECT_EQ(sum.accepted, result_->data.total_samples());
  EXPECT_EQ(result_->spread.samples, sum.accepted);
}

TEST_F(SamplerTest, SpreadMovesTheEndBeforeAndKeepsPosturesApartAfterTheGoalSet) {
  const SampleSpread& spread = result_->spread;
  const SamplerOptions options = small_options(1);
  // Before the projection the end moves by centimetres; after it the palm is on the goal.
  EXPECT_GT(spread.palm_before_norm, 0.01);
  EXPECT_LE(spread.palm_after_norm, options.goal_set.tolerance);
  // Different postures at the same goal.
  EXPECT_GT(spread.moving_after, 1e-3);
  // Held DoFs get no noise and no projection step: they end exactly where the demonstration does.
  for (int j = 0; j < kNumDof; ++j) {
    if (!options.moving[std::size_t(j)]) {
      EXPECT_EQ(spread.configuration_after[j], 0.0) << j;
    }
  }
}

TEST(SamplerTest2, PartnerIntersectingEverySampleIsReportedNotThrown) {
  REACHCAST_REQUIRE_DATA();
  // Under the strict rule, with one demonstration that is collision-free itself.
  std::vector<Demonstration> demos;
  {
    const FeatureSet set;
    FeatureWorkspace ws = set.make_workspace(100);
    Vector phi(set.size());
    for (const Demonstration& d : training_demonstrations(8)) {
      set.evaluate(d.trajectory, feature_context(d, model(), &scene()), &ws, phi);
      if (!ws.in_collision) {
        demos = {d, d};
        break;
      }
    }
  }
  ASSERT_EQ(demos.size(), 2u) << "no collision-free demonstration among the first 8";
  // The partner stands where the person starts: every sample (which starts there) collides.
  demos[0].name += "/partner-inside";
  demos[0].partner = demos[0].trajectory.positions.col(0);
  demos[0].has_partner = true;
  SamplerOptions options;
  options.samples = 4;
  options.max_attempts = 3;
  options.threads = 2;
  options.strict_collision = true;  // the partner collides with the demonstration too
  const SamplerResult r = sample_demonstrations(
      demos, model(), &scene(), testing::training_limits(model()), FeatureSet{}, options);
  EXPECT_EQ(r.demonstrations[0].status, DemonstrationSamplingStatus::no_samples);
  EXPECT_EQ(r.demonstrations[0].data_index, -1);
  EXPECT_EQ(r.demonstrations[0].counts.accepted, 0);
  EXPECT_EQ(r.demonstrations[0].counts.rejected_collision, 4 * 3);
  EXPECT_EQ(r.demonstrations[0].counts.empty_slots, 4);
  EXPECT_NE(r.demonstrations[1].status, DemonstrationSamplingStatus::no_samples);
  EXPECT_EQ(r.status, SamplerResult::Status::demonstrations_skipped);
  EXPECT_EQ(r.data.num_demonstrations(), 1);
  EXPECT_NE(r.message.find(demos[0].name), std::string::npos);
  EXPECT_NO_THROW(r.data.validate());

  // Alone, it leaves nothing to learn from: a status, not an exception.
  const SamplerResult alone = sample_demonstrations(
      {demos[0]}, model(), &scene(), testing::training_limits(model()), FeatureSet{}, options);
  EXPECT_EQ(alone.status, SamplerResult::Status::no_samples);
  EXPECT_FALSE(alone.usable());
  EXPECT_EQ(alone.data.num_demonstrations(), 0);
}

TEST(SamplerTest2, StrictRuleAcceptsOnlyCollisionFreeSamples) {
  REACHCAST_REQUIRE_DATA();
  const std::vector<Demonstration> demos = training_demonstrations(3);
  SamplerOptions options = small_options(2);
  options.samples = 4;
  options.strict_collision = true;
  const SamplerResult r = sample_demonstrations(
      demos, model(), &scene(), testing::training_limits(model()), FeatureSet{}, options);
  const FeatureSet set;
  FeatureWorkspace ws = set.make_workspace(100);
  Vector phi(set.size());
  for (std::size_t d = 0; d < demos.size(); ++d) {
    for (const Trajectory& t : r.trajectories[d]) {
      set.evaluate(t, feature_context(demos[d], model(), &scene()), &ws, phi);
      EXPECT_FALSE(ws.in_collision) << demos[d].name;
    }
  }
}

TEST(SamplerTest2, OptionsAreValidated) {
  SamplerOptions options;
  EXPECT_NO_THROW(options.validate());
  options.goal_set.tolerance = 6e-3;
  EXPECT_THROW(options.validate(), OptionError);
  options = SamplerOptions{};
  options.samples = 0;
  EXPECT_THROW(options.validate(), OptionError);
  options = SamplerOptions{};
  options.sigma = std::nan("");
  EXPECT_THROW(options.validate(), OptionError);
  options = SamplerOptions{};
  options.moving.fill(false);
  EXPECT_THROW(options.validate(), OptionError);
  options = SamplerOptions{};
  options.penetration_tolerance = -1e-3;
  EXPECT_THROW(options.validate(), OptionError);
}

}  // namespace
}  // namespace reachcast
