// A robot as the partner: URDF reading (primitives, STL bounding boxes, refused meshes), the
// mapping of the four distance points, joint trajectories, straight-line moves with IK, and the
// features computed on robot links.

#include "reachcast/scene/robot_partner.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/features/distance.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/io/csv.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/kinematics.hpp"
#include "support/data.hpp"
#include "support/pairs.hpp"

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
        fs::temp_directory_path() / ("reachcast_robot_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = work_dir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

// A two-link arm: a base box on the root, a revolute joint about z at (1, 0, 0.5), and a link
// with a sphere; `extra` is appended inside the arm link.
std::string two_link_urdf(const std::string& extra = "") {
  return R"(<robot name="two">
  <link name="root"><collision><origin xyz="0 0 0.25"/><geometry><box size="0.4 0.4 0.5"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0.3 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>)" +
         extra + R"(</link>
  <joint name="turn" type="revolute"><parent link="root"/><child link="arm"/>
    <origin xyz="1 0 0.5"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";
}

std::string mapping_json(const char* pelvis,
                         const char* wrist,
                         const char* elbow,
                         const char* shoulder) {
  auto item = [](const char* link, const char* offset) {
    return std::string("{\"link\": \"") + link + "\", \"offset\": " + offset + "}";
  };
  return std::string("{\"pelvis\": ") + item(pelvis, "[0, 0, 0.1]") +
         ", \"wrist\": " + item(wrist, "[0.4, 0, 0]") +
         ", \"elbow\": " + item(elbow, "[0.2, 0, 0]") +
         ", \"shoulder\": " + item(shoulder, "[0, 0, 0]") + "}";
}

TEST(RobotModel, ReadsJointsLinksAndPrimitives) {
  const RobotModel robot = RobotModel::load(write("two.urdf", two_link_urdf()));
  EXPECT_EQ(robot.num_dofs(), 1);
  EXPECT_EQ(robot.dof_names()[0], "turn");
  EXPECT_EQ(robot.num_links(), 2);
  ASSERT_EQ(robot.shapes().size(), 2u);
  EXPECT_EQ(robot.shapes()[0].local.shape, ShapeType::box);
  EXPECT_EQ(robot.shapes()[1].local.shape, ShapeType::sphere);
  EXPECT_DOUBLE_EQ(robot.lower()[0], -3.0);
}

// Points on the rotating link, by hand: the joint at (1, 0, 0.5) turned by θ about z moves a
// point (a, 0, c) of the link to (1 + a cos θ, a sin θ, 0.5 + c).
TEST(RobotPartnerState, PlacesMappedPointsAndShapesByHand) {
  const RobotModel robot = RobotModel::load(write("two.urdf", two_link_urdf()));
  const PartnerMapping mapping =
      PartnerMapping::parse(mapping_json("root", "arm", "arm", "arm"), "map.json", robot);
  const double theta = 0.7;
  Isometry3 base = Isometry3::Identity();
  base.translation() = Vector3(0.5, -0.25, 0.0);
  const PartnerState state = robot_partner_state(robot, mapping, Vector::Constant(1, theta), base);
  const Vector3 shift(0.5, -0.25, 0.0);
  EXPECT_LT((state.points[0] - (shift + Vector3(0, 0, 0.1))).norm(), 1e-14);  // pelvis
  const Vector3 joint = shift + Vector3(1, 0, 0.5);
  const Vector3 dir(std::cos(theta), std::sin(theta), 0);
  EXPECT_LT((state.points[1] - (joint + 0.4 * dir)).norm(), 1e-14);  // wrist
  EXPECT_LT((state.points[2] - (joint + 0.2 * dir)).norm(), 1e-14);  // elbow
  EXPECT_LT((state.points[3] - joint).norm(), 1e-14);                // shoulder
  ASSERT_EQ(state.shapes.size(), 2u);
  EXPECT_LT((state.shapes[1].position - (joint + 0.3 * dir)).norm(), 1e-14);
  EXPECT_TRUE(state.capsules.empty());
}

