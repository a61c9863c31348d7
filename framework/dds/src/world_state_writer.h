// Private to cgda_dds: the robot-side world's drawable state on ROBOT/world
// (msg::WorldState, latched): each object's world estimates, for viewers
// (cgda-view). Written when the world changed, at most every `period`, so
// that a 200 Hz world sends only what a viewer can draw, and the last
// change always goes out.
#pragma once

#include <chrono>
#include <string>

#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/types.h"
#include "cgda/simulator.h"

namespace cgda::dds::world {

class WorldStateWriter {
 public:
  using Clock = std::chrono::steady_clock;
  WorldStateWriter(const Participant& participant, const std::string& robot,
                   std::chrono::milliseconds period = std::chrono::milliseconds(50));
  // After a tick: `changed` when the arm moved or an intervention happened.
  void tick(const Simulator& sim, bool changed, Clock::time_point now);

 private:
  Publisher<msg::WorldState> writer_;
  std::chrono::milliseconds period_;
  bool pending_ = true;  // the first tick publishes the start
  Clock::time_point last_{};
  SensorData scratch_;
};

}  // namespace cgda::dds::world
