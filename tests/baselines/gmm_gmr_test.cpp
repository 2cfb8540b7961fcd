// GMM-GMR predictor: feature layout, early classification of separable synthetic classes, the
// shape of a prediction (start, timing, held DoFs, end at the class mean), and a real-data run on
// the 73 T-RO training motions.

#include "reachcast/baselines/gmm_gmr.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"
#include "support/data.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

using namespace dof;

Configuration base_configuration() {
  Configuration q = Configuration::Zero();
  q[kPelvisTransX] = 0.5;
  q[kPelvisTransY] = -0.2;
  q[kPelvisTransZ] = 1.1;
  q[kPelvisRotZ] = 2.0;
  q[kShoulderTransX] = 0.1;
  q[kShoulderTransY] = 0.15;
  q[kShoulderTransZ] = 0.2;
  q[kArmTrans] = 0.35;
  q[kForeArmTrans] = 0.25;
  q[kShoulderY1] = 0.3;
  q[kElbowY] = 0.5;
  return q;
}

// The goal offset of class c (0..2): large, distinct arm configurations.
Configuration goal_offset(int c) {
  Configuration d = Configuration::Zero();
  const double sign[3][4] = {{1, 1, 0, 0}, {-1, 0, 1, 0}, {0, -1, -1, 1}};
  d[kShoulderY1] = 0.8 * sign[c][0];
  d[kShoulderX] = 0.8 * sign[c][1];
  d[kElbowZ] = 0.8 * sign[c][2];
  d[kTorsoX] = 0.3 * sign[c][3];
  d[kPelvisTransX] = 0.05 * sign[c][0];
  return d;
}

// A reach of class c: start near the base, progress sin(πτ/2) (moving from the first frame, so a
// 10 % prefix already shows the direction), frames at irregular times around 100 Hz.
Recording synthetic_motion(int c, RandomStream* rng, double partner_sign = 0.0) {
  Recording r;
  r.path = "synthetic";
  const double duration = 0.9 + 0.4 * rng->uniform();
  Configuration start = base_configuration();
  for (int j = 0; j < kNumDof; ++j) start[j] += 0.01 * rng->normal();
  Configuration goal = start + goal_offset(c);
  for (int j = 0; j < kNumDof; ++j) goal[j] += 0.02 * rng->normal();
  if (partner_sign != 0.0) {  // the partner: same shape, mirrored
    start[kPelvisRotZ] += 1.0;
    goal = start - partner_sign * goal_offset(c);
  }
  double t = 0.0;
  std::vector<Vector> cols;
  while (true) {
    r.time.push_back(t);
    const double s = std::sin(0.5 * std::numbers::pi * std::min(t / duration, 1.0));
    cols.push_back(start + s * (goal - start));
    if (t >= duration) break;
    t = std::min(duration, t + 0.008 + 0.004 * rng->uniform());
  }
  r.positions.resize(kNumDof, Index(cols.size()));
  for (size_t i = 0; i < cols.size(); ++i) r.positions.col(Index(i)) = cols[i];
  return r;
}

struct SyntheticSet {
  std::vector<Recording> actives, partners;
  std::vector<int> labels;
};

// `per_class` motions of each of the 3 classes; labels 10, 20, 30 (not 0-based on purpose).
SyntheticSet synthetic_set(int per_class, std::uint64_t seed) {
  SyntheticSet s;
  RandomStream rng(seed);
  for (int c = 0; c < 3; ++c) {
    for (int m = 0; m < per_class; ++m) {
      s.actives.push_back(synthetic_motion(c, &rng));
      s.partners.push_back(synthetic_motion(c, &rng, 1.0));
      s.labels.push_back(10 * (c + 1));
    }
  }
  return s;
}

GmmGmrOptions small_options() {
  GmmGmrOptions o;
  o.classification_components = 8;
  o.joint_classification_components = 8;
  o.regression_components = 3;
  o.em.max_iterations = 40;
  o.threads = 1;
  return o;
}

