#include "reachcast/evaluation/scores.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "support/data.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

TEST(Summarize, HandComputedSet) {
  // mean 2.5; Σ(x − mean)² = 2.25 + 0.25 + 0.25 + 2.25 = 5; sample σ = √(5/3).
  const Summary s = summarize({3, 1, 4, 2});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.stddev, std::sqrt(5.0 / 3.0));
  EXPECT_EQ(s.min, 1);
  EXPECT_EQ(s.max, 4);
  EXPECT_EQ(s.count, 4);
  const Summary one = summarize({7});
  EXPECT_EQ(one.mean, 7);
  EXPECT_EQ(one.stddev, 0);
  EXPECT_EQ(one.count, 1);
  // Two-pass: a large offset does not cancel the spread.
  EXPECT_NEAR(summarize({1e9 + 1, 1e9 + 2, 1e9 + 3}).stddev, 1.0, 1e-6);
  EXPECT_THROW(summarize({}), InputError);
  EXPECT_THROW(summarize({1, std::nan("")}), InputError);
}

TEST(SalDifference, PositiveWhenPredictionIsSmoother) {
  EXPECT_NEAR(sal_difference_percent(-1.8, -2.0), 10.0, testing::kRoundoff);
  EXPECT_NEAR(sal_difference_percent(-2.2, -2.0), -10.0, testing::kRoundoff);
  EXPECT_THROW(sal_difference_percent(-1.0, 0.0), InputError);
}

// A recording read with the tests' own CSV reader (column 0 = time step, DoFs in their columns),
// with circular DoFs unwrapped so that configurations can be interpolated.
Motion read_motion(const std::filesystem::path& file, const HumanModel& model) {
  const auto rows = testing::read_numbers(file);
  Motion m;
  m.name = file.filename().string();
  m.times.resize(Index(rows.size()));
  m.positions.resize(kNumDof, Index(rows.size()));
  for (size_t f = 0; f < rows.size(); ++f) {
    m.times[Index(f)] = f == 0 ? 0.0 : m.times[Index(f) - 1] + rows[f][0];
    for (int d = 0; d < kNumDof; ++d) {
      double v = rows[f][size_t(dof_csv_columns()[d])];
      if (f > 0 && model.is_circular(d)) {
        const double prev = m.positions(d, Index(f) - 1);
        v = prev + std::remainder(v - prev, 2 * std::numbers::pi);
      }
      m.positions(d, Index(f)) = v;
    }
  }
  return m;
}

// The motion at a uniform step close to 0.01 s over its whole duration, by linear interpolation.
Trajectory resample_motion(const Motion& m) {
  const double duration = m.times[m.times.size() - 1];
  const Index n = std::max<Index>(2, Index(std::lround(duration / 0.01)) + 1);
  Trajectory t;
  t.dt = duration / double(n - 1);
  t.positions.resize(kNumDof, n);
  Index seg = 0;
  for (Index k = 0; k < n; ++k) {
    const double time = std::min(duration, double(k) * t.dt);
    while (seg + 2 < m.times.size() && m.times[seg + 1] <= time) ++seg;
    const double w = (time - m.times[seg]) / (m.times[seg + 1] - m.times[seg]);
    t.positions.col(k) = (1 - w) * m.positions.col(seg) + w * m.positions.col(seg + 1);
  }
  return t;
}

class ScoreRecordings : public ::testing::Test {
 protected:
  void SetUp() override { REACHCAST_REQUIRE_DATA(); }
  static void SetUpTestSuite() {
    REACHCAST_REQUIRE_DATA();
    model_ = new HumanModel(HumanModel::load_default());
    const auto files = testing::csv_files(testing::tro_training() / "human_one");
    ASSERT_GE(files.size(), 2u);
    first_ = new Motion(read_motion(files[0], *model_));
    second_ = new Motion(read_motion(files[1], *model_));
  }
  static void TearDownTestSuite() {
    delete first_;
    delete second_;
    delete model_;
  }
  static HumanModel* model_;
  static Motion *first_, *second_;
};
HumanModel* ScoreRecordings::model_ = nullptr;
Motion* ScoreRecordings::first_ = nullptr;
Motion* ScoreRecordings::second_ = nullptr;

TEST_F(ScoreRecordings, StoredFramesAgainstThemselvesGiveZeroDtw) {
  const MotionSamples s = sample_motion(*model_, *first_);
  EXPECT_EQ(s.num_frames(), first_->num_frames());
  EXPECT_EQ(dtw_joint_centres(s, s), 0.0);
  EXPECT_EQ(dtw_task_space(s, s), 0.0);
}

TEST_F(ScoreRecordings, ResampledSelfScoresFarBetterThanAnotherMotion) {
  const Trajectory self = resample_motion(*first_);
  const Trajectory other = resample_motion(*second_);
  const MotionScores same = score_prediction(*model_, *first_, self);
  const MotionScores different = score_prediction(*model_, *first_, other);
  // Resampling only moves frames along the recorded path by less than one step: DTW stays far
  // below that of another motion (on the 73 training motions the ratio stays under 0.3 %), and the
  // speed spectra barely change (under 1 % on those motions).
  EXPECT_GE(same.dtw_joints, 0.0);
  EXPECT_GE(same.dtw_task, 0.0);
  EXPECT_LT(same.dtw_joints, 0.02 * different.dtw_joints);
  EXPECT_LT(same.dtw_task, 0.02 * different.dtw_task);
  EXPECT_LT(std::abs(same.sal_joints), 2.0);
  EXPECT_LT(std::abs(same.sal_task), 2.0);
  EXPECT_TRUE(std::isfinite(different.sal_joints));
  EXPECT_TRUE(std::isfinite(different.sal_task));
  // SPARC of the same speed profiles: the resampled self is as smooth, another motion is not.
  EXPECT_LT(std::abs(same.sparc_joints), 2.0);
  EXPECT_LT(std::abs(same.sparc_task), 2.0);
  EXPECT_TRUE(std::isfinite(different.sparc_joints));
  EXPECT_TRUE(std::isfinite(different.sparc_task));
  EXPECT_GT(std::abs(different.sparc_task), std::abs(same.sparc_task));
}

TEST_F(ScoreRecordings, RejectsTooShortMotions) {
  Trajectory one;
  one.positions = first_->positions.leftCols(1);
  EXPECT_THROW(score_prediction(*model_, *first_, one), InputError);
}

}  // namespace
}  // namespace reachcast
