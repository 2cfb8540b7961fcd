#include "reachcast/experiments/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string_view>
#include <tuple>

#include "reachcast/experiments/svg.hpp"

namespace reachcast {
namespace {

std::string fixed(double x, int decimals) {
  if (!std::isfinite(x)) return "nan";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  return buffer;
}

/// Conditions (method, replan) that have rows, in method order, replan no before yes.
std::vector<std::pair<std::string, bool>> conditions(const std::vector<ScoreRow>& rows,
                                                     const std::vector<std::string>& methods) {
  std::set<std::pair<std::string, bool>> present;
  for (const auto& r : rows) present.insert({r.method, r.replan});
  std::vector<std::pair<std::string, bool>> out;
  for (const auto& m : methods) {
    for (bool replan : {false, true}) {
      if (present.count({m, replan})) out.push_back({m, replan});
    }
  }
  return out;
}

std::vector<double> values(const std::vector<ScoreRow>& rows,
                           const std::string& method,
                           bool replan,
                           int metric) {
  std::vector<double> v;
  for (const auto& r : rows) {
    if (r.method != method || r.replan != replan) continue;
    const double x = metric_value(r.scores, metric);
    if (std::isfinite(x)) v.push_back(x);
  }
  return v;
}

std::string summary_cells(const Summary& s) {
  if (s.count == 0) return " — | — | — | — |";
  return " " + fixed(s.mean, 2) + " | " + fixed(s.stddev, 2) + " | " + fixed(s.min, 2) + " | " +
         fixed(s.max, 2) + " |";
}

std::string replan_word(bool replan) { return replan ? "yes" : "no"; }

/// Mean of a metric per motion for one condition.
std::map<std::string, double> per_motion_means(const std::vector<ScoreRow>& rows,
                                               const std::string& method,
                                               bool replan,
                                               int metric) {
  std::map<std::string, std::pair<double, int>> acc;
  for (const auto& r : rows) {
    if (r.method != method || r.replan != replan) continue;
    const double x = metric_value(r.scores, metric);
    if (!std::isfinite(x)) continue;
    acc[r.motion].first += x;
    acc[r.motion].second++;
  }
  std::map<std::string, double> out;
  for (const auto& [m, a] : acc) out[m] = a.first / a.second;
  return out;
}

}  // namespace

const char* metric_key(int metric) {
  static constexpr const char* kKeys[kNumMetrics] = {"dtw_task",   "dtw_joints", "sal_task",
                                                     "sal_joints", "sparc_task", "sparc_joints"};
  return kKeys[metric];
}

const char* metric_title(int metric) {
  static constexpr const char* kTitles[kNumMetrics] = {
      "DTW, task space (palm frame)",
      "DTW, joint centres",
      "Spectral arc length difference, task space (%)",
      "Spectral arc length difference, joint centres (%)",
      "SPARC difference, task space (%)",
      "SPARC difference, joint centres (%)"};
  return kTitles[metric];
}

double metric_value(const MotionScores& scores, int metric) {
  switch (metric) {
    case 0:
      return scores.dtw_task;
    case 1:
      return scores.dtw_joints;
    case 2:
      return scores.sal_task;
    case 3:
      return scores.sal_joints;
    case 4:
      return scores.sparc_task;
    default:
      return scores.sparc_joints;
  }
}

std::vector<std::vector<std::string>> identical_method_groups(
    const std::vector<ScoreRow>& rows, const std::vector<std::string>& methods) {
  // Per method: its rows keyed by (replan, motion, run), with their metric values.
  using Key = std::tuple<bool, std::string, int>;
  std::map<std::string, std::map<Key, const MotionScores*>> by_method;
  for (const auto& r : rows) by_method[r.method][{r.replan, r.motion, r.run}] = &r.scores;
  auto same = [](const std::map<Key, const MotionScores*>& a,
                 const std::map<Key, const MotionScores*>& b) {
    if (a.size() != b.size()) return false;
    for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j) {
      if (i->first != j->first) return false;
      for (int m = 0; m < kNumMetrics; ++m) {
        const double x = metric_value(*i->second, m), y = metric_value(*j->second, m);
        if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
      }
    }
    return true;
  };
  std::vector<std::vector<std::string>> groups;
  for (const auto& m : methods) {
    const auto it = by_method.find(m);
    if (it == by_method.end()) continue;
    bool placed = false;
    for (auto& g : groups) {
      if (same(by_method.at(g.front()), it->second)) {
        if (std::find(g.begin(), g.end(), m) == g.end()) g.push_back(m);
        placed = true;
        break;
      }
    }
    if (!placed) groups.push_back({m});
  }
  return groups;
}