// distance/a-b on robot links equals Σ_i 5·6^(−d_i/0.16)·dt with d_i from the hand-computed
// robot points and the person's joint centres.
TEST(RobotPartnerState, DistanceFeaturesEqualHandComputedValues) {
  const RobotModel robot = RobotModel::load(write("two.urdf", two_link_urdf()));
  const PartnerMapping mapping =
      PartnerMapping::parse(mapping_json("root", "arm", "arm", "arm"), "map.json", robot);
  // The person at rest; the robot placed so that its points lie within the 0.8 m cutoff.
  const Configuration q = model().resting_posture();
  KinematicsData fk;
  forward_kinematics(model(), q, &fk);
  const Vector3 wrist = fk.point(Point::wrist);
  const double theta = 2.0;
  Isometry3 base = Isometry3::Identity();
  base.translation() = wrist + Vector3(-1.0, 0.1, -0.5);
  const Vector3 joint = base.translation() + Vector3(1, 0, 0.5);
  const Vector3 dir(std::cos(theta), std::sin(theta), 0);
  const Vector3 robot_points[4] = {base.translation() + Vector3(0, 0, 0.1), joint + 0.4 * dir,
                                   joint + 0.2 * dir, joint};
  const Point person_points[4] = {Point::pelvis, Point::wrist, Point::elbow, Point::shoulder};

  FeatureSetOptions options;
  options.groups = {"distance"};
  const FeatureSet set(options);
  const Index n = 5;
  Trajectory trajectory;
  trajectory.positions = q.replicate(1, n);
  trajectory.dt = 0.1;
  FeatureContext context;
  context.model = &model();
  context.partner = robot_partner_state(robot, mapping, Vector::Constant(1, theta), base);
  FeatureWorkspace ws = set.make_workspace(n);
  Vector phi(set.size());
  set.evaluate(trajectory, context, &ws, phi);
  const char* names[4] = {"pelvis", "wrist", "elbow", "shoulder"};
  int near = 0;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      const double d = (fk.point(person_points[a]) - robot_points[b]).norm();
      const double f = d < 0.8 ? 5.0 * std::pow(6.0, -d / 0.16) : 0.0;
      near += d < 0.8;
      const std::string name = std::string("distance/") + names[a] + "-" + names[b];
      EXPECT_NEAR(phi[set.index(name)], double(n) * f * 0.1, 1e-12 * (1.0 + f)) << name;
    }
  }
  EXPECT_GE(near, 4);  // the check covers non-zero values
}

// The human model's URDF read as a robot, with the identity mapping (the links whose origins are
// the joint centres), gives the distance features of the recorded human.
TEST(RobotPartner, HumanThroughTheRobotInterfaceGivesTheSameDistanceFeatures) {
  REACHCAST_REQUIRE_DATA();
  const RobotModel robot = RobotModel::load(HumanModel::default_urdf_path());
  ASSERT_EQ(robot.num_dofs(), kNumDof);
  const std::string identity = R"({"pelvis": {"link": "PelvisBody"}, "wrist": {"link": "r_wrist_z"},
      "elbow": {"link": "r_elbow_z"}, "shoulder": {"link": "r_shoulder_y1"}})";
  const PartnerMapping mapping = PartnerMapping::parse(identity, "identity.json", robot);

  const LoadedPair pair = testing::tro_training_pair(3, model());
  const Motion motion = to_motion(pair.partner);
  // The partner's motion as a joint-trajectory table: time, then the URDF's joint names.
  std::vector<std::string> header = {"time"};
  for (const auto& name : robot.dof_names()) header.push_back(name);
  Matrix table(motion.num_frames(), kNumDof + 1);
  for (Index f = 0; f < motion.num_frames(); ++f) {
    table(f, 0) = motion.times[f];
    for (int d = 0; d < kNumDof; ++d) {
      table(f, d + 1) = motion.positions(model().dof_index(robot.dof_names()[std::size_t(d)]), f);
    }
  }
  auto robot_ptr = std::make_shared<const RobotModel>(robot);
  const RobotPartner through(robot_ptr, mapping,
                             robot_trajectory_from_table(robot, header, table, {}, "human.csv"));
  const RecordedHumanPartner direct(model(), motion);

  FeatureSetOptions options;
  options.groups = {"distance"};
  const FeatureSet set(options);
  const Trajectory trajectory = to_trajectory(pair.active, 100);
  FeatureWorkspace ws = set.make_workspace(100);
  for (double t : {0.0, 0.35, 0.9}) {
    SCOPED_TRACE(t);
    const PartnerState a = through.state_at(t), b = direct.state_at(t);
    for (int k = 0; k < kNumDistancePoints; ++k) {
      EXPECT_LT((a.points[std::size_t(k)] - b.points[std::size_t(k)]).norm(), 1e-12) << k;
    }
    FeatureContext ca, cb;
    ca.model = cb.model = &model();
    ca.partner = a;
    cb.partner = b;
    Vector phi_a(set.size()), phi_b(set.size());
    set.evaluate(trajectory, ca, &ws, phi_a);
    set.evaluate(trajectory, cb, &ws, phi_b);
    EXPECT_GT(phi_b.sum(), 0.0);
    EXPECT_LT((phi_a - phi_b).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + phi_b.cwiseAbs().maxCoeff()));
  }
}