TEST(GmmGmrPoints, LayoutOfTheCompoundFiles) {
  RandomStream rng(1);
  const Recording r = synthetic_motion(0, &rng);
  const Matrix p = gmm_gmr_points(r, 100);
  ASSERT_EQ(p.rows(), 17);
  ASSERT_EQ(p.cols(), 100);
  for (int t = 0; t < 100; ++t) EXPECT_EQ(p(0, t), double(t));
  const auto& dofs = gmm_gmr_dofs();
  const Index last = r.num_frames() - 1;
  for (int k = 0; k < kGmmGmrDofs; ++k) {
    const double first = k < 3 ? r.positions(dofs[size_t(k)], 0) : 0.0;
    EXPECT_NEAR(p(1 + k, 0), k < 3 ? 0.0 : r.positions(dofs[size_t(k)], 0), testing::kRoundoff);
    EXPECT_NEAR(p(1 + k, 99), r.positions(dofs[size_t(k)], last) - first, testing::kRoundoff);
  }
}

TEST(GmmGmrBlend, SmoothRampFromZeroToOne) {
  EXPECT_EQ(gmm_gmr_blend(0.0), 0.0);
  EXPECT_EQ(gmm_gmr_blend(1.0), 1.0);
  const double h = 1e-5;
  EXPECT_NEAR((gmm_gmr_blend(h) - gmm_gmr_blend(0)) / h, 0.0, 1e-8);
  EXPECT_NEAR((gmm_gmr_blend(1) - gmm_gmr_blend(1 - h)) / h, 0.0, 1e-8);
  for (double t = 0.0; t < 1.0; t += 0.01) EXPECT_LE(gmm_gmr_blend(t), gmm_gmr_blend(t + 0.01));
}

TEST(GmmGmrModel, SeparableClassesFromTenPercent) {
  const SyntheticSet train = synthetic_set(20, 101);
  const GmmGmrModel p = GmmGmrModel::fit(train.actives, nullptr, train.labels, small_options());
  ASSERT_TRUE(p.usable()) << p.message();
  EXPECT_EQ(p.labels(), (std::vector<int>{10, 20, 30}));
  EXPECT_EQ(p.prefix_points(0.1), 10);
  EXPECT_EQ(p.prefix_points(0.3), 30);
  EXPECT_EQ(p.prefix_points(0.001), 1);
  const SyntheticSet test = synthetic_set(4, 202);  // motions not seen in training
  for (size_t i = 0; i < test.actives.size(); ++i) {
    for (double fraction : {0.1, 0.3, 1.0})
      EXPECT_EQ(p.classify(test.actives[i], nullptr, fraction), test.labels[i])
          << "motion " << i << " at " << fraction;
  }
}

TEST(GmmGmrModel, JointVariantUsesThePartner) {
  const SyntheticSet train = synthetic_set(20, 303);
  const GmmGmrModel p =
      GmmGmrModel::fit(train.actives, &train.partners, train.labels, small_options());
  ASSERT_TRUE(p.usable()) << p.message();
  EXPECT_TRUE(p.joint());
  const SyntheticSet test = synthetic_set(3, 404);
  for (size_t i = 0; i < test.actives.size(); ++i)
    EXPECT_EQ(p.classify(test.actives[i], &test.partners[i], 0.1), test.labels[i]);
  EXPECT_THROW(p.classify(test.actives[0], nullptr, 0.1), InputError);
  // The partner alone carries the class: an active motion of another class with the right
  // partner still scores worse than with the matching active.
  const Vector matched = p.class_log_likelihoods(test.actives[0], &test.partners[0], 0.3);
  const Vector mixed = p.class_log_likelihoods(test.actives.back(), &test.partners[0], 0.3);
  EXPECT_GT(matched.maxCoeff(), mixed.maxCoeff());
}

