// World object plugin: one type of thing in a simulated world (a paintable
// surface with its cell grid, a compliant surface, a rigid box, ...). A
// world file lists its objects as [[objects]] tables; each names its type
// (= the plugin's name), a pose and the type's own keys, and the simulator
// loads the type's plugin with the same loader as every other plugin. A new
// object type is a new plugin: the simulator knows only this interface.
//
// Frames: the simulator places the object (its `xyz`/`rpy_deg` in the
// robot's root frame, or fixed to a robot link with `link`) and speaks to
// it in the object's own frame only: tool points, the camera, contact
// shapes. An object never needs to know where it stands.
//
// Lifecycle and threading: the factory builds the object from its
// [[objects]] table once per world load; unknown keys are reported by the
// simulator after construction. The object is then immutable and shared by
// every clone of the simulator, in every thread: every method is const and
// must not modify anything but its arguments. Its changing state (which
// cells are painted, how far the board was moved) is plain numbers the
// simulator owns and copies with its own state, so a candidate's restart
// copies it without knowing the type and without allocating. The state's
// size never changes after initial_state().
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "cgda/config.h"
#include "cgda/plugin.h"
#include "cgda/scene.h"
#include "cgda/sensors.h"

namespace cgda {

// A shape the physics engine meets with compliant contact (Hertz with
// Hunt–Crossley dissipation in the simbody simulator). Where two surfaces
// meet, the engine combines their materials.
struct ContactSurface {
  enum class Shape { half_space, box, sphere };
  Shape shape = Shape::half_space;
  // In the object's frame. A half-space is the solid below the xy plane of
  // its pose frame (+z is its outward normal): a board's top, a floor.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();  // box
  double radius_m = 0;                                       // sphere
  double stiffness_pa = 1e6;
  double dissipation_s_per_m = 0.5;
  double friction = 0;  // static = dynamic
};

// The pinhole camera an object is drawn for (OpenCV axes: x right, y down,
// z forward): the ray of pixel (col, row) runs along
// ((col + 0.5 - cx) / fx, (row + 0.5 - cy) / fx, 1) in the camera frame, so
// a ray parameter is also the depth along the camera's z.
struct CameraView {
  int width = 0, height = 0;
  double fx = 1, cx = 0, cy = 0;
  Eigen::Isometry3d camera_to_object = Eigen::Isometry3d::Identity();  // the camera's pose in the object's frame
};

class WorldObject {
 public:
  virtual ~WorldObject() = default;

  // The object's state at the world's start (e.g. one 0/1 per wall cell);
  // its size is the state's size for good.
  virtual std::vector<double> initial_state() const { return {}; }

  // Whether tool_moved() does anything: the simulator samples the tool's
  // path along a move only when some object follows it (objects fixed to a
  // link cannot: they move with the arm).
  virtual bool follows_tool() const { return false; }
  // The tool point went along the straight segment a -> b (object frame),
  // one sub-step of a move (docs/algorithms.md §6: paint marks every cell the brush
  // crosses). a == b when the arm did not move.
  virtual void tool_moved(const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::span<double> state) const {
    (void)a, (void)b, (void)state;
  }
  // After the simulator swept the tool over the world's [reach] ranges
  // (tool_moved() into a state that started as initial_state()): what of the
  // object the tool cannot reach, in words, or empty when it reaches all.
  virtual std::string unreached(std::span<const double> swept) const {
    (void)swept;
    return {};
  }

  // Contact shapes for the physics, and how far the state has moved the
  // object (a translation along the root frame's axes; e.g. a board raised
  // by an intervention; ignored for objects fixed to a link).
  virtual std::vector<ContactSurface> contact_surfaces() const { return {}; }
  // The solids the robot's links must stay out of (their shape and pose;
  // the material is unused), moved as displacement() says: the mind takes
  // a move whose path enters one as infeasible. The contact shapes by
  // default; override for an object the tool works on without pressing on
  // it (a wall it paints). The tool and what is fixed to it may touch them.
  virtual std::vector<ContactSurface> solids() const { return contact_surfaces(); }
  virtual Eigen::Vector3d displacement(std::span<const double> state) const {
    (void)state;
    return Eigen::Vector3d::Zero();
  }

  // Draws the object into `image` as `camera` sees it, over what is there:
  // a pixel is drawn only where the object is nearer than depth_m (one value
  // per pixel, row-major, depth along the camera's z; +inf where only the
  // background is), which it then updates. No noise: the camera adds it.
  virtual void draw(const CameraView& camera, std::span<const double> state, Image& image,
                    std::vector<double>& depth_m) const {
    (void)camera, (void)state, (void)image, (void)depth_m;
  }

  // What a viewer draws of the object in this state (cgda/scene.h), in
  // the object's frame, displacement() not applied: the simulator places
  // the shapes as it places the contact shapes. The default draws the
  // contact shapes: a box or a sphere as it is, a half-space as a square
  // of 1 m on its plane (a board's top). Override to show state (painted
  // cells) or shapes the physics does not need.
  virtual void shapes(std::span<const double> state, std::vector<SceneShape>& out) const {
    (void)state;
    for (const ContactSurface& c : contact_surfaces()) {
      SceneShape s;
      s.pose = c.pose;
      switch (c.shape) {
        case ContactSurface::Shape::box:
          s.kind = SceneShape::Kind::box, s.half_extents = c.half_extents_m;
          break;
        case ContactSurface::Shape::sphere:
          s.kind = SceneShape::Kind::sphere, s.radius = c.radius_m;
          break;
        case ContactSurface::Shape::half_space:
          s.kind = SceneShape::Kind::plane, s.half_extents = Eigen::Vector3d(0.5, 0.5, 0);
          break;
      }
      out.push_back(std::move(s));
    }
  }

  // World estimates of the state by name (e.g. "painted_cells"), what a
  // feature plugin infers from the sensors and the simulator is synced from.
  virtual void estimate(std::span<const double> state, WorldEstimate& out) const { (void)state, (void)out; }
  // Sets the state from the estimates it knows; names it does not know are
  // left alone. A known name with the wrong size is a cgda::Error.
  virtual void sync(const WorldEstimate& in, std::span<double> state) const { (void)in, (void)state; }

  // Features straight from the state (the simulator's fast path; e.g.
  // "painted_percent"), in order; `out` has feature_names().size() values.
  virtual std::vector<std::string> feature_names() const { return {}; }
  virtual void features(std::span<const double> state, std::span<double> out) const { (void)state, (void)out; }

  // Scripted changes by someone else this type takes (a person painting
  // cells, moving the board): their names, and the change itself. intervene()
  // is called only with a name from interventions(); it reads every key of
  // `params` it takes (the simulator reports the rest as unknown) and
  // reports errors in them with params.fail().
  virtual std::vector<std::string> interventions() const { return {}; }
  virtual void intervene(const std::string& what, const Config& params, std::span<double> state) const {
    (void)what, (void)params, (void)state;
  }
};

}  // namespace cgda
