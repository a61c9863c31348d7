#include "cgda/dds/robot_table.h"

#include <map>
#include <utility>

#include <fmt/format.h>

#include "cgda/dds/topics.h"
#include "cgda/error.h"

namespace cgda::dds {

namespace {

// A topic name made of config values: its error names the key that holds
// the offending segment.
template <typename Make>
std::string topic_at(const Config& table, std::string_view key, Make make) {
  try {
    return make();
  } catch (const Error& e) {
    table.fail(key, e.what());
  }
}

}  // namespace

std::optional<RobotLink::Defaults> RobotLink::of_plugin(std::string_view plugin) {
  if (plugin == "dds_robot") return Defaults{};
  if (plugin == "teo") return Defaults{.robot = "teo", .wrench_sensor = "", .camera = ""};
  return std::nullopt;
}

RobotLink RobotLink::from_config(const Config& robot, const Defaults& defaults) {
  RobotLink link;
  if (defaults.robot.empty() && !robot.has("name"))
    robot.fail("name", "expected the robot's name, the first segment of its topics (NAME/PART/state, "
                       "NAME/PART/command, ...), found none: a robot on cgda's topics has no default name (robot "
                       "plugin \"teo\", TEO's settings, defaults to \"teo\")");
  link.robot = defaults.robot.empty() ? robot.get_string("name") : robot.get_string("name", defaults.robot);
  link.wrench_sensor = robot.get_string("wrench", defaults.wrench_sensor);
  link.camera = robot.get_string("camera", defaults.camera);
  // The robot name alone (a part segment that is surely valid), so that a bad
  // name is reported at `name`, not at the first part.
  topic_at(robot, "name", [&] { return topics::joint_state(link.robot, "part"); });
  if (!link.wrench_sensor.empty())
    link.wrench_topic = topic_at(robot, "wrench", [&] { return topics::wrench(link.robot, link.wrench_sensor); });
  if (!link.camera.empty())
    link.image_topic = topic_at(robot, "camera", [&] { return topics::image(link.robot, link.camera); });

  if (!robot.has("parts")) robot.fail("parts", "expected [[robot.parts]] tables (name, joints), found none");
  std::map<std::string, std::string> owner;  // joint -> its part
  for (const auto& t : robot.get_tables("parts")) {
    RobotPart part;
    part.name = t.get_string("name");
    part.joints = t.get_strings("joints");
    part.table = t;
    if (part.joints.empty()) t.fail("joints", "expected at least one joint name, found an empty list");
    part.state_topic = topic_at(t, "name", [&] { return topics::joint_state(link.robot, part.name); });
    part.command_topic = topic_at(t, "name", [&] { return topics::joint_command(link.robot, part.name); });
    for (const auto& other : link.parts)
      if (other.name == part.name) t.fail("name", fmt::format("body part '{}' is listed twice", part.name));
    for (const auto& joint : part.joints) {
      const auto [it, fresh] = owner.emplace(joint, part.name);
      if (!fresh) t.fail("joints", fmt::format("joint '{}' is already in body part '{}'", joint, it->second));
    }
    link.parts.push_back(std::move(part));
  }
  if (link.parts.empty()) robot.fail("parts", "expected [[robot.parts]] tables (name, joints), found none");
  return link;
}

std::vector<std::string> RobotLink::joint_names() const {
  std::vector<std::string> out;
  for (const auto& part : parts) out.insert(out.end(), part.joints.begin(), part.joints.end());
  return out;
}

}  // namespace cgda::dds
