// Line charts written as PNG files: the figures of cgda-experiment (the
// paper's Fig. 4: generalized action against what each strategy achieved).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace cgda::plot {

struct Series {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  std::array<unsigned char, 3> rgb{31, 119, 180};
  bool markers = true;  // a dot at every point
  bool dashed = false;
};

struct Chart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
};

// Several charts stacked vertically in one image (one per feature).
// Written with write_file_atomically() (cgda/atomic_file.h). Non-finite
// points are an error.
void write_png(const std::vector<Chart>& charts, const std::filesystem::path& file, int width = 900,
               int chart_height = 380);

// The palette used for successive series.
std::array<unsigned char, 3> color(int i);

}  // namespace cgda::plot
