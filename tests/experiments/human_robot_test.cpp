// The robot as the partner of predictions: a robot on the straight path of a reach changes the
// prediction and the palm goes around it; facing the moving shipped robot, whose future is known,
// the predicted arm keeps a positive clearance; the experiment writes its table and plots.

#include "reachcast/experiments/human_robot.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "reachcast/io/recording.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/pipeline.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

fs::path work_dir() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("reachcast_human_robot_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

Recording recording(int index) {
  const auto files = testing::csv_files(testing::tro_training() / "human_one");
  return read_configuration_csv(files.at(std::size_t(index)).string());
}

JointLimits limits() { return JointLimits::load(default_limits_path()); }

PredictOptions quick(bool replan) {
  PredictOptions o;
  o.method = "conservative";
  o.replan = replan;
  o.seed = 3;
  o.stomp.num_threads = 1;
  return o;
}

Matrix palm_path(const Trajectory& t) {
  Matrix points;
  forward_kinematics_batch(model(), t.positions, &points);
  return points.middleRows<3>(3 * int(Point::palm));
}

// A robot that is one ball on a fixed post, standing still (a one-frame joint trajectory).
RobotSetup ball_robot(const Vector3& centre, double radius) {
  const std::string urdf = (work_dir() / "ball.urdf").string();
  std::ofstream(urdf) << "<robot name=\"ball\"><link name=\"base\"/><link name=\"ball\">"
                      << "<collision><geometry><sphere radius=\"" << radius
                      << "\"/></geometry></collision></link>"
                      << "<joint name=\"lift\" type=\"prismatic\"><parent link=\"base\"/>"
                      << "<child link=\"ball\"/><origin xyz=\"" << centre.x() << " " << centre.y()
                      << " 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"3\" effort=\"1\" "
                      << "velocity=\"1\"/></joint></robot>";
  const std::string map = (work_dir() / "ball_map.json").string();
  std::ofstream(map) << R"({"pelvis": {"link": "base"}, "wrist": {"link": "ball"},
      "elbow": {"link": "ball"}, "shoulder": {"link": "ball"}})";
  const std::string csv = (work_dir() / "ball.csv").string();
  std::ofstream(csv) << "time,lift\n0," << centre.z() << "\n";
  return load_robot_setup(urdf, map, csv, "");
}

// A ball centred on the palm path predicted without the robot, half way along: the prediction
// changes, and its palm passes around the ball, never through it.
TEST(HumanRobot, ARobotOnTheStraightPathIsAvoided) {
  REACHCAST_REQUIRE_DATA();
  const Recording active = recording(10);
  const RecordedReach reach = recorded_reach(model(), active, nullptr, nullptr, limits());
  const Prediction alone = predict(model(), reach.request, quick(false));
  ASSERT_TRUE(alone.usable()) << alone.brief_report();
  const Matrix free_path = palm_path(alone.trajectory);
  const Vector3 middle = free_path.col(free_path.cols() / 2);
  const double radius = 0.06;
  const RobotSetup setup = ball_robot(middle, radius);
  double free_closest = 1e9;
  for (Index i = 0; i < free_path.cols(); ++i) {
    free_closest = std::min(free_closest, (free_path.col(i) - middle).norm());
  }
  ASSERT_LT(free_closest, radius) << "the test needs a ball that blocks the free path";

  PredictionRequest request = reach.request;
  request.partner = setup.partner();
  const Prediction around = predict(model(), request, quick(false));
  ASSERT_TRUE(around.usable()) << around.brief_report();
  const Matrix path = palm_path(around.trajectory);
  double closest = 1e9, moved = 0.0;
  for (Index i = 0; i < path.cols(); ++i) {
    closest = std::min(closest, (path.col(i) - middle).norm());
    moved = std::max(moved, (path.col(i) - free_path.col(i)).norm());
  }
  EXPECT_GT(moved, 0.05) << "the robot does not change the prediction";
  EXPECT_GT(closest, radius) << "the palm passes through the robot";
  // The whole arm, not only the palm, stays outside the ball.
  const Vector clearance = clearance_over_time(model(), around.trajectory, *request.partner);
  EXPECT_GT(clearance.minCoeff(), 0.0);
}

