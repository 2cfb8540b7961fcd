// The command-line tool as a user runs it: exit codes, one-line errors, output formats.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reachcast/experiments/viewer_page.hpp"
#include "reachcast/io/recording.hpp"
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

TEST(Cli, HelpForEverySubcommand) {
  for (const char* sub :
       {"", "inspect", "joints", "limits", "features", "demo", "predict", "learn", "view"}) {
    const CliRun r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_THAT(r.out, HasSubstr("Usage")) << sub;
  }
}

TEST(Cli, BadInputIsOneLineWithPositionAndExitCode2) {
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
  const auto name = "[0235-0413]_human1_.csv";
  const CliRun r = run("joints " + quote(testing::tro_training() / "human_one" / name));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string header = r.out.substr(0, r.out.find('\n'));
  EXPECT_EQ(header,
            "frame,pelvis_x,pelvis_y,pelvis_z,torso_x,torso_y,torso_z,shoulder_x,shoulder_y,"
            "shoulder_z,elbow_x,elbow_y,elbow_z,wrist_x,wrist_y,wrist_z,palm_x,palm_y,palm_z,"
            "palm_qw,palm_qx,palm_qy,palm_qz");
  const auto printed = write_temp("joints.csv", r.out);
  const auto got = testing::read_numbers(printed);
  const auto expected = testing::read_numbers(testing::shared_data() / "tro2016" / "joint-centres" /
                                              "human_one" / name);
  ASSERT_EQ(got.size(), expected.size());
  double worst = 0;
  for (size_t f = 0; f < got.size(); ++f) {
    ASSERT_EQ(got[f].size(), 23u);
    for (size_t c = 1; c < 23; ++c) worst = std::max(worst, std::abs(got[f][c] - expected[f][c]));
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
}

TEST(Cli, PredictRefusesBadInputAndNeedsACost) {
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
