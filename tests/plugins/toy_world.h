// The toy world of the test plugins: features computed from joint angles
// alone, so that a feature plugin and a simulator agree by construction.
#pragma once

#include <numeric>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda::test {

inline const std::vector<std::string>& toy_feature_names() {
  static const std::vector<std::string> names{"reach", "first"};
  return names;
}

// reach = sum of the joints [rad]; first = the first joint [rad].
inline double toy_feature(const std::string& name, std::span<const double> joints) {
  if (name == "reach") return std::accumulate(joints.begin(), joints.end(), 0.0);
  if (name == "first") return joints.empty() ? 0.0 : joints[0];
  throw Error(fmt::format("toy world: no feature '{}' (known: reach, first)", name));
}

}  // namespace cgda::test
