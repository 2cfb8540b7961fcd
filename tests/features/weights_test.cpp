#include "reachcast/features/weights.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "support/errors.hpp"

#include "reachcast/core/error.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/features/normalization.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

// A folder per process and test (tests may run in parallel processes).
fs::path temp_dir() {
  const fs::path dir =
      fs::temp_directory_path() / ("reachcast_weights_test_" + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

using testing::error_of;

// ---------------------------------------------------------------------------------------------
// Normalisation

TEST(Normalization, RangeScalesToUnitIntervalAndReportsConstantFeatures) {
  const std::vector<std::string> names = {"a", "b", "c"};
  Matrix phis(3, 4);
  phis << 1, 3, 2, 5,       //
      7, 7, 7, 7,           //
      -2, 0.5, 0.25, -1.0;  //
  const FeatureNormalization n = normalization_from_range(phis, names);
  EXPECT_EQ(n.mode, FeatureNormalization::Mode::range);
  EXPECT_DOUBLE_EQ(n.scale[0], 1.0 / 4.0);
  EXPECT_EQ(n.scale[1], 0.0);
  EXPECT_DOUBLE_EQ(n.scale[2], 1.0 / 2.5);
  EXPECT_EQ(n.zero_range, std::vector<std::string>{"b"});
  for (Index s = 0; s < 4; ++s) {
    const Vector x = n.normalized(phis.col(s));
    EXPECT_GE(x.minCoeff(), 0.0);
    EXPECT_LE(x.maxCoeff(), 1.0);
  }
  EXPECT_DOUBLE_EQ(n.normalized(phis.col(3))[0], 1.0);
  EXPECT_DOUBLE_EQ(n.normalized(phis.col(0))[2], 0.0);
  EXPECT_THROW(normalization_from_range(phis, {"a", "b"}), InputError);
  EXPECT_THROW(normalization_from_range(Matrix(3, 0), names), InputError);
}

TEST(Normalization, FixedUsesTheReferenceConstants) {
  const FeatureSet set;
  Configuration range = Configuration::Constant(2.0);
  range[dof::kElbowZ] = 0.5;
  const FeatureNormalization n = fixed_normalization(set.names(), range);
  EXPECT_EQ(n.mode, FeatureNormalization::Mode::fixed);
  EXPECT_EQ(n.scale[set.index("smoothness/config_length")], 0.1519);
  EXPECT_EQ(n.scale[set.index("smoothness/config_jerk")], 8.65e-11);
  EXPECT_EQ(n.scale[set.index("smoothness/task_length")], 32.9508 / 100);
  EXPECT_EQ(n.scale[set.index("smoothness/task_jerk")], 9.62e-08);
  EXPECT_EQ(n.scale[set.index("distance/wrist-wrist")], 1.0);
  EXPECT_DOUBLE_EQ(n.scale[set.index("posture/rElbowZ")], 1.0 / (0.5 * 70));
  EXPECT_DOUBLE_EQ(n.scale[set.index("posture/TorsoX")], 1.0 / (2.0 * 70));
  EXPECT_EQ(n.scale[set.index("obstacle/penetration")], 1.0);
  range[dof::kWristY] = 0.0;
  EXPECT_NE(error_of([&] { fixed_normalization(set.names(), range); }).find("rWristY"),
            std::string::npos);
  EXPECT_THROW(fixed_normalization({"nope"}, range), InputError);
}

// ---------------------------------------------------------------------------------------------
// Weights file

FeatureWeights sample_weights(const FeatureSet& set) {
  Vector w(set.size());
  for (int k = 0; k < set.size(); ++k) w[k] = 0.1 * k + 1.0 / 3.0;
  Matrix phis(set.size(), 3);
  phis.setRandom();
  phis.row(10).setConstant(2.0);
  FeatureWeights fw =
      FeatureWeights::from_vector(set, w, normalization_from_range(phis, set.names()));
  fw.info["joint_limits"] = R"({"lower":[0.1,-0.2],"upper":[1.5,2.25]})";
  fw.info["seed"] = "1437922374";
  fw.info["objective"] = R"("log-likelihood")";
  return fw;
}

TEST(Weights, JsonRoundTripKeepsEverything) {
  const FeatureSet set;
  const FeatureWeights fw = sample_weights(set);
  const fs::path file = temp_dir() / "weights.json";
  save_weights(fw, file.string());
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
  const FeatureWeights back = load_weights(file.string());
  EXPECT_EQ(back.source, file.string());
  EXPECT_EQ(back.weights, fw.weights);  // exact: JSON numbers round trip
  EXPECT_EQ(back.normalization.mode, fw.normalization.mode);
  EXPECT_EQ(back.normalization.names, fw.normalization.names);
  EXPECT_EQ(back.normalization.scale, fw.normalization.scale);
  EXPECT_EQ(back.normalization.offset, fw.normalization.offset);
  EXPECT_EQ(back.normalization.zero_range, fw.normalization.zero_range);
  ASSERT_EQ(back.info.size(), 3u);
  EXPECT_EQ(nlohmann::json::parse(back.info.at("joint_limits")),
            nlohmann::json::parse(fw.info.at("joint_limits")));
  EXPECT_EQ(back.info.at("seed"), "1437922374");
  EXPECT_EQ(back.info.at("objective"), "\"log-likelihood\"");
  EXPECT_EQ(back.effective_weights(set), fw.effective_weights(set));

  // The file is the documented format.
  std::ifstream in(file);
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc["weights"]["posture/rElbowZ"].get<double>(), fw.weights.at("posture/rElbowZ"));
  EXPECT_EQ(doc["normalization"]["mode"], "range");
  EXPECT_EQ(doc["joint_limits"]["upper"][1].get<double>(), 2.25);
}

TEST(Weights, EffectiveWeightsFoldTheScaleAndListMissingFeatures) {
  const FeatureSet set;
  FeatureWeights fw;
  fw.weights["smoothness/config_jerk"] = 2.0;
  fw.weights["posture/rElbowZ"] = 3.0;
  fw.normalization = fixed_normalization(set.names(), Configuration::Constant(1.5));
  WeightMatch match;
  const Vector w = fw.effective_weights(set, &match);
  ASSERT_EQ(w.size(), set.size());
  const int jerk = set.index("smoothness/config_jerk");
  EXPECT_DOUBLE_EQ(w[jerk], 2.0 * 8.65e-11);
  EXPECT_DOUBLE_EQ(w[set.index("posture/rElbowZ")], 3.0 / (1.5 * 70));
  EXPECT_EQ(w.cwiseAbs().sum(), std::abs(w[jerk]) + std::abs(w[set.index("posture/rElbowZ")]));
  EXPECT_EQ(match.missing.size(), std::size_t(set.size() - 2));
  EXPECT_TRUE(match.ignored.empty());

  // Mode none: scale 1.
  fw.normalization = {};
  EXPECT_EQ(fw.effective_weights(set)[jerk], 2.0);

  // A known feature the set disables is ignored and reported.
  FeatureSetOptions o;
  o.groups = {"smoothness", "distance", "obstacle"};
  const FeatureSet no_posture(o);
  fw.effective_weights(no_posture, &match);
  EXPECT_EQ(match.ignored, std::vector<std::string>{"posture/rElbowZ"});
}

TEST(Weights, UnknownNameIsAnInputErrorNamingFileAndName) {
  const FeatureSet set;
  const fs::path file = temp_dir() / "w.json";
  write_text(file, R"({"weights": {"smoothness/config_jerk": 1, "distance/knee-knee": 2}})");
  const FeatureWeights fw = load_weights(file.string());
  const std::string m = error_of([&] { fw.effective_weights(set); });
  EXPECT_NE(m.find(file.string()), std::string::npos) << m;
  EXPECT_NE(m.find("distance/knee-knee"), std::string::npos) << m;
}

TEST(Weights, MalformedFilesAreInputErrors) {
  const fs::path dir = temp_dir();
  auto load_text = [&](const std::string& text) {
    write_text(dir / "bad.json", text);
    return error_of([&] { load_weights((dir / "bad.json").string()); });
  };
  const std::string path = (dir / "bad.json").string();
  for (const std::string& m :
       {load_text("{not json"), load_text("[1, 2]"), load_text(R"({"w": {}})"),
        load_text(R"({"weights": [1]})"),
        load_text(R"({"weights": {"smoothness/config_jerk": "1"}})"),
        load_text(R"({"weights": {}, "normalization": {"mode": "zscore", "scale": {}}})"),
        load_text(R"({"weights": {}, "normalization": {"mode": "range"}})"),
        load_text(
            R"({"weights": {}, "normalization": {"mode": "range", "scale": {"a": null}}})")}) {
    EXPECT_NE(m.find(path), std::string::npos) << m;
  }
  EXPECT_NE(load_text(R"({"weights": {"smoothness/config_jerk": "1"}})")
                .find("weights.smoothness/config_jerk"),
            std::string::npos);
  EXPECT_NE(load_text(R"({"weights": {}, "normalization": {"mode": "zscore"}})").find("zscore"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_weights((dir / "missing.json").string()); }).find("missing.json"),
            std::string::npos);
}

