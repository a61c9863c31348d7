// Private to cgda_dds: the ROS 2 side of the robot-side world (WorldServer
// with a [robot.ros2] table, docs/ros2.md). The simulated robot plays a
// ros2_control robot: sensor_msgs/JointState of every joint on
// /joint_states, the wrench as geometry_msgs/WrenchStamped and the camera as
// sensor_msgs/Image (rgb8), all with ROS 2's sensor-data QoS; it takes
// trajectory_msgs/JointTrajectory on the joint_trajectory_controller's topic
// (ROS 2's default QoS) and follows each trajectory's points in order, at
// finite joint speed, timed by their time_from_start where the world's
// speed limit allows.
#pragma once

#include <chrono>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/types.h"

namespace cgda::dds::world {

// The [robot.ros2] table: keys joint_states_topic, trajectory_topic,
// wrench_topic, image_topic (as the ros2 robot plugin names them; ROS 2
// names, "rt" added on the wire), wrench_frame, camera_frame,
// trajectory_lease_s.
struct Ros2Options {
  std::string joint_states = "/joint_states";
  std::string trajectory = "/joint_trajectory_controller/joint_trajectory";
  std::string wrench = "/wrench";            // "": no WrenchStamped stream
  std::string image = "/camera/image_raw";   // "": no Image stream
  std::string wrench_frame;              // header.frame_id of the wrench: the sensor's link, no default
  std::string camera_frame = "camera";   // header.frame_id of the image
  // The AUTOMATIC liveliness lease the trajectory reader asks of its writer
  // [s]: the controller is lost (and the world holds) when it lapses. 0:
  // infinite, ROS 2's default, which any ROS 2 publisher offers; then the
  // world holds only when the controller's writer goes away.
  double trajectory_lease_s = kCommandLease_s;

  // Reads the keys above; a bad topic name is a cgda::Error naming the key.
  // `wrench`: whether the world senses a wrench (WorldStreams publishes
  // one): then, with a wrench_topic, wrench_frame is required, since the
  // link a robot's sensor sits on is that robot's (TEO's JR3:
  // r_wrist_pitch_link, as configs/iron-world-ros2.toml says).
  static Ros2Options from_config(const Config& table, bool wrench);
};

// One trajectory as the DDS thread checked it.
struct Trajectory {
  std::vector<int> joints;  // simulator joint indices, in joint_names order
  struct Point {
    std::vector<double> positions;  // [rad], one per joint
    double time_s = 0;              // time_from_start
  };
  std::vector<Point> points;  // empty: stop where the arm is

  // The same move: the same joints through the same positions (a resend,
  // which may be timed anew from where the arm is).
  bool same_path(const Trajectory& o) const {
    if (joints != o.joints || points.size() != o.points.size() || points.empty()) return false;
    for (std::size_t k = 0; k < points.size(); ++k)
      if (points[k].positions != o.points[k].positions) return false;
    return true;
  }
};

// Checks a JointTrajectory against the world's joints; the refusal reason
// (empty when accepted, then `out` holds it).
std::string check_trajectory(const ros2_msg::JointTrajectory& t, const std::vector<std::string>& world_joints,
                             Trajectory& out);

class Ros2World {
 public:
  // `wrench` / `image`: whether the world senses them (a stream exists only then).
  Ros2World(const Participant& participant, Ros2Options options, std::vector<std::string> joints,
            std::vector<std::pair<double, double>> limits, bool wrench, bool image);

  std::string describe() const;

  // Before this tick's move: a new trajectory, or the next point of the one
  // being followed once the arm is at the goal, sets goal and speed of its
  // joints (clamped to the joint limits). Refusals are logged here.
  // True when it took a new trajectory this tick (from the live
  // controller: one its writer sent just before it was lost is dropped).
  bool steer(std::chrono::steady_clock::time_point now, const std::vector<double>& q, std::vector<double>& goal,
             std::vector<double>& speed, double max_velocity, std::ostream& log);
  // Motor executions that ended by `now` (cumulative): one per trajectory
  // (ROS 2's JointTrajectory has no field for a move number: the message is
  // the move, counted on arrival, not by timing), over when a newer one
  // arrives or once the arm has rested at its last point for rest_s.
  int motor_executions(std::chrono::steady_clock::time_point now, bool at_goal, double rest_s);

  void publish_joint_states(const msg::Time& stamp, const std::vector<double>& q, const std::vector<double>& v);
  void publish_wrench(const msg::Wrench& w);
  void publish_image(const msg::Image& image);

  std::pair<long, long> commands() const;  // trajectories accepted, refused

  // The trajectory reader takes one controller's trajectories (the first
  // writer); the world watches it for a lost controller and a second one.
  const detail::ReaderBase& reader() const { return *trajectories_; }
  // Stops following: the arm is held (the world set its goal); a trajectory
  // that arrives afterwards is followed, the one that was cut off is not
  // resumed.
  void abandon();

 private:
  void load_point(const std::vector<double>& q, std::vector<double>& goal, std::vector<double>& speed,
                  double max_velocity);

  Ros2Options o_;
  std::vector<std::string> joints_;
  std::vector<std::pair<double, double>> limits_;

  // Written by the DDS thread.
  mutable std::mutex mutex_;
  std::optional<Trajectory> fresh_;
  detail::WriterId fresh_writer_{};
  long accepted_ = 0, refused_ = 0;
  int superseded_ = 0;  // trajectories replaced in fresh_ before the loop took them
  std::vector<std::pair<long, std::string>> refusals_;  // (n-th refusal, why) since the loop looked

  // The loop's (steer(), motor_executions()).
  Trajectory active_;
  std::size_t next_ = 0;  // next point to load
  bool following_ = false;
  int ended_ = 0;
  bool in_progress_ = false;  // a motor execution started and not yet over
  bool finished_ = false;     // the last trajectory's last point was reached
  std::chrono::steady_clock::time_point finished_at_;

  Publisher<ros2_msg::JointState> states_;
  std::unique_ptr<Publisher<ros2_msg::WrenchStamped>> wrench_;
  std::unique_ptr<Publisher<ros2_msg::Image>> image_;
  ros2_msg::Image frame_;  // reused buffer
  std::unique_ptr<Subscriber<ros2_msg::JointTrajectory>> trajectories_;  // last: it fills fresh_
};

}  // namespace cgda::dds::world