std::string identical_reason(const std::vector<ScoreRow>& rows,
                             const std::vector<std::string>& group) {
  // The class each method recognised on each (replan, motion, run).
  std::map<std::tuple<bool, std::string, int>, std::set<int>> classes;
  bool all_classify = true;
  for (const auto& r : rows) {
    if (std::find(group.begin(), group.end(), r.method) == group.end()) continue;
    all_classify &= r.recognised >= 0;
    classes[{r.replan, r.motion, r.run}].insert(r.recognised);
  }
  bool same_class = all_classify && !classes.empty();
  for (const auto& [key, found] : classes) same_class &= found.size() == 1;
  std::string why;
  if (same_class) {
    why =
        "they classify the reach and recognised the same goal class on every test motion (see "
        "the classification table), and their prediction depends on the observation only "
        "through that class: the class's mean motion, started at the recorded start";
  } else {
    why = "their predictions score identically on every test motion, run and metric";
  }
  bool one_run = true;
  for (const auto& [key, found] : classes) one_run &= std::get<2>(key) == 0;
  if (one_run) why += "; they are deterministic (one run, no seed, no re-planning rows)";
  return why + ". scores.csv keeps every method's rows.";
}

std::string relative_paths(const std::string& text, const std::string& base) {
  namespace fs = std::filesystem;
  const fs::path from = fs::absolute(fs::path(base)).lexically_normal();
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    const bool starts =
        text[i] == '/' && i + 1 < text.size() && text[i + 1] != ' ' && text[i + 1] != '/' &&
        (i == 0 || std::string_view(" \t\n(\"'`=").find(text[i - 1]) != std::string_view::npos);
    if (!starts) {
      out += text[i++];
      continue;
    }
    size_t end = i;
    while (end < text.size() &&
           std::string_view(" \t\n)\"'`,;|").find(text[end]) == std::string_view::npos) {
      ++end;
    }
    // Trailing punctuation of the sentence is not part of the path.
    while (end > i + 1 && (text[end - 1] == ':' || text[end - 1] == '.')) --end;
    const fs::path absolute = fs::path(text.substr(i, end - i)).lexically_normal();
    fs::path relative = absolute.lexically_relative(from);
    if (relative.empty()) relative = absolute.relative_path();
    out += relative.string();
    i = end;
  }
  return out;
}

std::string scores_csv(const std::vector<ScoreRow>& rows) {
  std::string out = std::string(kScoresHeader) + "\n";
  for (const auto& r : rows) {
    std::string status = r.status;
    if (status.find_first_of(",\"\n") != std::string::npos) {
      std::string quoted = "\"";
      for (char c : status) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
      status = quoted + "\"";
    }
    out += r.method + "," + replan_word(r.replan) + "," + r.motion + "," + std::to_string(r.run);
    for (int m = 0; m < kNumMetrics; ++m) out += "," + fixed(metric_value(r.scores, m), 10);
    out += "," + status + "\n";
  }
  return out;
}

Summary condition_summary(const std::vector<ScoreRow>& rows,
                          const std::string& method,
                          bool replan,
                          int metric) {
  const std::vector<double> v = values(rows, method, replan, metric);
  if (v.empty()) return Summary{};
  return summarize(v);
}

