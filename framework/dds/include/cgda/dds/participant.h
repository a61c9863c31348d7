// A DDS domain participant that stays on this host unless told otherwise
// (DESIGN.md "DDS stays on loopback"). Fast DDS defaults discover by
// multicast on every interface; the framework never uses them:
//  - builtin transports off; one UDPv4 transport whitelisted to 127.0.0.1
//    (plus `interfaces`) and the shared-memory transport;
//  - discovery by unicast only: initial peers and metatraffic locators on
//    127.0.0.1 (plus `peers` / `interfaces`), avoid_builtin_multicast, and
//    maxInitialPeersRange raised so that many participants on one host find
//    each other, announcements every 0.5 s so that a late joiner finds the
//    others at once.
// When FASTRTPS_DEFAULT_PROFILES_FILE is set (or a `profile` is named) the
// XML profile decides instead: reaching other hosts is an explicit choice.
// With `security` (a [dds.security] table), DDS Security authenticates,
// checks permissions and encrypts (cgda/dds/security.h).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cgda/config.h"
#include "cgda/dds/security.h"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}  // namespace eprosima::fastdds::dds

namespace cgda::dds {

// A remote writer or reader seen by discovery (builtin topics).
struct DiscoveredEndpoint {
  enum class Kind { writer, reader };
  Kind kind = Kind::writer;
  bool alive = true;  // false: the endpoint (or its participant) went away
  std::string topic;
  std::string type;
  bool reliable = false;
  bool transient_local = false;
  std::string guid;
};

inline constexpr int kMaxDomainId = 232;  // RTPS well-known ports fit in 16 bits up to here

struct ParticipantOptions {
  std::optional<int> domain_id;  // unset: env CGDA_DOMAIN, else 0
  std::string name = "cgda";     // participant name others see in discovery
  // Extra IPv4 addresses of this host's interfaces to talk on (beyond 127.0.0.1).
  std::vector<std::string> interfaces;
  // Extra IPv4 addresses of remote hosts to discover by unicast.
  std::vector<std::string> peers;
  // Participants per host an initial peer is probed for (Fast DDS default: 4).
  int max_initial_peers_range = 32;
  // Period of the participant announcements [s]: how long a participant
  // that joins late may wait to hear of one already running (Fast DDS
  // default: 3 s).
  double announcement_period_s = 0.5;
  // Shared-memory segment per participant [bytes]: room for a few camera frames.
  int shm_segment_bytes = 8 * 1024 * 1024;
  // Name of a participant profile in the XML file of FASTRTPS_DEFAULT_PROFILES_FILE.
  std::string profile;
  // DDS Security on (authentication, access control, encryption) with
  // these files; unset: off, the participant talks to anyone on the domain.
  std::optional<SecurityFiles> security;
  // Called (from a DDS thread) for every remote writer/reader discovered or lost.
  std::function<void(const DiscoveredEndpoint&)> on_endpoint;

  // Reads a [dds] table: domain, name, interfaces, peers,
  // max_initial_peers_range, announcement_period_s, shm_segment_bytes, profile,
  // and the [security] sub-table (SecurityFiles::from_config). Unknown keys are
  // left for Config::check_all_used(); bad values throw naming the key.
  static ParticipantOptions from_config(const Config& dds);
};

// The domain id to use: `configured` if set, else env CGDA_DOMAIN, else 0;
// anything outside 0..kMaxDomainId (or a non-number in the env) is a cgda::Error.
int resolve_domain_id(std::optional<int> configured);

// True when the XML profile decides (FASTRTPS_DEFAULT_PROFILES_FILE set and
// not empty, or options.profile named).
bool uses_xml_profile(const ParticipantOptions& options);

// Copies share one DDS participant; it is deleted when the last copy and
// the last Publisher/Subscriber made from it are gone.
class Participant {
 public:
  explicit Participant(ParticipantOptions options = {});

  int domain_id() const;
  const std::string& name() const;
  bool from_xml_profile() const;
  // What discovery saw, for errors that would otherwise only guess why a
  // peer is silent: the names of the remote participants discovered so far
  // (sorted; a participant with no name shows its GUID prefix), and, with
  // DDS Security, the remote participants that failed authentication
  // (cumulative) and the latest, worded with its GUID prefix.
  std::vector<std::string> discovered_participants() const;
  std::uint64_t unauthenticated_participants() const;
  std::string unauthenticated_participant() const;
  // The Fast DDS participant, for what the helpers do not cover.
  eprosima::fastdds::dds::DomainParticipant* native() const;

  struct Impl;  // defined in the library (participant_impl.h)
  const std::shared_ptr<Impl>& impl() const { return impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

// What discovery saw, worded for an error when a peer stayed silent: the
// participants that failed DDS Security authentication (a peer without DDS
// Security, or with another CA's credentials), else the participants
// discovered (at most five named), none of which wrote what was waited for
// (DDS Security on their side only, or another robot name); empty when
// the domain was silent, for the caller's "is it running?".
std::string what_discovery_saw(const Participant& participant);

}  // namespace cgda::dds
