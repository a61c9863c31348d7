// Feature plugin: turns sensor data into named scalar features (painted %,
// end-effector x y z, a force axis). It may also leave world estimates in
// `world` (e.g. which wall cells are painted) for the mental simulator.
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
  // Writes names().size() values. Throws cgda::Error when the sensor data
  // lacks what the feature needs (e.g. no image), never writes NaN.
  virtual void extract(const SensorData& sensors, std::span<double> out, WorldEstimate& world) const = 0;
};

}  // namespace cgda
