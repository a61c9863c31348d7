// What a viewer draws of a simulated world (cgda-view): simple shapes in the
// robot's root frame, with the state they show (which wall cells are
// painted). The simulator gives the robot's links and asks each world object
// for its own shapes (WorldObject::shapes), so a new object type draws
// itself without the viewer knowing it. Everything here is plain data that
// serializes to the viewer's JSON (docs/viewer.md).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace cgda {

struct SceneShape {
  // box: a solid of half_extents about the pose's origin; sphere: of radius
  // about it; plane: the rectangle |x| <= half_extents.x, |y| <=
  // half_extents.y of the pose's xy plane; cells: that rectangle split into
  // rows x cols cells, row r from y = -hy + r * 2hy / rows upwards, column c
  // from x = -hx + c * 2hx / cols, `on` holding one 0/1 per cell, row-major
  // (1 drawn in on_rgb).
  // cylinder: of radius about the pose's z axis, |z| <= half_extents.z.
  enum class Kind { box, sphere, plane, cells, cylinder };
  Kind kind = Kind::box;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // object frame until the simulator places it
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  double radius = 0;
  std::array<double, 3> rgb{0.6, 0.6, 0.6};  // 0..1
  int rows = 0, cols = 0;
  std::vector<std::uint8_t> on;
  std::array<double, 3> on_rgb{0.8, 0.15, 0.14};
};

// One link of the robot as a capsule from one joint to the next.
struct SceneLink {
  std::string name;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius = 0.03;
};

struct SceneObject {
  std::string name, type;
  std::vector<SceneShape> shapes;  // root frame
  // A feature reads its state from the camera image (the wall's paint): what
  // hides it from the camera is misread (arm_cover()).
  bool watched = false;
};

// The world's camera, for a viewer that looks through it.
struct SceneCamera {
  int width = 0, height = 0;
  double fx = 1, cx = 0, cy = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // root <- camera, OpenCV axes (x right, y down, z forward)
};

struct Scene {
  std::vector<double> joints;  // [rad], the simulator's joint order
  Eigen::Vector3d tool = Eigen::Vector3d::Zero();
  std::vector<SceneLink> links;      // a capsule per link drawn from the chain (one without <visual>)
  std::vector<SceneShape> visuals;   // the URDF's <visual> shapes of the other links, root frame
  std::vector<std::string> visual_links;  // the link of each of `visuals`, same order
  std::vector<SceneObject> objects;
  bool has_camera = false;
  SceneCamera camera;
};

// How much of a watched object the robot hides from the scene's camera: a
// camera image shows the arm, not the cells behind it, so a feature that
// reads them from the image (painted_area) misreads them, and a simulated
// camera, which does not draw the arm, reads them through it. Found by
// casting a ray through every `stride`-th pixel in both directions.
struct ArmCover {
  std::string object;         // the watched object
  long pixels = 0;            // the rays that meet it
  long covered = 0;           // of those, the rays that meet a link first
  std::vector<std::pair<std::string, long>> by_link;  // the nearer link, and how many of the covered rays; most first
  double fraction() const { return pixels > 0 ? static_cast<double>(covered) / static_cast<double>(pixels) : 0.0; }
};
// One entry per watched object; none without a camera.
std::vector<ArmCover> arm_cover(const Scene& scene, int stride = 4);

// The distance along a ray (origin o, unit direction d, both in the root
// frame) to where it first meets the shape or the capsule, or +infinity.
double ray_hit(const SceneShape& shape, const Eigen::Vector3d& o, const Eigen::Vector3d& d);
double ray_hit(const SceneLink& link, const Eigen::Vector3d& o, const Eigen::Vector3d& d);

}  // namespace cgda
