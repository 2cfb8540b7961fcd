// The report's pieces on synthetic rows: identical methods collapse into one row with the reason,
// paths are written relative to the output folder, the SPARC tables, scores.csv's columns, and the
// figures (small multiples, their CSV, geometric properties of what they draw).
#include "reachcast/experiments/report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reachcast/experiments/figure.hpp"

namespace reachcast {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

ScoreRow row(const std::string& method, const std::string& motion, double base, int recognised) {
  ScoreRow r;
  r.method = method;
  r.motion = motion;
  r.status = "ok";
  r.recognised = recognised;
  r.scores = {base, base + 1, base + 2, base + 3, base + 4, base + 5};
  return r;
}

/// Two classifying variants with the same scores, a third that differs on one metric of one
/// motion, and a method without a class that equals nothing else.
std::vector<ScoreRow> rows_with_twins() {
  std::vector<ScoreRow> rows;
  for (const char* m : {"gmm-a", "gmm-b", "gmm-c"}) {
    rows.push_back(row(m, "m1", 10, 2));
    rows.push_back(row(m, "m2", 20, 3));
  }
  rows[5].scores.sparc_joints += 1e-9;  // gmm-c, m2: one metric differs
  rows.push_back(row("min-jerk", "m1", 30, -1));
  rows.push_back(row("min-jerk", "m2", 40, -1));
  return rows;
}

const std::vector<std::string> kMethods = {"min-jerk", "gmm-a", "gmm-b", "gmm-c"};

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line);
  return out;
}

TEST(Report, IdenticalMethodsAreFoundFromTheScores) {
  const auto groups = identical_method_groups(rows_with_twins(), kMethods);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0], std::vector<std::string>{"min-jerk"});
  EXPECT_EQ(groups[1], (std::vector<std::string>{"gmm-a", "gmm-b"}));
  EXPECT_EQ(groups[2], std::vector<std::string>{"gmm-c"});

  // A missing row, or NaN against a number, separates; NaN against NaN does not.
  std::vector<ScoreRow> rows = rows_with_twins();
  rows.erase(rows.begin() + 3);  // gmm-b, m2
  EXPECT_EQ(identical_method_groups(rows, kMethods).size(), 4u);
  rows = rows_with_twins();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  rows[0].scores.sal_task = rows[2].scores.sal_task = nan;
  EXPECT_EQ(identical_method_groups(rows, kMethods).size(), 3u);
  rows[2].scores.sal_task = 0.0;
  EXPECT_EQ(identical_method_groups(rows, kMethods).size(), 4u);
}

TEST(Report, IdenticalVariantsCollapseIntoOneRowWithTheReason) {
  ExperimentResult result;
  result.rows = rows_with_twins();
  ReportContext context;
  context.protocol = "generalization";
  context.methods = kMethods;
  const std::string md = report_markdown(context, result);
  int collapsed = 0, alone = 0;
  for (const auto& l : lines(md)) {
    collapsed += l.rfind("| gmm-a, gmm-b (identical, note 1) |", 0) == 0;
    alone += l.rfind("| gmm-b |", 0) == 0 || l.rfind("| gmm-a |", 0) == 0;
  }
  EXPECT_EQ(collapsed, kNumMetrics);  // one row per metric table
  EXPECT_EQ(alone, 0);
  EXPECT_THAT(md, HasSubstr("| gmm-c |"));
  EXPECT_THAT(md, HasSubstr("recognised the same goal class"));
  EXPECT_THAT(md, HasSubstr("scores.csv keeps every method's rows"));

  // Classes that differ between the twins: the generic reason.
  result.rows[2].recognised = 5;
  EXPECT_THAT(report_markdown(context, result), Not(HasSubstr("recognised the same goal class")));
  EXPECT_THAT(report_markdown(context, result), HasSubstr("score identically on every"));
  // scores.csv keeps every row.
  EXPECT_EQ(lines(scores_csv(result.rows)).size(), result.rows.size() + 1);
}

