// Robot plugin "ros2": any robot driven by ros2_control, over ROS 2's DDS
// wire conventions with no ROS 2 installed (docs/ros2.md).
//  - Joints from sensor_msgs/JointState (default /joint_states), matched by
//    name to the configured joints (the URDF's movable ones by default);
//    other joints are ignored.
//  - Each motor execution is one trajectory_msgs/JointTrajectory to a
//    joint_trajectory_controller (default
//    /joint_trajectory_controller/joint_trajectory): one point, positions
//    only (the controller interpolates linearly), time_from_start so that
//    no joint moves faster than max_velocity. The move is over once the
//    joint states are within tolerance, else it times out naming the topic.
//  - Optionally the wrench (geometry_msgs/WrenchStamped) and the camera
//    (sensor_msgs/Image, rgb8 or bgr8).
// Never commands outside the joint limits; a stream that is stale, missing
// or malformed is a cgda::Error naming its topic. QoS as ROS 2's defaults:
// the command reliable, volatile, keep-last 10; sensor topics sensor-data
// (best effort, keep-last 5), which also match reliable ROS 2 publishers.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/options.h"
#include "cgda/robot.h"

namespace cgda::ros2 {

struct Ros2Options {
  std::vector<std::string> joints;  // the robot's joints, the controller's order
  std::vector<double> lower;        // joint limits [rad], one per joint
  std::vector<double> upper;
  // ROS 2 topic names as a ROS 2 user writes them; "rt" is added on the wire.
  std::string joint_states_topic = "/joint_states";
  std::string trajectory_topic = "/joint_trajectory_controller/joint_trajectory";
  std::string wrench_topic;          // empty: no wrench in perception
  std::string image_topic;           // empty: no image in perception
  double max_velocity = 0.5;         // [rad/s], fastest any joint is commanded to move
  double min_duration_s = 0.1;       // shortest time_from_start sent
  double tolerance = 0.01;           // [rad], |state - target| for "there"
  double settle_timeout_s = 5;       // after time_from_start, to get there
  double stale_after_s = 0.5;        // a stream whose latest sample is older has gone quiet
  double startup_timeout_s = 5;      // for the first joint states and the controller
  dds::ParticipantOptions dds;       // domain unset: CGDA_DOMAIN, else ROS_DOMAIN_ID, else 0

  // The [robot] table (keys in describe()). Joints and limits come from the
  // URDF (`urdf`: every movable joint, or the `joints` named) unless
  // `lower` / `upper` [rad] are given.
  static Ros2Options from_config(const Config& config);
  // The driver's numeric keys, declared once (cgda/options.h): read by
  // from_config(), listed by describe(), checked for options made in code.
  void visit(Keys& keys);
};

class Ros2Robot : public Robot {
 public:
  explicit Ros2Robot(const Config& config);
  explicit Ros2Robot(Ros2Options options);
  static PluginDescription describe();
  ~Ros2Robot() override;
  Ros2Robot(const Ros2Robot&) = delete;
  Ros2Robot& operator=(const Ros2Robot&) = delete;

  const std::vector<std::string>& joint_names() const override;
  void execute(std::span<const double> target, std::uint32_t move) override;
  SensorData perceive() override;
  // Ends the waits of connect() and execute() (within 50 ms) with an error:
  // no trajectory is sent after it. The one in progress runs to its end, or
  // the robot side holds once this plugin's liveliness lease lapses as the
  // host exits (docs/ros2.md).
  void hold() noexcept override;
  SensorRequest provides() const override {
    return {!options().wrench_topic.empty(), !options().image_topic.empty(), false};
  }

  const Ros2Options& options() const;
  int domain_id() const;

 private:
  void connect();  // waits for the ROS 2 side once, at first use
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgda::ros2
