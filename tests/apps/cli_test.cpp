// The command-line tool as a user runs it: exit codes, one-line errors, output formats.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reachcast/experiments/viewer_page.hpp"
#include "reachcast/io/csv.hpp"
#include "reachcast/io/read_recording.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/scene/scene.hpp"
#include "support/data.hpp"
#include "support/sanitizer.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun run(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("reachcast_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "out").string(), err = (dir / "err").string();
  const std::string command = std::string(REACHCAST_CLI) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string quote(const fs::path& p) { return "'" + p.string() + "'"; }

fs::path write_temp(const std::string& name, const std::string& content) {
  const fs::path dir =
      fs::temp_directory_path() / ("reachcast_cli_in_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << content;
  return p;
}

std::string valid_row(double dt) {
  std::string row = std::to_string(dt);
  for (int c = 1; c < 50; ++c) row += ",0.1";
  return row + "\n";
}

void expect_one_line_error(const CliRun& r, const std::string& mentions) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(mentions));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// The subcommand names listed under "Subcommands:" in a help text.
std::vector<std::string> listed_subcommands(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool in_list = false;
  while (std::getline(in, line)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_list = true;
    } else if (in_list && line.rfind("  ", 0) == 0 && line.find_first_not_of(' ') == 2) {
      names.push_back(line.substr(2, line.find(' ', 2) - 2));
    } else if (in_list && !line.empty() && line[0] != ' ') {
      in_list = false;
    }
  }
  return names;
}

