// The online protocol end to end on a few recordings: online.csv has the documented header, one
// row per method, goal source, motion, run and observed fraction, oracle rows know the goal, and
// the probabilities are probabilities.
#include "reachcast/experiments/online.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reachcast/features/feature_set.hpp"
#include "reachcast/features/weights.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;

/// A folder of `count` pairs from `first` on (symbolic links to the shared recordings).
fs::path pair_folder(const fs::path& root, const std::string& name, size_t first, size_t count) {
  const fs::path dir = root / name;
  for (const char* person : {"human_one", "human_two"}) {
    fs::create_directories(dir / person);
    const auto files = testing::csv_files(testing::tro_training() / person);
    for (size_t i = first; i < first + count; ++i) {
      fs::create_symlink(files[i], dir / person / files[i].filename());
    }
  }
  return dir;
}

/// Options of a quick run with `weights` (saved as root/w.json): 2 threads, 1-iteration plans of 10
/// waypoints (the online model's β fit replays the training reaches with them).
OnlineExperimentOptions quick_options(const fs::path& root, const Vector& weights) {
  const FeatureSet set;
  save_weights(FeatureWeights::from_vector(set, weights), (root / "w.json").string());
  OnlineExperimentOptions o;
  o.threads = 2;
  o.weights = (root / "w.json").string();
  o.online.first_iterations = 1;
  o.online.iterations = 1;
  o.online.num_waypoints = 10;
  return o;
}

TEST(OnlineExperiment, WritesOneRowPerConditionWithTheDocumentedHeader) {
  REACHCAST_REQUIRE_DATA();
  const fs::path root =
      fs::temp_directory_path() / ("reachcast_online_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path train = pair_folder(root, "train", 0, 8);
  const fs::path test = pair_folder(root, "test", 40, 2);
  const FeatureSet set;
  Vector w = Vector::Zero(set.size());
  w[set.index("smoothness/task_length")] = 1.0;
  const HumanModel model = HumanModel::load_default();
  OnlineExperimentOptions o = quick_options(root, w);
  o.runs = 2;
  o.fractions = {0.3, 0.7};
  o.methods = {"ioc", "min-jerk", "gmm-gmr", "nearest-neighbour"};
  o.online.num_waypoints = 20;
  o.online.first_iterations = 5;
  o.online.iterations = 2;
  const std::string out = (root / "out").string();
  const OnlineExperimentResult r = run_online_experiment(
      train.string(), test.string(), (testing::shared_data() / "tro2016" / "scene.json").string(),
      model, o, out);
  // ioc: 2 motions × 2 runs × 2 fractions × 2 goal sources; the others once per motion.
  EXPECT_EQ(r.rows.size(), size_t(16 + 8 + 8 + 8));
  std::ifstream in(fs::path(out) / "online.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "method,goal_source,motion,run,observed,goal_correct,goal_probability,arrival_error_s,"
            "frames_remainder,dtw_task_remainder,dtw_joints_remainder,latency_ms");
  int lines = 0;
  for (std::string line; std::getline(in, line);) lines++;
  EXPECT_EQ(lines, int(r.rows.size()));
  std::set<std::string> methods;
  for (const auto& row : r.rows) {
    methods.insert(row.method);
    EXPECT_GE(row.goal_probability, 0.0);
    EXPECT_LE(row.goal_probability, 1.0);
    EXPECT_GT(row.frames_remainder, 0);
    // GMM-GMR has no mean motion for a goal class absent from the training pairs (NaN).
    if (row.method != "gmm-gmr") {
      EXPECT_TRUE(std::isfinite(row.dtw_task_remainder)) << row.method << " " << row.motion;
      EXPECT_TRUE(std::isfinite(row.dtw_joints_remainder)) << row.method << " " << row.motion;
    }
    if (row.goal_source == "oracle") {
      EXPECT_EQ(row.goal_correct, 1);
      // The true remaining duration: the predicted end is the recorded one.
      EXPECT_NEAR(row.arrival_error_s, 0.0, 0.03) << row.method;
    }
  }
  EXPECT_EQ(methods.size(), 4u);
  EXPECT_TRUE(fs::exists(fs::path(out) / "report.md"));
  std::ifstream report_file(fs::path(out) / "report.md");
  const std::string report((std::istreambuf_iterator<char>(report_file)),
                           std::istreambuf_iterator<char>());
  for (const char* plot :
       {"online-goal", "online-remainder-dtw", "online-arrival", "online-latency"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / "plots" / (std::string(plot) + ".svg"))) << plot;
    EXPECT_TRUE(fs::exists(fs::path(out) / "plots" / (std::string(plot) + ".csv"))) << plot;
    EXPECT_NE(report.find("plots/" + std::string(plot) + ".svg"), std::string::npos) << plot;
  }
  EXPECT_TRUE(fs::exists(fs::path(out) / "weights.json"));
  // Every option in options.json, the ones not at their defaults in the report.
  std::ifstream options_file(fs::path(out) / "options.json");
  const auto echoed = nlohmann::json::parse(options_file);
  EXPECT_EQ(echoed["online"]["first_iterations"], 5);
  EXPECT_EQ(echoed["runs"], 2);
  EXPECT_NE(report.find("online.first_iterations = 5"), std::string::npos);
  fs::remove_all(root);
}