// A partner passed through with its future hidden: each plan holds it where it is at the plan's
// start, as for a recorded human.
class HeldPartner : public Partner {
 public:
  explicit HeldPartner(std::shared_ptr<const Partner> partner) : partner_(std::move(partner)) {}
  PartnerState state_at(double t) const override { return partner_->state_at(t); }

 private:
  std::shared_ptr<const Partner> partner_;
};

// The shipped robot moving through the workspace (the default scenario), on a reach whose plan
// runs into it when the plan holds the robot where it starts: with the robot's known future over
// each plan, the single plan and the re-planned motion keep a positive clearance on every
// waypoint.
TEST(HumanRobot, TheRobotsKnownFutureKeepsThePlansClear) {
  REACHCAST_REQUIRE_DATA();
  const RobotSetup setup = load_robot_setup("", "", "", "");
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  const RecordedReach reach = recorded_reach(model(), recording(55), nullptr, &scene, limits());
  const std::shared_ptr<const Partner> robot = setup.partner();
  ASSERT_TRUE(robot->future_known());
  PredictionRequest request = reach.request;
  request.partner = std::make_shared<HeldPartner>(robot);
  const Prediction held = predict(model(), request, quick(false));
  ASSERT_LT(clearance_over_time(model(), held.trajectory, *robot).minCoeff(), 0.02)
      << "the test needs a reach that runs into the robot held where it starts";

  request.partner = robot;
  for (const bool replan : {false, true}) {
    const Prediction p = predict(model(), request, quick(replan));
    ASSERT_TRUE(p.usable()) << p.brief_report();
    if (replan) {
      EXPECT_GT(p.plans, 1);
    }
    EXPECT_GT(clearance_over_time(model(), p.trajectory, *robot).minCoeff(), 0.0)
        << (replan ? "re-planned" : "single plan");
  }
}

TEST(HumanRobot, ExperimentWritesScoresAndPlots) {
  REACHCAST_REQUIRE_DATA();
  // Two training pairs and one test motion, a preset method: the outputs, not the numbers.
  const fs::path data = work_dir() / "data";
  for (const char* part : {"train", "test"}) {
    for (const char* who : {"human_one", "human_two"}) fs::create_directories(data / part / who);
  }
  const auto ones = testing::csv_files(testing::tro_training() / "human_one");
  const auto twos = testing::csv_files(testing::tro_training() / "human_two");
  for (int k : {0, 1}) {
    fs::create_symlink(ones[std::size_t(k)],
                       data / "train" / "human_one" / ones[std::size_t(k)].filename());
    fs::create_symlink(twos[std::size_t(k)],
                       data / "train" / "human_two" / twos[std::size_t(k)].filename());
  }
  fs::create_symlink(ones[10], data / "test" / "human_one" / ones[10].filename());
  ExperimentOptions o;
  o.methods = {"conservative"};
  o.runs = 1;
  o.threads = 1;
  o.stomp.max_iterations = 40;
  o.replan.replan_iterations = 10;
  const RobotSetup setup = load_robot_setup("", "", "", "");
  const fs::path out = work_dir() / "out";
  const HumanRobotResult r =
      run_human_robot((data / "train").string(), (data / "test").string(),
                      (testing::shared_data() / "tro2016" / "scene.json").string(), setup, model(),
                      o, out.string());
  ASSERT_EQ(r.rows.size(), 3u);  // robot, robot re-planning, no robot
  std::ifstream scores(out / "scores.csv");
  std::string header;
  std::getline(scores, header);
  EXPECT_EQ(header, kHumanRobotScoresHeader);
  EXPECT_TRUE(fs::exists(out / "report.md"));
  EXPECT_TRUE(fs::exists(out / "plots" / "clearance.svg"));
  EXPECT_EQ(r.motions.size(), 1u);
  for (const auto& row : r.rows) EXPECT_TRUE(std::isfinite(row.min_clearance)) << row.method;
}

}  // namespace
}  // namespace reachcast
