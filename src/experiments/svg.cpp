#include "reachcast/experiments/svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace reachcast {
namespace {

std::string num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", x);
  return buffer;
}

std::string tick_label(double x, double step) {
  char buffer[32];
  const int decimals = step >= 1 ? 0 : int(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buffer, sizeof buffer, "%.*f", std::max(0, decimals), x);
  return buffer;
}

}  // namespace

std::string svg_escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

SvgDocument::SvgDocument(double width, double height) : width_(width), height_(height) {}

void SvgDocument::line(double x1,
                       double y1,
                       double x2,
                       double y2,
                       std::string_view stroke,
                       double stroke_width,
                       std::string_view dash) {
  body_ += "<line x1=\"" + num(x1) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(x2) + "\" y2=\"" +
           num(y2) + "\" stroke=\"" + svg_escape(stroke) + "\" stroke-width=\"" +
           num(stroke_width) + "\"";
  if (!dash.empty()) body_ += " stroke-dasharray=\"" + svg_escape(dash) + "\"";
  body_ += "/>\n";
}

void SvgDocument::rect(double x,
                       double y,
                       double width,
                       double height,
                       std::string_view fill,
                       std::string_view stroke,
                       double stroke_width) {
  body_ += "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(width) +
           "\" height=\"" + num(height) + "\" fill=\"" + svg_escape(fill) + "\" stroke=\"" +
           svg_escape(stroke) + "\" stroke-width=\"" + num(stroke_width) + "\"/>\n";
}

void SvgDocument::circle(double cx, double cy, double r, std::string_view fill, double opacity) {
  body_ += "<circle cx=\"" + num(cx) + "\" cy=\"" + num(cy) + "\" r=\"" + num(r) + "\" fill=\"" +
           svg_escape(fill) + "\" fill-opacity=\"" + num(opacity) + "\"/>\n";
}

void SvgDocument::polyline(const std::vector<double>& x,
                           const std::vector<double>& y,
                           std::string_view stroke,
                           double stroke_width,
                           double opacity) {
  body_ += "<polyline fill=\"none\" stroke=\"" + svg_escape(stroke) + "\" stroke-width=\"" +
           num(stroke_width) + "\" stroke-opacity=\"" + num(opacity) + "\" points=\"";
  const size_t n = std::min(x.size(), y.size());
  for (size_t i = 0; i < n; ++i) {
    if (i) body_ += ' ';
    body_ += num(x[i]) + "," + num(y[i]);
  }
  body_ += "\"/>\n";
}

void SvgDocument::polygon(const std::vector<double>& x,
                          const std::vector<double>& y,
                          std::string_view fill,
                          double opacity,
                          std::string_view stroke,
                          double stroke_width) {
  body_ += "<polygon fill=\"" + svg_escape(fill) + "\" fill-opacity=\"" + num(opacity) +
           "\" stroke=\"" + svg_escape(stroke) + "\" stroke-width=\"" + num(stroke_width) +
           "\" points=\"";
  const size_t n = std::min(x.size(), y.size());
  for (size_t i = 0; i < n; ++i) {
    if (i) body_ += ' ';
    body_ += num(x[i]) + "," + num(y[i]);
  }
  body_ += "\"/>\n";
}

void SvgDocument::text(double x,
                       double y,
                       std::string_view content,
                       double size,
                       std::string_view anchor,
                       double rotate) {
  body_ += "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" font-size=\"" + num(size) +
           "\" text-anchor=\"" + svg_escape(anchor) + "\"";
  if (rotate != 0.0) {
    body_ += " transform=\"rotate(" + num(rotate) + " " + num(x) + " " + num(y) + ")\"";
  }
  body_ += ">" + svg_escape(content) + "</text>\n";
}

std::string SvgDocument::str() const {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         num(width_) + "\" height=\"" + num(height_) + "\" viewBox=\"0 0 " + num(width_) + " " +
         num(height_) + "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" " +
         "fill=\"white\"/>\n" + body_ + "</svg>\n";
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || count < 1) return {lo};
  const double raw = (hi - lo) / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::string_view palette_colour(int index) {
  // Tableau 10 then its lighter companions: 20 distinct colours before repeating.
  static constexpr std::array<std::string_view, 20> kColours = {
      "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
      "#7f7f7f", "#bcbd22", "#17becf", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896",
      "#c5b0d5", "#c49c94", "#f7b6d2", "#c7c7c7", "#dbdb8d", "#9edae5"};
  return kColours[size_t(std::abs(index)) % kColours.size()];
}

SvgAxes::SvgAxes(double left,
                 double top,
                 double width,
                 double height,
                 double x0,
                 double x1,
                 double y0,
                 double y1)
    : left_(left), top_(top), width_(width), height_(height), x0_(x0), x1_(x1), y0_(y0), y1_(y1) {
  // A degenerate range (one value) is widened so the mapping stays finite.
  if (!(x1_ > x0_)) x0_ -= 0.5, x1_ = x0_ + 1.0;
  if (!(y1_ > y0_)) y0_ -= 0.5, y1_ = y0_ + 1.0;
}

double SvgAxes::px(double x) const { return left_ + (x - x0_) / (x1_ - x0_) * width_; }
double SvgAxes::py(double y) const { return top_ + height_ - (y - y0_) / (y1_ - y0_) * height_; }

void SvgAxes::draw_y(SvgDocument* doc, std::string_view y_title, int ticks) const {
  const auto ys = nice_ticks(y0_, y1_, ticks);
  const double step = ys.size() > 1 ? ys[1] - ys[0] : 1.0;
  for (double y : ys) {
    doc->line(left_, py(y), left_ + width_, py(y), "#dddddd", 0.5);
    doc->line(left_ - 4, py(y), left_, py(y), "black");
    doc->text(left_ - 6, py(y) + 4, tick_label(y, step), 10, "end");
  }
  doc->rect(left_, top_, width_, height_, "none", "black");
  doc->text(left_ - 42, top_ + height_ / 2, y_title, 12, "middle", -90);
}

void SvgAxes::draw(SvgDocument* doc,
                   std::string_view x_title,
                   std::string_view y_title,
                   int ticks) const {
  const auto xs = nice_ticks(x0_, x1_, ticks);
  const double step = xs.size() > 1 ? xs[1] - xs[0] : 1.0;
  for (double x : xs) {
    doc->line(px(x), top_, px(x), top_ + height_, "#dddddd", 0.5);
    doc->line(px(x), top_ + height_, px(x), top_ + height_ + 4, "black");
    doc->text(px(x), top_ + height_ + 16, tick_label(x, step), 10, "middle");
  }
  draw_y(doc, y_title, ticks);
  doc->text(left_ + width_ / 2, top_ + height_ + 34, x_title, 12, "middle");
}

}  // namespace reachcast
