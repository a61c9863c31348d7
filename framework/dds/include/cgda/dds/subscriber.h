// A typed DDS reader on one topic of a Participant: a callback per sample,
// or a poll of the latest sample with its arrival time (for stale-stream
// detection: a stream whose latest sample is too old has gone quiet).
// An optional check refuses malformed samples: they are dropped and counted
// (rejected(), last_rejection()), never the latest, so a stream that sends
// only malformed samples goes stale.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "cgda/dds/checked_type.h"
#include "cgda/dds/detail/endpoint.h"
#include "cgda/dds/types.h"

namespace cgda::dds {

template <class T>
struct Received {
  T data;
  std::chrono::steady_clock::time_point arrival;  // when the listener took it
  std::uint64_t index = 0;                        // 1 for the first sample received
  detail::WriterId writer{};                      // the GUID of the writer that sent it

  std::chrono::duration<double> age() const { return std::chrono::steady_clock::now() - arrival; }
};

template <class T, class PubSub = PubSubType<T>>
class Subscriber : public detail::ReaderBase {
 public:
  // Called from a DDS thread for every sample, one at a time; it must not
  // block for long (other samples of this topic wait) nor throw.
  using Callback = std::function<void(const Received<T>& sample)>;
  // Why a sample is malformed, or empty when it is fine; called from the
  // DDS thread before the callback, it must not throw.
  using Check = std::function<std::string(const T& sample)>;

  Subscriber(const Participant& participant, const std::string& topic, const Qos& qos,
             Callback callback = {}, Check check = {})
      : detail::ReaderBase(participant, spec(topic), qos), callback_(std::move(callback)), check_(std::move(check)) {
    start(&scratch_, [this](const void* scratch, detail::Clock::time_point arrival, const detail::WriterId& writer) {
      const T& sample = *static_cast<const T*>(scratch);
      if (check_) {
        std::string why = check_(sample);
        if (!why.empty()) {
          std::lock_guard lock(mutex_);
          last_rejection_ = std::move(why);
          return false;
        }
      }
      // Deliveries come one at a time; one copy out of the scratch sample
      // (a camera frame is ~1 MB), moved into latest_ after the callback.
      Received<T> received{sample, arrival, count_ + 1, writer};
      if (callback_) callback_(received);
      std::lock_guard lock(mutex_);
      count_ = received.index;
      latest_ = std::move(received);
      return true;
    });
  }
  ~Subscriber() { stop(); }

  // The newest sample, or nullopt when none arrived yet.
  std::optional<Received<T>> latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
  }

  // Why the latest malformed sample was refused (empty: none was).
  std::string last_rejection() const {
    std::lock_guard lock(mutex_);
    return last_rejection_;
  }

  // Waits (at most `timeout`) for a sample with index > `seen`; nullopt on timeout.
  std::optional<Received<T>> wait_for_newer(std::uint64_t seen, std::chrono::duration<double> timeout) const {
    if (wait_for_sample(seen, timeout) <= seen) return std::nullopt;
    return latest();
  }

 private:
  static detail::TopicSpec spec(const std::string& topic) {
    return {topic, type_name<T, PubSub>(),
            []() -> eprosima::fastdds::dds::TopicDataType* { return new CheckedType<PubSub>(); }};
  }

  Callback callback_;
  Check check_;
  T scratch_;                // only the delivering thread touches it
  std::uint64_t count_ = 0;  // written by the delivering thread only (under mutex_)
  mutable std::mutex mutex_;
  std::optional<Received<T>> latest_;
  std::string last_rejection_;
};

}  // namespace cgda::dds
