// Private to cgda_dds: the hold of the robot-side world (WorldServer;
// docs/dds.md "The robot-side contract"). It watches the command readers
// for a controller that is lost (its writer went away or its liveliness
// lease lapsed), a second controller and a writer whose QoS cannot match;
// it takes the e-stop (ROBOT/estop, from any permitted writer); and on a
// lost controller or an engaged e-stop it brakes every joint to a stop at
// the world's acceleration and holds there until a live controller
// commands again.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "cgda/dds/participant.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/types.h"

namespace cgda::dds::world {

class Hold {
 public:
  using Clock = std::chrono::steady_clock;

  // Listens to `robot`/estop on `participant`; `log` takes what happens.
  Hold(const Participant& participant, const std::string& robot, double max_acceleration, std::ostream& log);
  Hold(const Hold&) = delete;
  Hold& operator=(const Hold&) = delete;

  // A command reader to watch (it must outlive every check()); `refused`
  // says what happens to a second writer's samples, for the warning.
  void watch(const detail::ReaderBase& reader, std::string refused);

  // Before a tick's commands: on a lost controller or an engaged e-stop,
  // every joint's goal becomes where it can stop (within `limits`) and a
  // hold begins; also warns of a second writer and of a writer that cannot
  // match. `elapsed_s` is the world's time, for the log. True when a hold
  // began this tick.
  bool check(Clock::time_point now, double elapsed_s, const std::vector<double>& q,
             const std::vector<double>& velocity, const std::vector<std::pair<double, double>>& limits,
             std::vector<double>& goal);
  // After the tick's move: says once how long the held arm took to stop.
  void after_move(Clock::time_point now, bool moved);
  // A command from the live controller (`what`, for the log) was taken:
  // a hold is over, and the log says so.
  void release(double elapsed_s, const std::string& what);

  bool estop_engaged() const { return estop_engaged_.load(); }  // any thread
  bool holding() const { return holding_; }
  int holds() const { return holds_; }  // times a hold began
  const std::string& estop_topic() const { return estop_reader_->topic(); }
  // While the e-stop is engaged (as of the last check()): that, and who
  // engaged it, for the states' `refusing`; else empty. The loop's.
  const std::string& estop_refusal() const { return estop_refusal_; }

 private:
  void begin(Clock::time_point now, double elapsed_s, const std::string& why, const std::vector<double>& q,
             const std::vector<double>& velocity, const std::vector<std::pair<double, double>>& limits,
             std::vector<double>& goal);

  double max_acceleration_;
  std::ostream& log_;

  // What was seen of each watched reader when last looked.
  struct Watched {
    const detail::ReaderBase* reader = nullptr;
    std::string refused;
    std::uint64_t lost = 0, conflicts = 0, incompatible = 0;
  };
  std::vector<Watched> watched_;

  // The e-stop, as its reader's DDS thread leaves it.
  struct EstopEvent {
    bool engaged = false;
    std::string source;
    detail::WriterId writer{};
  };
  std::atomic<bool> estop_engaged_{false};
  std::mutex estop_mutex_;
  std::vector<EstopEvent> estop_events_;  // since the last check()

  // The loop's.
  std::string estop_refusal_;
  bool holding_ = false, stopped_ = false;
  Clock::time_point since_;
  int holds_ = 0;

  std::unique_ptr<Subscriber<msg::EmergencyStop>> estop_reader_;  // last: it fills estop_events_
};

}  // namespace cgda::dds::world
