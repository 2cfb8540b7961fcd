#include "reachcast/io/joint_centres.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"
#include "support/data.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

using testing::error_of;

TEST(ReadJointCentreCsv, ReadsUolaAndRejectsBadInput) {
  REACHCAST_REQUIRE_DATA();
  const auto file = testing::shared_data() / "uola" / "traj_1.csv";
  const auto rows = testing::read_numbers(file);
  const JointCentreRecording r = read_joint_centre_csv(file.string(), 120);
  ASSERT_EQ(r.num_frames(), Index(rows.size()));
  EXPECT_EQ(r.marker(2).z(), rows[2][11]);
  EXPECT_EQ(r.elbow(0).x(), rows[0][3]);
  EXPECT_NEAR(r.time.back(), double(rows.size() - 1) / 120, testing::kRoundoff);

  const fs::path dir = fs::temp_directory_path() / "reachcast_io_joint_centres_test";
  fs::create_directories(dir);
  const std::string good = "1,2,3,4,5,6,7,8,9,10,11,12\n";
  const auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
  };
  std::string p = write("count.csv", good + "1,2,3\n");
  EXPECT_THAT(error_of([&] { read_joint_centre_csv(p); }),
              AllOf(HasSubstr(p + ":2:"), HasSubstr("found 3 fields, expected 12")));
  p = write("text.csv", good + "1,2,3,4,x5,6,7,8,9,10,11,12\n");
  EXPECT_THAT(error_of([&] { read_joint_centre_csv(p); }),
              AllOf(HasSubstr(p + ":2:5:"), HasSubstr("'x5'")));
  p = write("truncated.csv", good + "1,2,3,4");
  EXPECT_THAT(error_of([&] { read_joint_centre_csv(p); }),
              AllOf(HasSubstr(p + ":2:"), HasSubstr("truncated")));
  EXPECT_THAT(error_of([&] { read_joint_centre_csv(p, 0); }), HasSubstr("rate"));
  EXPECT_THAT(error_of([&] { read_joint_centre_csv(p, 1e300); }), HasSubstr("[1, 1000000] Hz"));
  p = write("far.csv", good + "1,2,3,4,5,6,7,-101,9,10,11,12\n");
  EXPECT_THAT(error_of([&] { read_joint_centre_csv(p); }),
              AllOf(HasSubstr(p + ":2:8: wrist y = -101"), HasSubstr("[-100, 100] (m)")));
  p = write("one.csv", good);
  EXPECT_THAT(error_of([&] { read_joint_centre_csv(p); }),
              AllOf(HasSubstr(p + ":1: 1 frame"), HasSubstr("at least 2")));
  EXPECT_THAT(error_of([&] { read_joint_centre_csv(dir.string()); }), HasSubstr("is a folder"));
  fs::remove_all(dir);
}

// Joint centres made by the model's own FK from known configurations are
// recovered exactly.
TEST(FitConfigurations, RecoversSyntheticJointCentres) {
  const int frames = 60;
  const double yaw = 2.1;
  JointCentreRecording jc;
  jc.path = "synthetic";
  jc.points.resize(12, frames);
  jc.time.resize(frames);
  std::vector<Configuration> truth;
  KinematicsData fk;
  for (int f = 0; f < frames; ++f) {
    const double s = f / double(frames - 1);
    Configuration q = model().resting_posture();
    q[dof::kPelvisTransX] = 1.2 + 0.05 * s;
    q[dof::kPelvisTransY] = 0.4;
    q[dof::kPelvisTransZ] = 1.1;
    q[dof::kPelvisRotZ] = yaw;
    q[dof::kShoulderY1] += 0.8 * s;
    q[dof::kShoulderX] -= 0.9 * s;
    q[dof::kElbowZ] += 1.0 * s;
    q[dof::kElbowX] += 0.3 * s;
    q[dof::kWristZ] += 0.4 * s;
    q[dof::kWristX] -= 0.3 * s;
    q[dof::kArmTrans] += 0.01 * s;
    truth.push_back(q);
    forward_kinematics(model(), q, &fk);
    const Vector3 direction = -fk.hand_rotation.col(1);
    jc.points.block<3, 1>(0, f) = fk.point(Point::shoulder);
    jc.points.block<3, 1>(3, f) = fk.point(Point::elbow);
    jc.points.block<3, 1>(6, f) = fk.point(Point::wrist);
    jc.points.block<3, 1>(9, f) = fk.point(Point::wrist) + 0.054 * direction;
    jc.time[size_t(f)] = 0.01 * f;
  }
  FitOptions options;
  options.estimate_yaw = false;
  options.yaw = yaw;
  const Recording r = fit_configurations(jc, model(), options);
  ASSERT_EQ(r.num_frames(), frames);
  EXPECT_TRUE(r.report.fit.fitted);
  EXPECT_LT(r.report.fit.elbow_max, 1e-6);
  EXPECT_LT(r.report.fit.wrist_max, 1e-6);
  EXPECT_LT(r.report.fit.direction_max, 1e-6);
  EXPECT_EQ(r.report.fit.unconverged_frames, 0);
  for (int f = 0; f < frames; ++f) {
    forward_kinematics(model(), r.positions.col(f), &fk);
    EXPECT_LT((fk.point(Point::shoulder) - jc.shoulder(f)).norm(), 1e-9);
    EXPECT_LT((fk.point(Point::elbow) - jc.elbow(f)).norm(), 1e-6);
    EXPECT_LT((fk.point(Point::wrist) - jc.wrist(f)).norm(), 1e-6);
    // The pelvis, lengths and offsets are those of the truth (same torso and
    // shoulder offsets).
    EXPECT_LT((r.positions.col(f).head<3>() - truth[size_t(f)].head<3>()).norm(), 1e-9);
    EXPECT_NEAR(r.positions(dof::kArmTrans, f), truth[size_t(f)][dof::kArmTrans],
                testing::kRoundoff);
  }
}

// Real single-arm reaches: the arm reaches every recorded elbow and wrist and
// points at the marker.
TEST(FitConfigurations, FitsRealUolaReaches) {
  REACHCAST_REQUIRE_DATA();
  for (const char* name : {"traj_1.csv", "traj_57.csv", "traj_103.csv"}) {
    const auto jc = read_joint_centre_csv((testing::shared_data() / "uola" / name).string());
    const Recording r = fit_configurations(jc, model());
    const FitResidual& fit = r.report.fit;
    EXPECT_LT(fit.elbow_max, 0.01) << name << ": " << r.report.summary();
    EXPECT_LT(fit.wrist_max, 0.01) << name << ": " << r.report.summary();
    EXPECT_LT(fit.direction_max, 0.05) << name << ": " << r.report.summary();
    EXPECT_TRUE(r.positions.allFinite());
    EXPECT_EQ(r.time, jc.time);
    std::cout << name << ": " << r.report.summary() << "\n";
  }
}

}  // namespace
}  // namespace reachcast
