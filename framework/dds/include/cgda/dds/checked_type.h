// The TopicDataType every Publisher and Subscriber registers: the type's own
// (fastddsgen's, or a third party's) with a deserialize() that never throws.
// Fast DDS hands each sample that arrives, from any writer, to the type's
// deserialize(); fastddsgen's catches only a payload too short, so a bad
// encapsulation (Fast CDR's BadParamException) escaped into Fast DDS's
// thread (found by the cdr fuzz target, docs/robustness.md). A payload that
// cannot be decoded is refused (false) instead, and the sample is dropped.
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace cgda::dds {

template <class PubSub>
struct CheckedType : PubSub {
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSub::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace cgda::dds
