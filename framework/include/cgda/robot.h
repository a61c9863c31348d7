// Robot plugin: the real world, reached only by motor execution and sensor
// perception (the TEO driver over DDS, or a simulated robot).
#pragma once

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
  // Motor execution: sends `target` [rad] and returns once the robot is
  // there. Errors (timeout, limits, a stream gone quiet) throw cgda::Error.
  virtual void execute(std::span<const double> target) = 0;
  // Sensor perception: the latest joint positions, wrench and image.
  virtual SensorData perceive() = 0;
  // What perceive() gives besides the joints (never world estimates: those
  // are what feature plugins infer). The host checks every feature's
  // needs() against it when it assembles a run. The default claims every
  // sensor, for a robot that cannot tell before it runs.
  virtual SensorRequest provides() const { return {true, true, false}; }
};

}  // namespace cgda
