// Feature plugin "testfeature": toy features from the perceived joints.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "cgda/feature.h"
#include "toy_world.h"

namespace cgda::test {
namespace {

class TestFeature final : public Feature {
 public:
  explicit TestFeature(const Config& config)
      : names_(config.has("names") ? config.get_strings("names") : std::vector<std::string>{"reach"}),
        gain_(config.get_number("gain", 1.0, -100.0, 100.0)),
        wrong_beyond_rad_(config.get_number("wrong_beyond_deg", 1e6, -1e6, 1e6) * std::numbers::pi / 180) {
    for (const auto& n : names_)
      if (std::find(toy_feature_names().begin(), toy_feature_names().end(), n) == toy_feature_names().end())
        config.fail("names", fmt::format("expected names among reach, first; found '{}'", n));
  }
  static PluginDescription describe() {
    return {"Toy features of the perceived joints (test-only)",
            {{"names", "strings", "", "", "the features, among reach and first (default [\"reach\"])", false},
             {"gain", "number", "1", "", "every feature is multiplied by it, -100 to 100", false},
             {"wrong_beyond_deg", "number", "1000000", "deg",
              "every feature is 1 too high while the first joint is beyond this (a plugin that disagrees with "
              "the simulator's state only away from the initial state)", false}},
            {"reach|first (the `names` key)"}};
  }
  std::vector<std::string> names() const override { return names_; }
  void extract(const SensorData& sensors, std::span<double> out, WorldEstimate& world) const override {
    require(out.size() == names_.size(), "testfeature: wrong output size");
    require(!sensors.joint_positions.empty(), "testfeature: the sensor data has no joint positions");
    const bool wrong = sensors.joint_positions[0] > wrong_beyond_rad_;
    for (std::size_t i = 0; i < names_.size(); ++i)
      out[i] = gain_ * toy_feature(names_[i], sensors.joint_positions) + (wrong ? 1.0 : 0.0);
    world["testfeature_seen"].push_back(1.0);
  }

 private:
  std::vector<std::string> names_;
  double gain_;
  double wrong_beyond_rad_;
};

}  // namespace
}  // namespace cgda::test

CGDA_PLUGIN(Feature, cgda::test::TestFeature, "testfeature", "1.2.3")
