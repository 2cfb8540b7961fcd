#include "reachcast/model/joint_limits.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/io/recording.hpp"
#include "support/data.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

TEST(WrapInto, LandsInHalfOpenWindowByWholeTurns) {
  RandomStream rng(1);
  for (int k = 0; k < 1000; ++k) {
    const double angle = 40 * (rng.uniform() - 0.5), lower = 10 * (rng.uniform() - 0.5);
    const double w = wrap_into(angle, lower);
    EXPECT_GE(w, lower);
    EXPECT_LT(w, lower + 2 * kPi);
    const double turns = (w - angle) / (2 * kPi);
    EXPECT_NEAR(turns, std::round(turns), testing::kRoundoff);
  }
  EXPECT_EQ(wrap_into(-kPi, -kPi), -kPi);
  EXPECT_LT(wrap_into(kPi, -kPi), kPi);
}

Recording recording_of(const Matrix& positions) {
  Recording r;
  r.positions = positions;
  r.time.resize(size_t(positions.cols()));
  for (size_t f = 0; f < r.time.size(); ++f) r.time[f] = 0.01 * double(f);
  return r;
}

// Synthetic data: a circular DoF crossing ±π gets the short arc through π, one
// covering the whole circle is unbounded, a constant DoF gets ±margin, a
// prismatic one min/max ± 5 %.
TEST(DeriveJointLimits, ArcsMarginsAndUnbounded) {
  Matrix q = Matrix::Zero(kNumDof, 200);
  for (int f = 0; f < 200; ++f) {
    const double s = f / 199.0;
    q(dof::kPelvisTransZ, f) = 1.0 + 0.2 * s;
    q(dof::kWristZ, f) = 2.8 + 0.8 * s;       // 2.8 → 3.6, i.e. across π
    q(dof::kElbowY, f) = -kPi + 2 * kPi * s;  // the whole circle
    q(dof::kShoulderX, f) = -1.0 + 0.5 * s;
  }
  const JointLimits l = derive_joint_limits({recording_of(q)}, model(), 0.02, 0.05);
  EXPECT_NEAR(l.lower[dof::kPelvisTransZ], 1.0 - 0.02,
              1e-12);  // 5 % of 0.2 < 0.02
  EXPECT_NEAR(l.upper[dof::kPelvisTransZ], 1.2 + 0.02, testing::kRoundoff);
  EXPECT_FALSE(l.circular[dof::kPelvisTransZ]);
  EXPECT_TRUE(l.bounded[dof::kPelvisRotX]);
  EXPECT_NEAR(l.lower[dof::kPelvisRotX], -0.02, testing::kRoundoff);
  EXPECT_NEAR(l.upper[dof::kPelvisRotX], 0.02, testing::kRoundoff);
  EXPECT_TRUE(l.circular[dof::kWristZ]);
  EXPECT_GT(l.lower[dof::kWristZ], -kPi);
  EXPECT_LE(l.lower[dof::kWristZ], kPi);
  EXPECT_NEAR(l.lower[dof::kWristZ], 2.8 - 0.04, 1e-9);
  EXPECT_NEAR(l.upper[dof::kWristZ], 3.6 + 0.04, 1e-9);
  EXPECT_FALSE(l.bounded[dof::kElbowY]);
  EXPECT_NEAR(l.range()[dof::kElbowY], 2 * kPi, testing::kUlps);
  EXPECT_NEAR(l.lower[dof::kShoulderX], -1.0 - 0.025, testing::kRoundoff);
  // The same data read as angles in (−π, π] is covered once wrapped into the
  // limits.
  Matrix wrapped = q;
  for (int f = 0; f < 200; ++f)
    wrapped(dof::kWristZ, f) = std::remainder(q(dof::kWristZ, f), 2 * kPi);
  EXPECT_LT(wrapped(dof::kWristZ, 199), 0);
  const Recording w = wrap_into_limits(recording_of(wrapped.rightCols(1)), l);
  EXPECT_NEAR(w.positions(dof::kWristZ, 0), 3.6, testing::kRoundoff);
  for (int f = 0; f < 200; ++f) EXPECT_TRUE(l.contains(q.col(f))) << f;
  EXPECT_THROW(derive_joint_limits({}, model()), InputError);
  EXPECT_THROW(derive_joint_limits({recording_of(q)}, model(), -1.0), std::invalid_argument);
}

TEST(JointLimits, ContainsClampRange) {
  JointLimits l;
  l.lower.setConstant(-1);
  l.upper.setConstant(2);
  l.bounded.fill(true);
  l.bounded[4] = false;
  Configuration q = Configuration::Constant(0.5);
  q[4] = 100;
  EXPECT_TRUE(l.contains(q));
  q[0] = 2.05;
  EXPECT_FALSE(l.contains(q));
  EXPECT_TRUE(l.contains(q, 0.1));
  const Configuration c = l.clamp(q);
  EXPECT_EQ(c[0], 2.0);
  EXPECT_EQ(c[4], 100.0);
  EXPECT_TRUE(l.contains(c));
  EXPECT_EQ(l.range()[0], 3.0);
  EXPECT_NEAR(l.range()[4], 2 * kPi, testing::kUlps);
}

