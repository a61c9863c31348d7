// Topic names (docs/topics.md is the reference: every topic, its type, QoS).
//   ROBOT/PART/state     msg::JointState     sensor QoS
//   ROBOT/PART/command   msg::JointCommand   command QoS
//   ROBOT/SENSOR/wrench  msg::Wrench         sensor QoS
//   ROBOT/CAMERA/rgb     msg::Image          sensor QoS
//   ROBOT/estop          msg::EmergencyStop  e-stop QoS
//   cgda/features        msg::FeatureVector  sensor QoS
//   cgda/progress        msg::ExecutionProgress  latched, depth 100
//   cgda/summary         msg::RunSummary     latched, depth 1
//   cgda/action_model    msg::ActionModel    latched, depth 1
//   rt/cgda/progress     std_msgs/String (the JSON line)  latched, depth 100
//   rt/cgda/summary      std_msgs/String (the JSON line)  latched, depth 1
// (the last two for ROS 2 tools: `ros2 topic echo /cgda/progress`, docs/ros2.md)
#pragma once

#include <string>
#include <string_view>

#include "cgda/dds/qos.h"

namespace cgda::dds::topics {

inline constexpr std::string_view kProgress = "cgda/progress";
inline constexpr std::string_view kSummary = "cgda/summary";
inline constexpr std::string_view kActionModel = "cgda/action_model";
inline constexpr std::string_view kFeatures = "cgda/features";
inline constexpr std::string_view kTarget = "cgda/target";  // the mind's chosen move (MoveTarget)
// The same samples as JSON lines in std_msgs/String, on ROS 2's "rt/" topics.
inline constexpr std::string_view kRos2Progress = "rt/cgda/progress";
inline constexpr std::string_view kRos2Summary = "rt/cgda/summary";
inline constexpr int kProgressDepth = 100;  // a late joiner sees the whole run (OET: otc <= 100 moves)

// Names are path-like segments: letters, digits, '_' (a bad segment is a
// cgda::Error naming it), e.g. joint_state("teo", "rightArm") = "teo/rightArm/state".
std::string joint_state(std::string_view robot, std::string_view part);
std::string joint_command(std::string_view robot, std::string_view part);
std::string wrench(std::string_view robot, std::string_view sensor);  // teo/jr3/wrench
std::string image(std::string_view robot, std::string_view camera);   // teo/camera/rgb
std::string estop(std::string_view robot);                            // teo/estop
std::string world_state(std::string_view robot);                      // teo/world

// The QoS the project uses for a topic of the scheme above: command QoS for
// ".../command", e-stop QoS for ".../estop", latched for cgda/progress, cgda/summary, cgda/action_model
// (and their rt/ twins), sensor QoS for everything else.
Qos qos_for(std::string_view topic);

}  // namespace cgda::dds::topics
