#include "reachcast/io/recording.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"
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

// A fresh temporary folder per test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            (std::string("reachcast_io_") + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name, const std::string& content) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }
  std::string path(const std::string& name = "") const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// One CSV row of 50 fields: dt then 49 configuration values, with optional
// replaced fields.
std::string row(double dt,
                int fields = kRecordingColumns,
                int bad_field = -1,
                const std::string& bad = "") {
  std::string s;
  for (int c = 0; c < fields; ++c) {
    if (c > 0) s += ',';
    if (c == bad_field) {
      s += bad;
    } else {
      s += c == 0 ? std::to_string(dt) : std::to_string(0.01 * c);
    }
  }
  return s;
}

using testing::error_of;

// Each malformed file gives one line naming the file, the line and (where it
// applies) the field.
TEST(ReadConfigurationCsv, BadInputNamesFileLineAndField) {
  TempDir dir;
  const auto read = [](const std::string& p) { return [p] { read_configuration_csv(p); }; };
  std::string p = dir.file("columns.csv", row(0) + "\n" + row(0.01, 49) + "\n");
  EXPECT_THAT(error_of(read(p)),
              AllOf(HasSubstr(p + ":2:"), HasSubstr("found 49 fields"), HasSubstr("expected 50")));
  p = dir.file("text.csv", row(0) + "\n" + row(0.01) + "\n" + row(0.01, 50, 6, "abc") + "\n");
  EXPECT_THAT(error_of(read(p)), AllOf(HasSubstr(p + ":3:7:"), HasSubstr("'abc'")));
  p = dir.file("nan.csv", row(0) + "\n" + row(0.01, 50, 4, "nan") + "\n");
  EXPECT_THAT(error_of(read(p)),
              AllOf(HasSubstr(p + ":2:5:"), HasSubstr("finite"), HasSubstr("'nan'")));
  p = dir.file("inf.csv", row(0) + "\n" + row(0.01, 50, 20, "-inf") + "\n");
  EXPECT_THAT(error_of(read(p)), AllOf(HasSubstr(p + ":2:21:"), HasSubstr("'-inf'")));
  p = dir.file("time.csv", row(0) + "\n" + row(0.01) + "\n" + row(0.0) + "\n");
  EXPECT_THAT(error_of(read(p)), AllOf(HasSubstr(p + ":3:1:"), HasSubstr("time step")));
  p = dir.file("negative_time.csv", row(0) + "\n" + row(-0.01) + "\n");
  EXPECT_THAT(error_of(read(p)), AllOf(HasSubstr(p + ":2:1:"), HasSubstr("time step")));
  p = dir.file("empty.csv", "");
  EXPECT_THAT(error_of(read(p)), AllOf(HasSubstr(p + ":"), HasSubstr("empty file")));
  p = dir.file("truncated.csv", row(0) + "\n" + row(0.01) + "\n" + row(0.01, 20));
  EXPECT_THAT(error_of(read(p)), AllOf(HasSubstr(p + ":3:"), HasSubstr("truncated last line"),
                                       HasSubstr("found 20 fields")));
  p = dir.path("missing.csv");
  EXPECT_THAT(error_of(read(p)), AllOf(HasSubstr(p + ":"), HasSubstr("cannot open")));
}

// Values valid in form but physically impossible are refused with the allowed range.
TEST(ReadConfigurationCsv, ImpossibleValuesNameTheFieldAndTheRange) {
  TempDir dir;
  const auto read = [](const std::string& p) { return [p] { read_configuration_csv(p); }; };
  const std::string first = row(0) + "\n";
  for (const char* dt : {"1e308", "5e-324", "1.5", "0"}) {
    const std::string p =
        dir.file("dt.csv", first + row(0.01) + "\n" + row(0.01, 50, 0, dt) + "\n");
    EXPECT_THAT(error_of(read(p)), AllOf(HasSubstr(p + ":3:1: time step"), HasSubstr("[1e-06, 1]")))
        << dt;
  }
  std::string p = dir.file("pelvis.csv", first + row(0.01, 50, 1, "1e308") + "\n");
  EXPECT_THAT(error_of(read(p)),
              AllOf(HasSubstr(p + ":2:2: PelvisTransX = 1e+308"), HasSubstr("[-100, 100]")));
  p = dir.file("elbow.csv", first + row(0.01, 50, 21, "-100.5") + "\n");
  EXPECT_THAT(error_of(read(p)), HasSubstr(p + ":2:22: rElbowZ = -100.5"));
  p = dir.file("unused.csv", first + row(0.01, 50, 40, "250") + "\n");
  EXPECT_THAT(error_of(read(p)), HasSubstr(p + ":2:41: column 40 = 250"));
  p = dir.file("one.csv", first);
  EXPECT_THAT(error_of(read(p)), AllOf(HasSubstr(p + ":1: 1 frame"), HasSubstr("at least 2")));
  // The limits themselves are allowed.
  p = dir.file("edge.csv",
               first + row(1.0, 50, 1, "-100") + "\n" + row(1e-6, 50, 21, "100") + "\n");
  EXPECT_EQ(read_configuration_csv(p).num_frames(), 3);
}

