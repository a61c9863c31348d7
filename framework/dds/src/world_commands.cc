#include "world_commands.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace cgda::dds::world {

// Checks one command against its part; the refusal reason, or empty.
std::string check_command(const RobotPart& part, const msg::JointCommand& c) {
  if (c.names().size() != c.positions().size())
    return fmt::format("{} names but {} positions", c.names().size(), c.positions().size());
  if (c.names().empty()) return "no joints";
  if (!(std::isfinite(c.max_velocity()) && c.max_velocity() > 0))
    return fmt::format("max_velocity must be > 0 [rad/s], found {}", c.max_velocity());
  for (std::size_t k = 0; k < c.names().size(); ++k) {
    if (std::find(part.joints.begin(), part.joints.end(), c.names()[k]) == part.joints.end())
      return fmt::format("joint '{}' is not in body part '{}' ({})", c.names()[k], part.name,
                         fmt::join(part.joints, ", "));
    if (!std::isfinite(c.positions()[k])) return fmt::format("joint '{}': position is not finite", c.names()[k]);
  }
  return {};
}

}  // namespace cgda::dds::world
