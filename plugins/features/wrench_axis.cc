#include "wrench_axis.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/options.h"

namespace cgda::features {

namespace {
const std::vector<std::string> kAxes = {"fx", "fy", "fz", "tx", "ty", "tz"};

// The one key, declared once (cgda/options.h).
struct WrenchAxisOptions {
  std::string axis = "fz";
  void visit(Keys& keys) {
    keys("axis", axis, "the axis: forces [N] fx, fy, fz or torques [N m] tx, ty, tz", {.choices = kAxes});
  }
};
}  // namespace

WrenchAxis::WrenchAxis(const Config& c) : name_(read_keys<WrenchAxisOptions>(c).axis) {
  index_ = static_cast<int>(std::find(kAxes.begin(), kAxes.end(), name_) - kAxes.begin());
}

PluginDescription WrenchAxis::describe() {
  return {"One axis of the wrist force/torque sensor, named after the axis", declared_keys<WrenchAxisOptions>(),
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
