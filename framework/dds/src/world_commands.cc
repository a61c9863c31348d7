#include "world_commands.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/dds/stamp.h"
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

void Inbox::take(const RobotPart& part, const std::vector<std::string>& joints, const msg::JointCommand& c,
                 const detail::WriterId& from, const PublishedPositions& published, const std::string& estop_refusal) {
  std::string refusal = check_command(part, c);
  std::lock_guard lock(mutex);
  // A new controller: its own id sequence (and its own move numbers).
  const bool new_controller = writer != from;
  if (new_controller) {
    writer = from;
    id = 0;
  }
  if (refusal.empty()) refusal = check_command_id(c.id(), id);
  if (refusal.empty()) refusal = estop_refusal;
  if (!refusal.empty()) {
    ++refused;
    last_refusal = fmt::format("command {} on '{}' refused: {}", c.id(), part.command_topic, refusal);
    return;
  }
  // check_command found every name among the part's joints, which are the
  // simulator's (WorldOptions::read).
  targets.clear();
  for (std::size_t k = 0; k < c.names().size(); ++k) {
    const auto it = std::find(joints.begin(), joints.end(), c.names()[k]);
    targets.emplace_back(static_cast<int>(it - joints.begin()), c.positions()[k]);
  }
  events.push_back({c.move(), to_seconds(c.stamp()),
                    published.contains(targets, c.max_velocity() * MotorExecutions::kStillFor), new_controller});
  id = c.id();
  max_velocity = c.max_velocity();
  fresh = true;
  ++accepted;
}

}  // namespace cgda::dds::world
