#include "cgda/plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgda/atomic_file.h"
#include "cgda/error.h"

namespace cgda::plot {
namespace {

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

void draw_chart(cv::Mat& img, const Chart& chart, int top, int width, int height) {
  const int left = 80, right = 240, head = 52, foot = 50;
  const cv::Rect area(left, top + head, width - left - right, height - head - foot);
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar black(0, 0, 0), grey(225, 225, 225);

  Range rx, ry;
  for (const auto& s : chart.series) {
    require(s.x.size() == s.y.size(), fmt::format("plot '{}': series '{}' has {} x and {} y values", chart.title,
                                                  s.name, s.x.size(), s.y.size()));
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      require(std::isfinite(s.x[i]) && std::isfinite(s.y[i]),
              fmt::format("plot '{}': series '{}' point {} is not finite", chart.title, s.name, i));
      rx.add(s.x[i]), ry.add(s.y[i]);
    }
  }
  if (!std::isfinite(rx.lo)) rx = {0, 1}, ry = {0, 1};
  rx.pad(), ry.pad();
  const auto px = [&](double x) { return area.x + (x - rx.lo) / (rx.hi - rx.lo) * area.width; };
  const auto py = [&](double y) { return area.y + area.height - (y - ry.lo) / (ry.hi - ry.lo) * area.height; };
  const auto pt = [&](double x, double y) { return cv::Point(cvRound(px(x)), cvRound(py(y))); };

  cv::putText(img, chart.title, {left, top + 22}, font, 0.6, black, 1, cv::LINE_AA);
  for (const auto& [r, vertical] : {std::pair{rx, true}, std::pair{ry, false}}) {
    const double step = tick_step(r, vertical ? 8 : 5);
    for (double v = std::ceil(r.lo / step) * step; v <= r.hi; v += step) {
      const auto label = tick_label(v, step);
      if (vertical) {
        const int x = cvRound(px(v));
        cv::line(img, {x, area.y}, {x, area.y + area.height}, grey, 1);
        cv::putText(img, label, {x - 12, area.y + area.height + 18}, font, 0.4, black, 1, cv::LINE_AA);
      } else {
        const int y = cvRound(py(v));
        cv::line(img, {area.x, y}, {area.x + area.width, y}, grey, 1);
        cv::putText(img, label, {8, y + 4}, font, 0.4, black, 1, cv::LINE_AA);
      }
    }
  }
  cv::rectangle(img, area, black, 1);
  cv::putText(img, chart.x_label, {area.x + area.width / 2 - 40, top + height - 12}, font, 0.45, black, 1,
              cv::LINE_AA);
  cv::putText(img, chart.y_label, {8, area.y - 8}, font, 0.45, black, 1, cv::LINE_AA);

  int legend_y = area.y + 14;
  for (const auto& s : chart.series) {
    const cv::Scalar c(s.rgb[2], s.rgb[1], s.rgb[0]);
    for (std::size_t i = 1; i < s.x.size(); ++i) {
      const cv::Point a = pt(s.x[i - 1], s.y[i - 1]), b = pt(s.x[i], s.y[i]);
      if (!s.dashed) {
        cv::line(img, a, b, c, 2, cv::LINE_AA);
        continue;
      }
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      for (double t = 0; t < len; t += 12) {
        const double u = t / len, v = std::min(1.0, (t + 6) / len);
        cv::line(img, a + (b - a) * u, a + (b - a) * v, c, 2, cv::LINE_AA);
      }
    }
    if (s.markers)
      for (std::size_t i = 0; i < s.x.size(); ++i) cv::circle(img, pt(s.x[i], s.y[i]), 4, c, cv::FILLED, cv::LINE_AA);
    const int lx = area.x + area.width + 12;
    cv::line(img, {lx, legend_y - 4}, {lx + 24, legend_y - 4}, c, 2, cv::LINE_AA);
    cv::putText(img, s.name, {lx + 30, legend_y}, font, 0.45, black, 1, cv::LINE_AA);
    legend_y += 20;
  }
}

}  // namespace

std::array<unsigned char, 3> color(int i) {
  static constexpr std::array<std::array<unsigned char, 3>, 6> palette{
      {{0, 0, 0}, {214, 39, 40}, {31, 119, 180}, {44, 160, 44}, {255, 127, 14}, {148, 103, 189}}};
  return palette[static_cast<std::size_t>(i) % palette.size()];
}

void write_png(const std::vector<Chart>& charts, const std::filesystem::path& file, int width, int chart_height) {
  require(!charts.empty(), fmt::format("plot {}: nothing to draw", file.string()));
  cv::Mat img(chart_height * static_cast<int>(charts.size()), width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < charts.size(); ++i)
    draw_chart(img, charts[i], static_cast<int>(i) * chart_height, width, chart_height);
  // Encoded in memory, so that the one atomic writer puts it on disk.
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png))
    throw Error(fmt::format("{}: cannot write the plot: PNG encoding failed", file.string()));
  write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()), "the plot");
}

}  // namespace cgda::plot
