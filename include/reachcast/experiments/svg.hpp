#pragma once
/// A small SVG writer for the experiment plots (no dependency): a document of primitives and a
/// rectangular plot area that maps data coordinates to pixels and draws its axes.

#include <string>
#include <string_view>
#include <vector>

namespace reachcast {

/// An SVG document built element by element.
class SvgDocument {
 public:
  SvgDocument(double width, double height);

  void line(double x1,
            double y1,
            double x2,
            double y2,
            std::string_view stroke,
            double stroke_width = 1.0,
            std::string_view dash = {});
  void rect(double x,
            double y,
            double width,
            double height,
            std::string_view fill,
            std::string_view stroke = "none",
            double stroke_width = 1.0);
  void circle(double cx, double cy, double r, std::string_view fill, double opacity = 1.0);
  /// Polyline through the points (x[i], y[i]).
  void polyline(const std::vector<double>& x,
                const std::vector<double>& y,
                std::string_view stroke,
                double stroke_width = 1.0,
                double opacity = 1.0);
  /// Closed polygon through the points (x[i], y[i]).
  void polygon(const std::vector<double>& x,
               const std::vector<double>& y,
               std::string_view fill,
               double opacity = 1.0,
               std::string_view stroke = "none",
               double stroke_width = 1.0);
  /// anchor: "start", "middle" or "end"; rotate in degrees about (x, y).
  void text(double x,
            double y,
            std::string_view content,
            double size = 12.0,
            std::string_view anchor = "start",
            double rotate = 0.0);

  /// The complete document.
  std::string str() const;

 private:
  double width_, height_;
  std::string body_;
};

/// Escapes &, <, >, " for SVG text and attributes.
std::string svg_escape(std::string_view text);

/// A plot area: data box [x0, x1] × [y0, y1] drawn in the pixel box (left, top, width, height).
class SvgAxes {
 public:
  SvgAxes(double left,
          double top,
          double width,
          double height,
          double x0,
          double x1,
          double y0,
          double y1);

  double px(double x) const;
  double py(double y) const;
  /// Frame, ticks with labels (about `ticks` per axis at round values) and axis titles.
  void draw(SvgDocument* doc,
            std::string_view x_title,
            std::string_view y_title,
            int ticks = 5) const;
  /// Only the y axis (categorical x axes label their own columns).
  void draw_y(SvgDocument* doc, std::string_view y_title, int ticks = 5) const;

 private:
  double left_, top_, width_, height_, x0_, x1_, y0_, y1_;
};

/// Round tick values covering [lo, hi] (1, 2, 5 × 10^k steps), about `count` of them.
std::vector<double> nice_ticks(double lo, double hi, int count);

/// A categorical palette colour (cycled).
std::string_view palette_colour(int index);

}  // namespace reachcast