// A huge field is echoed as an excerpt; a line beyond the limit is refused before parsing.
TEST(ReadConfigurationCsv, HugeFieldsAreNotEchoed) {
  TempDir dir;
  const auto read = [](const std::string& p) { return [p] { read_configuration_csv(p); }; };
  std::string p = dir.file("long.csv", row(0) + "\n" + row(0.01, 50, 7, std::string(20000, '9')));
  const std::string m = error_of(read(p));
  EXPECT_THAT(m, AllOf(HasSubstr(p + ":2:8:"), HasSubstr("(20000 characters)")));
  EXPECT_LT(m.size(), p.size() + 200);
  p = dir.file("huge.csv", row(0) + "\n" + row(0.01, 50, 7, std::string(10'000'000, '9')));
  EXPECT_THAT(error_of(read(p)), AllOf(HasSubstr(p + ":2: line longer than the limit of 64 KiB")));
  EXPECT_THAT(error_of(read(dir.path())), HasSubstr("is a folder"));
  EXPECT_THAT(error_of(read("/dev/zero")), HasSubstr("/dev/zero:1: line longer"));
}

TEST(ReadConfigurationCsv, ParseReadsTextAsReadReadsTheFile) {
  REACHCAST_REQUIRE_DATA();
  const fs::path file = testing::tro_training() / "human_one" / "[0235-0413]_human1_.csv";
  std::ifstream in(file);
  const std::string text(std::istreambuf_iterator<char>(in), {});
  const Recording parsed = parse_configuration_csv(text, file.string());
  const Recording read = read_configuration_csv(file.string());
  EXPECT_EQ(parsed.positions, read.positions);
  EXPECT_EQ(parsed.time, read.time);
}

TEST(ReadConfigurationCsv, AcceptsNonZeroFirstStepAndFinalLineWithoutNewline) {
  TempDir dir;
  const auto p = dir.file("ok.csv", row(0.5) + "\n" + row(0.01) + "\r\n" + row(0.02));
  const Recording r = read_configuration_csv(p);
  ASSERT_EQ(r.num_frames(), 3);
  EXPECT_EQ(r.time[0], 0.0);  // the first row's step is ignored
  EXPECT_NEAR(r.time[2], 0.03, testing::kUlps);
  EXPECT_NEAR(r.report.dt_min, 0.01, testing::kUlps);
  EXPECT_NEAR(r.report.dt_max, 0.02, testing::kUlps);
  EXPECT_DOUBLE_EQ(r.positions(dof::kShoulderY1, 0), 0.17);  // column 17
}

TEST(RecordingOptions, ValidateNamesField) {
  RecordingOptions o;
  o.jump_threshold = 0;
  EXPECT_THROW(o.validate(), OptionError);
  o = {};
  o.unwrap = false;  // repair_euler still true
  try {
    o.validate();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_THAT(e.what(), HasSubstr("repair_euler"));
  }
}

Trajectory smooth_trajectory(int n, double dt) {
  Trajectory t;
  t.dt = dt;
  t.positions.resize(kNumDof, n);
  RandomStream rng(3);
  Configuration a, b;
  for (int i = 0; i < kNumDof; ++i) a[i] = 2 * rng.uniform() - 1, b[i] = 2 * rng.uniform() - 1;
  a[dof::kWristZ] = 3.0;  // outside (−π, π] at the end: must survive unwrapping
  for (int k = 0; k < n; ++k) {
    t.positions.col(k) = model().resting_posture() + a * std::sin(0.02 * k) + 0.1 * b * k / n;
  }
  return t;
}

