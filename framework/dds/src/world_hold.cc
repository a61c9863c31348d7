#include "world_hold.h"

#include <algorithm>
#include <ostream>

#include <fmt/format.h>

#include "cgda/dds/qos.h"
#include "cgda/dds/topics.h"
#include "world_commands.h"

namespace cgda::dds::world {

Hold::Hold(const Participant& participant, const std::string& robot, double max_acceleration, std::ostream& log)
    : max_acceleration_(max_acceleration), log_(log) {
  // Any writer may send the e-stop (a permitted one, with DDS Security).
  estop_reader_ = std::make_unique<Subscriber<msg::EmergencyStop>>(
      participant, topics::estop(robot), Qos::estop(), [this](const Received<msg::EmergencyStop>& e) {
        estop_engaged_.store(e.data.engaged());
        std::lock_guard lock(estop_mutex_);
        estop_events_.push_back({e.data.engaged(), e.data.source().substr(0, 64), e.writer});
      });
}

void Hold::watch(const detail::ReaderBase& reader, std::string refused) {
  watched_.push_back({&reader, std::move(refused)});
}

bool Hold::check(Clock::time_point now, double elapsed_s, const std::vector<double>& q,
                 const std::vector<double>& velocity, const std::vector<std::pair<double, double>>& limits,
                 std::vector<double>& goal) {
  bool began = false;
  for (auto& w : watched_) {
    const auto& reader = *w.reader;
    if (const auto lost = reader.writers_lost(); lost != w.lost) {
      w.lost = lost;
      begin(now, elapsed_s, reader.writer_lost(), q, velocity, limits, goal);
      began = true;
    }
    if (const auto conflicts = reader.writer_conflicts(); conflicts != w.conflicts) {
      w.conflicts = conflicts;
      log_ << fmt::format("[cgda-world] warning: {}: {}\n", reader.writer_conflict(), w.refused);
    }
    if (const auto incompatible = reader.incompatible_writers(); incompatible != w.incompatible) {
      w.incompatible = incompatible;
      log_ << fmt::format("[cgda-world] warning: {}; it is not followed\n", reader.incompatible_writer());
    }
  }
  std::vector<EstopEvent> events;
  {
    std::lock_guard lock(estop_mutex_);
    events.swap(estop_events_);
  }
  for (const auto& e : events) {
    const std::string from = fmt::format("'{}' from {}", e.source, estop_reader_->describe_writer(e.writer));
    if (e.engaged) {
      estop_refusal_ = fmt::format("the e-stop is engaged ({}) by {}", estop_topic(), from);
      begin(now, elapsed_s, "e-stop " + from, q, velocity, limits, goal);
      began = true;
    } else {
      estop_refusal_.clear();
      log_ << fmt::format("[cgda-world] e-stop released by {} at {:.3f} s; {}\n", from, elapsed_s,
                          holding_ ? "holding until a new command" : "commands are followed again");
    }
  }
  return began;
}

void Hold::begin(Clock::time_point now, double elapsed_s, const std::string& why, const std::vector<double>& q,
                 const std::vector<double>& velocity, const std::vector<std::pair<double, double>>& limits,
                 std::vector<double>& goal) {
  for (std::size_t i = 0; i < q.size(); ++i) {
    const auto& [lo, hi] = limits[i];
    goal[i] = std::clamp(stopping_point(q[i], velocity[i], max_acceleration_), lo, hi);
  }
  log_ << fmt::format("[cgda-world] holding at {:.3f} s: {}; until a new command{}\n", elapsed_s, why,
                      estop_engaged_ ? " after the e-stop's release" : " from a live controller");
  if (!holding_) ++holds_;
  holding_ = true;
  since_ = now;
  stopped_ = false;
}

void Hold::release(double elapsed_s, const std::string& what) {
  if (holding_) log_ << fmt::format("[cgda-world] {}: moving again at {:.3f} s\n", what, elapsed_s);
  holding_ = false;
}

void Hold::after_move(Clock::time_point now, bool moved) {
  if (!holding_ || moved || stopped_) return;
  stopped_ = true;
  log_ << fmt::format("[cgda-world] held: the arm stopped {:.0f} ms after the hold began\n",
                      1e3 * std::chrono::duration<double>(now - since_).count());
}

}  // namespace cgda::dds::world