TEST(Weights, WeightWithoutScaleIsAnInputError) {
  const FeatureSet set;
  FeatureWeights fw;
  fw.source = "w.json";
  fw.weights["smoothness/config_jerk"] = 1.0;
  fw.weights["smoothness/config_length"] = 0.0;
  fw.normalization.mode = FeatureNormalization::Mode::range;
  fw.normalization.names = {"smoothness/config_length"};
  fw.normalization.scale = Vector::Ones(1);
  const std::string m = error_of([&] { fw.effective_weights(set); });
  EXPECT_NE(m.find("smoothness/config_jerk"), std::string::npos) << m;
  fw.weights["smoothness/config_jerk"] = 0.0;
  EXPECT_TRUE(fw.effective_weights(set).isZero(0.0));
}

TEST(Weights, SaveCreatesMissingFoldersAndLeavesNoTemporaryFile) {
  const FeatureSet set;
  const fs::path file = temp_dir() / "no" / "such" / "dir" / "w.json";
  fs::remove_all(temp_dir() / "no");
  save_weights(sample_weights(set), file.string());
  EXPECT_EQ(load_weights(file.string()).weights, sample_weights(set).weights);
  EXPECT_EQ(std::distance(fs::directory_iterator(file.parent_path()), fs::directory_iterator()), 1);
  FeatureWeights bad;
  bad.info["x"] = "{broken";
  EXPECT_THROW(save_weights(bad, (temp_dir() / "x.json").string()), InputError);
  EXPECT_FALSE(fs::exists(temp_dir() / "x.json"));
  EXPECT_THAT(error_of([&] { save_weights(sample_weights(set), temp_dir().string()); }),
              HasSubstr("exists and is a folder"));
}

