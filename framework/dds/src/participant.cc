#include "cgda/dds/participant.h"

#include <arpa/inet.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/dds/participant_qos.h"
#include "cgda/dds/wire_text.h"
#include "cgda/error.h"
#include "participant_impl.h"
#include "security_fault.h"

namespace cgda::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

constexpr const char* kLoopback = "127.0.0.1";

void require_ipv4(const std::string& address, const std::string& option) {
  in_addr parsed{};
  require(inet_pton(AF_INET, address.c_str(), &parsed) == 1,
          "DDS participant option '" + option + "': expected an IPv4 address (e.g. 192.168.1.10), found '" +
              address + "'");
}

rtps::Locator_t udp_locator(const std::string& address) {
  rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  locator.port = 0;  // 0: Fast DDS derives the well-known ports from domain and participant id
  eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address);
  return locator;
}

std::string to_string(const rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}

}  // namespace

int resolve_domain_id(std::optional<int> configured) {
  if (configured) {
    require(*configured >= 0 && *configured <= kMaxDomainId,
            "DDS domain id: expected an integer in 0.." + std::to_string(kMaxDomainId) + ", found " +
                std::to_string(*configured));
    return *configured;
  }
  const char* env = std::getenv("CGDA_DOMAIN");
  if (env == nullptr || *env == '\0') return 0;
  const std::string text(env);
  std::size_t used = 0;
  int id = -1;
  try {
    id = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  require(used == text.size() && id >= 0 && id <= kMaxDomainId,
          "environment variable CGDA_DOMAIN: expected an integer in 0.." + std::to_string(kMaxDomainId) +
              ", found '" + text + "'");
  return id;
}

bool uses_xml_profile(const ParticipantOptions& options) {
  const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  return !options.profile.empty() || (env != nullptr && *env != '\0');
}

ParticipantOptions ParticipantOptions::from_config(const Config& dds) {
  ParticipantOptions options;
  if (dds.has("domain")) options.domain_id = dds.get_int_as<int>("domain", 0, 0, kMaxDomainId);
  options.name = dds.get_string("name", options.name);
  if (dds.has("interfaces")) options.interfaces = dds.get_strings("interfaces");
  if (dds.has("peers")) options.peers = dds.get_strings("peers");
  options.max_initial_peers_range =
      dds.get_int_as<int>("max_initial_peers_range", options.max_initial_peers_range, 1, 120);
  options.shm_segment_bytes = dds.get_int_as<int>("shm_segment_bytes", options.shm_segment_bytes, 64 * 1024, 1024 * 1024 * 1024);
  options.announcement_period_s =
      dds.get_number("announcement_period_s", options.announcement_period_s, 0.01, 60.0);
  options.profile = dds.get_string("profile", options.profile);
  if (auto security = dds.optional_section("security")) options.security = SecurityFiles::from_config(*security);
  for (const auto& address : options.interfaces) {
    try {
      require_ipv4(address, "interfaces");
    } catch (const Error& e) {
      dds.fail("interfaces", e.what());
    }
  }
  for (const auto& address : options.peers) {
    try {
      require_ipv4(address, "peers");
    } catch (const Error& e) {
      dds.fail("peers", e.what());
    }
  }
  return options;
}

fdds::DomainParticipantQos localhost_participant_qos(const ParticipantOptions& options) {
  require(options.max_initial_peers_range >= 1,
          "DDS participant option 'max_initial_peers_range': expected >= 1, found " +
              std::to_string(options.max_initial_peers_range));
  require(options.announcement_period_s >= 0.01 && options.announcement_period_s <= 60,
          "DDS participant option 'announcement_period_s': expected 0.01..60 s, found " +
              std::to_string(options.announcement_period_s));
  require(options.shm_segment_bytes >= 64 * 1024,
          "DDS participant option 'shm_segment_bytes': expected >= 65536, found " +
              std::to_string(options.shm_segment_bytes));
  for (const auto& address : options.interfaces) require_ipv4(address, "interfaces");
  for (const auto& address : options.peers) require_ipv4(address, "peers");

  fdds::DomainParticipantQos qos;
  qos.name(options.name);

  // Never the builtin transports: they include UDP on every interface and
  // discovery by multicast.
  qos.transport().use_builtin_transports = false;
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(static_cast<uint32_t>(options.shm_segment_bytes));
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {kLoopback};
  for (const auto& address : options.interfaces) udp->interfaceWhiteList.push_back(address);
  udp->maxInitialPeersRange = static_cast<uint32_t>(options.max_initial_peers_range);
  qos.transport().user_transports = {shm, udp};

  // Discovery by unicast: announce to the initial peers (each probed on the
  // ports of participant ids 0..maxInitialPeersRange-1), listen on loopback
  // (and the chosen interfaces); no multicast locator anywhere.
  auto& builtin = qos.wire_protocol().builtin;
  builtin.avoid_builtin_multicast = true;
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.initialPeersList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.initialPeersList.push_back(udp_locator(kLoopback));
  builtin.metatrafficUnicastLocatorList.push_back(udp_locator(kLoopback));
  for (const auto& address : options.peers) builtin.initialPeersList.push_back(udp_locator(address));
  for (const auto& address : options.interfaces) {
    builtin.metatrafficUnicastLocatorList.push_back(udp_locator(address));
  }
  qos.wire_protocol().default_multicast_locator_list.clear();
  // A newcomer hears of the participants already running only when they
  // announce again (measured here: up to the whole period, Fast DDS default
  // 3 s), so announce often; on loopback that is a few datagrams a second.
  builtin.discovery_config.leaseDuration_announcementperiod =
      eprosima::fastrtps::Duration_t(options.announcement_period_s);
  if (options.security) add_security_properties(*options.security, qos);
  return qos;
}

void DiscoveryListener::on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) {
  if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT &&
      info.status != rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT)
    return;
  ParticipantNames::Prefix prefix{};
  std::copy(std::begin(info.info.m_guid.guidPrefix.value), std::end(info.info.m_guid.guidPrefix.value),
            prefix.begin());
  names_->set(prefix, info.info.m_participantName.to_string());
}