std::string report_markdown(const ReportContext& context, const ExperimentResult& result) {
  std::string md = "# reachcast experiment: " + context.protocol + "\n\n";
  auto bullets = [&](const std::vector<std::string>& lines) {
    for (const auto& l : lines) md += "- " + l + "\n";
    md += "\n";
  };
  md += "## Options\n\n";
  bullets(context.option_lines);
  md += "## Data\n\n";
  bullets(context.data_lines);
  if (!context.notes.empty()) {
    md += "## Selection\n\n";
    bullets(context.notes);
  }
  if (!result.warnings.empty()) {
    md += "## Warnings\n\n";
    bullets(result.warnings);
  }
  if (!result.learning.empty()) {
    md += "## Learned weights\n\n";
    bullets(result.learning);
  }

  md +=
      "## Results\n\n"
      "Statistics over test motions × runs (sample σ). DTW: unnormalised totals, recording on "
      "its stored frames, prediction at about 0.01 s over the recorded duration. Spectral arc "
      "length (2012, 20 Hz): 100·(SAL_pred − SAL_rec)/|SAL_rec|, positive = prediction "
      "smoother. SPARC (2015, adaptive cut-off up to 10 Hz) of the same speed profiles, the same "
      "relative difference. Deterministic methods (min-jerk, nearest-neighbour, gmm-gmr-*) have "
      "one row per motion (run 0) and no re-planning.\n\n";
  const auto groups = identical_method_groups(result.rows, context.methods);
  std::vector<std::string> group_labels;
  int notes = 0;
  std::string note_lines;
  for (const auto& g : groups) {
    std::string label;
    for (const auto& m : g) label += (label.empty() ? "" : ", ") + m;
    if (g.size() > 1) {
      ++notes;
      label += " (identical, note " + std::to_string(notes) + ")";
      note_lines += std::to_string(notes) + ". " + std::to_string(g.size()) +
                    " methods with identical scores (" + label.substr(0, label.find(" (")) +
                    "): " + identical_reason(result.rows, g) + "\n";
    }
    group_labels.push_back(label);
  }
  if (notes > 0) md += "Identical variants, one row each in the tables:\n\n" + note_lines + "\n";
  for (int metric = 0; metric < kNumMetrics; ++metric) {
    md += "### " + std::string(metric_title(metric)) + "\n\n";
    md += "| Method | no: μ | σ | min | max | yes: μ | σ | min | max |\n";
    md += "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (size_t g = 0; g < groups.size(); ++g) {
      const std::string& m = groups[g].front();
      const Summary no = condition_summary(result.rows, m, false, metric);
      const Summary yes = condition_summary(result.rows, m, true, metric);
      if (no.count == 0 && yes.count == 0) continue;
      md += "| " + group_labels[g] + " |" + summary_cells(no) + summary_cells(yes) + "\n";
    }
    md += "\n(column groups: re-planning no / yes)\n\n";
  }

  if (!result.accuracy.empty()) {
    md +=
        "### GMM-GMR early classification (goal classes: nearest scene box of the final palm)\n\n";
    std::map<double, std::map<bool, const ClassificationAccuracy*>> by_prefix;
    for (const auto& a : result.accuracy) {
      by_prefix[a.prefix][a.method.rfind("gmm-gmr-joint-", 0) == 0] = &a;
    }
    md += "| prefix | active person | both persons (joint) |\n|---:|---:|---:|\n";
    for (const auto& [prefix, variants] : by_prefix) {
      md += "| " + fixed(100 * prefix, 0) + " % |";
      for (bool joint : {false, true}) {
        const auto it = variants.find(joint);
        if (it == variants.end()) {
          md += " — |";
        } else {
          const auto& a = *it->second;
          md += " " + std::to_string(a.correct) + "/" + std::to_string(a.total) + " (" +
                fixed(100.0 * a.correct / std::max(1, a.total), 1) + " %) |";
        }
      }
      md += "\n";
    }
    md += "\n";
  }

  md += "### Summary\n\n";
  std::vector<std::string> representatives;
  for (const auto& g : groups) representatives.push_back(g.front());
  const auto conds = conditions(result.rows, representatives);
  auto group_of = [&](const std::string& m) {
    for (size_t g = 0; g < groups.size(); ++g) {
      if (groups[g].front() == m) return group_labels[g];
    }
    return m;
  };
  for (int metric = 0; metric < kNumMetrics; ++metric) {
    const bool dtw = metric < 2;
    std::string best;
    double best_value = 0.0;
    for (const auto& [m, replan] : conds) {
      const Summary s = condition_summary(result.rows, m, replan, metric);
      if (s.count == 0) continue;
      const double key = dtw ? s.mean : std::abs(s.mean);
      if (best.empty() || key < best_value) {
        best = group_of(m) + " (re-planning " + replan_word(replan) + "), μ = " + fixed(s.mean, 2);
        best_value = key;
      }
    }
    if (!best.empty()) {
      md += "- " + std::string(metric_title(metric)) + ": best " + best +
            (dtw ? " (lowest mean)" : " (mean closest to 0)") + "\n";
    }
  }
  const bool have_min_jerk = !values(result.rows, "min-jerk", false, 0).empty();
  bool ioc_lost = false, compared = false;
  for (bool replan : {false, true}) {
    if (!have_min_jerk || values(result.rows, "ioc", replan, 0).empty()) continue;
    for (int metric = 0; metric < 2; ++metric) {
      const Summary ioc = condition_summary(result.rows, "ioc", replan, metric);
      const Summary mj = condition_summary(result.rows, "min-jerk", false, metric);
      const auto ioc_motions = per_motion_means(result.rows, "ioc", replan, metric);
      const auto mj_motions = per_motion_means(result.rows, "min-jerk", false, metric);
      int wins = 0, paired = 0;
      for (const auto& [motion, x] : ioc_motions) {
        const auto it = mj_motions.find(motion);
        if (it == mj_motions.end()) continue;
        paired++;
        wins += x < it->second;
      }
      const bool beats = ioc.mean < mj.mean;
      ioc_lost |= !beats;
      compared = true;
      md += "- ioc (re-planning " + replan_word(replan) + ") vs min-jerk, " + metric_title(metric) +
            ": μ " + fixed(ioc.mean, 2) + " vs " + fixed(mj.mean, 2) + " → ioc " +
            (beats ? "beats" : "does not beat") + " min-jerk (ioc lower on " +
            std::to_string(wins) + " of " + std::to_string(paired) + " motions)\n";
    }
  }
  if (compared && ioc_lost) {
    md +=
        "- ioc loses to min-jerk on at least one DTW metric: treat this as a defect to investigate "
        "(features, normalisation, sampling, solver), not as a finding.\n";
  }
  md += "\n";

  // Rows that are not ok, per condition and status.
  std::map<std::string, int> failures;
  for (const auto& r : result.rows) {
    if (r.status != "ok") failures[condition_name(r.method, r.replan) + ": " + r.status]++;
  }
  if (!failures.empty()) {
    md += "### Rows not ok (scored and written regardless)\n\n";
    for (const auto& [what, n] : failures) md += "- " + what + ": " + std::to_string(n) + "\n";
    md += "\n";
  }

  if (!context.plots.empty()) {
    md +=
        "## Plots\n\n"
        "The data of every figure is in plots/NAME.csv next to its SVG; `python3 "
        "plots/redraw.py` redraws them all with matplotlib (plots/NAME.png), for restyling.\n\n";
    for (const auto& p : context.plots) md += "![" + p + "](" + p + ")\n\n";
  }
  return md;
}