// The position Jacobian agrees with central differences of forward kinematics.
TEST(RobotModel, PointJacobianMatchesFiniteDifferences) {
  const RobotModel robot = RobotModel::load(RobotModel::default_urdf_path());
  const int ee = robot.link_index("r_gripper_tool_frame");
  ASSERT_GE(ee, 0);
  Vector q = Vector::Zero(robot.num_dofs());
  for (int d = 0; d < robot.num_dofs(); ++d) q[d] = 0.1 * (d + 1) - 0.35;
  q = q.cwiseMax(robot.lower()).cwiseMin(robot.upper());
  Isometry3 base = Isometry3::Identity();
  base.rotate(Eigen::AngleAxisd(0.4, Vector3::UnitZ()));
  std::vector<Isometry3> poses;
  robot.link_poses(q, base, &poses);
  const Vector3 offset(0.01, 0.02, -0.03);
  const Matrix jacobian = robot.point_jacobian(poses, q, ee, offset);
  const double h = 1e-6;
  for (int d = 0; d < robot.num_dofs(); ++d) {
    Vector qp = q, qm = q;
    qp[d] += h;
    qm[d] -= h;
    robot.link_poses(qp, base, &poses);
    const Vector3 xp = poses[std::size_t(ee)] * offset;
    robot.link_poses(qm, base, &poses);
    const Vector3 xm = poses[std::size_t(ee)] * offset;
    EXPECT_LT((jacobian.col(d) - (xp - xm) / (2 * h)).norm(), 1e-7) << robot.dof_names()[d];
  }
}

// Binary and ASCII STL meshes become their (scaled) bounding box, with a warning each.
TEST(RobotModel, StlMeshesBecomeTheirBoundingBox) {
  // Binary: one facet with vertices spanning [−1, 2] × [0, 3] × [−0.5, 0.5].
  std::string binary(84 + 50, '\0');
  const std::uint32_t count = 1;
  std::memcpy(&binary[80], &count, 4);
  const float v[9] = {-1, 0, -0.5f, 2, 3, 0.5f, 0, 1, 0};
  std::memcpy(&binary[84 + 12], v, sizeof v);
  write("part.stl", binary);
  write("part_ascii.STL",
        "solid p\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 2 3\nvertex 0.5 -1 1\n"
        "endloop\nendfacet\nendsolid p\n");
  const std::string urdf = two_link_urdf(
      R"(<collision><origin xyz="1 0 0"/><geometry><mesh filename="part.stl" scale="0.1 0.1 0.1"/></geometry></collision>
<collision><geometry><mesh filename="package://anything/part_ascii.STL"/></geometry></collision>)");
  std::vector<std::string> warnings;
  const RobotModel robot = RobotModel::load(write("mesh.urdf", urdf), &warnings);
  EXPECT_EQ(warnings.size(), 2u);
  ASSERT_EQ(robot.shapes().size(), 4u);
  const Obstacle& a = robot.shapes()[2].local;
  EXPECT_EQ(a.shape, ShapeType::box);
  EXPECT_LT((a.size - Vector3(0.3, 0.3, 0.1)).norm(), 1e-7);
  EXPECT_LT((a.position - Vector3(1.05, 0.15, 0.0)).norm(), 1e-7);
  const Obstacle& b = robot.shapes()[3].local;
  EXPECT_LT((b.size - Vector3(1, 3, 3)).norm(), 1e-12);
  EXPECT_LT((b.position - Vector3(0.5, 0.5, 1.5)).norm(), 1e-12);
}

void expect_input_error(const std::function<void()>& f, const std::string& mentions) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected one mentioning " << mentions;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(RobotModel, RefusesOtherMeshesAndMissingCollisionGeometry) {
  const std::string dae = write(
      "dae.urdf",
      two_link_urdf(R"(<collision><geometry><mesh filename="arm.dae"/></geometry></collision>)"));
  expect_input_error([&] { RobotModel::load(dae); }, "is not an STL file");
  const std::string bare = write("bare.urdf", R"(<robot name="bare"><link name="a"/><link name="b"/>
    <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>)");
  expect_input_error([&] { RobotModel::load(bare); }, "no <collision> geometry");
  expect_input_error([&] { RobotModel::load(write("junk.urdf", "<robot")); }, "not a valid URDF");
}

