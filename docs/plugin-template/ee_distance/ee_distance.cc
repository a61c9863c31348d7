// ee_distance: a feature plugin giving the distance [m] from the robot's tool
// point to a fixed point of the world, e.g. to approach an object. A
// template: it shows the whole contract of a feature plugin (keys read in the
// constructor, what it reads of the sensors, errors as cgda::Error, no NaN)
// and uses the SDK's kinematics (cgda/kinematics.h) on the configured URDF.
// The same extract() serves sensor perception and the mind: the host runs it
// on what the mental simulator senses, since no simulator knows this feature.
#include <algorithm>
#include <cmath>

#include <cgda/error.h>
#include <cgda/feature.h>
#include <cgda/kinematics.h>
#include <cgda/plugin.h>

namespace {

Eigen::Vector3d vec3(const cgda::Config& c, const char* key) {
  const std::vector<double> v = c.get_numbers(key);
  if (v.size() != 3) c.fail(key, "expected 3 numbers [m], found " + std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x)) c.fail(key, "expected finite numbers [m]");
  return {v[0], v[1], v[2]};
}

class EeDistance final : public cgda::Feature {
 public:
  // Read every key here: the host reports keys nobody read as unknown.
  explicit EeDistance(const cgda::Config& config)
      : model_(cgda::RobotModel::load(config.get_path("model"))),
        name_(config.get_string("name", "ee_distance")),
        point_(vec3(config, "point_xyz")) {
    Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
    if (config.has("xyz")) tool.translation() = vec3(config, "xyz");
    const std::string link = config.get_string("link");
    model_.link_index(link, config.where("link"));  // an unknown link lists the model's links
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    if (config.has("root_offset_xyz")) base.translation() = vec3(config, "root_offset_xyz");
    chain_ = model_.chain(link, tool, base);
    q_.assign(model_.joint_names().size(), 0.0);
    for (const auto& step : chain_.steps())
      if (step.index >= 0) chain_joints_.push_back(step.index);
  }

  static cgda::PluginDescription describe() {
    return {"distance from the tool point to a fixed point [m]",
            {{"model", "path", "", "", "the robot's URDF", true},
             {"link", "string", "", "", "the link the tool is fixed to", true},
             {"xyz", "numbers", "[0.0, 0.0, 0.0]", "m", "the tool point in the link's frame", false},
             {"root_offset_xyz", "numbers", "[0.0, 0.0, 0.0]", "m", "the URDF root in the frame of point_xyz", false},
             {"point_xyz", "numbers", "", "m", "the point, in the root frame", true},
             {"name", "string", "\"ee_distance\"", "", "the feature's name (the action model's column)", false}},
            {"NAME (the `name` key, default ee_distance)"}};
  }

  std::vector<std::string> names() const override { return {name_}; }
  // The joints only: sensor perception and the mind always give them.
  cgda::SensorRequest needs() const override { return {}; }

  void extract(const cgda::SensorData& sensors, std::span<double> out, cgda::WorldEstimate&) const override {
    cgda::require(out.size() == 1, "ee_distance: expected room for 1 value");
    thread_local std::vector<double> q;
    q = q_;
    for (int i : chain_joints_) {
      const std::string& joint = model_.joint_names()[static_cast<std::size_t>(i)];
      const auto it = std::find(sensors.joint_names.begin(), sensors.joint_names.end(), joint);
      cgda::require(it != sensors.joint_names.end() &&
                        static_cast<std::size_t>(it - sensors.joint_names.begin()) < sensors.joint_positions.size(),
                    "ee_distance: the sensor data has no position for joint '" + joint + "' of the chain to the tool");
      const double v = sensors.joint_positions[static_cast<std::size_t>(it - sensors.joint_names.begin())];
      cgda::require(std::isfinite(v), "ee_distance: joint '" + joint + "' is not finite");
      q[static_cast<std::size_t>(i)] = v;
    }
    out[0] = (chain_.position(q) - point_).norm();
  }

 private:
  cgda::RobotModel model_;
  std::string name_;
  Eigen::Vector3d point_;
  cgda::KinematicChain chain_;
  std::vector<double> q_;            // the model's joint vector (joints off the chain stay 0)
  std::vector<int> chain_joints_;    // the joints the chain moves
};

}  // namespace

CGDA_PLUGIN(Feature, EeDistance, "ee_distance", "1.0.0")
