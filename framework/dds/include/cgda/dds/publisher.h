// A typed DDS writer on one topic of a Participant.
#pragma once

#include <string>

#include "cgda/dds/checked_type.h"
#include "cgda/dds/detail/endpoint.h"
#include "cgda/dds/types.h"

namespace cgda::dds {

template <class T, class PubSub = PubSubType<T>>
class Publisher : public detail::WriterBase {
 public:
  Publisher(const Participant& participant, const std::string& topic, const Qos& qos)
      : detail::WriterBase(participant, spec(topic), qos) {}

  // Hands the sample to DDS. False when Fast DDS refuses it (e.g. a
  // reliable history full past its blocking time); it does not throw, so a
  // control loop decides what a lost sample means.
  bool write(const T& sample) { return write_erased(&sample); }

 private:
  static detail::TopicSpec spec(const std::string& topic) {
    return {topic, type_name<T, PubSub>(),
            []() -> eprosima::fastdds::dds::TopicDataType* { return new CheckedType<PubSub>(); }};
  }
};

}  // namespace cgda::dds