std::string dotted_hex(std::span<const std::uint8_t> bytes) {
  std::string hex;
  for (const auto byte : bytes) hex += fmt::format("{}{:02x}", hex.empty() ? "" : ".", byte);
  return hex;
}

std::vector<std::string> ParticipantNames::all() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [prefix, name] : names_) out.push_back(name.empty() ? dotted_hex(prefix) : name);
  std::sort(out.begin(), out.end());
  return out;
}

void ParticipantNames::refused(const Prefix& prefix) {
  const std::string text = "participant " + dotted_hex(prefix) + " failed DDS Security authentication";
  std::lock_guard lock(mutex_);
  ++refusals_;
  last_refused_ = text;
}

#if HAVE_SECURITY
void DiscoveryListener::onParticipantAuthentication(fdds::DomainParticipant*,
                                                    rtps::ParticipantAuthenticationInfo&& info) {
  if (info.status != rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
  ParticipantNames::Prefix prefix{};
  std::copy(std::begin(info.guid.guidPrefix.value), std::end(info.guid.guidPrefix.value), prefix.begin());
  names_->refused(prefix);
}
#endif

void DiscoveryListener::on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  if (!on_endpoint_) return;
  DiscoveredEndpoint endpoint;
  endpoint.kind = DiscoveredEndpoint::Kind::writer;
  endpoint.alive = info.status != rtps::WriterDiscoveryInfo::REMOVED_WRITER;
  endpoint.topic = info.info.topicName().to_string();
  endpoint.type = info.info.typeName().to_string();
  endpoint.reliable = info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  endpoint.transient_local = info.info.m_qos.m_durability.kind >= fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  endpoint.guid = to_string(info.info.guid());
  on_endpoint_(endpoint);
}

void DiscoveryListener::on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) {
  if (!on_endpoint_) return;
  DiscoveredEndpoint endpoint;
  endpoint.kind = DiscoveredEndpoint::Kind::reader;
  endpoint.alive = info.status != rtps::ReaderDiscoveryInfo::REMOVED_READER;
  endpoint.topic = info.info.topicName().to_string();
  endpoint.type = info.info.typeName().to_string();
  endpoint.reliable = info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  endpoint.transient_local = info.info.m_qos.m_durability.kind >= fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  endpoint.guid = to_string(info.info.guid());
  on_endpoint_(endpoint);
}

namespace {

// Fast DDS 2.9.1 (Debian 12) can deadlock two participants of one process
// that both offer a liveliness lease (cgda's command writers do): each
// one's event thread holds its own PDP mutex while it hands its liveliness
// message to the other in-process, and a writer deleted then waits forever
// (eProsima/Fast-DDS#1950, fixed upstream by #3115, after 2.9.1; it hung
// Ros2World.FollowsOneControllerAndHoldsWhenItGoesAway under
// scripts/sanitize.sh). With intraprocess delivery off, participants of one
// process exchange samples through the transport, as those of two processes
// do. A process-wide library setting, so set again after any XML profile.
void no_intraprocess_delivery() {
  eprosima::fastrtps::LibrarySettingsAttributes settings = eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings();
  if (settings.intraprocess_delivery == eprosima::fastrtps::INTRAPROCESS_OFF) return;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
}

}  // namespace

std::vector<std::string> Participant::discovered_participants() const { return impl_->names.all(); }
std::uint64_t Participant::unauthenticated_participants() const { return impl_->names.refusals(); }
std::string Participant::unauthenticated_participant() const { return impl_->names.last_refused(); }

