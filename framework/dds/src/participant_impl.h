// Private: the state every copy of a Participant and every endpoint shares.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "cgda/dds/detail/endpoint.h"
#include "cgda/dds/participant.h"

namespace cgda::dds {

class DiscoveryListener : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(std::function<void(const DiscoveredEndpoint&)> on_endpoint)
      : on_endpoint_(std::move(on_endpoint)) {}
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

 private:
  std::function<void(const DiscoveredEndpoint&)> on_endpoint_;
};

struct Participant::Impl {
  ~Impl();
  // Finds or creates the topic (registering its type first).
  eprosima::fastdds::dds::Topic* topic(const detail::TopicSpec& spec);

  int domain_id = 0;
  std::string name;
  bool xml = false;
  std::unique_ptr<DiscoveryListener> listener;
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  std::mutex mutex;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics;
};

}  // namespace cgda::dds
