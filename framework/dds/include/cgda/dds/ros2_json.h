// The ROS 2 standard messages of ros2.h as JSON (found by ADL),
// one object per sample for cgda-echo: field names as in the .msg
// definitions, non-finite numbers as null, images with their size and a
// byte count instead of the pixels (as for cgda's own types, json.h).
#pragma once

#include <nlohmann/json.hpp>

#include "cgda/dds/ros2.h"

namespace builtin_interfaces::msg::dds_ {
void to_json(nlohmann::json& j, const Time_& v);
void to_json(nlohmann::json& j, const Duration_& v);
}  // namespace builtin_interfaces::msg::dds_

namespace std_msgs::msg::dds_ {
void to_json(nlohmann::json& j, const Header_& v);
void to_json(nlohmann::json& j, const String_& v);
}  // namespace std_msgs::msg::dds_

namespace sensor_msgs::msg::dds_ {
void to_json(nlohmann::json& j, const JointState_& v);
void to_json(nlohmann::json& j, const Image_& v);
}  // namespace sensor_msgs::msg::dds_

namespace geometry_msgs::msg::dds_ {
void to_json(nlohmann::json& j, const Vector3_& v);
void to_json(nlohmann::json& j, const WrenchStamped_& v);
}  // namespace geometry_msgs::msg::dds_

namespace trajectory_msgs::msg::dds_ {
void to_json(nlohmann::json& j, const JointTrajectoryPoint_& v);
void to_json(nlohmann::json& j, const JointTrajectory_& v);
}  // namespace trajectory_msgs::msg::dds_