std::string what_discovery_saw(const Participant& participant) {
  if (const auto refused = participant.unauthenticated_participants(); refused > 0)
    return fmt::format("{} participant(s) on DDS domain {} failed DDS Security authentication, the last: {} (a "
                       "peer without DDS Security, or with credentials of another CA?)",
                       refused, participant.domain_id(), participant.unauthenticated_participant());
  const auto seen = participant.discovered_participants();
  if (seen.empty()) return {};
  std::vector<std::string> shown;
  for (std::size_t i = 0; i < seen.size() && i < 5; ++i) shown.push_back("'" + wire_text(seen[i]) + "'");
  return fmt::format("participants on DDS domain {}: {}{}, none writing it (DDS Security on one side only, or "
                     "another robot name?)",
                     participant.domain_id(), fmt::join(shown, ", "), seen.size() > 5 ? fmt::format(" and {} more", seen.size() - 5) : "");
}

Participant::Participant(ParticipantOptions options) : impl_(std::make_shared<Impl>()) {
  impl_->domain_id = resolve_domain_id(options.domain_id);
  impl_->name = options.name;
  impl_->xml = uses_xml_profile(options);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  no_intraprocess_delivery();
  // Discovery callbacks only: data and matching statuses stay with the
  // endpoints' own listeners (an empty mask does not silence discovery).
  const fdds::StatusMask mask = fdds::StatusMask::none();
  impl_->listener = std::make_unique<DiscoveryListener>(options.on_endpoint, &impl_->names);
  if (impl_->xml) {
    require(factory->load_profiles() == ReturnCode_t::RETCODE_OK,
            "DDS: could not load the XML profiles of FASTRTPS_DEFAULT_PROFILES_FILE");
    no_intraprocess_delivery();
    if (!options.profile.empty()) {
      require(!options.security, "DDS: a [dds.security] table and the XML profile '" + options.profile +
                                     "' together: give the dds.sec.* properties in the profile instead");
      impl_->participant = factory->create_participant_with_profile(impl_->domain_id, options.profile,
                                                                    impl_->listener.get(), mask);
      require(impl_->participant != nullptr,
              "DDS: could not create a participant from XML profile '" + options.profile + "' on domain " +
                  std::to_string(impl_->domain_id) +
                  " (is it defined in the file FASTRTPS_DEFAULT_PROFILES_FILE names?)");
    } else {
      // The XML file's default participant profile decides everything.
      fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
      if (qos.name().to_string().empty() || qos.name().to_string() == "RTPSParticipant") qos.name(options.name);
      if (options.security) add_security_properties(*options.security, qos);
      impl_->participant = factory->create_participant(impl_->domain_id, qos, impl_->listener.get(), mask);
    }
  } else {
    impl_->participant = factory->create_participant(impl_->domain_id, localhost_participant_qos(options),
                                                     impl_->listener.get(), mask);
  }
  if (impl_->participant != nullptr) return;
  // Fast DDS says only that it refused: with DDS Security, find which file
  // failed which check (security_fault.h).
  std::string why = "; Fast DDS logged why above, if it did";
  if (options.security) {
    const std::string fault = security_fault(*options.security);
    why = "; DDS Security with identity '" + options.security->identity + "': " +
          (fault.empty() ? "every file parses and is signed by its CA, the key is the certificate's and the "
                           "permissions grant its subject now, so Fast DDS refused them for a reason of its own"
                         : fault);
  }
  throw Error("DDS: could not create a participant on domain " + std::to_string(impl_->domain_id) + " (name '" +
              options.name + "'" + why + ")");
}

int Participant::domain_id() const { return impl_->domain_id; }
const std::string& Participant::name() const { return impl_->name; }
bool Participant::from_xml_profile() const { return impl_->xml; }
fdds::DomainParticipant* Participant::native() const { return impl_->participant; }

Participant::Impl::~Impl() {
  if (participant == nullptr) return;
  // Every endpoint is gone (each held this Impl); topics are ours to delete.
  for (auto& entry : topics) participant->delete_topic(entry.second);
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
}

fdds::Topic* Participant::Impl::topic(const detail::TopicSpec& spec) {
  std::lock_guard lock(mutex);
  if (auto found = topics.find(spec.topic); found != topics.end()) {
    const std::string existing = found->second->get_type_name();
    require(existing == spec.type_name, "DDS topic '" + spec.topic + "': already used with type '" + existing +
                                            "' in this participant, asked for type '" + spec.type_name + "'");
    return found->second;
  }
  if (!participant->find_type(spec.type_name).empty()) {
    // registered by an earlier topic of the same type
  } else {
    fdds::TypeSupport type(spec.make_type());
    require(type.register_type(participant) == ReturnCode_t::RETCODE_OK,
            "DDS: could not register type '" + spec.type_name + "' for topic '" + spec.topic + "'");
  }
  fdds::Topic* created = participant->create_topic(spec.topic, spec.type_name, fdds::TOPIC_QOS_DEFAULT);
  require(created != nullptr, "DDS: could not create topic '" + spec.topic + "' of type '" + spec.type_name +
                                  "' (a topic name is letters, digits, '_' and '/')");
  topics.emplace(spec.topic, created);
  return created;
}

}  // namespace cgda::dds
