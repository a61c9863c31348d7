// Feature plugin: turns sensor data into named scalar features (whatever the
// action is measured in; the plugin names them). It may also leave world
// estimates in `world` (e.g. the state of an object it sees) for the mental
// simulator.
//
// The same extract() serves sensor perception (SensorData from the robot)
// and mental execution (SensorData the mental simulator senses in its
// state, Simulator::sense()): one code for both. A simulator may instead
// report a feature's name straight from its state (the fast path); the host
// picks that path by name unless the [[features]] table says `mind = "plugin"`.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "cgda/plugin.h"
#include "cgda/sensors.h"

namespace cgda {

class Feature {
 public:
  virtual ~Feature() = default;
  // The names of the values extract() writes, in order. A simulator that
  // reports the same names from its state provides the fast path.
  virtual std::vector<std::string> names() const = 0;
  // What extract() reads besides the joints (always given): the wrench, the
  // camera image, world estimates. Mental execution senses only what some
  // feature asks for; the host refuses a run whose simulator cannot give it.
  virtual SensorRequest needs() const { return {}; }
  // Writes names().size() values. Throws cgda::Error when the sensor data
  // lacks what the feature needs (e.g. no image), never writes NaN. Called
  // in a strategy's hot loop: const, no shared mutable state, no allocation
  // that can be avoided.
  virtual void extract(const SensorData& sensors, std::span<double> out, WorldEstimate& world) const = 0;
};

}  // namespace cgda
