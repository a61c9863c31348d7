#include "cgda/plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgda/atomic_file.h"
#include "cgda/error.h"

namespace cgda::plot {
namespace {

using Rgb = std::array<unsigned char, 3>;

struct P {
  double x = 0, y = 0;
};

enum class Anchor { start, middle, end };

// What a chart is drawn with: the PNG and the SVG writer each implement it,
// so that both draw one layout.
class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual void line(P a, P b, Rgb c, double width, bool dashed) = 0;
  virtual void polyline(const std::vector<P>& points, Rgb c, double width, bool dashed) = 0;
  virtual void polygon(const std::vector<P>& points, Rgb c, double opacity) = 0;
  virtual void rect(double x, double y, double w, double h, Rgb c, double opacity, bool filled) = 0;
  virtual void circle(P centre, double r, Rgb c, bool hollow) = 0;
  // Text with its baseline at p; `size` in pixels of the font's height.
  virtual void text(P p, const std::string& s, double size, Anchor anchor, bool bold = false,
                    bool vertical = false) = 0;
};

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
  void pad() {
    if (!(hi > lo)) lo -= 0.5, hi += 0.5;
    const double m = 0.05 * (hi - lo);
    lo -= m, hi += m;
  }
};

// A "nice" tick step: 1, 2 or 5 times a power of ten, about `count` ticks.
double tick_step(const Range& r, int count) {
  const double raw = (r.hi - r.lo) / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (raw <= f * p) return f * p;
  return 10 * p;
}

std::string tick_label(double v, double step) {
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step))));
  return fmt::format("{:.{}f}", std::abs(v) < step * 1e-9 ? 0.0 : v, decimals);
}

void check(const Chart& chart) {
  for (const auto& s : chart.series) {
    require(s.x.size() == s.y.size(), fmt::format("plot '{}': series '{}' has {} x and {} y values", chart.title,
                                                  s.name, s.x.size(), s.y.size()));
    require(s.band_low.size() == s.band_high.size() && (s.band_low.empty() || s.band_low.size() == s.x.size()),
            fmt::format("plot '{}': series '{}' has a band of {} and {} values for {} points", chart.title, s.name,
                        s.band_low.size(), s.band_high.size(), s.x.size()));
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      require(std::isfinite(s.x[i]) && std::isfinite(s.y[i]),
              fmt::format("plot '{}': series '{}' point {} is not finite", chart.title, s.name, i));
      if (!s.band_low.empty())
        require(std::isfinite(s.band_low[i]) && std::isfinite(s.band_high[i]),
                fmt::format("plot '{}': series '{}' band at point {} is not finite", chart.title, s.name, i));
    }
  }
  for (const auto& m : chart.marks)
    require(std::isfinite(m.x), fmt::format("plot '{}': mark '{}' is not finite", chart.title, m.label));
}

constexpr Rgb kBlack{0, 0, 0}, kGrey{225, 225, 225}, kMarkGrey{110, 110, 110};
constexpr double kBandOpacity = 0.18;

