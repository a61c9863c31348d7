#include "painted_area.h"

#include <algorithm>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "cgda/error.h"

namespace cgda::features {

void PaintedAreaOptions::visit(Keys& keys) {
  keys("rows", rows, "grid rows of the wall (must match the world's wall.rows)", {.min = 1, .max = 256});
  keys("cols", cols, "grid columns", {.min = 1, .max = 256});
  keys("brightness_threshold", brightness_threshold, "of 0-255: wall pixels are brighter than this (max channel)",
       {.min = 1, .max = 254});
  keys("saturation_threshold", saturation_threshold,
       "of 0-255: a cell is painted when its max - min channel exceeds this", {.min = 1, .max = 254});
  keys("min_wall_fraction", min_wall_fraction,
       "of the image area; a smaller bright region is \"no wall found\" (an error)", {.min = 1e-6, .max = 1});
}

PaintedArea::PaintedArea(const Config& c) : options_(read_keys<PaintedAreaOptions>(c)) {}

PluginDescription PaintedArea::describe() {
  return {"The painted wall percentage from a camera image: finds the wall, rectifies it to a grid, counts "
          "saturated cells",
          declared_keys<PaintedAreaOptions>(),
          {"painted_percent"}};
}

namespace {

// The bounding box, grown by `margin` and cut to the frame, of the pixels
// whose brightest channel exceeds `level`; empty when there is none.
cv::Rect bright_region(const Image& image, int level, int margin) {
  const int w = image.width, h = image.height;
  int lo_x = w, hi_x = -1, lo_y = h, hi_y = -1;
  const std::uint8_t* px = image.rgb.data();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x, px += 3)
      if (std::max({px[0], px[1], px[2]}) > level) {
        lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
        lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
      }
  if (hi_x < 0) return {};
  const int x0 = std::max(0, lo_x - margin), y0 = std::max(0, lo_y - margin);
  const int x1 = std::min(w, hi_x + 1 + margin), y1 = std::min(h, hi_y + 1 + margin);
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace

std::vector<double> PaintedArea::painted_cells(const Image& image, bool whole_frame) const {
  require(image.width > 0 && image.height > 0 &&
              image.rgb.size() == static_cast<std::size_t>(image.width) * image.height * 3,
          fmt::format("painted_area: image of {} x {} pixels has {} bytes, expected width * height * 3", image.width,
                      image.height, image.rgb.size()));
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  // The region a wall pixel can be in. A 5 x 5 smoothing is an average, so
  // a smoothed channel is no brighter than the brightest raw one within 2
  // pixels: a pixel 8 levels below the threshold everywhere around cannot
  // pass it (8 levels: room for the smoothing's fixed-point rounding). The
  // margin holds the smoothing's reach (2) and the opening's (1), with
  // room; the smoothing reads the pixels around the region from the frame
  // itself (an OpenCV region of a larger image is filtered with its
  // neighbours), so every value in it is the whole frame's.
  const cv::Rect all(0, 0, image.width, image.height);
  const cv::Rect region =
      whole_frame ? all : bright_region(image, static_cast<int>(options_.brightness_threshold) - 8, 6);
  // Smooth the pixel noise away before any decision.
  cv::Mat smooth = cv::Mat::zeros(rgb.size(), rgb.type());
  cv::Mat mask = cv::Mat::zeros(rgb.size(), CV_8UC1);
  if (!region.empty()) {
    cv::Mat smooth_region = smooth(region);
    cv::GaussianBlur(rgb(region), smooth_region, cv::Size(5, 5), 0);
    std::vector<cv::Mat> ch;
    cv::split(smooth_region, ch);
    cv::Mat brightest;
    cv::max(ch[0], ch[1], brightest);
    cv::max(brightest, ch[2], brightest);
    cv::Mat mask_region = mask(region);
    cv::threshold(brightest, mask_region, options_.brightness_threshold, 255, cv::THRESH_BINARY);
  }
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  // Grid lines split the wall into cells: take the hull of every bright
  // pixel. The outlines of the bright regions have the same hull as all
  // their pixels, at a fraction of the points (a hull of every pixel was
  // most of a perception's time).
  const int bright = cv::countNonZero(mask);
  const double area_needed = options_.min_wall_fraction * image.width * image.height;
  require(bright > 0 && static_cast<double>(bright) >= area_needed,
          fmt::format("painted_area: no wall in the {} x {} image ({} bright pixels, expected at least {:.0f}; "
                      "brightness_threshold = {})",
                      image.width, image.height, bright, area_needed, options_.brightness_threshold));
  std::vector<std::vector<cv::Point>> outlines;
  cv::findContours(mask, outlines, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<cv::Point> points;
  for (const auto& outline : outlines) points.insert(points.end(), outline.begin(), outline.end());
  std::vector<cv::Point> hull;
  cv::convexHull(points, hull);
  // Corners of the quadrilateral: extremes of x + y and x - y.
  cv::Point2f tl = hull[0], tr = hull[0], br = hull[0], bl = hull[0];
  for (const cv::Point& p : hull) {
    if (p.x + p.y < tl.x + tl.y) tl = p;
    if (p.x + p.y > br.x + br.y) br = p;
    if (p.x - p.y > tr.x - tr.y) tr = p;
    if (p.x - p.y < bl.x - bl.y) bl = p;
  }
  // Pixel centres vs. the outline: push each corner half a pixel outwards.
  tr.x += 1;
  br.x += 1;
  br.y += 1;
  bl.y += 1;
  const int cell_px = 24;
  const int cols = options_.cols, rows = options_.rows;
  const cv::Point2f src[4] = {tl, tr, br, bl};
  const cv::Point2f dst[4] = {{0, 0},
                              {static_cast<float>(cols * cell_px), 0},
                              {static_cast<float>(cols * cell_px), static_cast<float>(rows * cell_px)},
                              {0, static_cast<float>(rows * cell_px)}};
  const cv::Mat h = cv::getPerspectiveTransform(src, dst);
  cv::Mat rectified;
  cv::warpPerspective(smooth, rectified, h, cv::Size(cols * cell_px, rows * cell_px), cv::INTER_LINEAR);
  std::vector<double> cells(static_cast<std::size_t>(rows * cols), 0.0);
  const int margin = cell_px / 4;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const cv::Rect centre(c * cell_px + margin, r * cell_px + margin, cell_px - 2 * margin, cell_px - 2 * margin);
      const cv::Scalar m = cv::mean(rectified(centre));
      const double hi = std::max({m[0], m[1], m[2]}), lo = std::min({m[0], m[1], m[2]});
      cells[static_cast<std::size_t>(r * cols + c)] = hi - lo > options_.saturation_threshold ? 1.0 : 0.0;
    }
  }
  return cells;
}

void PaintedArea::extract(const SensorData& sensors, std::span<double> out, WorldEstimate& world) const {
  require(out.size() == 1, fmt::format("painted_area: expected room for 1 value, found {}", out.size()));
  require(sensors.image.has_value(), "painted_area: the sensor data has no camera image (expected an RGB image of the wall)");
  std::vector<double> cells = painted_cells(*sensors.image);
  double painted = 0;
  for (double v : cells) painted += v;
  out[0] = 100.0 * painted / static_cast<double>(cells.size());
  world["painted_cells"] = std::move(cells);
}

}  // namespace cgda::features