// Limits from the training folder cover every training frame once each
// recording is brought into the limits' 2π lift.
TEST(DeriveJointLimits, TrainingLimitsContainEveryTrainingFrame) {
  REACHCAST_REQUIRE_DATA();
  std::vector<Recording> recordings;
  for (const char* who : {"human_one", "human_two"}) {
    for (const auto& f : testing::csv_files(testing::tro_training() / who)) {
      recordings.push_back(read_configuration_csv(f.string()));
    }
  }
  ASSERT_EQ(recordings.size(), 146u);
  const JointLimits limits = derive_joint_limits(recordings, model());
  Index frames = 0;
  for (const auto& r : recordings) {
    const Recording w = wrap_into_limits(r, limits);
    for (Index f = 0; f < w.num_frames(); ++f) {
      const Configuration q = w.positions.col(f);
      ASSERT_TRUE(limits.contains(q)) << r.path << " frame " << f;
      ++frames;
    }
  }
  EXPECT_GT(frames, 2 * 73 * 70);
  for (int i = 0; i < kNumDof; ++i) {
    EXPECT_LE(limits.lower[i], limits.upper[i]);
    if (limits.circular[size_t(i)] && limits.bounded[size_t(i)]) {
      EXPECT_GT(limits.lower[i], -kPi) << dof_names()[size_t(i)];
      EXPECT_LE(limits.lower[i], kPi) << dof_names()[size_t(i)];
      EXPECT_LT(limits.range()[i], 2 * kPi);
    }
  }
  EXPECT_TRUE(limits.bounded[dof::kPelvisRotX]);
  EXPECT_NEAR(limits.upper[dof::kPelvisRotX] - limits.lower[dof::kPelvisRotX], 0.04,
              testing::kRoundoff);
}

class LimitsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / "reachcast_io_limits_test";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(LimitsFile, JsonRoundTripAndBadFields) {
  JointLimits l;
  RandomStream rng(9);
  for (int i = 0; i < kNumDof; ++i) {
    l.lower[i] = -rng.uniform();
    l.upper[i] = rng.uniform() + 0.1 * i;
    l.bounded[size_t(i)] = i % 5 != 0;
    l.circular[size_t(i)] = i % 3 == 0;
  }
  l.source = "training";
  l.margin = 0.02;
  const std::string path = (dir_ / "limits.json").string();
  l.save(path);
  const JointLimits back = JointLimits::load(path);
  EXPECT_EQ(back.lower, l.lower);
  EXPECT_EQ(back.upper, l.upper);
  EXPECT_EQ(back.bounded, l.bounded);
  EXPECT_EQ(back.circular, l.circular);
  EXPECT_EQ(back.source, "training");
  EXPECT_EQ(back.margin, 0.02);

  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bad = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    const std::string p = (dir_ / "bad.json").string();
    std::ofstream(p) << t;
    try {
      JointLimits::load(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no InputError)");
  };
  const std::string p = (dir_ / "bad.json").string();
  EXPECT_THAT(
      bad("\"rWristZ\": {\n    \"lower\": ", "\"rWristZ\": {\n    \"lower\": \"abc\", \"x\": "),
      AllOf(HasSubstr(p), HasSubstr("rWristZ.lower"), HasSubstr("abc")));
  EXPECT_THAT(bad("\"rElbowX\"", "\"rElbowQ\""), AllOf(HasSubstr(p), HasSubstr("rElbowQ")));
  EXPECT_THAT(bad("\"upper\"", "\"upperr\""),
              AllOf(HasSubstr(p), HasSubstr("PelvisTransX.upper"), HasSubstr("missing")));
  EXPECT_THAT(bad("{", "["), AllOf(HasSubstr(p), HasSubstr("JSON")));
  EXPECT_THAT(bad("\"bounded\": false", "\"bounded\": 3"), HasSubstr("PelvisTransX.bounded"));
  EXPECT_THROW(JointLimits::load((dir_ / "none.json").string()), InputError);
  // Values beyond the readers' limits, and input that is not a limits file at all.
  EXPECT_THAT(
      bad("\"rElbowZ\": {\n    \"lower\": ", "\"rElbowZ\": {\n    \"lower\": -1e308, \"x\": "),
      AllOf(HasSubstr("rElbowZ.lower"), HasSubstr("[-100, 100]")));
  EXPECT_THAT(bad("\"margin\": 0.02", "\"margin\": 1e999"),
              AllOf(HasSubstr(p), HasSubstr("out of the range of a double")));
  EXPECT_THAT(bad("\"margin\": 0.02", "\"margin\": -1"), HasSubstr("'margin'"));
  EXPECT_THAT(bad("\"source\": \"training\"",
                  "\"source\": " + std::string(100000, '[') + std::string(100000, ']')),
              AllOf(HasSubstr(p), HasSubstr("nested deeper than the limit")));
  EXPECT_THAT(
      bad("\"rElbowX\"", "\"" + std::string(100000, 'q') + "\""),
      AllOf(HasSubstr("(100000 characters)"), ::testing::Not(HasSubstr(std::string(100, 'q')))));
  try {
    JointLimits::load(dir_.string());
    ADD_FAILURE() << "a folder loaded";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is a folder"));
  }
}

}  // namespace
}  // namespace reachcast
