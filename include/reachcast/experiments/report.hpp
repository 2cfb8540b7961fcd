#pragma once
/// The written outputs of an experiment: the score table, the Markdown report and the plots.

#include <string>
#include <vector>

#include "reachcast/evaluation/statistics.hpp"
#include "reachcast/experiments/experiment.hpp"

namespace reachcast {

/// Header of scores.csv: the required columns, then the row status.
inline constexpr const char* kScoresHeader =
    "method,replan,motion,run,dtw_task,dtw_joints,sal_task,sal_joints,status";

/// scores.csv: kScoresHeader and one line per row; numbers with 10 decimals, replan yes/no.
std::string scores_csv(const std::vector<ScoreRow>& rows);

/// The four metrics of a row, in the order of the report's tables.
inline constexpr int kNumMetrics = 4;
/// "dtw_task", "dtw_joints", "sal_task", "sal_joints".
const char* metric_key(int metric);
/// Human-readable title of a metric.
const char* metric_title(int metric);
double metric_value(const MotionScores& scores, int metric);

/// Summary of one metric over the rows of a condition; count 0 if there is no row.
Summary condition_summary(const std::vector<ScoreRow>& rows,
                          const std::string& method,
                          bool replan,
                          int metric);

/// What the report states besides the result (options and inputs).
struct ReportContext {
  std::string protocol;
  std::vector<std::string> option_lines;  ///< "name: value"
  std::vector<std::string> data_lines;    ///< folders and counts
  std::vector<std::string> notes;
  std::vector<std::string> methods;  ///< method order of the tables
  std::vector<std::string> plots;    ///< SVG file names relative to the report
};

/// report.md: context, one table per metric (rows = methods, column groups replan no / yes with
/// μ, σ, min, max), GMM-GMR classification accuracy, the best method per metric and the ioc vs
/// min-jerk comparison, the plots.
std::string report_markdown(const ReportContext& context, const ExperimentResult& result);

/// Mean DTW per condition as a small fixed-width text table (method, DTW task, DTW joints), in
/// the rows' order: what the demo prints.
std::string condition_means_table(const ExperimentResult& result);

/// Box plot with the individual values (strip) of one DTW metric per condition.
std::string dtw_distribution_svg(const std::vector<ScoreRow>& rows,
                                 const std::vector<std::string>& methods,
                                 int metric);

/// Top view (x–y) and side view (along the horizontal start→goal direction vs z) of the palm
/// paths of one motion: the recording and every condition's run 0.
std::string palm_paths_svg(const PathPlot& plot);

}  // namespace reachcast
