// A virtual RGB camera looking at the world, for perception (docs/algorithms.md §6: the
// real robot counted painted cells in an RGB-D camera image). Pinhole
// model, OpenCV axis convention (x right, y down, z forward), configurable
// resolution, field of view, pose, mounting error and Gaussian pixel noise.
// It draws the background, asks every object to draw itself (nearest one
// wins a pixel), then adds its noise. The arm is not drawn, so it never hides
// the wall here; the host says where it would (arm_cover(), cgda/scene.h).
// Another object can hide it, and render() says so.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "cgda/config.h"
#include "cgda/sensors.h"
#include "cgda/world_object.h"

namespace cgda::sim {

// An object as the camera sees it now: where the root frame is in the
// object's frame (its pose, inverted) and its state.
struct DrawnObject {
  const WorldObject* object = nullptr;
  Eigen::Isometry3d root_to_object = Eigen::Isometry3d::Identity();
  std::span<const double> state;
  // Its state is perceived through the camera (it gives features and draws
  // itself): render() reports how much of it is in view.
  bool watched = false;
};

// How much of a watched object one frame shows. A detector reads whatever
// is in front of the object as the object (a box before the wall as painted
// cells), so the simulator refuses a frame where any of this is non-zero
// or where pixels is 0.
struct Sight {
  std::size_t object = 0;  // its index in the objects rendered
  long pixels = 0;         // the pixels it covers with nothing in the way
  long on_border = 0;      // of those, on the frame's outer rows and columns: cut off by the frame
  std::vector<std::pair<std::size_t, long>> hidden_by;  // a nearer object (index), and how many of them it covers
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

  // What the camera sees in an object's frame.
  CameraView view(const Eigen::Isometry3d& root_to_object) const;

  // Where the camera's noise starts: the generator seeded from `seed`,
  // past the draws that made the noise table. Each simulator keeps its own
  // copy (clones, copied states and resets take it with the rest of the
  // state), so that no two threads share one and a frame's noise does not
  // depend on what another clone rendered before it.
  const std::mt19937_64& noise_start() const { return rng_; }
  bool noisy() const { return !noise_table_.empty(); }  // without noise, frames never depend on the generator
  // Renders the objects over the background. Each call takes one draw from
  // `noise` (the caller's, begun at noise_start()) for the frame's noise:
  // frame k of a generator depends only on the seed and k. With `sights`,
  // one entry per watched object. Where other objects draw too, that costs
  // one more draw of each object.
  Image render(std::span<const DrawnObject> objects, std::mt19937_64& noise,
               std::vector<Sight>* sights = nullptr) const;

  // Whether the object draws anything at all, seen from the eight corners of
  // a 3 m cube around its frame's origin (wide angle, low resolution): an
  // object that never draws is not watched.
  static bool draws_itself(const WorldObject& object, std::span<const double> state);

  // painted_area relies only on the wall being brighter or more saturated
  // than this, never on the value (RGB).
  std::uint8_t background[3] = {45, 45, 50};

 private:
  int width_ = 0, height_ = 0;
  double fx_ = 1, cx_ = 0, cy_ = 0;
  Eigen::Isometry3d camera_to_root_ = Eigen::Isometry3d::Identity();
  std::mt19937_64 rng_{1};  // after the table's draws: noise_start()
  // Pixel noise: N(0, sigma) drawn once into a table (rounded to whole
  // levels), indexed per channel by a cheap generator reseeded from the
  // caller's generator every frame; empty without noise. A fresh normal sample per channel
  // (230,400 a 320x240 frame) cost more than the rest of the render.
  std::vector<int> noise_table_;

  // render()'s report, from the composed frame's depth.
  std::vector<Sight> sights(std::span<const DrawnObject> objects, const std::vector<double>& composed) const;
};

}  // namespace cgda::sim
