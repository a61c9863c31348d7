#include "wrench_axis.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda::features {

WrenchAxis::WrenchAxis(const Config& c) {
  static const std::vector<std::string> axes = {"fx", "fy", "fz", "tx", "ty", "tz"};
  name_ = c.get_choice("axis", "fz", axes);
  index_ = static_cast<int>(std::find(axes.begin(), axes.end(), name_) - axes.begin());
}

PluginDescription WrenchAxis::describe() {
  return {"One axis of the wrist force/torque sensor, named after the axis",
          {{"axis", "string", "\"fz\"", "", "the axis: fx, fy, fz (forces [N]) or tx, ty, tz (torques [N m])",
            false}},
          {"fx|fy|fz|tx|ty|tz (the `axis` key)"}};
}

void WrenchAxis::extract(const SensorData& sensors, std::span<double> out, WorldEstimate&) const {
  require(out.size() == 1, fmt::format("wrench_axis: expected room for 1 value, found {}", out.size()));
  require(sensors.wrench.has_value(),
          fmt::format("wrench_axis ({}): the sensor data has no wrench (expected the wrist force/torque sensor)", name_));
  const double v = (*sensors.wrench)[static_cast<std::size_t>(index_)];
  require(std::isfinite(v), fmt::format("wrench_axis: {} is {}, expected a finite value", name_, v));
  out[0] = v;
}

}  // namespace cgda::features