std::string dtw_distribution_svg(const std::vector<ScoreRow>& rows,
                                 const std::vector<std::string>& methods,
                                 int metric) {
  return figure_svg(distribution_figure(rows, methods, metric));
}

namespace {

/// How a figure names a method: itself, its group's first method with the group's size, or ""
/// for the other members of a group (not drawn: their data equal the first's).
std::string method_label(const std::string& method,
                         const std::vector<std::vector<std::string>>& groups) {
  for (const auto& g : groups) {
    const auto it = std::find(g.begin(), g.end(), method);
    if (it == g.end()) continue;
    if (it != g.begin()) return "";
    return g.size() == 1 ? method : method + " (×" + std::to_string(g.size()) + " identical)";
  }
  return method;
}

std::string condition_label(const std::string& method,
                            bool replan,
                            const std::vector<std::vector<std::string>>& groups) {
  const std::string label = method_label(method, groups);
  if (label.empty()) return "";
  return condition_name(method, replan) + label.substr(method.size());
}

/// The label of plotted condition c of `plot` ("" if it is not drawn).
std::string plotted_label(const PathPlot& plot,
                          size_t c,
                          const std::vector<std::vector<std::string>>& groups) {
  if (c >= plot.methods.size() || plot.methods[c].empty()) return plot.conditions[c];
  const std::string& method = plot.methods[c];
  const std::string label = method_label(method, groups);
  if (label.empty()) return "";
  return plot.conditions[c] + label.substr(method.size());
}

FigureSeries series(std::string name, std::string style, std::string colour, double width) {
  FigureSeries s;
  s.name = std::move(name);
  s.style = std::move(style);
  s.colour = std::move(colour);
  s.width = width;
  return s;
}

/// Palm speed ‖p_{i+1} − p_i‖ / (t_{i+1} − t_i) at t_i, the last value repeated.
void palm_speed(const Matrix& palm,
                const std::vector<double>& times,
                std::vector<double>* t,
                std::vector<double>* v) {
  const Index n = palm.cols();
  for (Index i = 0; i < n; ++i) {
    const Index a = std::min(i, n - 2), b = a + 1;
    if (n < 2) break;
    const double dt = times[size_t(b)] - times[size_t(a)];
    t->push_back(times[size_t(i)]);
    v->push_back(dt > 0 ? (palm.col(b) - palm.col(a)).norm() / dt : 0.0);
  }
}

void add_path(FigureSeries* s, const Matrix& p, int a, int b) {
  for (Index i = 0; i < p.cols(); ++i) {
    s->x.push_back(p(a, i));
    s->y.push_back(p(b, i));
  }
}

}  // namespace

