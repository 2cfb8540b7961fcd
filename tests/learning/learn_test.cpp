// Learning pipeline on a few real training pairs: finite, non-negative weights whose file round
// trips with the joint limits it was learned with.

#include "reachcast/learning/learn.hpp"

#include <unistd.h>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reachcast/core/error.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

std::vector<RecordingPair> first_pairs(int count) {
  const auto root = testing::tro_training();
  auto pairs = pair_folders((root / "human_one").string(), (root / "human_two").string());
  pairs.resize(std::size_t(count));
  return pairs;
}

/// Limits from the pairs' active recordings (what the CLI does without --limits).
JointLimits limits_of(const std::vector<RecordingPair>& pairs) {
  RecordingOptions reading;
  reading.model = &model();
  std::vector<Recording> active;
  for (const auto& p : pairs) active.push_back(read_configuration_csv(p.active_path, reading));
  JointLimits limits = derive_joint_limits(active, model());
  limits.source = "learn_test";
  return limits;
}

TEST(LearnTest, ThreePairsGiveFiniteNonNegativeWeightsThatRoundTripWithTheirLimits) {
  REACHCAST_REQUIRE_DATA();
  const auto pairs = first_pairs(3);
  const JointLimits limits = limits_of(pairs);
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  LearnOptions options;
  options.sampler.samples = 20;
  options.threads = 2;
  int progress_lines = 0;
  options.progress = [&](const std::string&) { ++progress_lines; };
  const LearnResult result = learn_from_pairs(pairs, &scene, limits, model(), options);
  ASSERT_NE(result.status, LearnResult::Status::no_samples) << result.brief_report();
  EXPECT_GT(progress_lines, 0);
  EXPECT_EQ(result.num_pairs, 3);
  EXPECT_EQ(result.num_demonstrations, 3);
  EXPECT_EQ(result.samples.attempts, result.samples.accepted + result.samples.rejected_collision +
                                         result.samples.rejected_projection);
  EXPECT_TRUE(result.regularizer_auto);
  // Three pairs are three groups to hold out: "auto" picks a candidate of the sweep.
  const auto& sweep = options.cross_validation.regularizers;
  ASSERT_EQ(result.cross_validation.status, CrossValidationResult::Status::ok)
      << result.cross_validation.message;
  EXPECT_NE(std::find(sweep.begin(), sweep.end(), result.regularizer), sweep.end());
  EXPECT_EQ(result.cross_validation.curve.size(), sweep.size());

  ASSERT_EQ(result.weights.weights.size(), FeatureSet{}.names().size());
  for (const auto& [name, w] : result.weights.weights) {
    EXPECT_TRUE(std::isfinite(w)) << name;
    EXPECT_GE(w, 0.0) << name;
  }
  EXPECT_TRUE(result.ioc.weights.allFinite());

  const fs::path file =
      fs::temp_directory_path() / ("reachcast_learn_test_" + std::to_string(::getpid()) + ".json");
  save_weights(result.weights, file.string());
  const FeatureWeights loaded = load_weights(file.string());
  fs::remove(file);
  EXPECT_EQ(loaded.weights, result.weights.weights);
  ASSERT_TRUE(loaded.info.count("joint_limits"));
  const JointLimits back = JointLimits::from_json(loaded.info.at("joint_limits"), "joint_limits");
  EXPECT_EQ(back.lower, limits.lower);
  EXPECT_EQ(back.upper, limits.upper);
  EXPECT_EQ(back.bounded, limits.bounded);
  EXPECT_EQ(back.circular, limits.circular);
  EXPECT_EQ(back.source, limits.source);
  for (const char* key :
       {"objective", "regularizer", "data", "seed", "samples", "demonstrations"}) {
    EXPECT_TRUE(loaded.info.count(key)) << key;
  }
  const auto samples = nlohmann::json::parse(loaded.info.at("samples"));
  EXPECT_EQ(samples.at("accepted").get<long long>(), result.samples.accepted);
  EXPECT_EQ(nlohmann::json::parse(loaded.info.at("seed")).get<std::uint64_t>(),
            options.sampler.seed);
}

TEST(LearnTest, GivenRegularizerIsUsedAndBadTextIsAnInputError) {
  REACHCAST_REQUIRE_DATA();
  EXPECT_EQ(parse_regularizer("auto"), -1.0);
  EXPECT_EQ(parse_regularizer("0.05"), 0.05);
  EXPECT_THROW(parse_regularizer("-1"), InputError);
  EXPECT_THROW(parse_regularizer("0.1x"), InputError);
  EXPECT_THROW(parse_regularizer(""), InputError);
  EXPECT_THROW(parse_regularizer("nan"), InputError);

  const auto pairs = first_pairs(2);
  LearnOptions options;
  options.sampler.samples = 8;
  options.regularizer = "0.5";
  options.ioc.objective = Objective::original;
  const LearnResult result = learn_from_pairs(pairs, nullptr, limits_of(pairs), model(), options);
  EXPECT_FALSE(result.regularizer_auto);
  EXPECT_EQ(result.regularizer, 0.5);
  EXPECT_EQ(result.ioc.status == IocResult::Status::no_samples,
            result.status == LearnResult::Status::no_samples);
  for (const auto& [name, w] : result.weights.weights) EXPECT_TRUE(std::isfinite(w)) << name;
  EXPECT_EQ(nlohmann::json::parse(result.weights.info.at("objective")).get<std::string>(),
            "original");

  EXPECT_THROW(learn_from_pairs({}, nullptr, limits_of(pairs), model(), options), InputError);
}

}  // namespace
}  // namespace reachcast
