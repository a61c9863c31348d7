// Simulator plugin: the robot's "mental" model of itself and the world.
// One instance per thread; copies by clone(); deterministic. Under
// [optimizer] threads, several threads at once call clone() on one instance
// and copy_state_from() from it while nothing moves it: those two only read
// it, and clones share nothing that any of them writes (noise generators
// included), so that a copy behaves the same whatever the other copies do.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cgda/plugin.h"
#include "cgda/scene.h"
#include "cgda/sensors.h"

namespace cgda {

// A link of the robot that met an object of the world in the mind: what
// makes a move infeasible, so that it is never chosen and never sent.
struct Collision {
  std::string link;             // the robot's link (its URDF name)
  std::string object;           // the world's object
  double depth_m = 0;           // how far the link went into it (its shape's margin included)
  std::vector<double> joints;   // where along the path it first did [rad], the simulator's joint order
};

class Simulator {
 public:
  virtual ~Simulator() = default;

  // The joints every joint vector below refers to, in order.
  virtual const std::vector<std::string>& joint_names() const = 0;
  // [lower, upper] of each joint [rad], from the model.
  virtual std::vector<std::pair<double, double>> joint_limits() const = 0;
  // Back to the configured initial state (initial joints, clean world).
  virtual void reset() = 0;
  // Sets the mental state from what the robot perceived: joint positions
  // (matched by name) and world estimates the simulator understands.
  virtual void sync(const SensorData& perceived) = 0;
  // Motor execution in the mind: follows a joint-space path from the current
  // positions to `target` [rad], affecting the world along the whole path.
  // Targets are clamped to the joint limits; NaN is a cgda::Error.
  virtual void move(std::span<const double> target) = 0;
  virtual std::vector<double> joint_positions() const = 0;

  // Features straight from the state (the fast path of mental execution;
  // may be empty: every feature plugin can serve the mind through sense()).
  virtual std::vector<std::string> feature_names() const = 0;
  virtual void features(std::span<double> out) const = 0;  // feature_names().size()

  // What the robot's sensors would read in this state, into `out` (reusing
  // its memory): the joints always, and what `request` asks of the rest:
  // the wrench, the camera image, world estimates of this state (e.g.
  // "painted_cells"). What the world lacks (no camera in it) stays empty;
  // provides() says what it has. Feature plugins compute their values in
  // the mind from this (Feature::needs()); a simulated robot perceives with
  // it (never with world estimates: those are what perception infers).
  virtual void sense(const SensorRequest& request, SensorData& out) const = 0;
  // What sense() can fill in this world.
  virtual SensorRequest provides() const = 0;
  // Every sensor but the world estimates: what a simulated robot perceives.
  SensorData sense_sensors() const {
    SensorData d;
    sense(SensorRequest{true, true, false}, d);
    return d;
  }

  // Scripted change of the world by someone else (a person painting cells,
  // moving the board, pushing a joint). `what` names the intervention and
  // `params` holds its keys; unknown names are a cgda::Error.
  virtual void intervene(const std::string& what, const Config& params) = 0;

  // What a viewer draws of this state (cgda/scene.h): the robot's links,
  // the tool point, the world's objects and camera. The default gives the
  // joints alone: a simulator that draws nothing.
  virtual Scene scene() const {
    Scene s;
    s.joints = joint_positions();
    return s;
  }

  // Whether the robot's links met the world's objects along the moves
  // since the state was last set (reset, sync, copy_state_from): the first
  // such contact, or none. The tool's own contact with the objects it works
  // on is not one. The default: a simulator that checks nothing.
  virtual std::optional<Collision> collision() const { return std::nullopt; }

  virtual std::unique_ptr<Simulator> clone() const = 0;
  // Makes this simulator's state (joints, world) equal to `other`'s, reusing
  // this one's memory: what a strategy does before every candidate, where a
  // clone() would allocate a whole simulator. `other` is of the same family
  // (this one, or `other`, is a clone of the other's original). Returns false
  // when it cannot (the default): the caller clones instead.
  virtual bool copy_state_from(const Simulator& other) {
    (void)other;
    return false;
  }
};

}  // namespace cgda