// write → read gives the same numbers, both raw and through the default repair
// (which must not touch a smooth motion).
TEST(WriteConfigurationCsv, RoundTripIsExact) {
  TempDir dir;
  const Trajectory t = smooth_trajectory(120, 0.0123456789);
  const auto p = dir.path("out.csv");
  write_configuration_csv(p, t);
  EXPECT_TRUE(fs::exists(p));
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "out.csv") << "temporary file left behind";
  }
  RecordingOptions raw;
  raw.unwrap = raw.repair_euler = false;
  for (const RecordingOptions& options : {raw, RecordingOptions{}}) {
    const Recording r = read_configuration_csv(p, options);
    ASSERT_EQ(r.num_frames(), t.num_waypoints());
    EXPECT_LT((r.positions - t.positions).cwiseAbs().maxCoeff(), 1e-12);
    for (Index k = 0; k < r.num_frames(); ++k)
      EXPECT_NEAR(r.time[size_t(k)], k * t.dt, testing::kRoundoff);
    EXPECT_EQ(r.report.repairs(), 0);
  }
  // Random values (not a motion) round-trip bit for bit when read raw.
  Trajectory noise;
  noise.dt = 0.01;
  noise.positions = Matrix::Random(kNumDof, 7) * 3.0;
  write_configuration_csv(p, noise);
  EXPECT_EQ(read_configuration_csv(p, raw).positions, noise.positions);
  // Other columns are 0, the DoFs sit in their columns.
  const auto rows = testing::read_numbers(p);
  ASSERT_EQ(rows[0].size(), 50u);
  EXPECT_EQ(rows[0][0], 0.0);
  EXPECT_EQ(rows[1][0], 0.01);
  EXPECT_EQ(rows[2][13], 0.0);
  EXPECT_EQ(rows[2][40], 0.0);
  EXPECT_EQ(rows[2][27], noise.positions(dof::kWristY, 2));
}

Recording linear_recording(std::vector<double> time,
                           const Configuration& a,
                           const Configuration& b) {
  Recording r;
  r.path = "linear";
  r.positions.resize(kNumDof, Index(time.size()));
  for (size_t f = 0; f < time.size(); ++f) r.positions.col(Index(f)) = a + b * time[f];
  r.time = std::move(time);
  return r;
}

// A linear motion stays linear under resampling; endpoints and duration are
// kept.
TEST(Resample, LinearMotionStaysLinearAndKeepsEndpoints) {
  RandomStream rng(11);
  std::vector<double> time = {0};
  for (int f = 1; f < 97; ++f) time.push_back(time.back() + 0.002 + 0.016 * rng.uniform());
  Configuration a = Configuration::Random(), b = Configuration::Random();
  const Recording r = linear_recording(time, a, b);
  for (double dt : {0.01, 0.0333, r.duration() / 10}) {
    const Recording s = resample(r, dt);
    EXPECT_EQ(s.time.front(), 0.0);
    EXPECT_EQ(s.duration(), r.duration());
    EXPECT_LT((s.positions.col(0) - r.positions.col(0)).norm(), 1e-12);
    EXPECT_LT((s.positions.rightCols(1) - r.positions.rightCols(1)).norm(), 1e-12);
    for (size_t k = 0; k < s.time.size(); ++k) {
      EXPECT_LT((s.positions.col(Index(k)) - (a + b * s.time[k])).norm(), 1e-12);
      if (k + 1 < s.time.size()) {
        EXPECT_NEAR(s.time[k], double(k) * dt, testing::kRoundoff);
      }
    }
    const double last_step = s.time.back() - s.time[s.time.size() - 2];
    EXPECT_GT(last_step, 0);
    EXPECT_LE(last_step, dt + 1e-12);
    EXPECT_NEAR(s.report.dt_max, dt, 1e-9);
  }
  const Trajectory t = to_trajectory(r, 100);
  EXPECT_EQ(t.num_waypoints(), 100);
  EXPECT_NEAR(t.duration(), r.duration(), testing::kRoundoff);
  for (Index k = 0; k < 100; ++k) {
    EXPECT_LT((t.positions.col(k) - (a + b * (double(k) * t.dt))).norm(), 1e-12);
  }
  EXPECT_LT((t.positions.col(99) - r.positions.rightCols(1)).norm(), 1e-12);
  EXPECT_THAT(error_of([&] { to_trajectory(linear_recording({0}, a, b), 10); }),
              HasSubstr("linear: a trajectory needs at least 2 frames"));
}

