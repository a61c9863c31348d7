#include "cgda/dds/topics.h"

#include <cctype>

#include "cgda/error.h"

namespace cgda::dds::topics {

namespace {

void check_segment(std::string_view segment, std::string_view what) {
  bool ok = !segment.empty();
  for (char c : segment) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  require(ok, "DDS topic name: " + std::string(what) +
                  " must be letters, digits and '_' (one segment of a topic name), found '" +
                  std::string(segment) + "'");
}

std::string join(std::string_view robot, std::string_view middle, std::string_view middle_what,
                 std::string_view last) {
  check_segment(robot, "the robot name");
  check_segment(middle, middle_what);
  return std::string(robot) + "/" + std::string(middle) + "/" + std::string(last);
}

}  // namespace

std::string joint_state(std::string_view robot, std::string_view part) {
  return join(robot, part, "the body part", "state");
}
std::string joint_command(std::string_view robot, std::string_view part) {
  return join(robot, part, "the body part", "command");
}
std::string wrench(std::string_view robot, std::string_view sensor) {
  return join(robot, sensor, "the force/torque sensor name", "wrench");
}
std::string image(std::string_view robot, std::string_view camera) {
  return join(robot, camera, "the camera name", "rgb");
}

std::string estop(std::string_view robot) {
  check_segment(robot, "the robot name");
  return std::string(robot) + "/estop";
}

std::string world_state(std::string_view robot) {
  check_segment(robot, "the robot name");
  return std::string(robot) + "/world";
}

Qos qos_for(std::string_view topic) {
  const auto slash = topic.rfind('/');
  const std::string_view last = slash == std::string_view::npos ? topic : topic.substr(slash + 1);
  if (last == "command") return Qos::command();
  if (last == "estop") return Qos::estop();
  if (topic == kProgress || topic == kRos2Progress) return Qos::latched(kProgressDepth);
  if (topic == kSummary || topic == kRos2Summary || topic == kActionModel || topic == kTarget || last == "world")
    return Qos::latched(1);
  return Qos::sensor();
}

}  // namespace cgda::dds::topics
