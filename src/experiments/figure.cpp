#include "reachcast/experiments/figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "reachcast/experiments/svg.hpp"

namespace reachcast {
namespace {

constexpr double kLeft = 62.0, kRight = 16.0, kTop = 34.0;

/// Room below a panel for its tick labels (rotated 45° on a categorical axis) and x title.
double bottom_margin(const FigurePanel& p) {
  if (p.categories.empty()) return 48.0;
  size_t longest = 0;
  for (const auto& c : p.categories) longest = std::max(longest, c.size());
  return 40.0 + 3.8 * double(longest);
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number(double x) {
  if (!std::isfinite(x)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

/// Linear-interpolated quantile of sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  const double pos = q * double(sorted.size() - 1);
  const size_t i = size_t(std::floor(pos));
  const size_t j = std::min(i + 1, sorted.size() - 1);
  return sorted[i] + (pos - double(i)) * (sorted[j] - sorted[i]);
}

struct Range {
  double lo = 1e300, hi = -1e300;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

/// The y values of a panel's data (0 included for columns).
Range y_range(const FigurePanel& panel) {
  Range yr;
  for (const auto& s : panel.series) {
    for (double v : s.y) yr.add(v);
    if (s.style == "bars") yr.add(0.0);
  }
  return yr;
}

/// `shared_y`: the y range of every panel of the figure (Figure::share_y), else null.
void draw_panel(SvgDocument* doc,
                const FigurePanel& panel,
                double left,
                double top,
                double w,
                double h,
                const Range* shared_y) {
  Range xr, yr = shared_y ? *shared_y : y_range(panel);
  int bar_series = 0;
  for (const auto& s : panel.series) {
    for (double v : s.x) xr.add(v);
    bar_series += s.style == "bars";
  }
  if (xr.empty()) xr = {0.0, 1.0};
  if (yr.empty()) yr = {0.0, 1.0};
  const bool categorical = !panel.categories.empty();
  if (categorical) {
    xr = {-0.5, double(panel.categories.size()) - 0.5};
  } else {
    const double pad = 0.03 * std::max(xr.hi - xr.lo, 1e-9);
    xr.lo -= pad, xr.hi += pad;
  }
  {
    const double pad = 0.05 * std::max(yr.hi - yr.lo, 1e-9);
    if (yr.lo != 0.0) yr.lo -= pad;
    yr.hi += pad;
  }
  if (panel.equal_axes && !categorical) {
    // Data units per pixel equal on both axes: widen the axis with fewer.
    const double per_px = std::max((xr.hi - xr.lo) / w, (yr.hi - yr.lo) / h);
    const double cx = 0.5 * (xr.lo + xr.hi), cy = 0.5 * (yr.lo + yr.hi);
    xr = {cx - 0.5 * per_px * w, cx + 0.5 * per_px * w};
    yr = {cy - 0.5 * per_px * h, cy + 0.5 * per_px * h};
  }
  const SvgAxes axes(left, top, w, h, xr.lo, xr.hi, yr.lo, yr.hi);
  doc->text(left + w / 2, top - 10, panel.title, 12, "middle");
  if (categorical) {
    axes.draw_y(doc, panel.y_title);
    for (size_t c = 0; c < panel.categories.size(); ++c) {
      doc->text(axes.px(double(c)) + 3, top + h + 12, panel.categories[c], 9, "end", -45);
    }
    doc->text(left + w / 2, top + h + bottom_margin(panel) - 6, panel.x_title, 12, "middle");
  } else {
    axes.draw(doc, panel.x_title, panel.y_title);
  }

  int bar_index = 0;
  for (const auto& s : panel.series) {
    const size_t n = std::min(s.x.size(), s.y.size());
    std::vector<double> px, py;
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      px.push_back(axes.px(s.x[i]));
      py.push_back(axes.py(s.y[i]));
    }
    if (s.style == "line") {
      doc->polyline(px, py, s.colour, s.width, 0.9);
    } else if (s.style == "polygon") {
      doc->polygon(px, py, s.colour, 0.3, s.colour, s.width);
    } else if (s.style == "segments") {
      for (size_t i = 0; i + 1 < px.size(); i += 2) {
        doc->line(px[i], py[i], px[i + 1], py[i + 1], s.colour, s.width);
      }
    } else if (s.style == "dots") {
      for (size_t i = 0; i < px.size(); ++i) doc->circle(px[i], py[i], s.width, s.colour, 0.8);
    } else if (s.style == "bars") {
      const double slot = 0.8 / std::max(1, bar_series);
      for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        const double x0 = s.x[i] - 0.4 + slot * bar_index;
        const double y_top = axes.py(std::max(s.y[i], 0.0)),
                     y_bottom = axes.py(std::min(s.y[i], 0.0));
        doc->rect(axes.px(x0), y_top, axes.px(x0 + slot) - axes.px(x0),
                  std::max(0.5, y_bottom - y_top), s.colour);
      }
      bar_index++;
    } else if (s.style == "box") {
      std::map<double, std::vector<double>> by_x;
      for (size_t i = 0; i < n; ++i) {
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) by_x[s.x[i]].push_back(s.y[i]);
      }
      const double half = std::min(16.0, 0.3 * (axes.px(1.0) - axes.px(0.0)));
      for (auto& [x, values] : by_x) {
        const double c = axes.px(x);
        std::vector<double> sorted = values;
        std::sort(sorted.begin(), sorted.end());
        const double q1 = quantile(sorted, 0.25), q2 = quantile(sorted, 0.5),
                     q3 = quantile(sorted, 0.75);
        doc->line(c, axes.py(sorted.front()), c, axes.py(sorted.back()), s.colour, 1.0);
        doc->rect(c - half, axes.py(q3), 2 * half, std::max(1.0, axes.py(q1) - axes.py(q3)), "none",
                  s.colour, 1.5);
        doc->line(c - half, axes.py(q2), c + half, axes.py(q2), s.colour, 2.5);
        for (size_t i = 0; i < values.size(); ++i) {
          // Deterministic jitter so that equal values stay visible.
          const double jitter = (double((i * 7919) % 101) / 100.0 - 0.5) * 1.5 * half;
          doc->circle(c + jitter, axes.py(values[i]), 2.2, s.colour, 0.55);
        }
      }
    }
  }
}

}  // namespace

std::string figure_svg(const Figure& figure) {
  const int columns = std::max(1, std::min(figure.columns, int(figure.panels.size())));
  const int rows = (int(figure.panels.size()) + columns - 1) / columns;
  double bottom = 48.0;
  for (const auto& p : figure.panels) bottom = std::max(bottom, bottom_margin(p));
  const double cell_w = kLeft + figure.panel_width + kRight;
  const double cell_h = kTop + figure.panel_height + bottom;
  // The legend: every named series once, in order of appearance.
  std::vector<const FigureSeries*> legend;
  for (const auto& p : figure.panels) {
    for (const auto& s : p.series) {
      if (s.name.empty()) continue;
      bool seen = false;
      for (const auto* l : legend) seen |= l->name == s.name;
      if (!seen) legend.push_back(&s);
    }
  }
  Range shared_y;
  for (const auto& p : figure.panels) {
    const Range r = y_range(p);
    if (!r.empty()) shared_y.add(r.lo), shared_y.add(r.hi);
  }
  const double width = std::max(cell_w * columns, 320.0);
  const int per_row = std::max(1, int(width / 240.0));
  const double legend_h = 18.0 * double((legend.size() + size_t(per_row) - 1) / size_t(per_row));
  const double title_h = 30.0;
  SvgDocument doc(width, title_h + cell_h * rows + legend_h + 10.0);
  doc.text(width / 2, 20, figure.title, 14, "middle");
  for (size_t i = 0; i < figure.panels.size(); ++i) {
    const double left = cell_w * double(int(i) % columns) + kLeft;
    const double top = title_h + cell_h * double(int(i) / columns) + kTop;
    draw_panel(&doc, figure.panels[i], left, top, figure.panel_width, figure.panel_height,
               figure.share_y ? &shared_y : nullptr);
  }
  for (size_t i = 0; i < legend.size(); ++i) {
    const double x = 20.0 + 240.0 * double(int(i) % per_row);
    const double y = title_h + cell_h * rows + 14.0 + 18.0 * double(int(i) / per_row);
    const FigureSeries& s = *legend[i];
    if (s.style == "dots" || s.style == "box") {
      doc.circle(x + 12, y - 4, 4, s.colour);
    } else if (s.style == "bars" || s.style == "polygon") {
      doc.rect(x + 4, y - 10, 16, 10, s.colour);
    } else {
      doc.line(x, y - 4, x + 24, y - 4, s.colour, std::max(2.0, s.width));
    }
    doc.text(x + 30, y, s.name, 11);
  }
  return doc.str();
}

std::string figure_csv(const Figure& figure) {
  char panel_size[64];
  std::snprintf(panel_size, sizeof panel_size, "# panel=%.0f,%.0f\n", figure.panel_width,
                figure.panel_height);
  std::string out =
      "# title=" + figure.title + "\n# columns=" + std::to_string(std::max(1, figure.columns)) +
      "\n" + panel_size + "# share_y=" + (figure.share_y ? "yes" : "no") + "\n" +
      "panel,panel_title,x_title,y_title,equal_axes,series,series_id,style,colour,x,y,label\n";
  for (size_t p = 0; p < figure.panels.size(); ++p) {
    const FigurePanel& panel = figure.panels[p];
    const std::string head = std::to_string(p) + "," + csv_cell(panel.title) + "," +
                             csv_cell(panel.x_title) + "," + csv_cell(panel.y_title) + "," +
                             (panel.equal_axes ? "yes" : "no") + ",";
    for (size_t k = 0; k < panel.series.size(); ++k) {
      const FigureSeries& s = panel.series[k];
      const std::string series = csv_cell(s.name) + "," + std::to_string(k) + "," + s.style + "," +
                                 csv_cell(s.colour) + ",";
      const size_t n = std::min(s.x.size(), s.y.size());
      for (size_t i = 0; i < n; ++i) {
        std::string label;
        const double c = std::round(s.x[i]);
        if (!panel.categories.empty() && c >= 0 && c < double(panel.categories.size()) &&
            c == s.x[i]) {
          label = panel.categories[size_t(c)];
        }
        out += head + series + number(s.x[i]) + "," + number(s.y[i]) + "," + csv_cell(label) + "\n";
      }
    }
  }
  return out;
}

const char* redraw_script() {
  return R"PY(#!/usr/bin/env python3
"""Redraws the report's figures from their CSV files with matplotlib, for restyling.

Usage: python3 redraw.py [FOLDER] [--format png|pdf]
Reads every FOLDER/*.csv written by reachcast (FOLDER defaults to this script's folder) and
writes FOLDER/NAME.FORMAT next to each. Edit draw_series() or the rcParams to restyle.
"""
import argparse
import csv
import math
import os
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_figure(path):
    meta, lines = {}, []
    with open(path, newline="") as f:
        for line in f:
            if line.startswith("#"):
                key, _, value = line[1:].strip().partition("=")
                meta[key] = value
            else:
                lines.append(line)
    panels = OrderedDict()
    for row in csv.DictReader(lines):
        panel = panels.setdefault(int(row["panel"]), {
            "title": row["panel_title"], "x_title": row["x_title"], "y_title": row["y_title"],
            "equal": row["equal_axes"] == "yes", "series": OrderedDict(), "labels": {}})
        key = (row["series"], row["style"], row["colour"], row["series_id"])
        series = panel["series"].setdefault(key, ([], []))
        series[0].append(float(row["x"]))
        series[1].append(float(row["y"]))
        if row["label"]:
            panel["labels"][float(row["x"])] = row["label"]
    return meta, panels


def draw_series(ax, name, style, colour, xs, ys, bar_slot, seen):
    label = name if name and name not in seen else None
    seen.add(name)
    if style == "line":
        ax.plot(xs, ys, color=colour, label=label, linewidth=1.3)
    elif style == "polygon":
        ax.fill(xs, ys, color=colour, alpha=0.3, label=label)
    elif style == "segments":
        for i in range(0, len(xs) - 1, 2):
            ax.plot(xs[i:i + 2], ys[i:i + 2], color=colour, linewidth=0.8,
                    label=label if i == 0 else None)
    elif style == "dots":
        ax.scatter(xs, ys, color=colour, s=14, label=label, zorder=3)
    elif style == "bars":
        offset, width = bar_slot
        ax.bar([x - 0.4 + offset for x in xs], ys, width=width, align="edge", color=colour,
               label=label)
    elif style == "box":
        groups = OrderedDict()
        for x, y in zip(xs, ys):
            if not math.isnan(y):
                groups.setdefault(x, []).append(y)
        if groups:
            ax.boxplot(list(groups.values()), positions=list(groups.keys()), widths=0.5)
            ax.scatter(xs, ys, color=colour, s=6, alpha=0.5, label=label)


def draw_figure(path, fmt):
    meta, panels = read_figure(path)
    columns = max(1, min(int(meta.get("columns", "1")), len(panels) or 1))
    rows = max(1, math.ceil(len(panels) / columns))
    # The panel size of the SVG (pixels) at 80 pixels per inch, plus room for the labels.
    width, height = (float(v) for v in meta.get("panel", "300,220").split(","))
    labels = max([len(label) for panel in panels.values() for label in panel["labels"].values()]
                 or [0])
    fig, axes = plt.subplots(rows, columns, squeeze=False, sharey=meta.get("share_y") == "yes",
                             figsize=(
        (width / 80 + 1.2) * columns, (height / 80 + 1.2 + labels / 14) * rows + 0.8))
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, panel in zip(axes.flat, panels.values()):
        bars = [key for key in panel["series"] if key[1] == "bars"]
        slot = 0.8 / max(1, len(bars))
        seen = set()
        for key, (xs, ys) in panel["series"].items():
            index = bars.index(key) if key in bars else 0
            draw_series(ax, *key[:3], xs, ys, (slot * index, slot), seen)
        ax.set_title(panel["title"], fontsize=9)
        ax.set_xlabel(panel["x_title"])
        ax.set_ylabel(panel["y_title"])
        if panel["labels"]:
            ticks = sorted(panel["labels"])
            ax.set_xticks(ticks)
            ax.set_xticklabels([panel["labels"][t] for t in ticks], rotation=45, ha="right",
                               fontsize=7)
        if panel["equal"]:
            ax.set_aspect("equal", adjustable="datalim")
    handles = OrderedDict()
    for ax in axes.flat:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    bottom = 0.0
    if handles:
        ncol = min(3, len(handles))
        fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=ncol, fontsize=8,
                   frameon=False)
        bottom = min(0.4, 0.25 * math.ceil(len(handles) / ncol) / fig.get_figheight())
    fig.suptitle(meta.get("title", ""), fontsize=10)
    fig.tight_layout(rect=(0, bottom, 1, 0.95))
    out = os.path.splitext(path)[0] + "." + fmt
    fig.savefig(out)
    plt.close(fig)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?", default=os.path.dirname(os.path.abspath(__file__)))
    parser.add_argument("--format", default="png", choices=("png", "pdf"))
    args = parser.parse_args()
    files = sorted(f for f in os.listdir(args.folder) if f.endswith(".csv"))
    if not files:
        print(f"{args.folder}: no .csv file, expected the plots folder of a reachcast report",
              file=sys.stderr)
        return 2
    for name in files:
        print(draw_figure(os.path.join(args.folder, name), args.format))
    return 0


if __name__ == "__main__":
    sys.exit(main())
)PY";
}

}  // namespace reachcast