std::vector<fs::path> all_recording_files() {
  std::vector<fs::path> files;
  for (const auto& dir :
       {testing::tro_training() / "human_one", testing::tro_training() / "human_two",
        testing::shared_data() / "icra2015" / "ten_motions_last" / "human_one",
        testing::shared_data() / "icra2015" / "ten_motions_last" / "human_two"}) {
    for (const auto& f : testing::csv_files(dir)) files.push_back(f);
  }
  return files;
}

// Every shared recording loads, agrees with an independent reader, and has
// increasing time.
TEST(ReadConfigurationCsv, EverySharedRecordingLoads) {
  REACHCAST_REQUIRE_DATA();
  const auto files = all_recording_files();
  ASSERT_EQ(files.size(), 2u * (73 + 16));
  Index frames = 0;
  RecordingOptions raw;
  raw.unwrap = raw.repair_euler = false;
  for (const auto& f : files) {
    const Recording r = read_configuration_csv(f.string(), raw);
    const auto rows = testing::read_numbers(f);
    ASSERT_EQ(r.num_frames(), Index(rows.size())) << f;
    for (Index k = 0; k < r.num_frames(); ++k) {
      for (int i = 0; i < kNumDof; ++i) {
        ASSERT_EQ(r.positions(i, k), rows[size_t(k)][size_t(dof_csv_columns()[size_t(i)])]) << f;
      }
      if (k > 0) {
        ASSERT_GT(r.time[size_t(k)], r.time[size_t(k) - 1]) << f;
      }
    }
    EXPECT_GT(r.report.dt_min, 0) << f;
    EXPECT_LE(r.report.dt_min, r.report.dt_median);
    EXPECT_LE(r.report.dt_median, r.report.dt_max);
    frames += r.num_frames();
  }
  EXPECT_GT(frames, 2 * (73 + 16) * 68);
}

// The two Euler branches are the same rotation for the model's own axes and
// signs: every joint centre and the hand frame are unchanged.
TEST(EulerRepair, BranchesGiveIdenticalForwardKinematics) {
  RandomStream rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    Configuration q = model().resting_posture();
    for (int i = 0; i < kNumDof; ++i) q[i] += 2 * (rng.uniform() - 0.5);
    KinematicsData a, b;
    forward_kinematics(model(), q, &a);
    for (int g = 0; g < kNumEulerGroups; ++g) {
      const auto& idx = euler_group_dofs(EulerGroup(g));
      const bool proper = model().joint(idx[0]).axis_index == model().joint(idx[2]).axis_index;
      EXPECT_EQ(proper, g == int(EulerGroup::shoulder));
      const auto alt = other_euler_branch({q[idx[0]], q[idx[1]], q[idx[2]]}, proper);
      Configuration p = q;
      for (int k = 0; k < 3; ++k) p[idx[size_t(k)]] = alt[size_t(k)];
      EXPECT_GT((p - q).norm(), 1.0);  // a genuinely different representation
      forward_kinematics(model(), p, &b);
      for (int k = 0; k < kNumPoints; ++k) EXPECT_LT((a.points[k] - b.points[k]).norm(), 1e-12);
      EXPECT_LT((a.hand_rotation - b.hand_rotation).norm(), 1e-12);
    }
  }
}

