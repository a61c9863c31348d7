// What the ros2 robot reads from the ROS 2 side, checked and converted
// without DDS endpoints (so tests drive it directly):
//  - JointPositions merges sensor_msgs/JointState samples by joint name:
//    the robot's joints are taken from whichever sample names them (several
//    publishers may share /joint_states), other joints are ignored, and a
//    malformed sample (name and position counts that differ, a position
//    that is not finite) is refused with a message naming the topic;
//  - image_from_ros turns an rgb8 or bgr8 sensor_msgs/Image into the
//    project's RGB image, refusing a wrong step or data size;
//  - wrench_from_ros takes a geometry_msgs/WrenchStamped.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cgda/dds/ros2.h"
#include "cgda/sensors.h"

namespace cgda::ros2 {

using Clock = std::chrono::steady_clock;

class JointPositions {
 public:
  // `joints`: the robot's joints, in its order; `topic` names the stream in
  // messages (e.g. "/joint_states (DDS topic rt/joint_states)").
  JointPositions(std::vector<std::string> joints, std::string topic);

  // Takes one sample (called from a DDS thread). A malformed one changes
  // nothing; it is remembered for the next check(). Returns false for it.
  bool take(const dds::ros2_msg::JointState& sample, Clock::time_point arrival);

  struct Snapshot {
    std::vector<double> positions;          // robot order
    std::vector<Clock::time_point> arrival;  // when each joint was last heard of
    std::vector<bool> known;                 // heard of at all
    double newest_stamp_s = 0;               // newest header stamp among them [s]
  };
  Snapshot snapshot() const;

  // Throws the first malformed sample received since the last check (then
  // forgets it), else a joint never heard of or last heard of more than
  // `stale_after_s` ago; returns the positions otherwise.
  std::vector<double> check(double stale_after_s, double* newest_stamp_s = nullptr);

  // Joints never named by any sample so far, comma-separated ("" if none).
  std::string missing() const;
  std::uint64_t refused() const;  // malformed samples so far
  const std::string& topic() const { return topic_; }

 private:
  std::vector<std::string> joints_;
  std::string topic_;
  mutable std::mutex mutex_;
  Snapshot latest_;
  std::optional<std::string> bad_;  // the first malformed sample since check()
  std::uint64_t refused_ = 0;
  std::vector<std::string> seen_names_;  // of the latest sample, for "has no joint" messages
};

// An rgb8 or bgr8 frame as the project's RGB image (row padding dropped).
// Anything else (another encoding, step < 3 * width, data other than
// step * height bytes, an empty frame) is a cgda::Error naming `topic`.
Image image_from_ros(const dds::ros2_msg::Image& frame, const std::string& topic);

// Fx Fy Fz Tx Ty Tz of a WrenchStamped; a value that is not finite is a
// cgda::Error naming `topic`.
Wrench wrench_from_ros(const dds::ros2_msg::WrenchStamped& sample, const std::string& topic);

}  // namespace cgda::ros2
