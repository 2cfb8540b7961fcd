// Ground-truth recovery on a few real T-RO reaches: reaches planned with known weights are learned
// back by Goalset-PIIRL. Fails if sampling or learning is broken.

#include "reachcast/experiments/recovery.hpp"

#include "reachcast/pipeline.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "support/data.hpp"
#include "support/sanitizer.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

std::vector<LoadedPair> first_pairs(int count) {
  const auto root = testing::tro_training();
  auto pairs = pair_folders((root / "human_one").string(), (root / "human_two").string());
  pairs.resize(std::size_t(count));
  RecordingOptions reading;
  reading.model = &model();
  std::vector<LoadedPair> loaded;
  for (const auto& p : pairs) loaded.push_back(load_pair(p, reading));
  return loaded;
}

/// The study at the paper's sample count: 20 motions, 300 samples each, 200 STOMP iterations
/// (about 15–25 s on 2 threads). Smaller studies were measured to be too noisy for the criterion:
/// with 5–10 motions (40–300 samples, 60–200 iterations) the learned/true DTW ratio ranged 1.2–2.0
/// and the distance cosine 0.01–0.7. This study gives 1.29 / 1.31 (uniform 2.46 / 2.88) and
/// cosines of 0.95 for posture and 1.0 for distance. The limits are those `reachcast recovery`
/// uses, derived from the whole T-RO training folder (the shipped file). With limits derived from
/// the 20 motions alone, and the original's sample projection, the task ratio was 1.51: the study
/// is sensitive to the limits, and docs/results.md says so.
/// In a sanitizer build the same study runs at a small size (3 motions, 20 samples, 30
/// iterations): it checks the memory and arithmetic of every step, not the statistical criterion.
RecoveryOptions study_options() {
  RecoveryOptions options;
  options.motions = testing::sanitizer_size(20, 3);
  options.samples = testing::sanitizer_size(300, 20);
  options.scale_samples = testing::sanitizer_size(options.scale_samples, 10);
  options.stomp.max_iterations = testing::sanitizer_size(options.stomp.max_iterations, 30);
  options.threads = 2;
  return options;
}

// The criterion: predictions with the learned weights are about as close to the synthetic
// demonstrations as re-planning with the true weights (whose distance is STOMP's own randomness),
// and clearly closer than with the uniform vector (the control: it knows the total weight, not
// which features carry it).
//
// The weights themselves are compared per group. Posture and partner-distance terms each describe
// a different DoF or body pair, and learning must close a clear part of the gap between the
// uniform vector's cosine and 1 there. The smoothness terms are not asserted: they are strongly
// correlated on these reaches (within the configuration-space and the task-space terms, their
// differences between IOC samples and demonstration correlate 0.57–0.98). Their cosine was 0 with
// the original's sample projection and is 0.77 with the default one, so it says more about the
// sampler than about learning.
TEST(RecoveryTest, LearnedWeightsPredictAsWellAsTheTrueOnes) {
  REACHCAST_REQUIRE_DATA();
  const RecoveryOptions options = study_options();
  const auto pairs = first_pairs(options.motions);
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  const RecoveryResult result =
      recover(pairs, &scene, JointLimits::load(default_limits_path()), model(), options);
  ASSERT_TRUE(result.usable()) << result.brief_report();
  ASSERT_EQ(result.motions.size(), std::size_t(options.motions)) << result.brief_report();
  ASSERT_EQ(result.true_weights.size(), Index(result.names.size()));
  EXPECT_TRUE(result.learned_weights.allFinite());
  EXPECT_GE(result.learned_weights.minCoeff(), 0.0);
  if (testing::kSanitizerBuild) return;  // the criterion needs the full study

  EXPECT_LT(result.learned.task.mean, 1.5 * result.truth.task.mean) << result.markdown();
  EXPECT_LT(result.learned.joints.mean, 1.5 * result.truth.joints.mean) << result.markdown();
  EXPECT_LT(result.learned.task.mean, result.uniform.task.mean) << result.markdown();
  EXPECT_LT(result.learned.joints.mean, result.uniform.joints.mean) << result.markdown();

  ASSERT_FALSE(result.cosines.empty());
  EXPECT_EQ(result.cosines.front().group, "all");
  const Vector& t = result.true_weights;
  EXPECT_NEAR(result.uniform_cosine(), t.sum() / (std::sqrt(double(t.size())) * t.norm()),
              testing::kRoundoff);
  int asserted = 0;
  for (const GroupCosine& g : result.cosines) {
    if (g.group != "posture" && g.group != "distance") continue;
    ++asserted;
    EXPECT_GT(g.learned, g.uniform + (1.0 - g.uniform) / 3.0) << g.group << "\n"
                                                              << result.markdown();
  }
  EXPECT_EQ(asserted, 2);
}

TEST(RecoveryTest, InvalidTrueWeightsAreInputErrors) {
  RecoveryOptions options;
  options.true_weights = {{"smoothness/no_such_term", 1.0}};
  EXPECT_THROW(options.validate(), InputError);
  options.true_weights = {{"posture/TorsoX", -1.0}};
  EXPECT_THROW(options.validate(), InputError);
  options.true_weights = {{"obstacle/penetration", 1.0}};
  EXPECT_THROW(options.validate(), InputError);
  options.true_weights = {{"posture/TorsoX", 0.0}};
  EXPECT_THROW(options.validate(), InputError);
  options = RecoveryOptions{};
  options.motions = 0;
  EXPECT_THROW(options.validate(), OptionError);
  EXPECT_NO_THROW(RecoveryOptions{}.validate());
}

}  // namespace
}  // namespace reachcast
