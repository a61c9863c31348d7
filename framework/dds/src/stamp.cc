#include "cgda/dds/stamp.h"

namespace cgda::dds {

msg::Time to_stamp(std::chrono::system_clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  // Floor division, so that times before the epoch keep 0 <= nanosec < 1e9.
  long long sec = ns / 1'000'000'000;
  long long rem = ns % 1'000'000'000;
  if (rem < 0) {
    rem += 1'000'000'000;
    --sec;
  }
  msg::Time stamp;
  stamp.sec(static_cast<int32_t>(sec));
  stamp.nanosec(static_cast<uint32_t>(rem));
  return stamp;
}

msg::Time now_stamp() { return to_stamp(std::chrono::system_clock::now()); }

double to_seconds(const msg::Time& stamp) { return stamp.sec() + stamp.nanosec() * 1e-9; }

}  // namespace cgda::dds
