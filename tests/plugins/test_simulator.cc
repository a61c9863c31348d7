// Simulator plugin "testsimulator": joints only, features of the toy world.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "cgda/simulator.h"
#include "toy_world.h"

namespace cgda::test {
namespace {

class TestSimulator final : public Simulator {
 public:
  explicit TestSimulator(const Config& config)
      : joints_(config.has("joints") ? config.get_strings("joints")
                                     : std::vector<std::string>{"j1", "j2", "j3"}),
        limit_(config.get_number("limit_rad", std::numbers::pi, 0.0, 10.0)) {
    if (joints_.empty()) config.fail("joints", "expected at least one joint name, found none");
    position_.assign(joints_.size(), 0.0);
  }
  static PluginDescription describe() {
    return {"Joints only, features of the toy world (test-only)",
            {{"joints", "strings", "", "", "its joints (default [\"j1\", \"j2\", \"j3\"])", false},
             {"limit_rad", "number", "3.141592653589793", "rad", "every joint within +-this, 0 to 10", false}},
            {}};
  }
  const std::vector<std::string>& joint_names() const override { return joints_; }
  std::vector<std::pair<double, double>> joint_limits() const override {
    return std::vector<std::pair<double, double>>(joints_.size(), {-limit_, limit_});
  }
  void reset() override { std::fill(position_.begin(), position_.end(), 0.0); }
  void sync(const SensorData& perceived) override {
    for (std::size_t i = 0; i < perceived.joint_names.size() && i < perceived.joint_positions.size(); ++i) {
      auto it = std::find(joints_.begin(), joints_.end(), perceived.joint_names[i]);
      if (it != joints_.end()) position_[static_cast<std::size_t>(it - joints_.begin())] = perceived.joint_positions[i];
    }
  }
  void move(std::span<const double> target) override {
    require(target.size() == joints_.size(),
            fmt::format("testsimulator: expected {} joint targets, found {}", joints_.size(), target.size()));
    for (std::size_t i = 0; i < target.size(); ++i) {
      require(!std::isnan(target[i]), "testsimulator: NaN joint target");
      position_[i] = std::clamp(target[i], -limit_, limit_);
    }
  }
  std::vector<double> joint_positions() const override { return position_; }
  std::vector<std::string> feature_names() const override { return toy_feature_names(); }
  void features(std::span<double> out) const override {
    for (std::size_t i = 0; i < toy_feature_names().size(); ++i) out[i] = toy_feature(toy_feature_names()[i], position_);
  }
  void sense(const SensorRequest&, SensorData& s) const override {
    s.joint_names = joints_;
    s.joint_positions = position_;
  }
  SensorRequest provides() const override { return {}; }
  void intervene(const std::string& what, const Config&) override {
    throw Error(fmt::format("testsimulator: no intervention named '{}'", what));
  }
  std::unique_ptr<Simulator> clone() const override { return std::make_unique<TestSimulator>(*this); }

 private:
  std::vector<std::string> joints_;
  double limit_;
  std::vector<double> position_;
};

}  // namespace
}  // namespace cgda::test

CGDA_PLUGIN(Simulator, cgda::test::TestSimulator, "testsimulator", "0.1.0")