TEST(PartnerMapping, RefusesAMissingLinkOrPoint) {
  const RobotModel robot = RobotModel::load(write("two.urdf", two_link_urdf()));
  expect_input_error(
      [&] { PartnerMapping::parse(mapping_json("root", "hand", "arm", "arm"), "m.json", robot); },
      "m.json: wrist.link: link 'hand' is not in");
  expect_input_error(
      [&] { PartnerMapping::parse(R"({"pelvis": {"link": "root"}})", "m.json", robot); },
      "m.json: wrist: missing");
}

TEST(RobotTrajectory, ReadsTheTableAndInterpolates) {
  const RobotModel robot = RobotModel::load(write("two.urdf", two_link_urdf()));
  const CsvTable table = parse_csv("time,turn\n0,0\n1,1\n3,-1\n", "t.csv");
  const RobotTrajectory t =
      robot_trajectory_from_table(robot, table.header, table.values, table.lines, "t.csv");
  EXPECT_DOUBLE_EQ(t.at(-1)[0], 0.0);
  EXPECT_DOUBLE_EQ(t.at(0.5)[0], 0.5);
  EXPECT_DOUBLE_EQ(t.at(2.0)[0], 0.0);
  EXPECT_DOUBLE_EQ(t.at(9.0)[0], -1.0);
  auto read = [&](const char* text) {
    const CsvTable bad = parse_csv(text, "bad.csv");
    robot_trajectory_from_table(robot, bad.header, bad.values, bad.lines, "bad.csv");
  };
  expect_input_error([&] { read("time,spin\n0,0\n"); }, "column 'spin' is not a movable joint");
  expect_input_error([&] { read("t,turn\n0,0\n"); }, "expected 'time'");
  expect_input_error([&] { read("time,turn\n0,0\n0,1\n"); }, "expected increasing times");
  expect_input_error([&] { read("time,turn\n0,4\n"); }, "within its limits");
}

RobotScenario shipped_scenario(const RobotModel& robot) {
  return RobotScenario::load(RobotModel::default_scenario_path(), robot);
}

// The generated end-effector path: on the straight lines between the points, with minimum-jerk
// timing (half way along at half the move's time), starting at points[0].
TEST(RobotMotion, FollowsStraightLinesWithMinimumJerkTiming) {
  const RobotModel robot = RobotModel::load(RobotModel::default_urdf_path());
  const RobotScenario s = shipped_scenario(robot);
  const RobotTrajectory motion = generate_robot_motion(robot, s);
  std::vector<Isometry3> poses;
  const LinkPoint& ee = s.end_effector;
  auto ee_at = [&](double t) {
    robot.link_poses(motion.at(t), motion.base, &poses);
    return Vector3(poses[std::size_t(ee.link)] * ee.offset);
  };
  EXPECT_LT((ee_at(s.start_time) - s.points[0]).norm(), 1e-3);
  double t = s.start_time;
  for (std::size_t k = 1; k < s.points.size(); ++k) {
    const Vector3 &a = s.points[k - 1], &b = s.points[k];
    EXPECT_LT((ee_at(t + 0.5 * s.move_duration) - 0.5 * (a + b)).norm(), 1e-3) << k;
    EXPECT_LT((ee_at(t + s.move_duration) - b).norm(), 1e-3) << k;
    // At a quarter of the time: s(1/4) = 10/64 − 15/256 + 6/1024 of the way.
    const double quarter = 10.0 / 64 - 15.0 / 256 + 6.0 / 1024;
    EXPECT_LT((ee_at(t + 0.25 * s.move_duration) - (a + quarter * (b - a))).norm(), 1e-3) << k;
    t += s.move_duration + s.pause;
  }
  // Joint limits hold on every frame.
  for (Index f = 0; f < motion.positions.cols(); ++f) {
    EXPECT_TRUE((motion.positions.col(f).array() >= robot.lower().array() - 1e-12).all());
    EXPECT_TRUE((motion.positions.col(f).array() <= robot.upper().array() + 1e-12).all());
  }
}

TEST(RobotMotion, AnUnreachablePointIsAnErrorNamingIt) {
  const RobotModel robot = RobotModel::load(RobotModel::default_urdf_path());
  RobotScenario s = shipped_scenario(robot);
  s.points.insert(s.points.begin() + 1, Vector3(4.0, 4.0, 1.0));
  expect_input_error([&] { generate_robot_motion(robot, s); }, "points[1] (4, 4, 1)");
  s.points.erase(s.points.begin() + 1);
  s.points[0] = Vector3(-3.0, 1.0, 1.0);
  expect_input_error([&] { generate_robot_motion(robot, s); }, "points[0] (-3, 1, 1)");
}

}  // namespace
}  // namespace reachcast
