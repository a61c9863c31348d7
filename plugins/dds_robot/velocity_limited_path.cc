#include "velocity_limited_path.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "cgda/error.h"

namespace cgda::dds_robot {

VelocityLimitedPath::VelocityLimitedPath(std::vector<double> start, std::vector<double> target, double max_velocity,
                                         double max_acceleration)
    : start_(std::move(start)), target_(std::move(target)) {
  require(start_.size() == target_.size(), "velocity-limited path: " + std::to_string(start_.size()) + " start positions but " +
                                               std::to_string(target_.size()) + " targets");
  require(std::isfinite(max_velocity) && max_velocity > 0,
          "velocity-limited path: max_velocity must be > 0 rad/s, found " + std::to_string(max_velocity));
  require(std::isfinite(max_acceleration) && max_acceleration >= 0,
          "velocity-limited path: max_acceleration must be > 0 rad/s^2 (or 0: none), found " + std::to_string(max_acceleration));
  for (std::size_t i = 0; i < start_.size(); ++i) {
    require(std::isfinite(start_[i]) && std::isfinite(target_[i]),
            "velocity-limited path: joint " + std::to_string(i) + " has a non-finite start or target");
    longest_ = std::max(longest_, std::abs(target_[i] - start_[i]));
  }
  peak_ = max_velocity;
  if (max_acceleration > 0) {
    // Trapezoid: ramp to max_velocity, cruise, ramp down; a way too short
    // to reach max_velocity is a triangle with a lower peak.
    peak_ = std::min(max_velocity, std::sqrt(longest_ * max_acceleration));
    ramp_s_ = peak_ / max_acceleration;
  }
  duration_s_ = longest_ <= 0 ? 0 : longest_ / peak_ + ramp_s_;
}

double VelocityLimitedPath::along(double t) const {
  if (ramp_s_ <= 0) return peak_ * t;
  const double a = peak_ / ramp_s_;
  if (t <= ramp_s_) return 0.5 * a * t * t;
  const double left = duration_s_ - t;
  if (left <= ramp_s_) return longest_ - 0.5 * a * left * left;
  return 0.5 * peak_ * ramp_s_ + peak_ * (t - ramp_s_);
}

std::vector<double> VelocityLimitedPath::at(double t_s) const {
  if (duration_s_ <= 0 || t_s >= duration_s_) return target_;
  const double s = std::clamp(along(std::max(0.0, t_s)) / longest_, 0.0, 1.0);
  std::vector<double> out(start_.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = start_[i] + s * (target_[i] - start_[i]);
  return out;
}

}  // namespace cgda::dds_robot
