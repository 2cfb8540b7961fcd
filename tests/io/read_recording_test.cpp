#include "reachcast/io/read_recording.hpp"

#include <filesystem>
#include <fstream>
#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "support/data.hpp"
#include "support/errors.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

using testing::error_of;

std::string write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "reachcast_io_read_recording_test";
  fs::create_directories(dir);
  const std::string p = (dir / name).string();
  std::ofstream(p) << text;
  return p;
}

// A 50-column file reads exactly as the configuration reader reads it.
TEST(ReadRecording, ConfigurationFileReadsAsTheConfigurationReader) {
  REACHCAST_REQUIRE_DATA();
  const auto file = testing::tro_training() / "human_one" / "[0235-0413]_human1_.csv";
  const Recording a = read_recording(file.string());
  const Recording b = read_configuration_csv(file.string());
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.time, b.time);
  EXPECT_FALSE(a.report.fit.fitted);
  EXPECT_EQ(a.report.summary(), b.report.summary());
}

// A 12-column file is fitted as fit_configurations does, at the options' rate, with its residual.
TEST(ReadRecording, JointCentreFileIsFittedWithItsResidual) {
  REACHCAST_REQUIRE_DATA();
  const auto file = testing::shared_data() / "uola" / "traj_1.csv";
  const auto rows = testing::read_numbers(file);
  RecordingOptions options;
  options.joint_centre_rate = 120;
  const Recording r = read_recording(file.string(), options);
  ASSERT_EQ(r.num_frames(), Index(rows.size()));
  EXPECT_DOUBLE_EQ(r.duration(), double(rows.size() - 1) / 120);
  EXPECT_TRUE(r.report.fit.fitted);
  EXPECT_LE(r.report.fit.wrist_rms, r.report.fit.wrist_max);

  const HumanModel model = HumanModel::load_default();
  const Recording direct =
      fit_configurations(read_joint_centre_csv(file.string(), 120), model, FitOptions{});
  EXPECT_EQ(r.positions, direct.positions);
  EXPECT_EQ(r.report.fit.elbow_rms, direct.report.fit.elbow_rms);
  EXPECT_EQ(read_recording(file.string()).duration(), double(rows.size() - 1) / 100);
}

TEST(ReadRecording, FormatIsTheFirstDataLineAndOtherCountsAreRefused) {
  const std::string centres =
      "\n  \r\n1,2,3,4,5,6,7.1,8,9,7.2,8.1,9\n1,2,3,4,5,6,7.1,8,9,7.2,8.1,9\n";
  EXPECT_TRUE(parse_recording(centres, "c.csv").report.fit.fitted);

  std::string p = write("seven.csv", "\n1,2,3,4,5,6,7\n1,2,3,4,5,6,7\n");
  EXPECT_THAT(
      error_of([&] { read_recording(p); }),
      AllOf(HasSubstr(p + ":2: found 7 fields"), HasSubstr("expected 50"), HasSubstr("or 12")));
  // A file that starts as one format keeps to it: the format's reader names the bad row.
  p = write("mixed.csv", "1,2,3,4,5,6,7.1,8,9,7.2,8.1,9\n1,2,3\n");
  EXPECT_THAT(error_of([&] { read_recording(p); }),
              AllOf(HasSubstr(p + ":2:"), HasSubstr("found 3 fields, expected 12")));
  p = write("empty.csv", "\n\n");
  EXPECT_THAT(error_of([&] { read_recording(p); }), HasSubstr("empty file"));
  EXPECT_THAT(error_of([] { read_recording("/nonexistent/r.csv"); }),
              HasSubstr("/nonexistent/r.csv"));

  RecordingOptions options;
  options.joint_centre_rate = 0;
  EXPECT_THROW(parse_recording(centres, "c.csv", options), OptionError);
}

}  // namespace
}  // namespace reachcast
