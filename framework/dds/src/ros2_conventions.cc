#include "cgda/dds/ros2_conventions.h"

#include <cctype>

#include "cgda/error.h"

namespace cgda::dds::ros2 {

std::string wire_topic(std::string_view ros_name) {
  std::string_view name = ros_name;
  if (!name.empty() && name.front() == '/') name.remove_prefix(1);
  bool ok = !name.empty() && name.back() != '/';
  bool token_start = true;
  for (char c : name) {
    if (c == '/') {
      ok = ok && !token_start;  // no empty token ("//")
      token_start = true;
      continue;
    }
    const auto u = static_cast<unsigned char>(c);
    ok = ok && (std::isalnum(u) || c == '_') && !(token_start && std::isdigit(u));
    token_start = false;
  }
  require(ok, "ROS 2 topic name: expected tokens of letters, digits and '_' (not starting with a digit) "
              "separated by '/', e.g. /joint_states, found '" +
                  std::string(ros_name) + "'");
  return "rt/" + std::string(name);
}

std::string ros_name(std::string_view wire_topic) {
  if (wire_topic.size() <= 3 || wire_topic.substr(0, 3) != "rt/") return {};
  return "/" + std::string(wire_topic.substr(3));
}

}  // namespace cgda::dds::ros2
