// Object plugin "touch_counter", a third-party object type: nothing in the
// simbody simulator knows it, so a world that uses it shows that a new type
// needs only a plugin. It counts the tool's path sub-steps that end within
// `radius_m` of its origin (state: that count), gives it as the feature and
// world estimate "touches", and takes the intervention "reset_touches".
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/plugin.h"
#include "cgda/world_object.h"

namespace cgda::test {
namespace {

class TouchCounter final : public WorldObject {
 public:
  explicit TouchCounter(const Config& c) : radius_(c.get_number("radius_m", 0.05, 1e-4, 10)) {}

  static PluginDescription describe() {
    return {"test object: counts the tool's path sub-steps that end near its origin",
            {{"radius_m", "number", "0.05", "m", "how near counts", false}},
            {"touches"}};
  }

  std::vector<double> initial_state() const override { return {0.0}; }
  bool follows_tool() const override { return true; }
  void tool_moved(const Eigen::Vector3d&, const Eigen::Vector3d& b, std::span<double> state) const override {
    if (b.norm() <= radius_) state[0] += 1;
  }
  std::string unreached(std::span<const double> swept) const override {
    return swept[0] > 0 ? "" : "the tool never comes near the counter";
  }
  void estimate(std::span<const double> state, WorldEstimate& out) const override { out["touches"] = {state[0]}; }
  void sync(const WorldEstimate& in, std::span<double> state) const override {
    if (const auto it = in.find("touches"); it != in.end()) {
      require(it->second.size() == 1, fmt::format("touch_counter: 'touches' has {} values, expected 1", it->second.size()));
      state[0] = it->second[0];
    }
  }
  std::vector<std::string> feature_names() const override { return {"touches"}; }
  void features(std::span<const double> state, std::span<double> out) const override { out[0] = state[0]; }
  std::vector<std::string> interventions() const override { return {"reset_touches"}; }
  void intervene(const std::string&, const Config& params, std::span<double> state) const override {
    state[0] = params.get_number("to", 0.0, 0, 1e9);
  }

 private:
  double radius_;
};

}  // namespace
}  // namespace cgda::test

CGDA_PLUGIN(WorldObject, cgda::test::TouchCounter, "touch_counter", "0.1.0")
