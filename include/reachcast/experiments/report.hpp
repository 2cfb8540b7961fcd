#pragma once
/// The written outputs of an experiment: the score table, the Markdown report and the plots.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "reachcast/evaluation/statistics.hpp"
#include "reachcast/experiments/experiment.hpp"
#include "reachcast/experiments/figure.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// Header of scores.csv: the required columns, the SPARC columns, then the row status.
inline constexpr const char* kScoresHeader =
    "method,replan,motion,run,dtw_task,dtw_joints,sal_task,sal_joints,sparc_task,sparc_joints,"
    "status";

/// scores.csv: kScoresHeader and one line per row; numbers with 10 decimals, replan yes/no.
std::string scores_csv(const std::vector<ScoreRow>& rows);

/// The metrics of a row, in the order of the report's tables and of scores.csv.
inline constexpr int kNumMetrics = 6;
/// "dtw_task", "dtw_joints", "sal_task", "sal_joints", "sparc_task", "sparc_joints".
const char* metric_key(int metric);
/// Human-readable title of a metric.
const char* metric_title(int metric);
double metric_value(const MotionScores& scores, int metric);

/// Summary of one metric over the rows of a condition; count 0 if there is no row.
Summary condition_summary(const std::vector<ScoreRow>& rows,
                          const std::string& method,
                          bool replan,
                          int metric);

/// Methods whose rows are identical: the same (replan, motion, run) rows with equal values of
/// every metric (NaN equal to NaN), detected from the scores, not from the names. Every method of
/// `methods` that has rows is in exactly one group; groups and their members in method order.
std::vector<std::vector<std::string>> identical_method_groups(
    const std::vector<ScoreRow>& rows, const std::vector<std::string>& methods);

/// Why the methods of a group (size > 1) score identically, from their rows: methods that
/// classify the reach and recognised the same goal class on every row predict from that class
/// only; otherwise the predictions are the same on every motion.
std::string identical_reason(const std::vector<ScoreRow>& rows,
                             const std::vector<std::string>& group);

/// `text` with every absolute path (a '/' followed by a non-space at the start of the text or after
/// a space, '(', '"', '\'', '`' or '=') written relative to the folder `base`, so that a report
/// names its inputs from where it lies and no path of the machine that wrote it.
std::string relative_paths(const std::string& text, const std::string& base);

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
/// μ, σ, min, max; identical methods in one row, with a note saying why), GMM-GMR
/// classification accuracy, the best method per metric and the ioc vs
/// min-jerk comparison, the plots.
std::string report_markdown(const ReportContext& context, const ExperimentResult& result);

/// Mean DTW per condition as a small fixed-width text table (method, DTW task, DTW joints): what
/// the demo prints. Single plans, then re-planning, methods in the rows' order; the methods of one
/// identical_method_groups() group share the first one's line, labelled "(+k identical)", and a
/// line after the table names them ("identical scores: a = b = …").
std::string condition_means_table(const ExperimentResult& result);

/// Box plot with the individual values (strip) of one DTW metric per condition.
std::string dtw_distribution_svg(const std::vector<ScoreRow>& rows,
                                 const std::vector<std::string>& methods,
                                 int metric);

/// The report's figures (figure.hpp: each written as plots/NAME.svg and plots/NAME.csv). Methods
/// of one identical_method_groups() group appear once, labelled with the group's size.
/// Box plot with the individual values of a metric per condition ("dtw_task", ...).
Figure distribution_figure(const std::vector<ScoreRow>& rows,
                           const std::vector<std::string>& methods,
                           int metric);
/// Small multiples of the palm paths of one motion: per condition a top view (x–y) and a side
/// view (along the recorded start → goal direction vs z), the recording in each panel.
Figure palm_paths_figure(const PathPlot& plot, const std::vector<std::vector<std::string>>& groups);
/// Small multiples of the palm speed over time of one motion, recorded against each condition.
Figure speed_profiles_figure(const PathPlot& plot,
                             const std::vector<std::vector<std::string>>& groups);
/// Palm error over normalised time, one panel per condition (mean over the test motions).
Figure palm_error_figure(const std::vector<ErrorCurve>& curves,
                         const std::vector<std::vector<std::string>>& groups);
/// Per test motion, the mean DTW of ioc (each re-planning condition) and of min-jerk as paired
/// dots, one panel per DTW metric; no panel if either method has no row.
Figure ioc_vs_min_jerk_figure(const std::vector<ScoreRow>& rows);
/// The learned weights as columns, one panel per weight set (name, feature → weight).
Figure weights_figure(
    const std::vector<std::pair<std::string, std::map<std::string, double>>>& sets);
/// Top view of one motion: the scene's obstacles (footprints), the partner at its first frame and
/// its palm path, the recorded palm path and the ioc and min-jerk predictions.
Figure scene_top_view_figure(const Scene& scene, const PathPlot& plot);

/// Top view (x–y) and side view (along the horizontal start→goal direction vs z) of the palm
/// paths of one motion: the recording and every condition's run 0.
std::string palm_paths_svg(const PathPlot& plot);

}  // namespace reachcast