void draw_chart(Canvas& canvas, const Chart& chart, int top, int width, int height) {
  const double left = 80, right = 250, head = 44, foot = chart.note.empty() ? 50 : 70;
  const double ax = left, ay = top + head, aw = width - left - right, ah = height - head - foot;

  Range rx, ry;
  for (const auto& s : chart.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      rx.add(s.x[i]), ry.add(s.y[i]);
      if (!s.band_low.empty()) ry.add(s.band_low[i]), ry.add(s.band_high[i]);
    }
  }
  for (const auto& m : chart.marks) rx.add(m.x);
  if (!std::isfinite(rx.lo)) rx = {0, 1};
  if (!std::isfinite(ry.lo)) ry = {0, 1};
  rx.pad(), ry.pad();
  const auto px = [&](double x) { return ax + (x - rx.lo) / (rx.hi - rx.lo) * aw; };
  const auto py = [&](double y) { return ay + ah - (y - ry.lo) / (ry.hi - ry.lo) * ah; };
  const auto pt = [&](double x, double y) { return P{px(x), py(y)}; };

  canvas.text({left, top + 24.0}, chart.title, 15, Anchor::start, true);
  for (const auto& [r, vertical] : {std::pair{rx, true}, std::pair{ry, false}}) {
    const double step = tick_step(r, vertical ? 8 : 5);
    for (double v = std::ceil(r.lo / step) * step; v <= r.hi; v += step) {
      const auto label = tick_label(v, step);
      if (vertical) {
        const double x = px(v);
        canvas.line({x, ay}, {x, ay + ah}, kGrey, 1, false);
        canvas.text({x, ay + ah + 16}, label, 11, Anchor::middle);
      } else {
        const double y = py(v);
        canvas.line({ax, y}, {ax + aw, y}, kGrey, 1, false);
        canvas.text({ax - 6, y + 4}, label, 11, Anchor::end);
      }
    }
  }
  canvas.text({ax + aw / 2, ay + ah + 36}, chart.x_label, 12, Anchor::middle);
  canvas.text({16, ay + ah / 2}, chart.y_label, 12, Anchor::middle, false, true);
  if (!chart.note.empty()) canvas.text({ax, top + height - 12.0}, chart.note, 10.5, Anchor::start);

  // Bands first, so that every line is drawn over every band.
  for (const auto& s : chart.series) {
    if (s.band_low.empty() || s.x.empty()) continue;
    std::vector<P> outline;
    for (std::size_t i = 0; i < s.x.size(); ++i) outline.push_back(pt(s.x[i], s.band_high[i]));
    for (std::size_t i = s.x.size(); i-- > 0;) outline.push_back(pt(s.x[i], s.band_low[i]));
    canvas.polygon(outline, s.rgb, kBandOpacity);
  }
  for (const auto& m : chart.marks) {
    const double x = px(m.x);
    canvas.line({x, ay}, {x, ay + ah}, kMarkGrey, 1.5, true);
    canvas.text({x + 4, ay + 14}, m.label, 11, Anchor::start);
  }
  for (const auto& s : chart.series) {
    std::vector<P> points;
    for (std::size_t i = 0; i < s.x.size(); ++i) points.push_back(pt(s.x[i], s.y[i]));
    if (s.line && points.size() > 1) canvas.polyline(points, s.rgb, 2, s.dashed);
    if (s.markers)
      for (const auto& p : points) canvas.circle(p, s.hollow ? 4.5 : 3.5, s.rgb, s.hollow);
  }
  canvas.rect(ax, ay, aw, ah, kBlack, 1, false);

  // The legend: each entry's swatch as the series is drawn (band, dashes,
  // markers).
  double ly = ay + 12;
  const double lx = ax + aw + 14;
  for (const auto& s : chart.series) {
    if (s.name.empty()) continue;
    if (!s.band_low.empty()) canvas.rect(lx, ly - 10, 28, 12, s.rgb, kBandOpacity, true);
    if (s.line && s.x.size() > 1) canvas.line({lx, ly - 4}, {lx + 28, ly - 4}, s.rgb, 2, s.dashed);
    if (s.markers) canvas.circle({lx + 14, ly - 4}, s.hollow ? 4.5 : 3.5, s.rgb, s.hollow);
    canvas.text({lx + 36, ly}, s.name, 11.5, Anchor::start);
    ly += 19;
  }
}

// ---------------------------------------------------------------- PNG

class PngCanvas final : public Canvas {
 public:
  PngCanvas(int width, int height) : img_(height, width, CV_8UC3, cv::Scalar(255, 255, 255)) {}
  const cv::Mat& image() const { return img_; }