// The demo's terminal table: one line per distinct condition, twins labelled, means as computed.
TEST(Report, MeansTableShowsIdenticalVariantsOnce) {
  ExperimentResult result;
  result.rows = rows_with_twins();
  const auto table = lines(condition_means_table(result));
  ASSERT_EQ(table.size(), 5u);  // header, gmm-a + gmm-b, gmm-c, min-jerk, the names of the twins
  EXPECT_THAT(table[1], HasSubstr("gmm-a (+1 identical)"));
  EXPECT_EQ(table[4], "identical scores: gmm-a = gmm-b");
  EXPECT_THAT(table[2], HasSubstr("gmm-c "));
  EXPECT_THAT(table[3], HasSubstr("min-jerk "));
  EXPECT_THAT(table[3], HasSubstr("35.00"));  // mean task DTW of 30 and 40
  EXPECT_THAT(table[3], HasSubstr("36.00"));  // and of the joint DTW, 31 and 41
  for (const auto& l : table) EXPECT_THAT(l, Not(HasSubstr("re-planning")));
  result.rows.push_back(row("ioc", "m1", 1, -1));
  result.rows.back().replan = true;
  EXPECT_THAT(condition_means_table(result), HasSubstr("ioc (re-planning)"));
}

TEST(Report, EveryMetricHasATableIncludingSparc) {
  ExperimentResult result;
  result.rows = rows_with_twins();
  ReportContext context;
  context.methods = kMethods;
  const std::string md = report_markdown(context, result);
  for (int metric = 0; metric < kNumMetrics; ++metric) {
    EXPECT_THAT(md, HasSubstr(std::string("### ") + metric_title(metric) + "\n\n| Method |"));
  }
  EXPECT_THAT(md, HasSubstr("### SPARC difference, task space (%)"));
  EXPECT_THAT(md, HasSubstr("### SPARC difference, joint centres (%)"));
}

TEST(Report, ScoresCsvHasTheSparcColumnsBeforeTheStatus) {
  const std::string csv = scores_csv(rows_with_twins());
  const auto l = lines(csv);
  EXPECT_EQ(l[0], kScoresHeader);
  EXPECT_EQ(l[0].rfind("method,replan,motion,run,dtw_task,dtw_joints,", 0), 0u);
  EXPECT_THAT(l[0], HasSubstr(",sparc_task,sparc_joints,status"));
  const size_t columns = size_t(std::count(l[0].begin(), l[0].end(), ',')) + 1;
  for (size_t i = 1; i < l.size(); ++i) {
    EXPECT_EQ(size_t(std::count(l[i].begin(), l[i].end(), ',')) + 1, columns) << l[i];
  }
  // The first row's SPARC values (base + 4, base + 5) in the SPARC columns.
  EXPECT_THAT(l[1], HasSubstr(",14.0000000000,15.0000000000,ok"));
}