TEST(GmmGmrModel, PredictionStartsAtTheObservedStartAndEndsAtTheClassMean) {
  const SyntheticSet train = synthetic_set(20, 505);
  const GmmGmrModel p = GmmGmrModel::fit(train.actives, nullptr, train.labels, small_options());
  ASSERT_TRUE(p.usable()) << p.message();
  RandomStream rng(606);
  const Recording observed = synthetic_motion(1, &rng);
  int recognised = -1;
  const int n = 73;
  const Trajectory traj = p.predict(observed, nullptr, 0.1, n, &recognised);
  EXPECT_EQ(recognised, 20);
  ASSERT_EQ(traj.positions.rows(), kNumDof);
  ASSERT_EQ(traj.num_waypoints(), n);
  EXPECT_NEAR(traj.duration(), observed.duration(), testing::kRoundoff);
  EXPECT_LT((traj.positions.col(0) - observed.positions.col(0)).norm(), 1e-12);
  for (int dof : {kPelvisRotX, kPelvisRotY, kShoulderTransX, kShoulderTransY, kShoulderTransZ,
                  kArmTrans, kForeArmTrans})
    for (int j = 0; j < n; ++j) EXPECT_EQ(traj.positions(dof, j), observed.positions(dof, 0));
  // End = regressed class mean at the last time index (pelvis translation from the start).
  const Matrix& mean = p.class_mean(20);
  const auto& dofs = gmm_gmr_dofs();
  for (int k = 0; k < kGmmGmrDofs; ++k) {
    const double base = k < 3 ? observed.positions(dofs[size_t(k)], 0) : 0.0;
    EXPECT_NEAR(traj.positions(dofs[size_t(k)], n - 1), base + mean(k, 99), testing::kRoundoff);
  }
  // The class mean reaches the class goal: the observed goal is within the noise of the data.
  const Index last = observed.num_frames() - 1;
  for (int dof : {kShoulderY1, kShoulderX, kElbowZ})
    EXPECT_NEAR(traj.positions(dof, n - 1), observed.positions(dof, last), 0.1);
}

TEST(GmmGmrModel, RejectsInvalidInput) {
  const SyntheticSet train = synthetic_set(2, 707);
  std::vector<int> short_labels(train.labels.begin(), train.labels.end() - 1);
  EXPECT_THROW(GmmGmrModel::fit(train.actives, nullptr, short_labels, small_options()), InputError);
  const GmmGmrModel p = GmmGmrModel::fit(train.actives, nullptr, train.labels, small_options());
  EXPECT_THROW(p.classify(train.actives[0], nullptr, 0.0), InputError);
  EXPECT_THROW(p.classify(train.actives[0], nullptr, 1.5), InputError);
  GmmGmrOptions bad = small_options();
  bad.regression_components = 0;
  EXPECT_THROW(bad.validate(), OptionError);
}

TEST(GmmGmrModel, TroTrainingMotionsClassifyMostlyCorrectlyFromThirtyPercent) {
  REACHCAST_REQUIRE_DATA();
  const auto dir = testing::tro_training();
  const HumanModel model = HumanModel::load_default();
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  std::vector<Recording> actives;
  std::vector<int> labels;
  for (const RecordingPair& pair :
       pair_folders((dir / "human_one").string(), (dir / "human_two").string())) {
    actives.push_back(read_configuration_csv(pair.active_path));
    labels.push_back(goal_class(model, scene, actives.back()));
  }
  ASSERT_EQ(actives.size(), 73u);
  GmmGmrOptions o;
  o.classification_components = 20;
  o.regression_components = 5;
  o.em.max_iterations = 50;
  const GmmGmrModel p = GmmGmrModel::fit(actives, nullptr, labels, o);
  ASSERT_TRUE(p.usable()) << p.message();
  EXPECT_GE(p.labels().size(), 2u);
  int correct = 0;
  for (size_t i = 0; i < actives.size(); ++i)
    correct += p.classify(actives[i], nullptr, 0.3) == labels[i];
  const double rate = double(correct) / double(actives.size());
  std::printf("training motions classified correctly from 30 %%: %d / %zu\n", correct,
              actives.size());
  // Resubstitution: each motion is in its class's training data, so most are recognised.
  EXPECT_GT(rate, 0.5);
}

}  // namespace
}  // namespace reachcast
