// The joint-space path a motor execution streams to the robot: a straight
// line from the start to the target, timed so that the joint with the
// longest way moves at max_velocity and every other one slower (they all
// arrive together). A move is a path, not a jump (docs/algorithms.md §4).
#pragma once

#include <vector>

namespace cgda::teo {

class VelocityLimitedPath {
 public:
  // Sizes must agree, values be finite and max_velocity > 0 (cgda::Error).
  VelocityLimitedPath(std::vector<double> start, std::vector<double> target, double max_velocity);

  double duration_s() const { return duration_s_; }
  // The setpoint t seconds after the start: start at t <= 0, target at
  // t >= duration_s(), on the line in between.
  std::vector<double> at(double t_s) const;
  const std::vector<double>& target() const { return target_; }

 private:
  std::vector<double> start_;
  std::vector<double> target_;
  double duration_s_ = 0;
};

}  // namespace cgda::teo