TEST(Report, PathsBecomeRelativeToTheOutputFolder) {
  EXPECT_EQ(relative_paths("training: /data/x/train (3 pairs)", "/data/x/out"),
            "training: ../train (3 pairs)");
  EXPECT_EQ(relative_paths("scene: /data/x/out/s.json.", "/data/x/out"), "scene: s.json.");
  EXPECT_EQ(relative_paths("weights read from /w.json -> weights.json", "/a/b"),
            "weights read from ../../w.json -> weights.json");
  EXPECT_EQ(relative_paths("[x](/a/b/c.svg) and `/a/d`", "/a/b"), "[x](c.svg) and `../d`");
  // Not paths: fractions, relative paths, a lone slash.
  EXPECT_EQ(relative_paths("shard 1/2, plots/a.svg, x / y, μ/σ", "/a"),
            "shard 1/2, plots/a.svg, x / y, μ/σ");
  const std::regex absolute(R"((^|[\s(="'`])/[^\s/])");
  EXPECT_FALSE(std::regex_search(
      relative_paths("a /tmp/q.csv: and (/usr/x) =/y \"/z\"", "/home/u/out"), absolute));
}

TEST(Report, FigureCsvHoldsEveryPointWithItsPanelAndCategory) {
  Figure f;
  f.name = "test";
  f.title = "a, title";
  FigurePanel p;
  p.title = "DTW, task";
  p.categories = {"c0", "c1"};
  FigureSeries s;
  s.name = "values";
  s.style = "box";
  s.x = {0, 0, 1};
  s.y = {1.5, 2.5, 3.5};
  p.series.push_back(s);
  f.panels = {p, p};
  const auto l = lines(figure_csv(f));
  ASSERT_EQ(l.size(), 5u + 6u);
  EXPECT_EQ(l[0], "# title=a, title");
  EXPECT_EQ(l[2], "# panel=300,220");
  EXPECT_EQ(l[3], "# share_y=no");
  EXPECT_EQ(l[4],
            "panel,panel_title,x_title,y_title,equal_axes,series,series_id,style,colour,x,y,label");
  EXPECT_EQ(l[5], "0,\"DTW, task\",,,no,values,0,box,black,0,1.5,c0");
  EXPECT_EQ(l[10], "1,\"DTW, task\",,,no,values,0,box,black,1,3.5,c1");
  const std::string svg = figure_svg(f);
  EXPECT_THAT(svg, HasSubstr("</svg>"));
  EXPECT_THAT(svg, HasSubstr(">c1</text>"));
}

TEST(Report, SharedYGivesEveryPanelTheSameAxis) {
  Figure f;
  for (double top : {1.0, 10.0}) {
    FigurePanel p;
    FigureSeries s;
    s.x = {0.0, 1.0};
    s.y = {0.0, top};
    p.series.push_back(s);
    f.panels.push_back(p);
  }
  auto count = [](const std::string& text, const std::string& what) {
    int n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) n++;
    return n;
  };
  EXPECT_EQ(count(figure_svg(f), ">10</text>"), 1);  // only the second panel reaches 10
  f.share_y = true;
  EXPECT_EQ(count(figure_svg(f), ">10</text>"), 2);
  EXPECT_THAT(figure_csv(f), HasSubstr("# share_y=yes\n"));
}

PathPlot three_conditions() {
  PathPlot plot;
  plot.motion = "m1";
  const int frames = 11;
  plot.recorded = Matrix::Zero(3, frames);
  plot.recorded_times = Vector::LinSpaced(frames, 0.0, 1.0);
  for (int i = 0; i < frames; ++i) plot.recorded(0, i) = 0.5 * plot.recorded_times[i];  // 0.5 m/s
  for (const char* m : {"gmm-a", "gmm-b", "min-jerk"}) {
    plot.conditions.push_back(condition_name(m, false));
    plot.methods.push_back(m);
    plot.predicted.push_back(plot.recorded);
    plot.predicted_dt.push_back(0.1);
  }
  return plot;
}

TEST(Report, SmallMultiplesShowEachDistinctConditionOnce) {
  const std::vector<std::vector<std::string>> groups = {{"gmm-a", "gmm-b"}, {"min-jerk"}};
  const Figure paths = palm_paths_figure(three_conditions(), groups);
  ASSERT_EQ(paths.panels.size(), 4u);  // top and side view of gmm-a (for both) and min-jerk
  EXPECT_THAT(paths.panels[0].title, HasSubstr("gmm-a-noreplan (×2 identical)"));
  EXPECT_EQ(paths.panels[2].title, "min-jerk-noreplan");
  for (const auto& panel : paths.panels) {
    EXPECT_TRUE(panel.equal_axes);
    ASSERT_EQ(panel.series.size(), 2u);  // the recording and one prediction
  }
  const Figure speed = speed_profiles_figure(three_conditions(), groups);
  ASSERT_EQ(speed.panels.size(), 2u);
  // A straight path at constant speed: every speed value is that speed.
  for (const auto& panel : speed.panels) {
    for (const auto& s : panel.series) {
      ASSERT_EQ(s.y.size(), 11u);
      for (double v : s.y) EXPECT_NEAR(v, 0.5, 1e-12);
    }
  }
}

TEST(Report, PalmErrorHasOnePanelPerDistinctCondition) {
  std::vector<ErrorCurve> curves(3);
  const char* methods[] = {"gmm-a", "gmm-b", "ioc"};
  for (int c = 0; c < 3; ++c) {
    curves[size_t(c)].method = methods[c];
    curves[size_t(c)].tau = {0.0, 0.5, 1.0};
    curves[size_t(c)].mean = {0.0, 0.1, 0.0};
    curves[size_t(c)].motions = 2;
  }
  const Figure f = palm_error_figure(curves, {{"gmm-a", "gmm-b"}, {"ioc"}});
  ASSERT_EQ(f.panels.size(), 2u);
  EXPECT_TRUE(f.share_y);
  EXPECT_EQ(f.panels[1].title, "ioc-noreplan");
}