Figure distribution_figure(const std::vector<ScoreRow>& rows,
                           const std::vector<std::string>& methods,
                           int metric) {
  const auto groups = identical_method_groups(rows, methods);
  std::vector<std::string> representatives;
  for (const auto& g : groups) representatives.push_back(g.front());
  Figure f;
  f.name = metric_key(metric);
  f.title = metric_title(metric);
  FigurePanel panel;
  panel.y_title = metric_title(metric);
  panel.x_title = "condition";
  const auto conds = conditions(rows, representatives);
  for (size_t c = 0; c < conds.size(); ++c) {
    const auto& [m, replan] = conds[c];
    panel.categories.push_back(condition_label(m, replan, groups));
    FigureSeries s = series("", "box", std::string(palette_colour(int(c))), 1.5);
    for (double v : values(rows, m, replan, metric)) {
      s.x.push_back(double(c));
      s.y.push_back(v);
    }
    panel.series.push_back(std::move(s));
  }
  f.panel_width = std::max(240.0, 44.0 * double(conds.size()));
  f.panel_height = 300.0;
  f.panels.push_back(std::move(panel));
  return f;
}

Figure palm_paths_figure(const PathPlot& plot,
                         const std::vector<std::vector<std::string>>& groups) {
  Figure f;
  f.name = "paths-" + file_safe(plot.motion);
  f.title = "palm paths: " + plot.motion + " (run 0; top and side view per condition)";
  f.columns = 4;
  f.panel_width = f.panel_height = 190.0;
  if (plot.recorded.cols() == 0) return f;
  // Side view: horizontal coordinate along the recorded start → goal direction.
  const Vector3 start = plot.recorded.col(0), end = plot.recorded.col(plot.recorded.cols() - 1);
  Vector3 along(end.x() - start.x(), end.y() - start.y(), 0.0);
  if (along.norm() < 1e-9) along = Vector3::UnitX();
  along.normalize();
  auto side = [&](const Matrix& p) {
    Matrix out(2, p.cols());
    for (Index i = 0; i < p.cols(); ++i) {
      out(0, i) = (p.col(i) - start).dot(along);
      out(1, i) = p(2, i);
    }
    return out;
  };
  const Matrix recorded_side = side(plot.recorded);
  for (size_t c = 0; c < plot.predicted.size(); ++c) {
    const std::string label = plotted_label(plot, c, groups);
    if (label.empty()) continue;
    const std::string colour(palette_colour(0));
    FigurePanel top, elevation;
    top.title = label;
    top.x_title = "x (m)";
    top.y_title = "y (m), top view";
    elevation.title = label;
    elevation.x_title = "along start → goal (m)";
    elevation.y_title = "z (m), side view";
    top.equal_axes = elevation.equal_axes = true;
    FigureSeries rec = series("recorded", "line", "black", 2.5);
    FigureSeries rec_side = rec;
    add_path(&rec, plot.recorded, 0, 1);
    add_path(&rec_side, recorded_side, 0, 1);
    FigureSeries pred = series("prediction", "line", colour, 1.5);
    FigureSeries pred_side = pred;
    add_path(&pred, plot.predicted[c], 0, 1);
    add_path(&pred_side, side(plot.predicted[c]), 0, 1);
    top.series = {rec, pred};
    elevation.series = {rec_side, pred_side};
    f.panels.push_back(std::move(top));
    f.panels.push_back(std::move(elevation));
  }
  return f;
}

Figure speed_profiles_figure(const PathPlot& plot,
                             const std::vector<std::vector<std::string>>& groups) {
  Figure f;
  f.name = "speed-" + file_safe(plot.motion);
  f.share_y = true;
  f.title = "palm speed: " + plot.motion + " (run 0), recorded against each condition";
  f.columns = 4;
  f.panel_width = 220.0;
  f.panel_height = 150.0;
  if (plot.recorded_times.size() != plot.recorded.cols()) return f;
  std::vector<double> rec_times(plot.recorded_times.data(),
                                plot.recorded_times.data() + plot.recorded_times.size());
  FigureSeries rec = series("recorded", "line", "black", 2.0);
  palm_speed(plot.recorded, rec_times, &rec.x, &rec.y);
  for (size_t c = 0; c < plot.predicted.size(); ++c) {
    const std::string label = plotted_label(plot, c, groups);
    if (label.empty() || c >= plot.predicted_dt.size()) continue;
    std::vector<double> times;
    for (Index i = 0; i < plot.predicted[c].cols(); ++i) {
      times.push_back(double(i) * plot.predicted_dt[c]);
    }
    FigureSeries pred = series("prediction", "line", std::string(palette_colour(0)), 1.5);
    palm_speed(plot.predicted[c], times, &pred.x, &pred.y);
    FigurePanel panel;
    panel.title = label;
    panel.x_title = "time (s)";
    panel.y_title = "palm speed (m/s)";
    panel.series = {rec, pred};
    f.panels.push_back(std::move(panel));
  }
  return f;
}

