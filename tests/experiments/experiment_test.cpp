// A small end-to-end experiment: output layout, one row per (method, replan, motion, run), scores
// recomputed from the written prediction files, the report's tables, determinism over threads.
#include "reachcast/experiments/experiment.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reachcast/baselines/gmm_gmr.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/experiments/report.hpp"
#include "reachcast/experiments/selection.hpp"
#include "reachcast/experiments/viewer_page.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, sep)) out.push_back(cell);
  return out;
}

struct Row {
  std::string method, replan, motion;
  int run = 0;
  double values[kNumMetrics] = {};
  std::string status;
};

std::vector<Row> read_scores(const fs::path& file, std::string* header) {
  std::ifstream in(file);
  std::getline(in, *header);
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    const auto c = split(line, ',');
    EXPECT_EQ(c.size(), 11u) << line;
    if (c.size() != 11) continue;
    Row r;
    r.method = c[0];
    r.replan = c[1];
    r.motion = c[2];
    r.run = std::stoi(c[3]);
    for (int k = 0; k < kNumMetrics; ++k) {
      // At least 9 decimals, so that the table round-trips the scores.
      EXPECT_TRUE(std::regex_match(c[size_t(4 + k)], std::regex(R"(-?\d+\.\d{9,})"))) << c[4 + k];
      r.values[k] = std::stod(c[size_t(4 + k)]);
    }
    r.status = c[10];
    rows.push_back(r);
  }
  return rows;
}

/// A training folder of 3 pairs and a test folder of 2 motions, the second without its partner,
/// from the embedded T-RO subset (symlinks).
struct Folders {
  fs::path root, train, test, out;
  std::vector<std::string> test_names;
};

Folders make_folders() {
  const fs::path data = fs::path(REACHCAST_SOURCE_DIR) / "data" / "tro2016";
  Folders f;
  f.root = fs::temp_directory_path() / ("reachcast_experiment_" + std::to_string(::getpid()));
  fs::remove_all(f.root);
  f.train = f.root / "train";
  f.test = f.root / "test";
  f.out = f.root / "out";
  for (const auto& d : {f.train, f.test}) {
    fs::create_directories(d / "human_one");
    fs::create_directories(d / "human_two");
  }
  const auto ones = testing::csv_files(data / "human_one");
  const auto twos = testing::csv_files(data / "human_two");
  for (size_t i = 0; i < 5; ++i) {
    const fs::path dir = i < 3 ? f.train : f.test;
    fs::create_symlink(ones[i], dir / "human_one" / ones[i].filename());
    if (i != 4) fs::create_symlink(twos[i], dir / "human_two" / twos[i].filename());
    if (i >= 3) f.test_names.push_back(ones[i].stem().string());
  }
  return f;
}

ExperimentOptions small_options() {
  ExperimentOptions o;
  o.runs = 2;
  o.seed = 7;
  o.threads = 2;
  o.learn.sampler.samples = 4;
  o.stomp.max_iterations = 8;
  o.replan.replan_iterations = 2;
  o.methods = {"ioc",        "aggressive",      "min-jerk", "nearest-neighbour",
               "gmm-gmr-10", "gmm-gmr-joint-30"};
  return o;
}

