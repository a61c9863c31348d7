// Feature "wrench_axis" -> {AXIS}: one component of the wrist wrench, named
// by `axis` (fx fy fz [N], tx ty tz [N m]); e.g. axis = "fz" -> {"fz"}, the
// iron's vertical force (docs/algorithms.md §1: jr3 field 4).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "cgda/config.h"
#include "cgda/feature.h"

namespace cgda::features {

class WrenchAxis final : public Feature {
 public:
  // Key: `axis` (one of fx fy fz tx ty tz, default "fz").
  explicit WrenchAxis(const Config& config);
  static PluginDescription describe();  // its config keys

  std::vector<std::string> names() const override { return {name_}; }
  SensorRequest needs() const override { return {.wrench = true, .image = false, .world = false}; }
  void extract(const SensorData& sensors, std::span<double> out, WorldEstimate& world) const override;

 private:
  std::string name_;
  int index_ = 2;
};

}  // namespace cgda::features