Figure palm_error_figure(const std::vector<ErrorCurve>& curves,
                         const std::vector<std::vector<std::string>>& groups) {
  Figure f;
  f.name = "palm-error";
  f.share_y = true;
  f.title = "palm error over normalised time (mean over the test motions, run 0)";
  f.columns = 4;
  f.panel_width = 220.0;
  f.panel_height = 150.0;
  for (size_t c = 0; c < curves.size(); ++c) {
    const ErrorCurve& curve = curves[c];
    const std::string label = condition_label(curve.method, curve.replan, groups);
    if (label.empty() || curve.motions == 0) continue;
    FigurePanel panel;
    panel.title = label;
    panel.x_title = "normalised time";
    panel.y_title = "palm error (m)";
    FigureSeries s = series("mean palm error", "line", std::string(palette_colour(0)), 1.8);
    s.x = curve.tau;
    s.y = curve.mean;
    panel.series.push_back(std::move(s));
    f.panels.push_back(std::move(panel));
  }
  return f;
}

Figure ioc_vs_min_jerk_figure(const std::vector<ScoreRow>& rows) {
  Figure f;
  f.name = "ioc-vs-min-jerk";
  f.title = "ioc against min-jerk per test motion (mean over runs; lower is better)";
  f.columns = 2;
  f.panel_width = 320.0;
  f.panel_height = 220.0;
  for (int metric = 0; metric < 2; ++metric) {
    const auto mj = per_motion_means(rows, "min-jerk", false, metric);
    if (mj.empty()) continue;
    FigurePanel panel;
    panel.title = metric_title(metric);
    panel.x_title = "test motion";
    panel.y_title = metric_key(metric);
    std::map<std::string, int> index;
    for (const auto& [motion, x] : mj) {
      index[motion] = int(panel.categories.size());
      panel.categories.push_back(motion);
    }
    FigureSeries pairs = series("", "segments", "#bbbbbb", 1.0);
    std::vector<FigureSeries> dots;
    for (bool replan : {false, true}) {
      const auto ioc = per_motion_means(rows, "ioc", replan, metric);
      if (ioc.empty()) continue;
      FigureSeries d = series(condition_name("ioc", replan), "dots",
                              std::string(palette_colour(replan ? 1 : 0)), 3.0);
      for (const auto& [motion, y] : ioc) {
        const auto it = mj.find(motion);
        if (it == mj.end()) continue;
        const double x = index.at(motion);
        d.x.push_back(x);
        d.y.push_back(y);
        pairs.x.insert(pairs.x.end(), {x, x});
        pairs.y.insert(pairs.y.end(), {it->second, y});
      }
      dots.push_back(std::move(d));
    }
    if (dots.empty()) continue;
    FigureSeries base = series("min-jerk", "dots", "black", 3.0);
    for (const auto& [motion, y] : mj) {
      base.x.push_back(index.at(motion));
      base.y.push_back(y);
    }
    panel.series.push_back(std::move(pairs));
    panel.series.push_back(std::move(base));
    for (auto& d : dots) panel.series.push_back(std::move(d));
    f.panels.push_back(std::move(panel));
  }
  return f;
}

Figure weights_figure(
    const std::vector<std::pair<std::string, std::map<std::string, double>>>& sets) {
  Figure f;
  f.name = "weights";
  f.title = "learned feature weights (on normalised features; fixed weights not shown)";
  FigurePanel panel;
  panel.x_title = "feature";
  panel.y_title = "weight";
  std::map<std::string, int> index;
  for (const auto& [set, weights] : sets) {
    for (const auto& [name, w] : weights) index.emplace(name, 0);
  }
  for (auto& [name, i] : index) {
    i = int(panel.categories.size());
    panel.categories.push_back(name);
  }
  for (size_t k = 0; k < sets.size(); ++k) {
    FigureSeries s = series(sets[k].first, "bars", std::string(palette_colour(int(k))), 1.0);
    for (const auto& [name, w] : sets[k].second) {
      s.x.push_back(index.at(name));
      s.y.push_back(w);
    }
    panel.series.push_back(std::move(s));
  }
  f.panel_width = std::max(300.0, 26.0 * double(panel.categories.size()));
  f.panel_height = 240.0;
  if (!panel.categories.empty()) f.panels.push_back(std::move(panel));
  return f;
}