// Repair never moves a joint centre or the hand frame, on every shared training
// file that needed it, and it leaves fewer large jumps than unwrapping alone.
TEST(EulerRepair, KeepsJointCentresOnRealData) {
  REACHCAST_REQUIRE_DATA();
  RecordingOptions raw, unwrap_only;
  raw.unwrap = raw.repair_euler = false;
  unwrap_only.repair_euler = false;
  int repaired_files = 0, switched_files = 0;
  size_t jumps_repaired = 0, jumps_unwrapped = 0;
  for (const char* who : {"human_one", "human_two"}) {
    for (const auto& f : testing::csv_files(testing::tro_training() / who)) {
      const Recording r = read_configuration_csv(f.string());
      jumps_repaired += r.report.remaining_jumps.size();
      jumps_unwrapped +=
          read_configuration_csv(f.string(), unwrap_only).report.remaining_jumps.size();
      if (r.report.repairs() == 0) continue;
      ++repaired_files;
      int switched = 0;
      for (int c : r.report.branch_switched_frames) switched += c;
      switched_files += switched > 0;
      const Recording original = read_configuration_csv(f.string(), raw);
      Matrix points_a, points_b, quat_a, quat_b;
      forward_kinematics_batch(model(), r.positions, &points_a, &quat_a);
      forward_kinematics_batch(model(), original.positions, &points_b, &quat_b);
      EXPECT_LT((points_a - points_b).cwiseAbs().maxCoeff(), 1e-9) << f;
      // Quaternions with w ≥ 0 are unique except at w = 0: compare the rotation
      // via |⟨q1, q2⟩|.
      for (Index k = 0; k < quat_a.cols(); ++k) {
        EXPECT_NEAR(std::abs(quat_a.col(k).dot(quat_b.col(k))), 1.0, 1e-9) << f;
      }
    }
  }
  EXPECT_GT(repaired_files, 0);
  EXPECT_GT(switched_files, 0);
  EXPECT_LT(jumps_repaired, jumps_unwrapped);
}

TEST(PairFolders, TrainingGives73PairsOfEqualLength) {
  REACHCAST_REQUIRE_DATA();
  const auto pairs = pair_folders((testing::tro_training() / "human_one").string(),
                                  (testing::tro_training() / "human_two").string());
  ASSERT_EQ(pairs.size(), 73u);
  EXPECT_EQ(pairs.front().name, "[0235-0413]_human1_");
  for (const auto& p : pairs) {
    EXPECT_EQ(fs::path(p.partner_path).filename().string().substr(0, 11), p.name.substr(0, 11));
  }
  const LoadedPair loaded = load_pair(pairs[3]);
  EXPECT_EQ(loaded.active.num_frames(), loaded.partner.num_frames());
  EXPECT_EQ(loaded.name, pairs[3].name);
}

TEST(PairFolders, BadFoldersNameTheFile) {
  TempDir dir;
  fs::create_directories(dir.path("a"));
  fs::create_directories(dir.path("b"));
  const std::string a = dir.path("a"), b = dir.path("b");
  EXPECT_THAT(error_of([&] { pair_folders(a, b); }),
              AllOf(HasSubstr(a), HasSubstr("no .csv recording")));
  const std::string body = row(0) + "\n" + row(0.01) + "\n";
  dir.file("a/[0001-0003]_human1_.csv", body);
  dir.file("b/[0001-0003]_human2_.csv", body);
  dir.file("a/notes.txt", "not a recording");
  EXPECT_EQ(pair_folders(a, b).size(), 1u);
  const auto unpaired = dir.file("a/[0005-0009]_human1_.csv", body);
  EXPECT_THAT(error_of([&] { pair_folders(a, b); }),
              AllOf(HasSubstr(unpaired), HasSubstr("no partner")));
  const auto orphan = dir.file("b/[0005-0008]_human2_.csv", body);
  fs::remove(unpaired);
  EXPECT_THAT(error_of([&] { pair_folders(a, b); }), HasSubstr(orphan));
  fs::remove(orphan);
  const auto unnamed = dir.file("b/motion.csv", body);
  EXPECT_THAT(error_of([&] { pair_folders(a, b); }),
              AllOf(HasSubstr(unnamed), HasSubstr("prefix")));
  fs::remove(unnamed);
  EXPECT_THAT(error_of([&] { pair_folders(dir.path("nowhere"), b); }),
              HasSubstr(dir.path("nowhere")));
  // Frame counts differ: both files named.
  const auto longer = dir.file("b/[0001-0003]_human2_.csv", body + row(0.01) + "\n");
  const auto pairs = pair_folders(a, b);
  EXPECT_THAT(error_of([&] { load_pair(pairs[0]); }),
              AllOf(HasSubstr(pairs[0].active_path), HasSubstr(longer)));
}

}  // namespace
}  // namespace reachcast
