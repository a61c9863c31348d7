#include "world_commands.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/dds/wire_text.h"

namespace cgda::dds::world {

namespace {

// A name from the wire, as the robot side's log shows it.
std::string clipped(const std::string& text) { return wire_text(text); }

}  // namespace

// Checks one command against its part; the refusal reason, or empty.
std::string check_command(const RobotPart& part, const msg::JointCommand& c) {
  if (c.names().size() != c.positions().size())
    return fmt::format("{} names but {} positions", c.names().size(), c.positions().size());
  if (c.names().empty()) return "no joints";
  // Addressed to this part: a command for another part on this topic is a
  // controller's mistake, not a move of this one.
  if (c.part() != part.name)
    return fmt::format("its part is '{}', not '{}'", clipped(c.part()), part.name);
  if (!(std::isfinite(c.max_velocity()) && c.max_velocity() > 0))
    return fmt::format("max_velocity must be > 0 [rad/s], found {}", c.max_velocity());
  for (std::size_t k = 0; k < c.names().size(); ++k) {
    if (std::find(part.joints.begin(), part.joints.end(), c.names()[k]) == part.joints.end())
      return fmt::format("joint '{}' is not in body part '{}' ({})", clipped(c.names()[k]), part.name,
                         fmt::join(part.joints, ", "));
    if (!std::isfinite(c.positions()[k])) return fmt::format("joint '{}': position is not finite", clipped(c.names()[k]));
    if (std::find(c.names().begin(), c.names().begin() + static_cast<long>(k), c.names()[k]) !=
        c.names().begin() + static_cast<long>(k))
      return fmt::format("joint '{}' is named twice", c.names()[k]);
  }
  return {};
}

std::string check_command_id(unsigned long long id, unsigned long long last) {
  if (id == 0) return "id 0 is not a command id (ids start at 1 and increase)";
  if (id == last) return fmt::format("id {} repeats the last accepted id", id);
  if (id < last) return fmt::format("id {} goes back (the last accepted id is {})", id, last);
  return {};
}

std::pair<double, double> follow(double q, double v, double goal, double speed, double a, double dt) {
  if (dt <= 0) return {q, v};
  const double d = goal - q;
  const double want = std::copysign(std::min(speed, std::sqrt(2 * a * std::abs(d))), d);
  const double next_v = v + std::clamp(want - v, -a * dt, a * dt);
  const double next_q = q + next_v * dt;
  // Arrived (or would pass the goal this period): stop there. The braking
  // curve keeps the speed at that moment within about 2 a dt.
  if ((d >= 0 && next_v >= 0 && next_q >= goal) || (d <= 0 && next_v <= 0 && next_q <= goal)) return {goal, 0.0};
  // Within what one period at full acceleration covers, and slow (on the
  // braking curve): there, rather than creeping closer for several periods.
  if (std::abs(d) <= 0.5 * a * dt * dt && std::abs(next_v) <= a * dt) return {goal, 0.0};
  return {next_q, next_v};
}

}  // namespace cgda::dds::world