Figure scene_top_view_figure(const Scene& scene, const PathPlot& plot) {
  Figure f;
  f.name = "scene-" + file_safe(plot.motion);
  f.title = "top view: " + plot.motion + " with the table, the boxes and the partner";
  f.panel_width = f.panel_height = 420.0;
  FigurePanel panel;
  panel.x_title = "x (m)";
  panel.y_title = "y (m)";
  panel.equal_axes = true;
  for (const auto& o : scene.obstacles()) {
    // The footprint: convex hull of surface points projected on the floor.
    std::vector<Vector3> local;
    if (o.shape == ShapeType::box) {
      for (int k = 0; k < 8; ++k) {
        local.push_back(0.5 * Vector3((k & 1 ? 1 : -1) * o.size.x(), (k & 2 ? 1 : -1) * o.size.y(),
                                      (k & 4 ? 1 : -1) * o.size.z()));
      }
    } else {
      const double half = o.shape == ShapeType::sphere ? 0.0 : 0.5 * o.length;
      for (int k = 0; k < 24; ++k) {
        const double a = 2.0 * 3.14159265358979323846 * k / 24.0;
        for (double z : {-half, half}) {
          local.push_back(Vector3(o.radius * std::cos(a), o.radius * std::sin(a), z));
          if (o.shape != ShapeType::cylinder) {
            local.push_back(Vector3(0, o.radius * std::cos(a), z + o.radius * std::sin(a)));
            local.push_back(Vector3(o.radius * std::cos(a), 0, z + o.radius * std::sin(a)));
          }
        }
      }
    }
    std::vector<std::pair<double, double>> points;
    for (const auto& p : local) {
      const Vector3 w = o.position + o.rotation * p;
      points.push_back({w.x(), w.y()});
    }
    // Monotone chain.
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
    auto cross = [](const auto& o2, const auto& a, const auto& b) {
      return (a.first - o2.first) * (b.second - o2.second) -
             (a.second - o2.second) * (b.first - o2.first);
    };
    std::vector<std::pair<double, double>> hull(2 * points.size());
    size_t k = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) k--;
      hull[k++] = points[i];
    }
    for (size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
      while (k >= t && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) k--;
      hull[k++] = points[i];
    }
    hull.resize(k > 1 ? k - 1 : k);
    const bool table = o.name.find("table") != std::string::npos;
    FigureSeries s =
        series(table ? "table" : "boxes", "polygon", table ? "#c49c94" : "#7f7f7f", 1.0);
    for (const auto& [x, y] : hull) {
      s.x.push_back(x);
      s.y.push_back(y);
    }
    panel.series.push_back(std::move(s));
  }
  if (plot.partner_points.cols() > 0) {
    FigureSeries body = series("partner, first frame", "line", "#9467bd", 3.0);
    for (int p = 0; p < kNumPoints; ++p) {
      body.x.push_back(plot.partner_points(3 * p, 0));
      body.y.push_back(plot.partner_points(3 * p + 1, 0));
    }
    FigureSeries palm = series("partner palm path", "line", "#c5b0d5", 1.5);
    add_path(&palm, plot.partner_points.middleRows<3>(3 * int(Point::palm)), 0, 1);
    panel.series.push_back(std::move(palm));
    panel.series.push_back(std::move(body));
  }
  FigureSeries rec = series("recorded palm path", "line", "black", 2.5);
  add_path(&rec, plot.recorded, 0, 1);
  panel.series.push_back(std::move(rec));
  for (size_t c = 0; c < plot.predicted.size(); ++c) {
    const std::string& name = plot.conditions[c];
    if (name != "ioc-noreplan" && name != "ioc-replan" && name != "min-jerk-noreplan") continue;
    FigureSeries s = series(name, "line", std::string(palette_colour(int(c))), 1.5);
    add_path(&s, plot.predicted[c], 0, 1);
    panel.series.push_back(std::move(s));
  }
  f.panels.push_back(std::move(panel));
  return f;
}

