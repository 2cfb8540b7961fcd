// `reachcast stream` as a user runs it: a recording piped in, with and without the partner's
// columns, one JSON line per update, and a corrupted line in the middle that is reported while
// the updates after it still come.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reachcast/features/feature_set.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/online.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path dir =
      fs::temp_directory_path() / ("reachcast_stream_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

/// A weights file with an online model from the first training pairs.
fs::path weights_file(const HumanModel& model) {
  const auto dir = testing::tro_training();
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  const TrainingData training =
      load_training((dir / "human_one").string(), (dir / "human_two").string(), "", model);
  std::vector<Recording> actives;
  for (size_t i = 0; i < 12; ++i) actives.push_back(training.pairs[i].active);
  const FeatureSet set;
  Vector w = Vector::Zero(set.size());
  w[set.index("smoothness/task_length")] = 1.0;
  w[set.index("smoothness/config_velocity")] = 1e-2;
  FeatureWeights weights = FeatureWeights::from_vector(set, w);
  OnlineModel online;
  online.goals = candidate_goals(model, actives, &scene);
  online.duration = fit_duration_model(model, actives);
  online.beta = 20.0;
  store_online_model(online, &weights);
  const fs::path path = temp_dir() / "weights.json";
  save_weights(weights, path.string());
  return path;
}

TEST(StreamCommand, CorruptedLineIsReportedAndLaterUpdatesStillCome) {
  REACHCAST_REQUIRE_DATA();
  const HumanModel model = HumanModel::load_default();
  const fs::path weights = weights_file(model);
  const auto dir = testing::tro_training();
  const auto active = testing::csv_files(dir / "human_one")[20];
  const auto partner = testing::csv_files(dir / "human_two")[20];
  std::vector<std::string> lines = lines_of(active);
  const std::vector<std::string> other = lines_of(partner);
  ASSERT_EQ(lines.size(), other.size());
  for (size_t i = 0; i < lines.size(); ++i) lines[i] += "," + other[i];  // 100 fields
  const size_t bad = lines.size() / 2;
  lines[bad] = lines[bad].substr(0, lines[bad].find(',')) + ",x" +
               lines[bad].substr(lines[bad].find(',', lines[bad].find(',') + 1));
  const fs::path input = temp_dir() / "input.csv";
  {
    std::ofstream out(input);
    for (const auto& l : lines) out << l << "\n";
  }
  const fs::path output = temp_dir() / "out.jsonl";
  const std::string command = std::string(REACHCAST_CLI) + " stream --weights '" +
                              weights.string() + "' --scene '" +
                              (testing::shared_data() / "tro2016" / "scene.json").string() +
                              "' --waypoints 30 --iterations 4 --set stomp.num_rollouts=6 < '" +
                              input.string() + "' > '" + output.string() + "' 2>/dev/null";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  int errors = 0, updates = 0, after = 0;
  double last_time = -1;
  for (const auto& line : lines_of(output)) {
    const nlohmann::json j = nlohmann::json::parse(line);  // every line is one JSON object
    if (j.contains("error")) {
      EXPECT_EQ(j["line"], int(bad) + 1);
      EXPECT_EQ(j["field"], 2);
      errors++;
      continue;
    }
    updates++;
    after += errors > 0;
    EXPECT_GT(j["time"].get<double>(), last_time);
    last_time = j["time"].get<double>();
    EXPECT_TRUE(j["latency_ms"].is_number());
    EXPECT_EQ(j["status"], "ok");
    EXPECT_TRUE(j["remainder"].is_object());
  }
  EXPECT_EQ(errors, 1);
  const double duration = last_time;
  EXPECT_GE(updates, int(std::floor(duration / 0.1)));
  EXPECT_GT(after, 2);
}

}  // namespace
}  // namespace reachcast
