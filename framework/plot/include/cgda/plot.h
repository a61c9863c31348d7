// Line charts written as PNG (raster, OpenCV) and SVG (vector, real fonts)
// files: the figures of cgda-experiment (the paper's Fig. 4: generalized
// action against what each strategy achieved; a run disturbed mid-action
// against an undisturbed one). Both writers draw the same layout.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace cgda::plot {

struct Series {
  std::string name;  // its legend entry; empty: none
  std::vector<double> x;
  std::vector<double> y;
  std::array<unsigned char, 3> rgb{31, 119, 180};
  bool markers = true;  // a dot at every point
  bool dashed = false;
  // A band behind the line: band_low[i] to band_high[i] at x[i], filled
  // translucent (e.g. mean ± sd); both empty for none, else x's size.
  std::vector<double> band_low{};
  std::vector<double> band_high{};
  bool line = true;     // false: the points are not joined (markers only)
  bool hollow = false;  // markers drawn as rings instead of dots
};

// A vertical line across the chart at x, e.g. the moment of an event.
struct Mark {
  double x = 0;
  std::string label;
};

struct Chart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  std::vector<Mark> marks{};
  std::string note{};  // one line under the chart (what the lines and bands are)
};

// Several charts stacked vertically in one image (one per feature).
// Written with write_file_atomically() (cgda/atomic_file.h). Non-finite
// points, and bands of another size than x, are an error.
void write_png(const std::vector<Chart>& charts, const std::filesystem::path& file, int width = 960,
               int chart_height = 400);
// The same charts as an SVG 1.1 document (text in a sans-serif font,
// lines as paths, bands as translucent polygons).
void write_svg(const std::vector<Chart>& charts, const std::filesystem::path& file, int width = 960,
               int chart_height = 400);
std::string to_svg(const std::vector<Chart>& charts, int width = 960, int chart_height = 400);

// The palette used for successive series.
std::array<unsigned char, 3> color(int i);

}  // namespace cgda::plot