std::string palm_paths_svg(const PathPlot& plot) {
  const double panel = 360.0, margin = 60.0, top = 50.0;
  const double legend_rows = double(plot.conditions.size() + 1);
  SvgDocument doc(2 * (panel + margin) + 20, top + panel + 60 + 16 * legend_rows);
  doc.text(panel + margin, 22, "palm paths: " + plot.motion + " (run 0)", 14, "middle");

  // Side view: horizontal coordinate along the recorded start → goal direction.
  const Vector3 start = plot.recorded.col(0), end = plot.recorded.col(plot.recorded.cols() - 1);
  Vector3 along(end.x() - start.x(), end.y() - start.y(), 0.0);
  if (along.norm() < 1e-9) along = Vector3::UnitX();
  along.normalize();
  auto side = [&](const Matrix& p, std::vector<double>* u, std::vector<double>* z) {
    for (Index i = 0; i < p.cols(); ++i) {
      u->push_back((p.col(i) - start).dot(along));
      z->push_back(p(2, i));
    }
  };
  std::vector<const Matrix*> all = {&plot.recorded};
  for (const auto& p : plot.predicted) all.push_back(&p);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, u0 = 1e300, u1 = -1e300, z0 = 1e300,
         z1 = -1e300;
  for (const Matrix* p : all) {
    std::vector<double> u, z;
    side(*p, &u, &z);
    for (Index i = 0; i < p->cols(); ++i) {
      x0 = std::min(x0, (*p)(0, i)), x1 = std::max(x1, (*p)(0, i));
      y0 = std::min(y0, (*p)(1, i)), y1 = std::max(y1, (*p)(1, i));
      u0 = std::min(u0, u[size_t(i)]), u1 = std::max(u1, u[size_t(i)]);
      z0 = std::min(z0, z[size_t(i)]), z1 = std::max(z1, z[size_t(i)]);
    }
  }
  // Equal scales on both axes of a panel, with a small border.
  auto square = [](double* a0, double* a1, double* b0, double* b1) {
    const double r = 1.1 * std::max({*a1 - *a0, *b1 - *b0, 0.05});
    const double ca = 0.5 * (*a0 + *a1), cb = 0.5 * (*b0 + *b1);
    *a0 = ca - r / 2, *a1 = ca + r / 2, *b0 = cb - r / 2, *b1 = cb + r / 2;
  };
  square(&x0, &x1, &y0, &y1);
  square(&u0, &u1, &z0, &z1);
  const SvgAxes top_view(margin, top, panel, panel, x0, x1, y0, y1);
  const SvgAxes side_view(2 * margin + panel + 20, top, panel, panel, u0, u1, z0, z1);
  top_view.draw(&doc, "x (m), top view", "y (m)");
  side_view.draw(&doc, "along start → goal (m), side view", "z (m)");

  auto draw = [&](const Matrix& p, std::string_view colour, double stroke) {
    std::vector<double> tx, ty, sx, sy, u, z;
    side(p, &u, &z);
    for (Index i = 0; i < p.cols(); ++i) {
      tx.push_back(top_view.px(p(0, i)));
      ty.push_back(top_view.py(p(1, i)));
      sx.push_back(side_view.px(u[size_t(i)]));
      sy.push_back(side_view.py(z[size_t(i)]));
    }
    doc.polyline(tx, ty, colour, stroke, 0.9);
    doc.polyline(sx, sy, colour, stroke, 0.9);
  };
  for (size_t c = 0; c < plot.predicted.size(); ++c) {
    draw(plot.predicted[c], palette_colour(int(c)), 1.5);
  }
  draw(plot.recorded, "black", 3.0);

  double y = top + panel + 56;
  doc.line(margin, y - 4, margin + 24, y - 4, "black", 3.0);
  doc.text(margin + 30, y, "recorded", 11);
  for (size_t c = 0; c < plot.conditions.size(); ++c) {
    y += 16;
    doc.line(margin, y - 4, margin + 24, y - 4, palette_colour(int(c)), 2.0);
    doc.text(margin + 30, y, plot.conditions[c], 11);
  }
  return doc.str();
}

std::string condition_means_table(const ExperimentResult& result) {
  std::vector<std::string> methods;
  for (const auto& row : result.rows) {
    if (std::find(methods.begin(), methods.end(), row.method) == methods.end()) {
      methods.push_back(row.method);
    }
  }
  char line[128];
  std::snprintf(line, sizeof line, "%-40s%12s%12s\n", "method", "DTW task", "DTW joints");
  std::string out = line, identical;
  const auto groups = identical_method_groups(result.rows, methods);
  for (const bool replan : {false, true}) {
    for (const auto& group : groups) {
      const std::string& m = group.front();
      const Summary task = condition_summary(result.rows, m, replan, 0);
      if (task.count == 0) continue;
      std::string label = m;  // the others are named below the table
      if (group.size() > 1) label += " (+" + std::to_string(group.size() - 1) + " identical)";
      if (group.size() > 1 && !replan) {
        std::string names;
        for (const auto& member : group) names += (names.empty() ? "" : " = ") + member;
        identical += "identical scores: " + names + "\n";
      }
      if (replan) label += " (re-planning)";
      if (label.size() < 40) label.resize(40, ' ');
      std::snprintf(line, sizeof line, "%12.2f%12.2f\n", task.mean,
                    condition_summary(result.rows, m, replan, 1).mean);
      out += label + line;
    }
  }
  return out + identical;
}

}  // namespace reachcast
