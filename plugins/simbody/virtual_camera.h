// A virtual RGB camera looking at the paint wall, for perception (SPEC §6:
// the real robot counted painted cells in an RGB-D camera image). Pinhole
// model, OpenCV axis convention (x right, y down, z forward), configurable
// resolution, field of view, pose, mounting error and Gaussian pixel noise.
// The arm is not drawn (it never hides the wall in this model).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "cgda/config.h"
#include "cgda/sensors.h"
#include "wall.h"

namespace cgda::sim {

// Colours of the rendered scene (RGB); painted_area relies only on the wall
// being brighter or more saturated than the background, never on these values.
struct SceneColours {
  std::uint8_t background[3] = {45, 45, 50};
  std::uint8_t wall[3] = {235, 235, 230};
  std::uint8_t paint[3] = {200, 40, 35};
  std::uint8_t grid[3] = {80, 80, 80};
  double grid_line_fraction = 0.04;  // line half-width, fraction of a cell side
};

class VirtualCamera {
 public:
  VirtualCamera() = default;
  // [camera] table: width, height (pixels), fov_deg (horizontal), position_xyz
  // and look_at_xyz (m, root frame; the image's up is the root's +z),
  // mounting_error_rpy_deg (a rotation of the camera about its own axes
  // after aiming, default 0), noise_sigma (pixel noise, 0-255 units, default
  // 0), seed (of the noise, default 1).
  static VirtualCamera from_config(const Config& camera);
  VirtualCamera(int width, int height, double fov_deg, const Eigen::Vector3d& position,
                const Eigen::Vector3d& look_at, const Eigen::Vector3d& mounting_error_rpy_deg,
                double noise_sigma, std::uint64_t seed);

  int width() const { return width_; }
  int height() const { return height_; }
  // Pixel (column, row) of a root-frame point; false if behind the camera.
  bool project(const Eigen::Vector3d& p, Eigen::Vector2d& pixel) const;

  // Renders the wall with its painted cells. Each call draws fresh noise
  // from the camera's own generator (repeatable from the seed).
  Image render(const WallGeometry& wall, const PaintedCells& cells) const;

  SceneColours colours;

 private:
  int width_ = 0, height_ = 0;
  double fx_ = 1, cx_ = 0, cy_ = 0;
  Eigen::Isometry3d camera_to_root_ = Eigen::Isometry3d::Identity();
  mutable std::mt19937_64 rng_{1};
  // Pixel noise: N(0, sigma) drawn once into a table (rounded to whole
  // levels), indexed per channel by a cheap generator reseeded from rng_
  // every frame; empty without noise. A fresh normal sample per channel
  // (230,400 a 320x240 frame) cost more than the rest of the render.
  std::vector<int> noise_table_;
};

}  // namespace cgda::sim
