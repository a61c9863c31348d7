// Private: the state every copy of a Participant and every endpoint shares.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "cgda/dds/detail/endpoint.h"
#include "cgda/dds/participant.h"

namespace cgda::dds {

// Bytes in hex, dot-separated, as Fast DDS prints a GUID prefix
// ("01.0f.a3...."); a whole GUID is its prefix's, '|', its entity id's.
std::string dotted_hex(std::span<const std::uint8_t> bytes);

// The names of the participants discovered, by GUID prefix (12 bytes): a
// reader that meets a second writer names both writers' participants.
// Kept after a participant goes away, so that a lost writer is named too.
class ParticipantNames {
 public:
  using Prefix = std::array<std::uint8_t, 12>;
  void set(const Prefix& prefix, std::string name) {
    std::lock_guard lock(mutex_);
    names_[prefix] = std::move(name);
  }
  std::string find(const Prefix& prefix) const {
    std::lock_guard lock(mutex_);
    const auto it = names_.find(prefix);
    return it == names_.end() ? std::string() : it->second;
  }
  std::vector<std::string> all() const;  // sorted; an empty name as the prefix
  // DDS Security: a remote participant that failed authentication.
  void refused(const Prefix& prefix);
  std::uint64_t refusals() const {
    std::lock_guard lock(mutex_);
    return refusals_;
  }
  std::string last_refused() const {
    std::lock_guard lock(mutex_);
    return last_refused_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<Prefix, std::string> names_;
  std::uint64_t refusals_ = 0;
  std::string last_refused_;
};

class DiscoveryListener : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  DiscoveryListener(std::function<void(const DiscoveredEndpoint&)> on_endpoint, ParticipantNames* names)
      : on_endpoint_(std::move(on_endpoint)), names_(names) {}
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
#if HAVE_SECURITY
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant* participant,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
#endif

 private:
  std::function<void(const DiscoveredEndpoint&)> on_endpoint_;
  ParticipantNames* names_;
};

struct Participant::Impl {
  ~Impl();
  // Finds or creates the topic (registering its type first).
  eprosima::fastdds::dds::Topic* topic(const detail::TopicSpec& spec);

  int domain_id = 0;
  std::string name;
  bool xml = false;
  ParticipantNames names;  // before the listener, which fills it
  std::unique_ptr<DiscoveryListener> listener;
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  std::mutex mutex;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics;
};

}  // namespace cgda::dds
