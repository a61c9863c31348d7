#include "cgda/dds/ros2_json.h"

#include <cmath>
#include <vector>

namespace {

// JSON has no NaN or infinity (see json.cc): null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json numbers(const std::vector<double>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : v) out.push_back(number(x));
  return out;
}

}  // namespace

namespace builtin_interfaces::msg::dds_ {
void to_json(nlohmann::json& j, const Time_& v) { j = {{"sec", v.sec()}, {"nanosec", v.nanosec()}}; }
void to_json(nlohmann::json& j, const Duration_& v) { j = {{"sec", v.sec()}, {"nanosec", v.nanosec()}}; }
}  // namespace builtin_interfaces::msg::dds_

namespace std_msgs::msg::dds_ {
void to_json(nlohmann::json& j, const Header_& v) { j = {{"stamp", v.stamp()}, {"frame_id", v.frame_id()}}; }
void to_json(nlohmann::json& j, const String_& v) { j = {{"data", v.data()}}; }
}  // namespace std_msgs::msg::dds_

namespace sensor_msgs::msg::dds_ {
void to_json(nlohmann::json& j, const JointState_& v) {
  j = {{"header", v.header()},
       {"name", v.name()},
       {"position", numbers(v.position())},
       {"velocity", numbers(v.velocity())},
       {"effort", numbers(v.effort())}};
}
void to_json(nlohmann::json& j, const Image_& v) {
  j = {{"header", v.header()},     {"height", v.height()}, {"width", v.width()},
       {"encoding", v.encoding()}, {"is_bigendian", v.is_bigendian()}, {"step", v.step()},
       {"data_bytes", v.data().size()}};
}
}  // namespace sensor_msgs::msg::dds_

namespace geometry_msgs::msg::dds_ {
void to_json(nlohmann::json& j, const Vector3_& v) {
  j = {{"x", number(v.x())}, {"y", number(v.y())}, {"z", number(v.z())}};
}
void to_json(nlohmann::json& j, const WrenchStamped_& v) {
  j = {{"header", v.header()}, {"wrench", {{"force", v.wrench().force()}, {"torque", v.wrench().torque()}}}};
}
}  // namespace geometry_msgs::msg::dds_

namespace trajectory_msgs::msg::dds_ {
void to_json(nlohmann::json& j, const JointTrajectoryPoint_& v) {
  j = {{"positions", numbers(v.positions())},
       {"velocities", numbers(v.velocities())},
       {"accelerations", numbers(v.accelerations())},
       {"effort", numbers(v.effort())},
       {"time_from_start", v.time_from_start()}};
}
void to_json(nlohmann::json& j, const JointTrajectory_& v) {
  j = {{"header", v.header()}, {"joint_names", v.joint_names()}, {"points", v.points()}};
}
}  // namespace trajectory_msgs::msg::dds_
