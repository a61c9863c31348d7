// The paint world's wall (SPEC §6): a vertical grid of rows x cols cells in
// front of the robot. A cell is painted when the brush tip touches it: the
// tip lies inside the cell's box, from `touch_m` in front of the wall plane
// to `depth_m` behind it. Painting follows the tip's path, not only its end
// points: every cell a tip segment crosses inside that box is marked (grid
// traversal), so a coarse path never skips a cell.
//
// Cell order (the "painted_cells" world estimate): row-major, row 0 = top
// row, column 0 = the robot's left end of the row (the +y end of the wall
// when the robot faces it), i.e. reading order as the robot and its camera
// see the wall.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "cgda/config.h"

namespace cgda::sim {

struct WallGeometry {
  int rows = 8;
  int cols = 8;
  double cell_width_m = 0.09;    // horizontal
  double cell_height_m = 0.065;  // vertical
  double touch_m = 0.005;        // how close in front of the plane the tip paints
  double depth_m = 0.05;         // how far behind the plane the tip still paints
  // Wall frame in the root frame: origin at the wall's centre, x = normal
  // pointing away from the robot (into the wall), y = towards the robot's
  // left along the wall, z = up along the wall.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();

  int cells() const { return rows * cols; }
  double width_m() const { return cols * cell_width_m; }
  double height_m() const { return rows * cell_height_m; }
  // Centre of a cell in the root frame (on the wall plane).
  Eigen::Vector3d cell_centre(int cell) const;
  // Cell under wall-plane coordinates (y, z in the wall frame), -1 outside.
  int cell_at(double y, double z) const;

  // [wall] table: rows, cols, cell_width_m, cell_height_m, touch_m, depth_m,
  // centre_xyz (m, root frame), rpy_deg (orientation of the wall frame).
  static WallGeometry from_config(const Config& wall);
};

// Which cells are painted: one bit a cell, cheap to copy and reset.
class PaintedCells {
 public:
  PaintedCells() = default;
  explicit PaintedCells(int cells) : painted_(static_cast<std::size_t>(cells), 0) {}
  int size() const { return static_cast<int>(painted_.size()); }
  int count() const { return count_; }
  bool painted(int cell) const { return painted_[static_cast<std::size_t>(cell)] != 0; }
  void paint(int cell) {
    auto& p = painted_[static_cast<std::size_t>(cell)];
    count_ += p == 0;
    p = 1;
  }
  void clear();
  // Percent painted: cells / total * 100.
  double percent() const { return size() == 0 ? 0.0 : 100.0 * count_ / size(); }

 private:
  std::vector<std::uint8_t> painted_;
  int count_ = 0;
};

// Paints every cell the tip segment a -> b (root frame) crosses inside the
// paint box. Exact for the straight segment (2-D DDA over the grid).
void paint_segment(const WallGeometry& wall, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   PaintedCells& cells);

}  // namespace cgda::sim
