#include "reachcast/experiments/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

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

/// Linear-interpolated quantile of sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double pos = q * double(sorted.size() - 1);
  const size_t i = size_t(std::floor(pos));
  const size_t j = std::min(i + 1, sorted.size() - 1);
  return sorted[i] + (pos - double(i)) * (sorted[j] - sorted[i]);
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
  static constexpr const char* kKeys[kNumMetrics] = {"dtw_task", "dtw_joints", "sal_task",
                                                     "sal_joints"};
  return kKeys[metric];
}

const char* metric_title(int metric) {
  static constexpr const char* kTitles[kNumMetrics] = {
      "DTW, task space (palm frame)", "DTW, joint centres",
      "Spectral arc length difference, task space (%)",
      "Spectral arc length difference, joint centres (%)"};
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
    default:
      return scores.sal_joints;
  }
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
      "smoother. Deterministic methods (min-jerk, nearest-neighbour, gmm-gmr-*) have one row per "
      "motion (run 0) and no re-planning.\n\n";
  for (int metric = 0; metric < kNumMetrics; ++metric) {
    md += "### " + std::string(metric_title(metric)) + "\n\n";
    md += "| Method | no: μ | σ | min | max | yes: μ | σ | min | max |\n";
    md += "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& m : context.methods) {
      const Summary no = condition_summary(result.rows, m, false, metric);
      const Summary yes = condition_summary(result.rows, m, true, metric);
      if (no.count == 0 && yes.count == 0) continue;
      md += "| " + m + " |" + summary_cells(no) + summary_cells(yes) + "\n";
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
  const auto conds = conditions(result.rows, context.methods);
  for (int metric = 0; metric < kNumMetrics; ++metric) {
    const bool dtw = metric < 2;
    std::string best;
    double best_value = 0.0;
    for (const auto& [m, replan] : conds) {
      const Summary s = condition_summary(result.rows, m, replan, metric);
      if (s.count == 0) continue;
      const double key = dtw ? s.mean : std::abs(s.mean);
      if (best.empty() || key < best_value) {
        best = m + " (re-planning " + replan_word(replan) + "), μ = " + fixed(s.mean, 2);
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
        "- ioc loses to min-jerk on at least one DTW metric: DESIGN.md treats this as a defect to "
        "investigate (features, normalisation, sampling, solver), not as a finding.\n";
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
    md += "## Plots\n\n";
    for (const auto& p : context.plots) md += "![" + p + "](" + p + ")\n\n";
  }
  return md;
}

std::string dtw_distribution_svg(const std::vector<ScoreRow>& rows,
                                 const std::vector<std::string>& methods,
                                 int metric) {
  const auto conds = conditions(rows, methods);
  // The left margin leaves room for the first rotated condition label.
  const double column = 56.0, left = 120.0, top = 40.0, plot_height = 320.0;
  const double width = left + 30.0 + column * double(std::max<size_t>(conds.size(), 1));
  const double height = top + plot_height + 150.0;
  double hi = 0.0;
  for (const auto& r : rows) {
    const double x = metric_value(r.scores, metric);
    if (std::isfinite(x)) hi = std::max(hi, x);
  }
  SvgDocument doc(width, height);
  const SvgAxes axes(left, top, column * double(conds.size()), plot_height, 0.0,
                     double(conds.size()), 0.0, hi > 0 ? 1.05 * hi : 1.0);
  doc.text(width / 2, 22, metric_title(metric), 14, "middle");
  axes.draw_y(&doc, metric_title(metric));
  for (size_t c = 0; c < conds.size(); ++c) {
    const auto& [m, replan] = conds[c];
    std::vector<double> v = values(rows, m, replan, metric);
    const std::string colour(palette_colour(int(c)));
    const double centre = axes.px(double(c) + 0.5);
    if (!v.empty()) {
      std::vector<double> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      const double q1 = quantile(sorted, 0.25), q2 = quantile(sorted, 0.5),
                   q3 = quantile(sorted, 0.75);
      doc.line(centre, axes.py(sorted.front()), centre, axes.py(sorted.back()), colour, 1.0);
      doc.rect(centre - 16, axes.py(q3), 32, std::max(1.0, axes.py(q1) - axes.py(q3)), "none",
               colour, 1.5);
      doc.line(centre - 16, axes.py(q2), centre + 16, axes.py(q2), colour, 2.5);
      for (size_t i = 0; i < v.size(); ++i) {
        // Deterministic jitter so that equal values stay visible.
        const double jitter = (double((i * 7919) % 101) / 100.0 - 0.5) * 24.0;
        doc.circle(centre + jitter, axes.py(v[i]), 2.2, colour, 0.55);
      }
    }
    doc.text(centre, top + plot_height + 14, condition_name(m, replan), 10, "end", -45);
  }
  return doc.str();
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
  std::map<std::string, std::vector<double>> task, joints;
  std::vector<std::string> order;
  for (const auto& row : result.rows) {
    const std::string key = row.method + (row.replan ? " (re-planning)" : "");
    if (!task.count(key)) order.push_back(key);
    task[key].push_back(row.scores.dtw_task);
    joints[key].push_back(row.scores.dtw_joints);
  }
  char line[96];
  std::snprintf(line, sizeof line, "%-30s%12s%12s\n", "method", "DTW task", "DTW joints");
  std::string out = line;
  for (const auto& key : order) {
    std::snprintf(line, sizeof line, "%-30s%12.2f%12.2f\n", key.c_str(), summarize(task[key]).mean,
                  summarize(joints[key]).mean);
    out += line;
  }
  return out;
}

}  // namespace reachcast
