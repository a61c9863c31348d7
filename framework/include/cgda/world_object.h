// World object plugin: one type of thing in a simulated world (a paintable
// surface with its cell grid, a compliant surface, a rigid box, ...). A
// world file lists its objects as [[objects]] tables; each names its type
// (= the plugin's name), a pose and the type's own keys, and the simulator
// loads the type's plugin with the same loader as every other plugin. A new
// object type is a new plugin: the simulator knows only this interface.
//
// The object itself is immutable after construction and shared by every
// clone of the simulator; its changing state (which cells are painted, how
// far the board was moved) is plain numbers the simulator owns and copies
// with its own state, so a candidate's restart copies it without knowing
// the type and without allocating.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cgda/config.h"
#include "cgda/plugin.h"
#include "cgda/sensors.h"

namespace cgda {

// A shape the physics engine meets with compliant contact (Hertz with
// Hunt–Crossley dissipation in the simbody simulator).
struct ContactSurface {
  enum class Shape { half_space, box, sphere };
  Shape shape = Shape::half_space;
  // Fixed to the world (link empty; pose in the root frame) or to a link of
  // the robot (pose in that link's frame). A half-space fills the side -x of
  // its pose frame's yz plane (Simbody's convention: +x is its outward normal).
  std::string link;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();  // box
  double radius_m = 0;                                       // sphere
  double stiffness_pa = 1e6;
  double dissipation_s_per_m = 0.5;
  double friction = 0;  // static = dynamic
};

// The pinhole camera an object is drawn for (OpenCV axes: x right, y down,
// z forward): pixel (u, v) of a camera-frame point p is
// (fx p.x / p.z + cx, fx p.y / p.z + cy).
struct CameraView {
  int width = 0, height = 0;
  double fx = 1, cx = 0, cy = 0;
  Eigen::Isometry3d camera_to_root = Eigen::Isometry3d::Identity();
};

class WorldObject {
 public:
  virtual ~WorldObject() = default;

  // The object's state at the world's start (e.g. one 0/1 per wall cell).
  virtual std::vector<double> initial_state() const { return {}; }

  // Whether tool_moved() does anything: the simulator samples the tool's
  // path along a move only when some object follows it.
  virtual bool follows_tool() const { return false; }
  // The tool point went along the straight segment a -> b (root frame), one
  // sub-step of a move (SPEC §6: paint marks every cell the brush crosses).
  virtual void tool_moved(const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::span<double> state) const {
    (void)a, (void)b, (void)state;
  }

  // Contact shapes for the physics, and how far the state has moved them
  // (a translation in the root frame applied to the surfaces fixed to the
  // world; e.g. a board raised by an intervention).
  virtual std::vector<ContactSurface> contact_surfaces() const { return {}; }
  virtual Eigen::Vector3d displacement(std::span<const double> state) const {
    (void)state;
    return Eigen::Vector3d::Zero();
  }

  // Draws the object into `image` as `camera` sees it, over what is there:
  // a pixel is drawn only where the object is nearer than depth_m (one value
  // per pixel, row-major, +inf where nothing is drawn yet), which it updates.
  virtual void draw(const CameraView& camera, std::span<const double> state, Image& image,
                    std::vector<double>& depth_m) const {
    (void)camera, (void)state, (void)image, (void)depth_m;
  }

  // World estimates of the state by name (e.g. "painted_cells"), what a
  // feature plugin infers from the sensors and the simulator is synced from.
  virtual void estimate(std::span<const double> state, WorldEstimate& out) const { (void)state, (void)out; }
  // Sets the state from the estimates it knows; names it does not know are
  // left alone. A known name with the wrong size is a cgda::Error.
  virtual void sync(const WorldEstimate& in, std::span<double> state) const { (void)in, (void)state; }

  // Features straight from the state (the simulator's fast path; e.g.
  // "painted_percent"), in order.
  virtual std::vector<std::string> feature_names() const { return {}; }
  virtual void features(std::span<const double> state, std::span<double> out) const { (void)state, (void)out; }

  // A scripted change by someone else (a person painting cells, moving the
  // board). Returns false when `what` is not one of this type's; errors in
  // `params` are a cgda::Error naming the key.
  virtual bool intervene(const std::string& what, const Config& params, std::span<double> state) const {
    (void)what, (void)params, (void)state;
    return false;
  }
};

}  // namespace cgda
