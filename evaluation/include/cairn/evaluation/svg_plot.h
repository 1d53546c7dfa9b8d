#pragma once
// A small, dependency-free SVG line-plot writer for the evaluation commands (`cairn eval`).
// The output is one self-contained SVG file (no scripts, fonts or external assets): axes with
// "nice" tick labels, optional equal axis scaling (for top views in metres), polylines, line
// segments, horizontal reference lines, point markers, a legend and a title.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace cairn::evaluation {

struct SvgStyle {
  std::string color = "#1f77b4";  // any SVG colour
  double width = 1.5;             // stroke width, px
  double opacity = 1.0;
  bool dashed = false;
};

class SvgPlot {
 public:
  // Canvas size in pixels.
  SvgPlot(double width_px, double height_px) : width_(width_px), height_(height_px) {}

  void SetTitle(std::string title) { title_ = std::move(title); }
  void SetSubtitle(std::string subtitle) { subtitle_ = std::move(subtitle); }
  void SetXLabel(std::string label) { x_label_ = std::move(label); }
  void SetYLabel(std::string label) { y_label_ = std::move(label); }
  // One data unit spans the same number of pixels on both axes (for top views).
  void SetEqualAspect(bool equal) { equal_aspect_ = equal; }
  // Include y = 0 in the vertical range (for error plots).
  void SetIncludeZeroY(bool include) { include_zero_y_ = include; }

  // A polyline in data coordinates. A point with a NaN coordinate breaks the line (a gap).
  // An empty legend label keeps the series out of the legend.
  void AddLine(std::vector<Eigen::Vector2d> points, const SvgStyle& style,
               const std::string& legend);
  // Independent segments (e.g. error lines between matched points), drawn as one path.
  void AddSegments(std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segments,
                   const SvgStyle& style, const std::string& legend);
  // A horizontal line across the plot at data height y.
  void AddHorizontalLine(double y, const SvgStyle& style, const std::string& legend);
  // A circular marker of `radius_px` at a data point.
  void AddMarker(const Eigen::Vector2d& point, double radius_px, const SvgStyle& style,
                 const std::string& legend);

  // The complete SVG document.
  std::string Render() const;
  // Writes Render() to `path`; throws cairn::InputError if the file cannot be written.
  void Write(const std::string& path) const;

 private:
  enum class Kind { kLine, kSegments, kHorizontal, kMarker };
  struct Series {
    Kind kind;
    std::vector<Eigen::Vector2d> points;  // kSegments: pairs of consecutive points
    double value = 0.0;                   // kHorizontal: y; kMarker: radius
    SvgStyle style;
    std::string legend;
  };

  double width_;
  double height_;
  std::string title_;
  std::string subtitle_;
  std::string x_label_;
  std::string y_label_;
  bool equal_aspect_ = false;
  bool include_zero_y_ = false;
  std::vector<Series> series_;
};

// Escapes text for use in SVG/XML character data and attribute values.
std::string XmlEscape(const std::string& text);
// Appends the entity of '&', '<' or '>' (the characters that start markup in XML, HTML and the HTML
// that Markdown passes through) and returns true; returns false for any other character.
bool AppendMarkupEntity(char c, std::string& out);

}  // namespace cairn::evaluation
