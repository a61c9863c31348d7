// Reading the world files' and feature tables' 3-vectors ([x, y, z],
// [roll, pitch, yaw]): one reader for the simbody core and the features
// that share it, so every such key fails with the same message.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>

#include "cgda/config.h"

namespace cgda::sim {

// Key `key` of `c` as 3 numbers; any other count is an error naming the key.
inline Eigen::Vector3d read_vec3(const Config& c, const char* key) {
  const std::vector<double> v = c.get_numbers(key);
  if (v.size() != 3) c.fail(key, fmt::format("expected 3 numbers, found {}", v.size()));
  return {v[0], v[1], v[2]};
}

}  // namespace cgda::sim
