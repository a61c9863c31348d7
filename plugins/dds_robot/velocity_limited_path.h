// The joint-space path a motor execution streams to the robot: a straight
// line from the start to the target, timed so that the joint with the
// longest way moves at max_velocity and every other one slower (they all
// arrive together). With a max_acceleration, the timing along the line is
// a trapezoid (or, for a short way, a triangle): the longest joint speeds
// up and slows down at max_acceleration, so no joint ever accelerates
// faster. A move is a path, not a jump (docs/algorithms.md §4).
#pragma once

#include <vector>

namespace cgda::dds_robot {

class VelocityLimitedPath {
 public:
  // Sizes must agree, values be finite, max_velocity > 0 and
  // max_acceleration > 0 or 0 for none (cgda::Error).
  VelocityLimitedPath(std::vector<double> start, std::vector<double> target, double max_velocity,
                      double max_acceleration = 0);

  double duration_s() const { return duration_s_; }
  // The setpoint t seconds after the start: start at t <= 0, target at
  // t >= duration_s(), on the line in between.
  std::vector<double> at(double t_s) const;
  const std::vector<double>& target() const { return target_; }

 private:
  // The longest joint's way done by t [rad].
  double along(double t_s) const;

  std::vector<double> start_;
  std::vector<double> target_;
  double longest_ = 0;     // [rad]
  double peak_ = 0;        // the longest joint's top speed [rad/s]
  double ramp_s_ = 0;      // speeding up (and slowing down) [s]; 0 without an acceleration limit
  double duration_s_ = 0;
};

}  // namespace cgda::dds_robot