  void line(P a, P b, Rgb c, double width, bool dashed) override {
    const int w = std::max(1, static_cast<int>(std::lround(width)));
    if (!dashed) {
      cv::line(img_, cvp(a), cvp(b), bgr(c), w, cv::LINE_AA);
      return;
    }
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    for (double t = 0; t < len; t += 12) {
      const double u = t / len, v = std::min(1.0, (t + 7) / len);
      cv::line(img_, cvp({a.x + (b.x - a.x) * u, a.y + (b.y - a.y) * u}),
               cvp({a.x + (b.x - a.x) * v, a.y + (b.y - a.y) * v}), bgr(c), w, cv::LINE_AA);
    }
  }
  void polyline(const std::vector<P>& points, Rgb c, double width, bool dashed) override {
    for (std::size_t i = 1; i < points.size(); ++i) line(points[i - 1], points[i], c, width, dashed);
  }
  void polygon(const std::vector<P>& points, Rgb c, double opacity) override {
    std::vector<cv::Point> poly;
    for (const auto& p : points) poly.push_back(cvp(p));
    cv::Mat overlay = img_.clone();
    cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{poly}, bgr(c), cv::LINE_AA);
    cv::addWeighted(overlay, opacity, img_, 1 - opacity, 0, img_);
  }
  void rect(double x, double y, double w, double h, Rgb c, double opacity, bool filled) override {
    const cv::Rect r(cvp({x, y}), cvp({x + w, y + h}));
    if (!filled) {
      cv::rectangle(img_, r, bgr(c), 1);
      return;
    }
    cv::Mat overlay = img_.clone();
    cv::rectangle(overlay, r, bgr(c), cv::FILLED);
    cv::addWeighted(overlay, opacity, img_, 1 - opacity, 0, img_);
  }
  void circle(P centre, double r, Rgb c, bool hollow) override {
    const int radius = static_cast<int>(std::lround(r));
    if (hollow) {
      cv::circle(img_, cvp(centre), radius, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
      cv::circle(img_, cvp(centre), radius, bgr(c), 2, cv::LINE_AA);
    } else {
      cv::circle(img_, cvp(centre), radius, bgr(c), cv::FILLED, cv::LINE_AA);
    }
  }
  void text(P p, const std::string& s, double size, Anchor anchor, bool bold, bool vertical) override {
    // Hershey fonts have no Unicode: the raster copy says "+-" for "±".
    std::string ascii;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.compare(i, 2, "\xC2\xB1") == 0) ascii += "+-", ++i;
      else if (s.compare(i, 3, "\xE2\x80\x93") == 0) ascii += "-", i += 2;
      else if (static_cast<unsigned char>(s[i]) < 0x80) ascii += s[i];
    }
    const double scale = size / 26.0;
    const int thickness = bold ? 2 : 1;
    int baseline = 0;
    const cv::Size extent = cv::getTextSize(ascii, kFont, scale, thickness, &baseline);
    if (vertical) {
      // Rotated a quarter turn: drawn on its own image, transposed and flipped.
      cv::Mat strip(extent.height + baseline + 2, extent.width + 2, CV_8UC3, cv::Scalar(255, 255, 255));
      cv::putText(strip, ascii, {1, extent.height + 1}, kFont, scale, cv::Scalar(0, 0, 0), thickness, cv::LINE_AA);
      cv::Mat turned;
      cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
      const int x0 = static_cast<int>(std::lround(p.x)) - turned.cols / 2;
      const int y0 = static_cast<int>(std::lround(p.y)) - turned.rows / 2;
      const cv::Rect target = cv::Rect(x0, y0, turned.cols, turned.rows) & cv::Rect(0, 0, img_.cols, img_.rows);
      if (target.area() > 0)
        turned(cv::Rect(target.x - x0, target.y - y0, target.width, target.height)).copyTo(img_(target));
      return;
    }
    double x = p.x;
    if (anchor == Anchor::middle) x -= extent.width / 2.0;
    if (anchor == Anchor::end) x -= extent.width;
    cv::putText(img_, ascii, cvp({x, p.y}), kFont, scale, cv::Scalar(0, 0, 0), thickness, cv::LINE_AA);
  }

 private:
  static constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
  static cv::Point cvp(P p) { return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))}; }
  static cv::Scalar bgr(Rgb c) { return cv::Scalar(c[2], c[1], c[0]); }
  cv::Mat img_;
};

// ---------------------------------------------------------------- SVG

