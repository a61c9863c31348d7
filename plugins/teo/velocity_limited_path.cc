#include "velocity_limited_path.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "cgda/error.h"

namespace cgda::teo {

VelocityLimitedPath::VelocityLimitedPath(std::vector<double> start, std::vector<double> target, double max_velocity)
    : start_(std::move(start)), target_(std::move(target)) {
  require(start_.size() == target_.size(), "teo path: " + std::to_string(start_.size()) + " start positions but " +
                                               std::to_string(target_.size()) + " targets");
  require(std::isfinite(max_velocity) && max_velocity > 0,
          "teo path: max_velocity must be > 0 rad/s, found " + std::to_string(max_velocity));
  double longest = 0;
  for (std::size_t i = 0; i < start_.size(); ++i) {
    require(std::isfinite(start_[i]) && std::isfinite(target_[i]),
            "teo path: joint " + std::to_string(i) + " has a non-finite start or target");
    longest = std::max(longest, std::abs(target_[i] - start_[i]));
  }
  duration_s_ = longest / max_velocity;
}

std::vector<double> VelocityLimitedPath::at(double t_s) const {
  if (duration_s_ <= 0 || t_s >= duration_s_) return target_;
  const double s = std::max(0.0, t_s / duration_s_);
  std::vector<double> out(start_.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = start_[i] + s * (target_[i] - start_[i]);
  return out;
}

}  // namespace cgda::teo
