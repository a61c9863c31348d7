#include "world_state_writer.h"

#include "cgda/dds/stamp.h"
#include "cgda/dds/topics.h"

namespace cgda::dds::world {

WorldStateWriter::WorldStateWriter(const Participant& participant, const std::string& robot,
                                   std::chrono::milliseconds period)
    : writer_(participant, topics::world_state(robot), topics::qos_for(topics::world_state(robot))), period_(period) {}

void WorldStateWriter::tick(const Simulator& sim, bool changed, Clock::time_point now) {
  pending_ = pending_ || changed;
  if (!pending_ || now - last_ < period_) return;
  sim.sense(SensorRequest{false, false, true}, scratch_);
  msg::WorldState state;
  state.stamp(now_stamp());
  for (const auto& [name, values] : scratch_.world) {
    msg::NamedValues v;
    v.name(name);
    v.values(values);
    state.estimates().push_back(std::move(v));
  }
  if (writer_.write(state)) pending_ = false;
  last_ = now;
}

}  // namespace cgda::dds::world
