// Robot plugin: the real world, reached only by motor execution and sensor
// perception (the dds_robot driver over DDS, e.g. TEO, or a simulated robot).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cgda/plugin.h"
#include "cgda/sensors.h"

namespace cgda {

class Robot {
 public:
  virtual ~Robot() = default;
  virtual const std::vector<std::string>& joint_names() const = 0;
  // Motor execution number `move` of the run: sends `target` [rad] and
  // returns once the robot is there. `move` is the host's count (1, 2, ...
  // in the order of the calls, as the report's steps and the progress
  // topic number them), so that a robot side can tell moves apart by
  // number rather than by the timing of its commands; 0 is a move outside
  // any run (a tool or a test jogging the arm). Errors (timeout, limits, a
  // stream gone quiet) throw cgda::Error.
  virtual void execute(std::span<const double> target, std::uint32_t move) = 0;
  // Stop where you are, for good: called from another thread than
  // execute()'s (the host's signal thread on SIGINT/SIGTERM, or after the
  // run failed), at any time, more than once. A motion in progress stops
  // (the robot is told to stay at its measured position) and the pending
  // execute() returns or throws a cgda::Error saying it was stopped; every
  // later execute() throws so. Must be thread-safe and must not throw.
  // The default does nothing: the robot finishes an execute() in progress
  // and the host makes no further motor execution; a robot that can stop
  // mid-motion overrides it.
  virtual void hold() noexcept {}
  // Sensor perception: the latest joint positions, wrench and image.
  virtual SensorData perceive() = 0;
  // What perceive() gives besides the joints (never world estimates: those
  // are what feature plugins infer). The host checks every feature's
  // needs() against it when it assembles a run. The default claims every
  // sensor, for a robot that cannot tell before it runs.
  virtual SensorRequest provides() const { return {true, true, false}; }
};

}  // namespace cgda
