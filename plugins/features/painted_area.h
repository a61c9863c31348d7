// Feature "painted_area" -> {"painted_percent"}: the painted wall percentage
// from a camera image of the wall (docs/algorithms.md §6: the real robot counted painted
// cells in its camera image). Also leaves world["painted_cells"] = rows*cols
// values of 0/1, row-major, row 0 = top row, column 0 = the image's left
// end of a row (the robot's left), for syncing the mental simulator.
//
// It finds the wall as the bright region of the image (the hull of every
// pixel brighter than the background after smoothing), maps its four
// corners to a rectified grid (a homography, so a camera a few degrees off
// or seeing the wall obliquely is fine), and calls a cell painted when the
// mean colour of its central part is saturated (unpainted cells are white).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "cgda/config.h"
#include "cgda/feature.h"
#include "cgda/options.h"

namespace cgda::features {

// Every key of painted_area, declared once (cgda/options.h).
struct PaintedAreaOptions {
  int rows = 8;
  int cols = 8;
  double brightness_threshold = 130;  // 0-255: wall pixels are brighter (max channel)
  double saturation_threshold = 60;   // 0-255: painted cells' max - min channel
  double min_wall_fraction = 0.01;    // of the image area, below it: no wall found
  void visit(Keys& keys);
};

class PaintedArea final : public Feature {
 public:
  explicit PaintedArea(const Config& config);
  static PluginDescription describe();  // its config keys
  explicit PaintedArea(PaintedAreaOptions options) : options_(options) {}

  std::vector<std::string> names() const override { return {"painted_percent"}; }
  SensorRequest needs() const override { return {.wrench = false, .image = true, .world = false}; }
  void extract(const SensorData& sensors, std::span<double> out, WorldEstimate& world) const override;

  // The cells (0/1, row-major) seen in an image; throws when no wall is found.
  // The smoothing and thresholding run only on the region that can hold a
  // wall pixel: around every pixel whose brightest channel is within 8 levels
  // of the threshold (smoothing only averages, so no other pixel can pass
  // it). `whole_frame` runs them on every pixel instead: the same cells,
  // for the test that says so.
  std::vector<double> painted_cells(const Image& image, bool whole_frame = false) const;

 private:
  PaintedAreaOptions options_;
};

}  // namespace cgda::features