TEST(Report, IocAgainstMinJerkPairsEveryMotion) {
  std::vector<ScoreRow> rows = {row("min-jerk", "m1", 10, -1), row("min-jerk", "m2", 20, -1),
                                row("ioc", "m1", 5, -1), row("ioc", "m2", 25, -1)};
  const Figure f = ioc_vs_min_jerk_figure(rows);
  ASSERT_EQ(f.panels.size(), 2u);  // DTW task, DTW joints
  const FigurePanel& task = f.panels[0];
  EXPECT_EQ(task.categories, (std::vector<std::string>{"m1", "m2"}));
  ASSERT_EQ(task.series[0].style, "segments");
  // Each segment joins min-jerk and ioc of one motion, at the motion's position.
  EXPECT_EQ(task.series[0].x, (std::vector<double>{0, 0, 1, 1}));
  EXPECT_EQ(task.series[0].y, (std::vector<double>{10, 5, 20, 25}));
  EXPECT_TRUE(ioc_vs_min_jerk_figure({rows[0], rows[1]}).panels.empty());
}

TEST(Report, WeightsAreColumnsPerFeatureAndSet) {
  const Figure f =
      weights_figure({{"single plan", {{"a", 1.0}, {"b", 2.0}}}, {"re-planning", {{"b", 3.0}}}});
  ASSERT_EQ(f.panels.size(), 1u);
  EXPECT_EQ(f.panels[0].categories, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(f.panels[0].series.size(), 2u);
  EXPECT_EQ(f.panels[0].series[1].x, std::vector<double>{1});
  EXPECT_EQ(f.panels[0].series[1].y, std::vector<double>{3.0});
  EXPECT_TRUE(weights_figure({}).panels.empty());
}

TEST(Report, TopViewDrawsTheBoxFootprintsAndThePartner) {
  Obstacle box;
  box.name = "table_top";
  box.size = Vector3(1.2, 0.5, 0.02);
  box.position = Vector3(1.0, 2.0, 0.7);
  const double yaw = 0.6;
  box.rotation = Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix();
  Obstacle ball;
  ball.name = "box_1";
  ball.shape = ShapeType::sphere;
  ball.radius = 0.1;
  const Scene scene({box, ball});
  PathPlot plot = three_conditions();
  plot.partner_points = Matrix::Zero(3 * kNumPoints, 4);
  const Figure f = scene_top_view_figure(scene, plot);
  ASSERT_EQ(f.panels.size(), 1u);
  const auto& series = f.panels[0].series;
  ASSERT_GE(series.size(), 5u);
  // The table's footprint: a rectangle of its size (shoelace area), around its centre.
  const FigureSeries& table = series[0];
  EXPECT_EQ(table.name, "table");
  ASSERT_EQ(table.x.size(), 4u);
  double area = 0.0, cx = 0.0, cy = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    area += table.x[i] * table.y[(i + 1) % 4] - table.x[(i + 1) % 4] * table.y[i];
    cx += table.x[i] / 4;
    cy += table.y[i] / 4;
  }
  EXPECT_NEAR(std::abs(area) / 2, 1.2 * 0.5, 1e-12);
  EXPECT_NEAR(cx, 1.0, 1e-12);
  EXPECT_NEAR(cy, 2.0, 1e-12);
  // The sphere's footprint: its circle (every vertex at the radius).
  EXPECT_EQ(series[1].name, "boxes");
  for (size_t i = 0; i < series[1].x.size(); ++i) {
    EXPECT_NEAR(std::hypot(series[1].x[i], series[1].y[i]), 0.1, 1e-12);
  }
  bool partner = false, recorded = false;
  for (const auto& s : series) {
    partner |= s.name == "partner, first frame" && s.x.size() == size_t(kNumPoints);
    recorded |= s.name == "recorded palm path";
  }
  EXPECT_TRUE(partner);
  EXPECT_TRUE(recorded);
  EXPECT_THAT(figure_svg(f), HasSubstr("<polygon"));
}

}  // namespace
}  // namespace reachcast