std::string escaped(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

class SvgCanvas final : public Canvas {
 public:
  std::ostringstream out;

  void line(P a, P b, Rgb c, double width, bool dashed) override {
    out << fmt::format(R"(<line x1="{:.2f}" y1="{:.2f}" x2="{:.2f}" y2="{:.2f}" stroke="{}" stroke-width="{}"{}/>)",
                       a.x, a.y, b.x, b.y, hex(c), width, dashed ? R"( stroke-dasharray="7 5")" : "")
        << "\n";
  }
  void polyline(const std::vector<P>& points, Rgb c, double width, bool dashed) override {
    out << fmt::format(R"(<polyline class="line" points="{}" fill="none" stroke="{}" stroke-width="{}" )"
                       R"(stroke-linejoin="round"{}/>)",
                       coords(points), hex(c), width, dashed ? R"( stroke-dasharray="7 5")" : "")
        << "\n";
  }
  void polygon(const std::vector<P>& points, Rgb c, double opacity) override {
    out << fmt::format(R"(<polygon class="band" points="{}" fill="{}" fill-opacity="{}" stroke="none"/>)",
                       coords(points), hex(c), opacity)
        << "\n";
  }
  void rect(double x, double y, double w, double h, Rgb c, double opacity, bool filled) override {
    if (filled)
      out << fmt::format(R"(<rect x="{:.2f}" y="{:.2f}" width="{:.2f}" height="{:.2f}" fill="{}" fill-opacity="{}"/>)",
                         x, y, w, h, hex(c), opacity);
    else
      out << fmt::format(R"(<rect x="{:.2f}" y="{:.2f}" width="{:.2f}" height="{:.2f}" fill="none" stroke="{}"/>)",
                         x, y, w, h, hex(c));
    out << "\n";
  }
  void circle(P centre, double r, Rgb c, bool hollow) override {
    if (hollow)
      out << fmt::format(R"(<circle cx="{:.2f}" cy="{:.2f}" r="{}" fill="white" stroke="{}" stroke-width="1.8"/>)",
                         centre.x, centre.y, r, hex(c));
    else
      out << fmt::format(R"(<circle cx="{:.2f}" cy="{:.2f}" r="{}" fill="{}"/>)", centre.x, centre.y, r, hex(c));
    out << "\n";
  }
  void text(P p, const std::string& s, double size, Anchor anchor, bool bold, bool vertical) override {
    const char* a = anchor == Anchor::start ? "start" : anchor == Anchor::middle ? "middle" : "end";
    std::string attrs = fmt::format(R"(x="{:.2f}" y="{:.2f}" font-size="{}" text-anchor="{}")", p.x, p.y, size,
                                    vertical ? "middle" : a);
    if (bold) attrs += R"( font-weight="bold")";
    if (vertical) attrs += fmt::format(" transform=\"rotate(-90 {:.2f} {:.2f})\"", p.x, p.y);
    out << "<text " << attrs << ">" << escaped(s) << "</text>\n";
  }

 private:
  static std::string hex(Rgb c) { return fmt::format("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]); }
  static std::string coords(const std::vector<P>& points) {
    std::string s;
    for (const auto& p : points) s += fmt::format("{}{:.2f},{:.2f}", s.empty() ? "" : " ", p.x, p.y);
    return s;
  }
};

}  // namespace

std::array<unsigned char, 3> color(int i) {
  static constexpr std::array<std::array<unsigned char, 3>, 6> palette{
      {{0, 0, 0}, {214, 39, 40}, {31, 119, 180}, {44, 160, 44}, {255, 127, 14}, {148, 103, 189}}};
  return palette[static_cast<std::size_t>(i) % palette.size()];
}

void write_png(const std::vector<Chart>& charts, const std::filesystem::path& file, int width, int chart_height) {
  require(!charts.empty(), fmt::format("plot {}: nothing to draw", file.string()));
  for (const auto& chart : charts) check(chart);
  PngCanvas canvas(width, chart_height * static_cast<int>(charts.size()));
  for (std::size_t i = 0; i < charts.size(); ++i)
    draw_chart(canvas, charts[i], static_cast<int>(i) * chart_height, width, chart_height);
  // Encoded in memory, so that the one atomic writer puts it on disk.
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", canvas.image(), png))
    throw Error(fmt::format("{}: cannot write the plot: PNG encoding failed", file.string()));
  write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()), "the plot");
}

std::string to_svg(const std::vector<Chart>& charts, int width, int chart_height) {
  require(!charts.empty(), "plot: nothing to draw");
  for (const auto& chart : charts) check(chart);
  const int height = chart_height * static_cast<int>(charts.size());
  SvgCanvas canvas;
  canvas.out << R"(<?xml version="1.0" encoding="UTF-8"?>)" << "\n"
             << fmt::format(R"(<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{}" height="{}" )"
                            R"(viewBox="0 0 {} {}" font-family="DejaVu Sans, Helvetica, Arial, sans-serif">)",
                            width, height, width, height)
             << "\n"
             << fmt::format(R"(<rect x="0" y="0" width="{}" height="{}" fill="white"/>)", width, height) << "\n";
  for (std::size_t i = 0; i < charts.size(); ++i) {
    canvas.out << "<g>\n";
    draw_chart(canvas, charts[i], static_cast<int>(i) * chart_height, width, chart_height);
    canvas.out << "</g>\n";
  }
  canvas.out << "</svg>\n";
  return canvas.out.str();
}

void write_svg(const std::vector<Chart>& charts, const std::filesystem::path& file, int width, int chart_height) {
  require(!charts.empty(), fmt::format("plot {}: nothing to draw", file.string()));
  write_file_atomically(file, to_svg(charts, width, chart_height), "the plot");
}

}  // namespace cgda::plot
