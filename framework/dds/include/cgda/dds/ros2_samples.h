// ROS 2 samples from outside, checked and turned into cgda's sensor data
// (cgda-record; anything that reads a ROS 2 robot's streams): a malformed
// sample is refused with the reason, never passed on with a NaN in it.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cgda/dds/ros2.h"
#include "cgda/sensors.h"

namespace cgda::dds::ros2 {

// Why a JointState is malformed (no names, name and position counts that
// differ, a joint named twice, a position that is not finite), or empty.
std::string joint_state_problem(const ros2_msg::JointState& s);
// Why a WrenchStamped is malformed (a value that is not finite), or empty.
std::string wrench_problem(const ros2_msg::WrenchStamped& w);
// Fx Fy Fz Tx Ty Tz.
Wrench wrench_of(const ros2_msg::WrenchStamped& w);
// An rgb8 or bgr8 Image as RGB rows; nullopt with the reason in `problem`
// for another encoding, a step other than width * 3 (or padded rows with a
// data size other than step * height), or an empty frame.
std::optional<Image> image_of(const ros2_msg::Image& m, std::string& problem);

// The latest position of every joint heard of on a JointState topic,
// merged over samples by name (several publishers may share /joint_states).
class JointPositionsByName {
 public:
  // False (and nothing taken) for a malformed sample; `problem` says why.
  bool take(const ros2_msg::JointState& s, std::string& problem);
  std::optional<double> position(const std::string& joint) const;
  double newest_stamp_s() const { return newest_stamp_s_; }
  std::vector<std::string> names() const;  // in the order first heard of

 private:
  std::map<std::string, double> positions_;
  std::vector<std::string> order_;
  double newest_stamp_s_ = 0;
};

}  // namespace cgda::dds::ros2