// A test motion that is also a training reach is its own nearest neighbour: the inferred goal is
// its own, and with the true remaining time (oracle rows) the predicted remainder is its recorded
// rest, up to resampling.
TEST(OnlineExperiment, NearestNeighbourFindsAReachItWasTrainedOn) {
  REACHCAST_REQUIRE_DATA();
  const fs::path root =
      fs::temp_directory_path() / ("reachcast_online_nn_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path train = pair_folder(root, "train", 0, 12);
  const fs::path test = pair_folder(root, "test", 5, 2);
  OnlineExperimentOptions o = quick_options(root, Vector::Ones(FeatureSet().size()));
  o.fractions = {0.2, 0.5, 0.8};
  o.methods = {"nearest-neighbour", "min-jerk"};
  const OnlineExperimentResult r = run_online_experiment(
      train.string(), test.string(), "", HumanModel::load_default(), o, (root / "out").string());
  int nn = 0;
  double min_jerk = 0;
  for (const auto& row : r.rows) {
    const double per_frame = row.dtw_task_remainder / row.frames_remainder;
    if (row.method == "min-jerk" && row.goal_source == "oracle") min_jerk += per_frame;
    if (row.method != "nearest-neighbour") continue;
    ++nn;
    EXPECT_EQ(row.goal_correct, 1) << row.motion << " " << row.observed;
    if (row.goal_source != "oracle") continue;
    EXPECT_NEAR(row.arrival_error_s, 0.0, 1e-6) << row.motion << " " << row.observed;
    EXPECT_LT(per_frame, 1e-3) << row.motion << " " << row.observed;  // under 1 mm per frame
  }
  EXPECT_EQ(nn, 2 * 3 * 2);
  // The certificate is not trivially met: min-jerk's oracle remainders are not the recorded ones.
  EXPECT_GT(min_jerk / (2 * 3), 5e-3);
  fs::remove_all(root);
}

// Single-person recordings of any name (UOLA, 12 columns, no human_two/ and no scene) as both the
// training and the test folder.
TEST(OnlineExperiment, RunsOnSinglePersonRecordings) {
  REACHCAST_REQUIRE_DATA();
  const fs::path root =
      fs::temp_directory_path() / ("reachcast_online_single_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const auto files = testing::csv_files(testing::shared_data() / "uola");
  ASSERT_GE(files.size(), 10u);
  for (size_t i = 0; i < 10; ++i) {
    const fs::path dir = root / (i < 8 ? "train" : "test") / "human_one";
    fs::create_directories(dir);
    fs::create_symlink(files[i], dir / files[i].filename());
  }
  OnlineExperimentOptions o = quick_options(root, Vector::Ones(FeatureSet().size()));
  o.fractions = {0.3, 0.6};
  o.methods = {"min-jerk", "nearest-neighbour", "gmm-gmr"};
  const OnlineExperimentResult r =
      run_online_experiment((root / "train").string(), (root / "test").string(), "",
                            HumanModel::load_default(), o, (root / "out").string());
  EXPECT_EQ(r.rows.size(), size_t(2 * 2 * 2 * 2));  // gmm-gmr needs a scene: skipped
  for (const auto& row : r.rows) {
    EXPECT_TRUE(std::isfinite(row.dtw_task_remainder)) << row.method << " " << row.motion;
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace reachcast
