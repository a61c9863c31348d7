// ROS 2's wire conventions, so that cgda talks to ROS 2 nodes with no ROS 2
// installed (docs/ros2.md): the standard messages of idl/ros2_*.idl under
// their DDS type names (sensor_msgs::msg::dds_::JointState_, ...), topic
// names as ROS 2 puts them on the wire ("/joint_states" -> "rt/joint_states"),
// ROS 2's two usual QoS profiles and its ROS_DOMAIN_ID.
#pragma once

#include <cgda/msg/ros2_builtin_interfaces.h>
#include <cgda/msg/ros2_builtin_interfacesPubSubTypes.h>
#include <cgda/msg/ros2_geometry_msgs.h>
#include <cgda/msg/ros2_geometry_msgsPubSubTypes.h>
#include <cgda/msg/ros2_sensor_msgs.h>
#include <cgda/msg/ros2_sensor_msgsPubSubTypes.h>
#include <cgda/msg/ros2_std_msgs.h>
#include <cgda/msg/ros2_std_msgsPubSubTypes.h>
#include <cgda/msg/ros2_trajectory_msgs.h>
#include <cgda/msg/ros2_trajectory_msgsPubSubTypes.h>

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include "cgda/dds/qos.h"
#include "cgda/dds/types.h"

namespace cgda::dds {

namespace ros2_msg {
using Time = builtin_interfaces::msg::dds_::Time_;
using Duration = builtin_interfaces::msg::dds_::Duration_;
using Header = std_msgs::msg::dds_::Header_;
using String = std_msgs::msg::dds_::String_;
using Vector3 = geometry_msgs::msg::dds_::Vector3_;
using Wrench = geometry_msgs::msg::dds_::Wrench_;
using WrenchStamped = geometry_msgs::msg::dds_::WrenchStamped_;
using JointState = sensor_msgs::msg::dds_::JointState_;
using Image = sensor_msgs::msg::dds_::Image_;
using JointTrajectoryPoint = trajectory_msgs::msg::dds_::JointTrajectoryPoint_;
using JointTrajectory = trajectory_msgs::msg::dds_::JointTrajectory_;
}  // namespace ros2_msg

// Publisher<T> / Subscriber<T> of the ROS 2 messages use their generated types.
template <> struct PubSubTypeOf<ros2_msg::String> { using type = std_msgs::msg::dds_::String_PubSubType; };
template <> struct PubSubTypeOf<ros2_msg::WrenchStamped> {
  using type = geometry_msgs::msg::dds_::WrenchStamped_PubSubType;
};
template <> struct PubSubTypeOf<ros2_msg::JointState> { using type = sensor_msgs::msg::dds_::JointState_PubSubType; };
template <> struct PubSubTypeOf<ros2_msg::Image> { using type = sensor_msgs::msg::dds_::Image_PubSubType; };
template <> struct PubSubTypeOf<ros2_msg::JointTrajectory> {
  using type = trajectory_msgs::msg::dds_::JointTrajectory_PubSubType;
};

namespace ros2 {

// The DDS topic of a ROS 2 topic name: "rt" + the fully qualified name,
// e.g. "/joint_states" -> "rt/joint_states". A relative name ("joint_states")
// is taken in the root namespace, as for a node without one. Names follow
// ROS 2's rules (tokens of letters, digits and '_', not starting with a
// digit, split by single '/'); anything else ("~", "{node}", "a//b",
// "/a/") is a cgda::Error naming it.
std::string wire_topic(std::string_view ros_topic);

// The ROS 2 name of a DDS topic: "rt/joint_states" -> "/joint_states";
// nullopt when the DDS topic is not a ROS 2 topic (no "rt/" prefix).
std::optional<std::string> ros_topic(std::string_view wire_topic);

// rclcpp's default QoS (rmw_qos_profile_default): reliable, volatile,
// keep-last 10. ros2_control's controllers take commands with it.
inline Qos default_qos() { return {true, false, 10}; }
// rmw_qos_profile_sensor_data: best effort, volatile, keep-last 5. A
// best-effort reader also matches a reliable writer (joint_state_broadcaster).
inline Qos sensor_data_qos() { return {false, false, 5}; }

// The domain id: `configured` if set, else env CGDA_DOMAIN, else env
// ROS_DOMAIN_ID (what the ROS 2 side uses), else 0. Out of range or not a
// number is a cgda::Error naming the variable.
int resolve_domain_id(std::optional<int> configured);

// builtin_interfaces/Time of a wall-clock time, and back [s since the epoch].
ros2_msg::Time to_time(std::chrono::system_clock::time_point t);
ros2_msg::Time now_time();
double to_seconds(const ros2_msg::Time& t);
// A Duration of `seconds` >= 0 (rounded to the nanosecond).
ros2_msg::Duration to_duration(double seconds);
double to_seconds(const ros2_msg::Duration& d);

}  // namespace ros2
}  // namespace cgda::dds
