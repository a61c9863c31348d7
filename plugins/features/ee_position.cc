#include "ee_position.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/error.h"
#include "cgda/options.h"
#include "config_vectors.h"
#include "world_robot.h"

namespace cgda::features {
namespace {

// The key added the new way (cgda/options.h); the older keys below are
// still read one by one.
struct AxesOption {
  std::vector<std::string> axes = {"x", "y", "z"};
  void visit(Keys& k) {
    k("axes", axes, "the coordinates given, in this order (e.g. [\"x\", \"z\"] for a wipe along x at a height)",
      {.choices = {"x", "y", "z"}});
  }
};

}  // namespace

EndEffectorPosition::EndEffectorPosition(const Config& c) {
  const AxesOption chosen = read_keys<AxesOption>(c);
  if (chosen.axes.empty()) c.fail("axes", "expected at least one of \"x\", \"y\", \"z\", found none");
  for (const std::string& axis : chosen.axes) {
    const int i = axis[0] - 'x';
    if (std::find(axes_.begin(), axes_.end(), i) != axes_.end())
      c.fail("axes", fmt::format("axis \"{}\" is given twice", axis));
    axes_.push_back(i);
    names_.push_back("ee_" + axis);
  }
  if (c.has("names")) {
    names_ = c.get_strings("names");
    if (names_.size() != axes_.size())
      c.fail("names", fmt::format("expected {} names (one per axis: {}), found {}", axes_.size(),
                                  fmt::join(chosen.axes, ", "), names_.size()));
    for (const auto& n : names_)
      if (n.empty()) c.fail("names", "expected non-empty names");
  }
  model_ = RobotModel::load(c.get_path("model"));
  sim::LinkFrame tool;
  Eigen::Vector3d root_offset = Eigen::Vector3d::Zero();
  if (c.has("world")) {
    // Only the world's [robot] and [tool] tables: the simulator that loads
    // the same file checks the rest (its objects are none of ours).
    const sim::WorldRobot world = sim::WorldRobot::load(c.get_path("world"));
    tool = world.tool;
    root_offset = world.root_offset;
  } else if (!c.has("link")) {
    c.fail("link", "missing: give `link` (and `xyz`) or a `world` whose tool frame to use");
  }
  if (c.has("link")) {
    tool.link = c.get_string("link");
    tool.offset = Eigen::Isometry3d::Identity();
  }
  if (c.has("xyz")) tool.offset.translation() = sim::read_vec3(c, "xyz");
  if (c.has("rpy_deg")) {
    const Eigen::Vector3d rpy = sim::read_vec3(c, "rpy_deg") * (M_PI / 180.0);
    tool.offset.linear() = rpy_to_matrix(rpy.x(), rpy.y(), rpy.z());
  }
  if (c.has("root_offset_xyz")) root_offset = sim::read_vec3(c, "root_offset_xyz");
  model_.link_index(tool.link, c.where(c.has("link") ? "link" : "world"));
  chain_ = model_.chain(tool.link, tool.offset, Eigen::Isometry3d(Eigen::Translation3d(root_offset)));
  for (const auto& s : chain_.steps())
    if (s.index >= 0) chain_joints_.push_back(s.index);
}

PluginDescription EndEffectorPosition::describe() {
  PluginDescription d{
      "The end-effector position from the perceived joints, by the robot's forward kinematics",
          {
              {"model", "path", "", "", "the robot's URDF (`teo/teo.urdf`)", true},
              {"world", "path", "", "",
               "a world file whose [tool] frame and robot.root_offset_xyz define the point (required unless `link`)",
               false},
              {"link", "string", "", "", "the link the point is fixed to (replaces the world's tool)", false},
              {"xyz", "numbers", "", "m", "the point in the link frame (default [0, 0, 0] or the world's)", false},
              {"rpy_deg", "numbers", "", "deg",
               "the tool frame's roll, pitch, yaw in the link frame (default [0, 0, 0] or the world's)", false},
              {"root_offset_xyz", "numbers", "", "m",
               "the model root in the demonstrations' frame (default [0, 0, 0] or the world's)", false},
              {"names", "strings", "", "",
               "the columns' names, one per axis (default ee_ and the axis; e.g. elbow_x, elbow_y, elbow_z for "
               "another point)",
               false},
          },
          {"ee_x, ee_y, ee_z (or those of `axes`, or the `names` key)"}};
  const std::vector<KeySpec> axes = declared_keys<AxesOption>();
  d.keys.insert(d.keys.end(), axes.begin(), axes.end());
  return d;
}

void EndEffectorPosition::extract(const SensorData& sensors, std::span<double> out, WorldEstimate&) const {
  require(out.size() == axes_.size(),
          fmt::format("ee_position: expected room for {} values, found {}", axes_.size(), out.size()));
  require(sensors.joint_names.size() == sensors.joint_positions.size(),
          fmt::format("ee_position: {} joint names but {} joint positions", sensors.joint_names.size(),
                      sensors.joint_positions.size()));
  std::vector<double> q(model_.joint_names().size(), 0.0);
  for (int i : chain_joints_) {
    const std::string& name = model_.joint_names()[static_cast<std::size_t>(i)];
    const auto it = std::find(sensors.joint_names.begin(), sensors.joint_names.end(), name);
    require(it != sensors.joint_names.end(),
            fmt::format("ee_position: the sensor data has no position for joint '{}' of the chain to the tool", name));
    const double v = sensors.joint_positions[static_cast<std::size_t>(it - sensors.joint_names.begin())];
    require(std::isfinite(v), fmt::format("ee_position: joint '{}' perceived at {}, expected a finite angle", name, v));
    q[static_cast<std::size_t>(i)] = v;
  }
  const Eigen::Vector3d p = chain_.position(q);
  for (std::size_t k = 0; k < axes_.size(); ++k) out[k] = p[axes_[k]];
}

}  // namespace cgda::features
