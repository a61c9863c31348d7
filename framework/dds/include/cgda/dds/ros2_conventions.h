// ROS 2's wire conventions, for speaking to ROS 2 nodes and tools with no
// ROS 2 installed (docs/ros2.md): the standard messages of idl/ros2_*.idl
// (DDS type names <package>::msg::dds_::<Type>_) as Publisher/Subscriber
// types, ROS 2 topic names ("/joint_states") on the wire ("rt/joint_states"),
// and the two QoS profiles ROS 2 nodes use by default.
#pragma once

#include <string>
#include <string_view>

#include <cgda/msg/ros2_geometry_msgs.h>
#include <cgda/msg/ros2_geometry_msgsPubSubTypes.h>
#include <cgda/msg/ros2_sensor_msgs.h>
#include <cgda/msg/ros2_sensor_msgsPubSubTypes.h>
#include <cgda/msg/ros2_std_msgs.h>
#include <cgda/msg/ros2_std_msgsPubSubTypes.h>
#include <cgda/msg/ros2_trajectory_msgs.h>
#include <cgda/msg/ros2_trajectory_msgsPubSubTypes.h>

#include "cgda/dds/qos.h"
#include "cgda/dds/types.h"

namespace cgda::dds {

namespace ros2 {
using JointState = sensor_msgs::msg::dds_::JointState_;
using Image = sensor_msgs::msg::dds_::Image_;
using WrenchStamped = geometry_msgs::msg::dds_::WrenchStamped_;
using JointTrajectory = trajectory_msgs::msg::dds_::JointTrajectory_;
using JointTrajectoryPoint = trajectory_msgs::msg::dds_::JointTrajectoryPoint_;
using String = std_msgs::msg::dds_::String_;
using Header = std_msgs::msg::dds_::Header_;
using Time = builtin_interfaces::msg::dds_::Time_;
using Duration = builtin_interfaces::msg::dds_::Duration_;
}  // namespace ros2

#define CGDA_DDS_ROS2_PUBSUB(T, PS) \
  template <> struct PubSubTypeOf<T> { \
    using type = PS;                   \
  }
CGDA_DDS_ROS2_PUBSUB(ros2::JointState, sensor_msgs::msg::dds_::JointState_PubSubType);
CGDA_DDS_ROS2_PUBSUB(ros2::Image, sensor_msgs::msg::dds_::Image_PubSubType);
CGDA_DDS_ROS2_PUBSUB(ros2::WrenchStamped, geometry_msgs::msg::dds_::WrenchStamped_PubSubType);
CGDA_DDS_ROS2_PUBSUB(ros2::JointTrajectory, trajectory_msgs::msg::dds_::JointTrajectory_PubSubType);
CGDA_DDS_ROS2_PUBSUB(ros2::String, std_msgs::msg::dds_::String_PubSubType);
#undef CGDA_DDS_ROS2_PUBSUB

namespace ros2 {

// The DDS topic of a ROS 2 topic name: "/joint_states" -> "rt/joint_states"
// (a name without the leading '/' is taken as absolute too: cgda has no node
// namespace). Tokens are letters, digits and '_', not starting with a digit,
// separated by single '/'; anything else is a cgda::Error naming the name.
std::string wire_topic(std::string_view ros_name);
// The ROS 2 name of a DDS topic: "rt/joint_states" -> "/joint_states";
// empty for a topic outside ROS 2's "rt/" space.
std::string ros_name(std::string_view wire_topic);

// ROS 2's sensor-data profile (rmw_qos_profile_sensor_data): best effort,
// volatile, keep-last 5 — joint states, wrenches, images.
inline Qos sensor_data() { return {false, false, 5}; }
// ROS 2's default profile (rmw_qos_profile_default): reliable, volatile,
// keep-last 10 — trajectories. A reliable writer serves a best-effort
// reader, not the other way round: a node reading joint states with the
// default profile does not match a sensor-data writer (docs/ros2.md).
inline Qos default_profile() { return {true, false, 10}; }

}  // namespace ros2
}  // namespace cgda::dds
