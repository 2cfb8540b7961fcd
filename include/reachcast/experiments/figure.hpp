#pragma once
/// A figure of the experiment reports as data: panels of series, drawn as SVG and written as CSV
/// (one file per figure, read by the redraw script that restyles them with matplotlib).
///
/// CSV layout (figure_csv): comment lines `# title=...`, `# columns=N`, `# panel=W,H` (pixels)
/// and `# share_y=yes|no`, then the header
/// `panel,panel_title,x_title,y_title,equal_axes,series,series_id,style,colour,x,y,label` and one
/// line per point (series_id: the series' index in its panel). Consecutive points of a series with
/// style `line` form a polyline, `polygon` a filled closed outline, `segments` one segment per pair
/// of points; `dots` are points, `bars` columns at x, `box` the values of a box plot at category x.
/// `label` names the category at x (a categorical x axis) and is empty otherwise.

#include <string>
#include <vector>

namespace reachcast {

struct FigureSeries {
  std::string name;            ///< legend entry; empty: not in the legend
  std::string style = "line";  ///< line, polygon, segments, dots, bars or box
  std::string colour = "black";
  std::vector<double> x, y;
  double width = 1.5;  ///< stroke width (line, segments, polygon outline), dot radius
};

struct FigurePanel {
  std::string title, x_title, y_title;
  bool equal_axes = false;              ///< the same scale on x and y (maps, top views)
  std::vector<std::string> categories;  ///< categorical x: the label of x = 0, 1, …
  std::vector<FigureSeries> series;
};

struct Figure {
  std::string name;  ///< file stem: plots/NAME.svg and plots/NAME.csv
  std::string title;
  int columns = 1;  ///< panels per row
  double panel_width = 300.0, panel_height = 220.0;
  bool share_y = false;  ///< one y range for every panel (small multiples compared by eye)
  std::vector<FigurePanel> panels;
};

/// The figure as an SVG document: a grid of panels with axes, then one legend of every named
/// series (first occurrence of each name).
std::string figure_svg(const Figure& figure);

/// The figure's data as CSV (see the file comment); numbers with 6 significant digits.
std::string figure_csv(const Figure& figure);

/// The matplotlib script that redraws every plots/*.csv written by figure_csv as plots/NAME.png
/// (`python3 redraw.py [FOLDER]`, FOLDER defaulting to the script's own).
const char* redraw_script();

}  // namespace reachcast