TEST(Experiment, GeneralizationEndToEnd) {
  const Folders f = make_folders();
  const std::string scene = (fs::path(REACHCAST_SOURCE_DIR) / "data/tro2016/scene.json").string();
  const HumanModel model = HumanModel::load_default();
  const ExperimentOptions options = small_options();
  const ExperimentResult result =
      run_generalization(f.train.string(), f.test.string(), scene, model, options, f.out.string());

  // Layout.
  for (const char* file : {"scores.csv", "report.md", "weights-noreplan.json",
                           "weights-replan.json", "plots/dtw_task.svg", "plots/dtw_joints.svg"}) {
    EXPECT_TRUE(fs::is_regular_file(f.out / file)) << file;
  }
  // Every figure as SVG with its data as CSV, and the script that redraws them.
  int path_plots = 0, figures = 0;
  for (const auto& e : fs::directory_iterator(f.out / "plots")) {
    if (e.path().extension() != ".svg") continue;
    figures++;
    path_plots += e.path().filename().string().rfind("paths-", 0) == 0;
    EXPECT_THAT(slurp(e.path()), HasSubstr("</svg>"));
    fs::path csv = e.path();
    csv.replace_extension(".csv");
    EXPECT_THAT(slurp(csv), HasSubstr("panel,panel_title,")) << csv;
  }
  EXPECT_EQ(path_plots, 2);
  for (const std::string name : {"palm-error", "ioc-vs-min-jerk", "weights"}) {
    EXPECT_TRUE(fs::is_regular_file(f.out / "plots" / (name + ".svg"))) << name;
  }
  for (const auto& name : f.test_names) {
    for (const std::string kind : {"speed-", "scene-", "paths-"}) {
      EXPECT_TRUE(fs::is_regular_file(f.out / "plots" / (kind + file_safe(name) + ".svg")))
          << kind << name;
    }
  }
  EXPECT_THAT(slurp(f.out / "plots" / "redraw.py"), HasSubstr("import matplotlib"));

  // One row per (method, replan, motion, run): stochastic methods both conditions and every run,
  // deterministic ones run 0 without re-planning, the joint GMM only with a partner.
  std::string header;
  const std::vector<Row> rows = read_scores(f.out / "scores.csv", &header);
  EXPECT_EQ(header,
            "method,replan,motion,run,dtw_task,dtw_joints,sal_task,sal_joints,sparc_task,"
            "sparc_joints,status");
  std::set<std::tuple<std::string, std::string, std::string, int>> expected, found;
  for (const auto& motion : f.test_names) {
    for (const char* m : {"ioc", "aggressive"}) {
      for (const char* replan : {"no", "yes"}) {
        for (int k = 0; k < options.runs; ++k) expected.insert({m, replan, motion, k});
      }
    }
    for (const char* m : {"min-jerk", "nearest-neighbour", "gmm-gmr-10"}) {
      expected.insert({m, "no", motion, 0});
    }
  }
  expected.insert({"gmm-gmr-joint-30", "no", f.test_names[0], 0});
  for (const auto& r : rows) {
    EXPECT_TRUE(found.insert({r.method, r.replan, r.motion, r.run}).second) << r.motion;
  }
  EXPECT_EQ(found, expected);
  EXPECT_EQ(result.rows.size(), rows.size());

  // Scores recomputed from the written files equal the table.
  RecordingOptions raw;
  raw.unwrap = false;
  raw.repair_euler = false;
  std::map<std::string, Motion> recorded;
  for (const auto& name : f.test_names) {
    recorded[name] =
        to_motion(read_configuration_csv((f.test / "human_one" / (name + ".csv")).string()));
  }
  for (const auto& r : rows) {
    const fs::path file = f.out / "predictions" /
                          (r.method + (r.replan == "yes" ? "-replan" : "-noreplan")) /
                          (r.motion + "-run" + std::to_string(r.run) + ".csv");
    ASSERT_TRUE(fs::is_regular_file(file)) << file;
    const Recording p = read_configuration_csv(file.string(), raw);
    Trajectory t;
    t.positions = p.positions;
    t.dt = p.duration() / double(p.num_frames() - 1);
    EXPECT_NEAR(t.duration(), recorded[r.motion].duration(), 1e-9) << file;
    const MotionScores s = score_prediction(model, recorded[r.motion], t);
    const double again[kNumMetrics] = {s.dtw_task,   s.dtw_joints, s.sal_task,
                                       s.sal_joints, s.sparc_task, s.sparc_joints};
    for (int k = 0; k < kNumMetrics; ++k) {
      EXPECT_NEAR(r.values[k], again[k], 1e-7 * (1.0 + std::abs(again[k]))) << file << " " << k;
    }
    EXPECT_FALSE(r.status.empty());
  }

  // The report: a table per metric, GMM accuracy, the ioc vs min-jerk line, the plots.
  const std::string report = slurp(f.out / "report.md");
  for (int metric = 0; metric < kNumMetrics; ++metric) {
    const auto at = report.find(std::string("### ") + metric_title(metric));
    ASSERT_NE(at, std::string::npos) << metric_title(metric);
    EXPECT_NE(report.find("| Method | no: μ |", at), std::string::npos);
    EXPECT_NE(report.find("| ioc |", at), std::string::npos);
  }
  EXPECT_THAT(report, HasSubstr("GMM-GMR early classification"));
  EXPECT_THAT(report, HasSubstr("vs min-jerk"));
  EXPECT_THAT(report, HasSubstr("seed: 7"));
  EXPECT_THAT(report, HasSubstr("without a partner file"));
  EXPECT_THAT(report, HasSubstr("plots/dtw_task.svg"));
  EXPECT_THAT(report, HasSubstr("plots/weights.svg"));
  EXPECT_THAT(report, HasSubstr("`python3 plots/redraw.py`"));
  // Nothing of the machine that ran it and nothing outside the repository: no absolute path
  // (the inputs are in a temporary folder), no design document.
  EXPECT_FALSE(std::regex_search(report, std::regex(R"((^|[\s(="'`])/[^\s/])"))) << report;
  EXPECT_THAT(report, Not(HasSubstr("DESIGN.md")));
  EXPECT_THAT(report, HasSubstr("training: ../train (3 pairs)"));
  // One viewer page per test motion, linked relative to the report, holding the recording, the
  // partner and every condition's run-0 prediction.
  if (viewer_available()) {
    for (const auto& name : f.test_names) {
      std::string file = "viewer/" + name + ".html";
      file.erase(
          std::remove_if(file.begin(), file.end(), [](char c) { return c == '[' || c == ']'; }),
          file.end());
      EXPECT_THAT(report, HasSubstr("](" + file + ")"));
      const std::string page = slurp(f.out / file);
      const std::string open = R"(id="reachcast-data">)";
      const auto start = page.find(open) + open.size();
      const auto data =
          nlohmann::json::parse(page.substr(start, page.find("</script>", start) - start));
      size_t expected_bodies = name == f.test_names[0] ? 2 : 1;  // the second has no partner
      for (const auto& r : rows) expected_bodies += r.motion == name && r.run == 0;
      EXPECT_EQ(data["episodes"][0]["bodies"].size(), expected_bodies) << name;
      EXPECT_EQ(data["episodes"][0]["name"], name);
    }
  } else {
    EXPECT_THAT(report, HasSubstr("built without the browser viewer"));
  }
  ASSERT_EQ(result.accuracy.size(), 2u);
  EXPECT_EQ(result.accuracy[0].total, 2);
  EXPECT_EQ(result.accuracy[1].total, 1);

  // An existing output folder is refused without force.
  EXPECT_THROW(
      run_generalization(f.train.string(), f.test.string(), scene, model, options, f.out.string()),
      InputError);

  // The same rows with another method list and thread count: bit-identical.
  ExperimentOptions one = options;
  one.methods = {"aggressive"};
  one.threads = 1;
  const ExperimentResult again = run_generalization(f.train.string(), f.test.string(), scene, model,
                                                    one, (f.root / "again").string());
  std::map<std::tuple<bool, std::string, int>, MotionScores> first;
  for (const auto& r : result.rows) {
    if (r.method == "aggressive") first[{r.replan, r.motion, r.run}] = r.scores;
  }
  ASSERT_EQ(again.rows.size(), first.size());
  for (const auto& r : again.rows) {
    const MotionScores& s = first.at({r.replan, r.motion, r.run});
    EXPECT_EQ(r.scores.dtw_task, s.dtw_task);
    EXPECT_EQ(r.scores.dtw_joints, s.dtw_joints);
    EXPECT_EQ(r.scores.sal_task, s.sal_task);
    EXPECT_EQ(r.scores.sal_joints, s.sal_joints);
  }
  fs::remove_all(f.root);
}

// The protocols' plumbing with the fast deterministic baseline only.
ExperimentOptions min_jerk_only() {
  ExperimentOptions o;
  o.methods = {"min-jerk"};
  o.threads = 2;
  o.plot_motions = 1;
  return o;
}

TEST(Experiment, LeaveOneOutTestsOnTheHeldOutRegionOnly) {
  const fs::path data = fs::path(REACHCAST_SOURCE_DIR) / "data" / "tro2016";
  const fs::path out = fs::temp_directory_path() / ("reachcast_loo_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const HumanModel model = HumanModel::load_default();
  const std::string scene_path = (data / "scene.json").string();
  const Scene scene = Scene::load(scene_path);
  const auto pairs = load_training_pairs(data.string(), model);
  std::vector<int> regions;
  std::vector<std::string> names;
  for (const auto& o : scene.obstacles()) names.push_back(o.name);
  for (const auto& p : pairs) regions.push_back(goal_class(model, scene, p.active));
  const RegionChoice choice = choose_held_out_region(regions, names, "");

  const ExperimentResult r =
      run_leave_one_out(data.string(), scene_path, "", model, min_jerk_only(), out.string());
  std::set<std::string> expected, found;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (regions[i] == choice.region) expected.insert(pairs[i].name);
  }
  for (const auto& row : r.rows) found.insert(row.motion);
  EXPECT_EQ(found, expected);
  EXPECT_THAT(slurp(out / "report.md"), HasSubstr("Held out: " + choice.name));
  EXPECT_THROW(run_leave_one_out(data.string(), scene_path, "no_such_box", model, min_jerk_only(),
                                 (out / "x").string()),
               InputError);
  fs::remove_all(out);
}

TEST(Experiment, InterferenceTestsOnTheSelectedMotionsOnly) {
  const fs::path data = fs::path(REACHCAST_SOURCE_DIR) / "data" / "tro2016";
  const fs::path out = fs::temp_directory_path() / ("reachcast_itf_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const HumanModel model = HumanModel::load_default();
  const auto pairs = load_training_pairs(data.string(), model);
  std::vector<double> distances;
  for (const auto& p : pairs)
    distances.push_back(partner_hand_distance(model, p.active, p.partner));
  std::vector<double> sorted = distances;
  std::sort(sorted.begin(), sorted.end());
  const double threshold = 0.5 * (sorted[2] + sorted[3]);  // the 3 closest
  ASSERT_LT(sorted[2], sorted[3]);

  const ExperimentResult r = run_interference(data.string(), data.string(), "", threshold, model,
                                              min_jerk_only(), out.string());
  std::set<std::string> expected, found;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (distances[i] < threshold) expected.insert(pairs[i].name);
  }
  for (const auto& row : r.rows) found.insert(row.motion);
  EXPECT_EQ(found.size(), 3u);
  EXPECT_EQ(found, expected);
  EXPECT_THROW(run_interference(data.string(), data.string(), "", 1e-6, model, min_jerk_only(),
                                (out / "x").string()),
               InputError);
  fs::remove_all(out);
}

TEST(Experiment, OptionsAreValidated) {
  ExperimentOptions o;
  EXPECT_NO_THROW(o.validate());
  o.runs = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = ExperimentOptions{};
  o.methods = {"ioc", "bogus"};
  EXPECT_THROW(o.validate(), InputError);
  o = ExperimentOptions{};
  o.learn.regularizer = "lots";
  EXPECT_THROW(o.validate(), InputError);
  o = ExperimentOptions{};
  o.threads = 1025;
  EXPECT_THROW(o.validate(), OptionError);
}

// --force replaces files by files and folders by folders: an output that is a file, or a file
// where the experiment writes a folder (or the reverse), is refused before any work, untouched.
TEST(Experiment, ForceNeverReplacesAFileByAFolderOrTheReverse) {
  REACHCAST_REQUIRE_DATA();
  const HumanModel model = HumanModel::load_default();
  const fs::path dir =
      fs::temp_directory_path() / ("reachcast_force_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  std::ofstream(dir / "file") << "keep\n";
  ExperimentOptions o;
  o.force = true;
  const std::string train = testing::tro_training().string();
  const auto run = [&](const fs::path& out) {
    try {
      run_generalization(train, train, "", model, o, out.string());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no InputError)");
  };
  EXPECT_THAT(run(dir / "file"), HasSubstr("exists and is a file"));
  EXPECT_EQ(slurp(dir / "file"), "keep\n");
  EXPECT_THAT(run(dir / "file" / "out"), HasSubstr("exists and is not a folder"));
  std::ofstream(dir / "out" / "predictions") << "keep\n";
  EXPECT_THAT(run(dir / "out"), HasSubstr("predictions: exists and is a file"));
  EXPECT_EQ(slurp(dir / "out" / "predictions"), "keep\n");
  fs::remove(dir / "out" / "predictions");
  fs::create_directories(dir / "out" / "scores.csv");
  EXPECT_THAT(run(dir / "out"), HasSubstr("scores.csv: exists and is a folder"));
  EXPECT_TRUE(fs::is_directory(dir / "out" / "scores.csv"));
  fs::remove_all(dir);
}

TEST(Experiment, TestFolderWithoutActiveRecordingsIsAnInputError) {
  const HumanModel model = HumanModel::load_default();
  std::vector<std::string> warnings;
  EXPECT_THROW(load_test_motions("/nonexistent/folder", model, &warnings), InputError);
}

}  // namespace
}  // namespace reachcast
