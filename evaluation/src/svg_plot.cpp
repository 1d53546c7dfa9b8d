#include "cairn/evaluation/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "cairn/graph/error.h"

namespace cairn::evaluation {
namespace {

constexpr double kMarginLeft = 78.0;
constexpr double kMarginRight = 28.0;
constexpr double kMarginTop = 72.0;
constexpr double kMarginBottom = 58.0;
constexpr const char* kFont = "DejaVu Sans, Helvetica, Arial, sans-serif";

std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  std::string s(buffer);
  // Trim trailing zeros ("12.50" -> "12.5", "3.00" -> "3").
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` intervals.
double NiceStep(double range, int target) {
  const double raw = range / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  double nice = 10.0;
  if (fraction <= 1.0) {
    nice = 1.0;
  } else if (fraction <= 2.0) {
    nice = 2.0;
  } else if (fraction <= 5.0) {
    nice = 5.0;
  }
  return nice * magnitude;
}

std::string TickLabel(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.*f", std::min(decimals, 9), value);
  std::string s(buffer);
  if (s.find_first_not_of("-0.") == std::string::npos) s = "0";  // "-0.00" -> "0"
  return s;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Valid() const { return lo <= hi; }
  double Size() const { return hi - lo; }
};

std::string StrokeAttributes(const SvgStyle& style) {
  std::ostringstream os;
  os << "fill=\"none\" stroke=\"" << XmlEscape(style.color) << "\" stroke-width=\""
     << Num(style.width) << "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  if (style.opacity < 1.0) os << " stroke-opacity=\"" << Num(style.opacity) << "\"";
  if (style.dashed)
    os << " stroke-dasharray=\"" << Num(4 * style.width) << " " << Num(3 * style.width) << "\"";
  return os.str();
}

}  // namespace

bool AppendMarkupEntity(char c, std::string& out) {
  switch (c) {
    case '&':
      out += "&amp;";
      return true;
    case '<':
      out += "&lt;";
      return true;
    case '>':
      out += "&gt;";
      return true;
    default:
      return false;
  }
}

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (AppendMarkupEntity(c, out)) continue;
    switch (c) {
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') out += c;
    }
  }
  return out;
}

void SvgPlot::AddLine(std::vector<Eigen::Vector2d> points, const SvgStyle& style,
                      const std::string& legend) {
  series_.push_back({Kind::kLine, std::move(points), 0.0, style, legend});
}

void SvgPlot::AddSegments(std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segments,
                          const SvgStyle& style, const std::string& legend) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(2 * segments.size());
  for (const auto& [a, b] : segments) {
    points.push_back(a);
    points.push_back(b);
  }
  series_.push_back({Kind::kSegments, std::move(points), 0.0, style, legend});
}

void SvgPlot::AddHorizontalLine(double y, const SvgStyle& style, const std::string& legend) {
  series_.push_back({Kind::kHorizontal, {}, y, style, legend});
}

void SvgPlot::AddMarker(const Eigen::Vector2d& point, double radius_px, const SvgStyle& style,
                        const std::string& legend) {
  series_.push_back({Kind::kMarker, {point}, radius_px, style, legend});
}

std::string SvgPlot::Render() const {
  // ---- data ranges ----
  Range xr;
  Range yr;
  for (const Series& s : series_) {
    for (const Eigen::Vector2d& p : s.points) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
      xr.Add(p.x());
      yr.Add(p.y());
    }
    if (s.kind == Kind::kHorizontal) yr.Add(s.value);
  }
  if (!xr.Valid()) xr.lo = 0.0, xr.hi = 1.0;
  if (!yr.Valid()) yr.lo = 0.0, yr.hi = 1.0;
  if (include_zero_y_) yr.Add(0.0);
  auto widen = [](Range* r) {
    if (r->Size() <= 0.0) {
      const double half = std::max(0.5, 0.05 * std::abs(r->lo));
      r->lo -= half;
      r->hi += half;
    }
  };
  widen(&xr);
  widen(&yr);
  // 4% padding around the data (none below a zero baseline).
  const double px = 0.04 * xr.Size();
  const double py = 0.04 * yr.Size();
  xr.lo -= px;
  xr.hi += px;
  if (!(include_zero_y_ && yr.lo == 0.0)) yr.lo -= py;
  yr.hi += py;

  const double left = kMarginLeft;
  const double top = kMarginTop;
  const double plot_w = std::max(50.0, width_ - kMarginLeft - kMarginRight);
  const double plot_h = std::max(50.0, height_ - kMarginTop - kMarginBottom);
  if (equal_aspect_) {
    const double scale = std::min(plot_w / xr.Size(), plot_h / yr.Size());
    const double grow_x = (plot_w / scale - xr.Size()) / 2.0;
    const double grow_y = (plot_h / scale - yr.Size()) / 2.0;
    xr.lo -= grow_x;
    xr.hi += grow_x;
    yr.lo -= grow_y;
    yr.hi += grow_y;
  }
  const double sx = plot_w / xr.Size();
  const double sy = plot_h / yr.Size();
  auto X = [&](double x) { return left + (x - xr.lo) * sx; };
  auto Y = [&](double y) { return top + plot_h - (y - yr.lo) * sy; };

  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Num(width_) << "\" height=\""
      << Num(height_) << "\" viewBox=\"0 0 " << Num(width_) << " " << Num(height_)
      << "\" font-family=\"" << kFont << "\">\n";
  svg << "<rect x=\"0\" y=\"0\" width=\"" << Num(width_) << "\" height=\"" << Num(height_)
      << "\" fill=\"#ffffff\"/>\n";
  svg << "<defs><clipPath id=\"plot-area\"><rect x=\"" << Num(left) << "\" y=\"" << Num(top)
      << "\" width=\"" << Num(plot_w) << "\" height=\"" << Num(plot_h)
      << "\"/></clipPath></defs>\n";

  // ---- title ----
  if (!title_.empty()) {
    svg << "<text x=\"" << Num(width_ / 2) << "\" y=\"28\" text-anchor=\"middle\" "
        << "font-size=\"18\" font-weight=\"bold\" fill=\"#222222\">" << XmlEscape(title_)
        << "</text>\n";
  }
  if (!subtitle_.empty()) {
    svg << "<text x=\"" << Num(width_ / 2) << "\" y=\"50\" text-anchor=\"middle\" "
        << "font-size=\"12\" fill=\"#666666\">" << XmlEscape(subtitle_) << "</text>\n";
  }

  // ---- grid, ticks and tick labels ----
  svg << "<rect x=\"" << Num(left) << "\" y=\"" << Num(top) << "\" width=\"" << Num(plot_w)
      << "\" height=\"" << Num(plot_h) << "\" fill=\"#fbfbfd\" stroke=\"none\"/>\n";
  const int x_ticks = std::max(3, static_cast<int>(plot_w / 110.0));
  const int y_ticks = std::max(3, static_cast<int>(plot_h / 70.0));
  double x_step = NiceStep(xr.Size(), x_ticks);
  double y_step = NiceStep(yr.Size(), y_ticks);
  if (equal_aspect_) x_step = y_step = std::max(x_step, y_step);  // same grid spacing both ways
  svg << "<g stroke=\"#e3e3ea\" stroke-width=\"1\">\n";
  std::ostringstream labels;
  labels << "<g font-size=\"11\" fill=\"#444444\">\n";
  for (double v = std::ceil(xr.lo / x_step) * x_step; v <= xr.hi + 1e-9 * x_step; v += x_step) {
    const double x = X(v);
    svg << "<line x1=\"" << Num(x) << "\" y1=\"" << Num(top) << "\" x2=\"" << Num(x) << "\" y2=\""
        << Num(top + plot_h) << "\"/>\n";
    labels << "<text x=\"" << Num(x) << "\" y=\"" << Num(top + plot_h + 16)
           << "\" text-anchor=\"middle\">" << TickLabel(v, x_step) << "</text>\n";
  }
  for (double v = std::ceil(yr.lo / y_step) * y_step; v <= yr.hi + 1e-9 * y_step; v += y_step) {
    const double y = Y(v);
    svg << "<line x1=\"" << Num(left) << "\" y1=\"" << Num(y) << "\" x2=\"" << Num(left + plot_w)
        << "\" y2=\"" << Num(y) << "\"/>\n";
    labels << "<text x=\"" << Num(left - 7) << "\" y=\"" << Num(y + 4) << "\" text-anchor=\"end\">"
           << TickLabel(v, y_step) << "</text>\n";
  }
  svg << "</g>\n";
  labels << "</g>\n";
  svg << labels.str();
  svg << "<rect x=\"" << Num(left) << "\" y=\"" << Num(top) << "\" width=\"" << Num(plot_w)
      << "\" height=\"" << Num(plot_h) << "\" fill=\"none\" stroke=\"#888888\"/>\n";
  if (!x_label_.empty()) {
    svg << "<text x=\"" << Num(left + plot_w / 2) << "\" y=\"" << Num(height_ - 16)
        << "\" text-anchor=\"middle\" font-size=\"13\" fill=\"#222222\">" << XmlEscape(x_label_)
        << "</text>\n";
  }
  if (!y_label_.empty()) {
    const double yx = 20.0;
    const double yy = top + plot_h / 2;
    svg << "<text x=\"" << Num(yx) << "\" y=\"" << Num(yy) << "\" transform=\"rotate(-90 "
        << Num(yx) << " " << Num(yy) << ")\" text-anchor=\"middle\" font-size=\"13\" "
        << "fill=\"#222222\">" << XmlEscape(y_label_) << "</text>\n";
  }

  // ---- data ----
  svg << "<g clip-path=\"url(#plot-area)\">\n";
  for (const Series& s : series_) {
    switch (s.kind) {
      case Kind::kLine: {
        // Drop points closer than 0.3 px to the last one drawn: keeps big files small.
        std::ostringstream d;
        bool pen_down = false;
        double last_x = 0.0;
        double last_y = 0.0;
        std::size_t drawn = 0;
        for (std::size_t k = 0; k < s.points.size(); ++k) {
          const Eigen::Vector2d& p = s.points[k];
          if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
            pen_down = false;
            continue;
          }
          const double x = X(p.x());
          const double y = Y(p.y());
          const bool is_last = k + 1 == s.points.size() || !std::isfinite(s.points[k + 1].x()) ||
                               !std::isfinite(s.points[k + 1].y());
          if (pen_down && !is_last && std::hypot(x - last_x, y - last_y) < 0.3) continue;
          d << (pen_down ? " L" : (drawn == 0 ? "M" : " M")) << Num(x) << " " << Num(y);
          pen_down = true;
          last_x = x;
          last_y = y;
          ++drawn;
        }
        if (drawn > 0) {
          svg << "<path d=\"" << d.str() << "\" " << StrokeAttributes(s.style) << "/>\n";
        }
        break;
      }
      case Kind::kSegments: {
        std::ostringstream d;
        for (std::size_t k = 0; k + 1 < s.points.size(); k += 2) {
          const Eigen::Vector2d& a = s.points[k];
          const Eigen::Vector2d& b = s.points[k + 1];
          if (!a.allFinite() || !b.allFinite()) continue;
          d << (k == 0 ? "M" : " M") << Num(X(a.x())) << " " << Num(Y(a.y())) << " L"
            << Num(X(b.x())) << " " << Num(Y(b.y()));
        }
        if (d.tellp() > 0) {
          svg << "<path d=\"" << d.str() << "\" " << StrokeAttributes(s.style) << "/>\n";
        }
        break;
      }
      case Kind::kHorizontal: {
        const double y = Y(s.value);
        svg << "<line x1=\"" << Num(left) << "\" y1=\"" << Num(y) << "\" x2=\""
            << Num(left + plot_w) << "\" y2=\"" << Num(y) << "\" " << StrokeAttributes(s.style)
            << "/>\n";
        break;
      }
      case Kind::kMarker: {
        const Eigen::Vector2d& p = s.points.front();
        if (!p.allFinite()) break;
        svg << "<circle cx=\"" << Num(X(p.x())) << "\" cy=\"" << Num(Y(p.y())) << "\" r=\""
            << Num(s.value) << "\" fill=\"" << XmlEscape(s.style.color)
            << "\" stroke=\"#ffffff\" stroke-width=\"1.5\"/>\n";
        break;
      }
    }
  }
  svg << "</g>\n";

  // ---- legend (top-left inside the plot) ----
  std::vector<const Series*> entries;
  for (const Series& s : series_) {
    if (!s.legend.empty()) entries.push_back(&s);
  }
  if (!entries.empty()) {
    std::size_t longest = 0;
    for (const Series* s : entries) longest = std::max(longest, s->legend.size());
    const double row = 18.0;
    const double box_w = 44.0 + 6.6 * static_cast<double>(longest);
    const double box_h = 8.0 + row * static_cast<double>(entries.size());
    const double bx = left + 10.0;
    const double by = top + 10.0;
    svg << "<g font-size=\"12\" fill=\"#222222\">\n";
    svg << "<rect x=\"" << Num(bx) << "\" y=\"" << Num(by) << "\" width=\"" << Num(box_w)
        << "\" height=\"" << Num(box_h) << "\" rx=\"4\" fill=\"#ffffff\" fill-opacity=\"0.88\" "
        << "stroke=\"#cccccc\"/>\n";
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const Series& s = *entries[k];
      const double cy = by + 4.0 + row * (static_cast<double>(k) + 0.5);
      if (s.kind == Kind::kMarker) {
        svg << "<circle cx=\"" << Num(bx + 20) << "\" cy=\"" << Num(cy) << "\" r=\""
            << Num(std::min(5.0, s.value)) << "\" fill=\"" << XmlEscape(s.style.color) << "\"/>\n";
      } else {
        SvgStyle sample = s.style;
        sample.width = std::max(sample.width, 2.0);
        sample.opacity = std::max(sample.opacity, 0.8);
        svg << "<line x1=\"" << Num(bx + 8) << "\" y1=\"" << Num(cy) << "\" x2=\"" << Num(bx + 32)
            << "\" y2=\"" << Num(cy) << "\" " << StrokeAttributes(sample) << "/>\n";
      }
      svg << "<text x=\"" << Num(bx + 40) << "\" y=\"" << Num(cy + 4) << "\">"
          << XmlEscape(s.legend) << "</text>\n";
    }
    svg << "</g>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

void SvgPlot::Write(const std::string& path) const {
  std::ofstream file(path);
  if (!file) throw InputError("cannot write plot file '" + path + "'");
  file << Render();
  file.flush();
  if (!file) throw InputError("error while writing plot file '" + path + "'");
}

}  // namespace cairn::evaluation
