// msg::Time <-> clocks. Stamps are wall-clock time (Unix epoch) so that
// processes and hosts can compare them; arrival times are steady-clock.
#pragma once

#include <chrono>

#include <cgda/msg/stamp.h>

namespace cgda::dds {

msg::Time to_stamp(std::chrono::system_clock::time_point t);
msg::Time now_stamp();
double to_seconds(const msg::Time& stamp);  // since the epoch [s]

}  // namespace cgda::dds