// Walks the tree of subcommands the help lists, so that a new subcommand is covered by itself.
TEST(Cli, HelpForEverySubcommand) {
  std::vector<std::string> pending{""}, seen;
  while (!pending.empty()) {
    const std::string sub = pending.back();
    pending.pop_back();
    const CliRun r = run(sub + (sub.empty() ? "" : " ") + "--help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_THAT(r.out, HasSubstr("Usage")) << sub;
    seen.push_back(sub);
    for (const std::string& child : listed_subcommands(r.out)) {
      pending.push_back(sub.empty() ? child : sub + " " + child);
    }
  }
  // The walk found the tree: top level, its commands and the experiment protocols.
  for (const char* expected :
       {"predict", "learn", "options", "view", "experiment generalization", "experiment merge"}) {
    EXPECT_NE(std::find(seen.begin(), seen.end(), expected), seen.end()) << expected;
  }
}

TEST(Cli, BadInputIsOneLineWithPositionAndExitCode2) {
  REACHCAST_REQUIRE_DATA();
  const auto missing = run("inspect /nonexistent/file.csv");
  expect_one_line_error(missing, "/nonexistent/file.csv");

  const auto columns = write_temp("columns.csv", valid_row(0) + "0.01,1,2,3\n");
  expect_one_line_error(run("inspect " + quote(columns)), "columns.csv:2");

  std::string text = valid_row(0) + valid_row(0.01);
  text.replace(text.rfind("0.1"), 3, "abc");
  const auto word = write_temp("word.csv", text);
  expect_one_line_error(run("joints " + quote(word)), "abc");

  std::string nan_row = "0.01,nan";
  for (int c = 2; c < 50; ++c) nan_row += ",0.1";
  const auto nan = write_temp("nan.csv", valid_row(0) + nan_row + "\n");
  expect_one_line_error(run("inspect " + quote(nan)), "nan.csv:2:2");

  const auto time = write_temp("time.csv", valid_row(0) + valid_row(-0.01));
  expect_one_line_error(run("inspect " + quote(time)), "time.csv:2");

  const auto empty = write_temp("empty.csv", "");
  expect_one_line_error(run("inspect " + quote(empty)), "empty.csv");

  expect_one_line_error(run("inspect --frobnicate x.csv"), "frobnicate");

  const auto scene = write_temp("scene.json", R"({"obstacles": [{"name": "a", "shape": "cone"}]})");
  const auto recording = testing::tro_training() / "human_one" / "[0235-0413]_human1_.csv";
  expect_one_line_error(
      run("features --recording " + quote(recording) + " --scene " + quote(scene)), "cone");
}

// `joints` writes the header of the issue and a row per frame whose numbers reproduce the oracle.
TEST(Cli, JointsMatchesOracleFile) {
  REACHCAST_REQUIRE_DATA();
  const auto name = "[0235-0413]_human1_.csv";
  const CliRun r = run("joints " + quote(testing::tro_training() / "human_one" / name));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string header = r.out.substr(0, r.out.find('\n'));
  EXPECT_EQ(header,
            "frame,time,pelvis_x,pelvis_y,pelvis_z,torso_x,torso_y,torso_z,shoulder_x,shoulder_y,"
            "shoulder_z,elbow_x,elbow_y,elbow_z,wrist_x,wrist_y,wrist_z,palm_x,palm_y,palm_z,"
            "palm_qw,palm_qx,palm_qy,palm_qz");
  const auto printed = write_temp("joints.csv", r.out);
  const auto got = testing::read_numbers(printed);
  const auto expected = testing::read_numbers(testing::shared_data() / "tro2016" / "joint-centres" /
                                              "human_one" / name);
  // The time column is the running sum of the file's time steps (column 0, after the first row).
  const auto rows = testing::read_numbers(testing::tro_training() / "human_one" / name);
  ASSERT_EQ(got.size(), expected.size());
  ASSERT_EQ(got.size(), rows.size());
  double worst = 0, time = 0;
  for (size_t f = 0; f < got.size(); ++f) {
    ASSERT_EQ(got[f].size(), 24u);
    EXPECT_EQ(got[f][0], double(f));
    if (f > 0) time += rows[f][0];
    EXPECT_NEAR(got[f][1], time, 1e-12) << "frame " << f;
    for (size_t c = 1; c < 23; ++c) {
      worst = std::max(worst, std::abs(got[f][c + 1] - expected[f][c]));
    }
  }
  EXPECT_LT(worst, 1e-6);
}

// The main job: learn on the embedded pairs, predict the held-out ones with every method, write
// the report. The table printed must name the learned method and the baselines.
// In a sanitizer build the demo runs on 4 of the embedded pairs (3 train, 1 test) with 5 samples.
TEST(Cli, DemoLearnsPredictsAndReportsOnEmbeddedData) {
  const fs::path out = fs::temp_directory_path() / ("reachcast_demo_" + std::to_string(::getpid()));
  std::string args = "demo --samples " + std::to_string(testing::sanitizer_size(20, 5));
  if (testing::kSanitizerBuild) {
    const fs::path data = fs::path(REACHCAST_SOURCE_DIR) / "data" / "tro2016";
    const fs::path small = out.string() + "_data";
    fs::remove_all(small);
    for (const char* person : {"human_one", "human_two"}) {
      fs::create_directories(small / person);
      const auto files = testing::csv_files(data / person);
      for (size_t i = 0; i < 4; ++i)
        fs::create_symlink(files[i], small / person / files[i].filename());
    }
    fs::create_symlink(data / "scene.json", small / "scene.json");
    args += " --data " + quote(small);
  }
  const CliRun r = run(args + " -o " + quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* method : {"ioc (re-planning)", "aggressive", "conservative", "min-jerk",
                             "nearest-neighbour", "gmm-gmr-10"}) {
    EXPECT_THAT(r.out, HasSubstr(method));
  }
  EXPECT_TRUE(fs::exists(out / "report.md"));
  // Online: one stream file per test motion, every line an update whose posterior sums to 1.
  EXPECT_THAT(r.out, HasSubstr("online: "));
  int streams = 0;
  for (const auto& file : fs::directory_iterator(out / "online")) {
    ++streams;
    std::ifstream in(file.path());
    int updates = 0;
    for (std::string line; std::getline(in, line); ++updates) {
      const auto j = nlohmann::json::parse(line);
      double sum = 0;
      for (const auto& g : j["goals"]) sum += g["probability"].get<double>();
      EXPECT_NEAR(sum, 1.0, 1e-9) << file.path();
    }
    EXPECT_GT(updates, 3) << file.path();
  }
  EXPECT_GE(streams, 1);
  if (viewer_available()) {
    EXPECT_THAT(r.out, HasSubstr("viewer: " + (out / "viewer.html").string()));
    EXPECT_GT(fs::file_size(out / "viewer.html"), 0u);
  } else {
    EXPECT_THAT(r.out, HasSubstr("viewer: not built"));
  }
  std::ifstream scores(out / "scores.csv");
  std::string header;
  std::getline(scores, header);
  EXPECT_EQ(header.rfind("method,replan,motion,run,dtw_task,dtw_joints,sal_task,sal_joints", 0),
            0u);
  fs::remove_all(out);
  fs::remove_all(out.string() + "_data");
}

// view: one self-contained page, or one line and exit code 2 for bad input and for a build
// without the viewer.
TEST(Cli, ViewWritesOnePageOrRefusesInOneLine) {
  const fs::path data = fs::path(REACHCAST_SOURCE_DIR) / "data" / "tro2016";
  const fs::path active = data / "human_one" / "[0282-0414]_human1_.csv";
  const fs::path partner = data / "human_two" / "[0282-0414]_human2_.csv";
  const fs::path other = data / "human_two" / "[0433-0586]_human2_.csv";
  const fs::path dir = fs::temp_directory_path() / ("reachcast_view_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path page = dir / "view.html";
  const std::string args = "view --recording " + quote(active) + " --partner " + quote(partner) +
                           " --scene " + quote(data / "scene.json") + " --prediction " +
                           quote(active) + " -o " + quote(page);
  const CliRun r = run(args);
  if (!viewer_available()) {
    expect_one_line_error(r, "built without the browser viewer");
    fs::remove_all(dir);
    return;
  }
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(page.string()));
  std::ifstream in(page);
  const std::string html(std::istreambuf_iterator<char>(in), {});
  EXPECT_THAT(html, HasSubstr("reachcast-data"));
  EXPECT_EQ(html.rfind("</html>"), html.size() - 8);

  const std::string base = "view --recording " + quote(active) + " -o " + quote(dir / "x.html");
  expect_one_line_error(run(base + " --partner " + quote(other)), "[0433-0586]_human2_.csv");
  expect_one_line_error(run(base + " --partner " + quote(dir / "missing.csv")), "missing.csv");
  expect_one_line_error(run(base + " --prediction " + quote(dir / "none.csv")), "none.csv");
  const fs::path scene = write_temp("bad_scene.json", R"({"obstacles": [{"name": "a"}]})");
  expect_one_line_error(run(base + " --scene " + quote(scene)), "bad_scene.json");
  EXPECT_FALSE(fs::exists(dir / "x.html"));
  fs::remove_all(dir);
}

// Issue "Goal Set STOMP": a prediction ends within 1 cm of the recorded final palm, respects the
// limits at every waypoint, does not go deeper into the table than the recorded start does, and
// is bit-identical at 1 and 2 threads.
TEST(Cli, PredictEndsAtGoalWithinLimitsAboveTableAndThreadIndependent) {
  REACHCAST_REQUIRE_DATA();
  const auto root = testing::tro_training();
  const std::string name = "[0593-0731]";
  const auto active = root / "human_one" / (name + "_human1_.csv");
  const auto partner = root / "human_two" / (name + "_human2_.csv");
  const auto scene_path = testing::shared_data() / "tro2016" / "scene.json";
  const fs::path dir =
      fs::temp_directory_path() / ("reachcast_predict_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string common = "predict --recording " + quote(active) + " --partner " +
                             quote(partner) + " --scene " + quote(scene_path) +
                             " --preset conservative --seed 3";
  const CliRun one = run(common + " --threads 1 -o " + quote(dir / "one.csv"));
  const CliRun two = run(common + " --threads 2 -o " + quote(dir / "two.csv"));
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_THAT(one.out, HasSubstr("goal error"));
  const Recording a = read_configuration_csv((dir / "one.csv").string());
  const Recording b = read_configuration_csv((dir / "two.csv").string());
  EXPECT_EQ(a.positions, b.positions);

  const HumanModel model = HumanModel::load_default();
  const Recording recorded = read_configuration_csv(active.string());
  const JointLimits limits = JointLimits::load(default_limits_path());
  const Recording wrapped = wrap_into_limits(recorded, limits);
  EXPECT_NEAR(a.duration(), recorded.duration(), 0.006);
  KinematicsData fk;
  forward_kinematics(model, wrapped.positions.col(wrapped.num_frames() - 1), &fk);
  const Vector3 goal = fk.point(Point::palm);
  forward_kinematics(model, a.positions.col(a.num_frames() - 1), &fk);
  EXPECT_LT((fk.point(Point::palm) - goal).norm(), 0.01);

  const JointLimits widened = limits_including(limits, wrapped.positions.col(0), 0.01);
  const Scene scene = Scene::load(scene_path.string());
  int table = -1;
  for (size_t i = 0; i < scene.obstacles().size(); ++i) {
    if (scene.obstacles()[i].name == "table_top") table = int(i);
  }
  ASSERT_GE(table, 0);
  const ArmSphereLayout layout = arm_sphere_layout(model);
  std::vector<Sphere> spheres(layout.total());
  auto depth = [&](const Configuration& q) {
    forward_kinematics(model, q, &fk);
    arm_spheres(model, layout, fk, spheres.data());
    double worst = 0;
    for (const Sphere& s : spheres) {
      worst = std::max(worst, s.radius - scene.obstacles()[table].signed_distance(s.centre));
    }
    return worst;
  };
  const double start_depth = depth(a.positions.col(0));
  for (Index f = 0; f < a.num_frames(); ++f) {
    EXPECT_TRUE(widened.contains(a.positions.col(f), 1e-6)) << "frame " << f;
    EXPECT_LE(depth(a.positions.col(f)), std::max(start_depth, 0.0) + 0.002) << "frame " << f;
  }
}

// `inspect --json` is one JSON document with the facts of the text output: the frame count of the
// file, the same DoF ranges (numbers that read back exactly in both) and the same problems.
TEST(Cli, InspectJsonHasTheTextsFacts) {
  REACHCAST_REQUIRE_DATA();
  const auto file = testing::tro_training() / "human_one" / "[0235-0413]_human1_.csv";
  const CliRun text = run("inspect " + quote(file));
  const CliRun json = run("inspect --json " + quote(file));
  ASSERT_EQ(text.code, 0) << text.err;
  ASSERT_EQ(json.code, 0) << json.err;
  const nlohmann::json doc = nlohmann::json::parse(json.out);  // throws if not one document
  const auto rows = testing::read_numbers(file);
  EXPECT_EQ(doc.at("frames").get<size_t>(), rows.size());
  EXPECT_EQ(doc.at("format"), "configuration");
  EXPECT_TRUE(doc.at("fit").is_null());
  EXPECT_THAT(text.out, HasSubstr("frames: " + std::to_string(rows.size()) + "\n"));
  EXPECT_THAT(text.out,
              HasSubstr("problems: " + doc.at("problems").at("summary").get<std::string>()));
  EXPECT_NEAR(1.0 / doc.at("rate").get<double>(), doc.at("time_step").at("median").get<double>(),
              1e-12);
  const auto& dofs = doc.at("dofs");
  ASSERT_EQ(dofs.size(), size_t(kNumDof));
  std::istringstream lines(text.out);
  std::string line;
  while (std::getline(lines, line) && line != "dof,min,max,first,last") {
  }
  for (const auto& dof : dofs) {
    ASSERT_TRUE(std::getline(lines, line));
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    for (std::string c; std::getline(cells_in, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 5u) << line;
    EXPECT_EQ(cells[0], dof.at("name").get<std::string>());
    EXPECT_EQ(std::stod(cells[1]), dof.at("min").get<double>()) << line;
    EXPECT_EQ(std::stod(cells[2]), dof.at("max").get<double>()) << line;
    EXPECT_EQ(std::stod(cells[3]), dof.at("first").get<double>()) << line;
    EXPECT_EQ(std::stod(cells[4]), dof.at("last").get<double>()) << line;
  }
}

// The 12-column joint-centre format is read wherever a recording is: inspect reports the fit
// residual (text and JSON), joints gives one row per file row at 100 Hz, predict plans from it.
// Another column count names both accepted ones.
TEST(Cli, JointCentreRecordingsAreFittedWhereverARecordingIsRead) {
  REACHCAST_REQUIRE_DATA();
  const auto file = testing::shared_data() / "uola" / "traj_1.csv";
  const auto rows = testing::read_numbers(file);
  const CliRun text = run("inspect " + quote(file));
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("fit: joint centres fitted"));
  EXPECT_THAT(text.out, HasSubstr("frames: " + std::to_string(rows.size()) + "\n"));
  const CliRun json = run("inspect --json " + quote(file));
  ASSERT_EQ(json.code, 0) << json.err;
  const nlohmann::json doc = nlohmann::json::parse(json.out);
  EXPECT_EQ(doc.at("format"), "joint-centres");
  EXPECT_EQ(doc.at("frames").get<size_t>(), rows.size());
  const auto& fit = doc.at("fit");
  ASSERT_TRUE(fit.is_object());
  for (const char* key : {"elbow", "wrist", "direction"}) {
    const double rms = fit.at(std::string(key) + "_rms"), max = fit.at(std::string(key) + "_max");
    EXPECT_GE(rms, 0.0) << key;
    EXPECT_LE(rms, max) << key;
  }
  // The fit is evaluated: the text prints the JSON's wrist rms in mm.
  EXPECT_THAT(text.out,
              HasSubstr("wrist rms " + format_number(fit.at("wrist_rms").get<double>() * 1e3)));

  const CliRun joints = run("joints " + quote(file));
  ASSERT_EQ(joints.code, 0) << joints.err;
  const auto table = testing::read_numbers(write_temp("uola_joints.csv", joints.out));
  ASSERT_EQ(table.size(), rows.size());
  for (size_t f = 0; f < table.size(); ++f) {
    EXPECT_NEAR(table[f][1], double(f) / 100, 1e-12);
    // The shoulder is put on the recorded shoulder (columns 8-10 after frame and time).
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(table[f][8 + size_t(a)], rows[f][size_t(a)], 1e-9);
  }

  const fs::path out = fs::temp_directory_path() / ("reachcast_uola_" + std::to_string(::getpid()));
  fs::create_directories(out);
  const CliRun predicted = run("predict --json --recording " + quote(file) +
                               " --preset aggressive -o " + quote(out / "p.csv"));
  EXPECT_EQ(predicted.code, 0) << predicted.err << predicted.out;
  ASSERT_FALSE(predicted.out.empty()) << predicted.err;
  EXPECT_EQ(nlohmann::json::parse(predicted.out).at("status"), "ok");
  EXPECT_GT(read_recording((out / "p.csv").string()).num_frames(), 1);

  const CliRun features = run("features --json --recording " + quote(file));
  ASSERT_EQ(features.code, 0) << features.err;
  EXPECT_FALSE(nlohmann::json::parse(features.out).at("features").empty());
  const CliRun limits =
      run("limits --data " + quote(file.parent_path()) + " -o " + quote(out / "uola_limits.json"));
  ASSERT_EQ(limits.code, 0) << limits.err;
  const size_t recordings = testing::csv_files(file.parent_path()).size();
  EXPECT_THAT(limits.out, HasSubstr("limits from " + std::to_string(recordings) + " recordings"));

  const auto seven = write_temp("seven.csv", "1,2,3,4,5,6,7\n1,2,3,4,5,6,7\n");
  for (const char* command :
       {"inspect ", "joints ", "predict --preset aggressive -o x.csv --recording "}) {
    const CliRun r = run(command + quote(seven));
    expect_one_line_error(r, "seven.csv:1: found 7 fields, expected 50");
    EXPECT_THAT(r.err, HasSubstr(" or 12 ")) << command;
  }
}

// `features --json` holds the CSV's names in order with the same values.
TEST(Cli, FeaturesJsonHasTheCsvValues) {
  REACHCAST_REQUIRE_DATA();
  const auto root = testing::tro_training();
  const std::string args = "features --recording " +
                           quote(root / "human_one" / "[0235-0413]_human1_.csv") + " --partner " +
                           quote(root / "human_two" / "[0235-0413]_human2_.csv") + " --scene " +
                           quote(testing::shared_data() / "tro2016" / "scene.json");
  const CliRun text = run(args);
  const CliRun json = run(args + " --json");
  ASSERT_EQ(text.code, 0) << text.err;
  ASSERT_EQ(json.code, 0) << json.err;
  const nlohmann::ordered_json doc = nlohmann::ordered_json::parse(json.out);
  const auto& features = doc.at("features");
  std::istringstream lines(text.out);
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(line, "feature,value");
  size_t n = 0;
  auto it = features.begin();
  while (std::getline(lines, line)) {
    ASSERT_NE(it, features.end()) << line;
    const size_t comma = line.find(',');
    EXPECT_EQ(line.substr(0, comma), it.key());
    EXPECT_EQ(std::stod(line.substr(comma + 1)), it.value().get<double>()) << line;
    ++it;
    ++n;
  }
  EXPECT_EQ(it, features.end());
  EXPECT_GT(n, 0u);
}

// `predict --json` reports what the text line does and still writes the motion; a result that is
// not usable exits 3 (README: exit codes) after writing the file and the JSON document.
TEST(Cli, PredictJsonAndExitCode3ForAnUnusableResult) {
  REACHCAST_REQUIRE_DATA();
  const auto root = testing::tro_training();
  const fs::path dir =
      fs::temp_directory_path() / ("reachcast_pjson_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string common = "predict --recording " +
                             quote(root / "human_one" / "[0235-0413]_human1_.csv") +
                             " --preset aggressive --seed 2 --set stomp.max_iterations=5";
  const CliRun text = run(common + " -o " + quote(dir / "text.csv"));
  const CliRun json = run(common + " --json -o " + quote(dir / "json.csv"));
  ASSERT_EQ(text.code, 0) << text.err;
  ASSERT_EQ(json.code, 0) << json.err;
  const nlohmann::json doc = nlohmann::json::parse(json.out);
  EXPECT_EQ(doc.at("status"), "ok");
  EXPECT_EQ(doc.at("usable"), true);
  EXPECT_EQ(doc.at("output"), (dir / "json.csv").string());
  EXPECT_EQ(doc.at("seed"), 2);
  const Recording written = read_recording((dir / "json.csv").string());
  EXPECT_EQ(doc.at("waypoints").get<Index>(), written.num_frames());
  EXPECT_EQ(read_recording((dir / "text.csv").string()).positions, written.positions);
  char goal[64];
  std::snprintf(goal, sizeof goal, "final goal error %.2f mm",
                doc.at("goal_error").get<double>() * 1e3);
  EXPECT_THAT(text.out, HasSubstr(goal));

  // No plan can end within 1e-300 m of the goal: not usable, written, exit 3 with one line.
  const CliRun unusable =
      run(common + " --json --set stomp.goal_tolerance=1e-300 -o " + quote(dir / "bad.csv"));
  EXPECT_EQ(unusable.code, 3) << unusable.err;
  EXPECT_THAT(unusable.err, HasSubstr("not usable"));
  EXPECT_EQ(std::count(unusable.err.begin(), unusable.err.end(), '\n'), 1) << unusable.err;
  EXPECT_TRUE(fs::exists(dir / "bad.csv"));
  const nlohmann::json bad = nlohmann::json::parse(unusable.out);
  EXPECT_EQ(bad.at("usable"), false);
  EXPECT_NE(bad.at("status"), "ok");
}

// `learn --json` reports the status, the output and the weights by name, which are the ones written
// to -o. The embedded recordings are enough (no shared data needed).
TEST(Cli, LearnJsonNamesTheWrittenWeights) {
  const fs::path data = fs::path(REACHCAST_SOURCE_DIR) / "data" / "tro2016";
  const fs::path out =
      fs::temp_directory_path() / ("reachcast_ljson_" + std::to_string(::getpid()));
  fs::create_directories(out);
  const CliRun r = run("learn --json --recordings " + quote(data / "human_one") + " --partners " +
                       quote(data / "human_two") + " --scene " + quote(data / "scene.json") +
                       " --set sampler.samples=5 --set regularizer=0.01 --threads 2 -o " +
                       quote(out / "w.json"));
  ASSERT_TRUE(r.code == 0 || r.code == 3) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc.at("usable").get<bool>(), r.code == 0);
  EXPECT_EQ(doc.at("status") == "ok", r.code == 0);
  EXPECT_EQ(doc.at("output"), (out / "w.json").string());
  EXPECT_GE(doc.at("iterations").get<int>(), 0);
  std::ifstream in(out / "w.json");
  const nlohmann::json written = nlohmann::json::parse(in);
  ASSERT_FALSE(doc.at("weights").empty());
  EXPECT_EQ(doc.at("weights"), written.at("weights"));
}

// Single-person recordings of any name (the 12-column UOLA reaches): no --partners, no --scene.
TEST(Cli, LearnsFromSinglePersonRecordingsWithoutPartnerOrScene) {
  REACHCAST_REQUIRE_DATA();
  const fs::path out =
      fs::temp_directory_path() / ("reachcast_lsingle_" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out / "reaches");
  const auto files = testing::csv_files(testing::shared_data() / "uola");
  ASSERT_GE(files.size(), 4u);
  for (size_t i = 0; i < 4; ++i)
    fs::create_symlink(files[i], out / "reaches" / files[i].filename());
  const CliRun r = run("learn --json --recordings " + quote(out / "reaches") +
                       " --set sampler.samples=5 --set regularizer=0.01 --threads 2 -o " +
                       quote(out / "w.json"));
  ASSERT_TRUE(r.code == 0 || r.code == 3) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc.at("demonstrations").get<int>(), 4);
  EXPECT_EQ(doc.at("used_demonstrations").get<int>(), 4);
  EXPECT_TRUE(fs::exists(out / "w.json"));
  fs::create_directories(out / "empty");
  expect_one_line_error(
      run("learn --recordings " + quote(out / "empty") + " -o " + quote(out / "w2.json")),
      "no .csv recording");
  fs::remove_all(out);
}

TEST(Cli, OptionsListsEveryKeyAndTheProfile) {
  const CliRun text = run("options experiment");
  EXPECT_EQ(text.code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("stomp.seed_timing = minimum-jerk"));
  EXPECT_THAT(text.out, HasSubstr("learn.sampler.samples = 300"));
  const CliRun original = run("options experiment --profile original-2016 --json");
  EXPECT_EQ(original.code, 0) << original.err;
  const auto j = nlohmann::json::parse(original.out);
  EXPECT_EQ(j["stomp"]["seed_timing"], "uniform");
  EXPECT_EQ(j["learn"]["sampler"]["limits_in_sampling_metric"], false);
  expect_one_line_error(run("options bogus"), "bogus");
  const CliRun stream = run("options stream --json");
  EXPECT_EQ(stream.code, 0) << stream.err;
  EXPECT_EQ(nlohmann::json::parse(stream.out)["stomp"]["num_rollouts"], 10);
  const CliRun online = run("options experiment-online");
  EXPECT_EQ(online.code, 0) << online.err;
  EXPECT_THAT(online.out, HasSubstr("online.first_iterations = 40"));
}

TEST(Cli, PredictRefusesBadInputAndNeedsACost) {
  REACHCAST_REQUIRE_DATA();
  const auto active = testing::tro_training() / "human_one" / "[0593-0731]_human1_.csv";
  expect_one_line_error(run("predict --recording " + quote(active) + " -o /tmp/x.csv"), "--preset");
  expect_one_line_error(
      run("predict --recording " + quote(active) + " --preset bold -o /tmp/x.csv"), "bold");
  const auto nan = write_temp("w.json", R"({"weights": {"smoothness/config_jerk": "x"}})");
  expect_one_line_error(
      run("predict --recording " + quote(active) + " --weights " + quote(nan) + " -o /tmp/x.csv"),
      "w.json");
  expect_one_line_error(run("predict --recording " + quote(active) +
                            " --preset aggressive --set stomp.seed_timing=fast -o /tmp/x.csv"),
                        "fast");
  expect_one_line_error(run("predict --recording " + quote(active) +
                            " --preset aggressive --set stomp.bogus=1 -o /tmp/x.csv"),
                        "stomp.bogus");
  expect_one_line_error(run("predict --recording " + quote(active) +
                            " --preset aggressive --profile newest -o /tmp/x.csv"),
                        "original-2016");
  expect_one_line_error(
      run("predict --recording " + quote(active) + " --preset aggressive --seed -1 -o /tmp/x.csv"),
      "seed");
  expect_one_line_error(run("predict --recording " + quote(active) +
                            " --preset aggressive --threads 5000 -o /tmp/x.csv"),
                        "num_threads");
  const auto root = testing::tro_training();
  expect_one_line_error(
      run("learn --recordings " + quote(root / "human_one") + " --partners " +
          quote(root / "human_two") + " --scene x --sampler-sigma -1 -o /tmp/x.json"),
      "sigma");
  expect_one_line_error(run("experiment generalization --train " + quote(root) + " --test " +
                            quote(root) + " --weights-noreplan /nonexistent/w.json -o /tmp/x"),
                        "/nonexistent/w.json");
}

}  // namespace
}  // namespace reachcast