// Two threads saving the same file never share a temporary file: both finish, and the file is
// one of the two complete versions.
TEST(Weights, ConcurrentSavesOfTheSameFileBothFinish) {
  const FeatureSet set;
  const fs::path file = temp_dir() / "concurrent" / "w.json";
  FeatureWeights a = sample_weights(set), b = sample_weights(set);
  b.info["run"] = "2";
  int failures = 0;
  int other_failures = 0;
  std::thread other([&] {
    for (int i = 0; i < 50; ++i) {
      try {
        save_weights(a, file.string());
      } catch (const InputError&) {
        ++other_failures;
      }
    }
  });
  for (int i = 0; i < 50; ++i) {
    try {
      save_weights(b, file.string());
    } catch (const InputError&) {
      ++failures;
    }
  }
  other.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(other_failures, 0);
  const FeatureWeights back = load_weights(file.string());
  EXPECT_EQ(back.weights, a.weights);  // the same in both versions
  EXPECT_TRUE(back.info.count("run") == 0 || back.info.at("run") == "2");
  EXPECT_EQ(std::distance(fs::directory_iterator(file.parent_path()), fs::directory_iterator()), 1);
}

TEST(Weights, InputBeyondTheReadersLimitsIsRefused) {
  const fs::path dir = temp_dir();
  auto load_text = [&](const std::string& text) {
    write_text(dir / "bad.json", text);
    return error_of([&] { load_weights((dir / "bad.json").string()); });
  };
  EXPECT_THAT(load_text(R"({"weights": {"smoothness/config_jerk": 1e400}})"),
              HasSubstr("out of the range of a double"));
  EXPECT_THAT(
      load_text(R"({"weights": )" + std::string(100000, '[') + std::string(100000, ']') + "}"),
      HasSubstr("nested deeper than the limit of 64 levels"));
  const std::string m = load_text(R"({"weights": {"smoothness/config_jerk": ")" +
                                  std::string(1'000'000, 'x') + R"("}})");
  EXPECT_THAT(m, HasSubstr("(1000000 characters)"));
  EXPECT_LT(m.size(), 300u);
  EXPECT_THAT(load_text(R"({"weights": {"smoothness/config_jerk": )" + std::string(1'000'000, '1')),
              AllOf(HasSubstr("invalid JSON"), ::testing::Not(HasSubstr(std::string(100, '1')))));
  EXPECT_THAT(error_of([&] { load_weights(dir.string()); }), HasSubstr("is a folder"));
}

}  // namespace
}  // namespace reachcast
