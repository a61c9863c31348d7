// The default participant stays on loopback: what QoS it is built from, and
// what another participant actually discovers about it (its locators).
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/participant_qos.h"
#include "cgda/error.h"
#include "domain_ids.h"

namespace cgda::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using testing::HasSubstr;

std::vector<std::string> addresses(const rtps::LocatorList_t& list) {
  std::vector<std::string> out;
  for (const auto& locator : list) out.push_back(IPLocator::toIPv4string(locator));
  return out;
}

TEST(LocalhostParticipantQos, NoBuiltinTransportsNoMulticast) {
  const auto qos = localhost_participant_qos(ParticipantOptions{});
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 2u);
  const eprosima::fastdds::rtps::UDPv4TransportDescriptor* udp = nullptr;
  const eprosima::fastdds::rtps::SharedMemTransportDescriptor* shm = nullptr;
  for (const auto& t : qos.transport().user_transports) {
    if (auto* u = dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(t.get())) udp = u;
    if (auto* s = dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(t.get())) shm = s;
  }
  ASSERT_NE(udp, nullptr);
  ASSERT_NE(shm, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(udp->maxInitialPeersRange, 32u);
  EXPECT_EQ(shm->segment_size(), 8u * 1024 * 1024);

  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_TRUE(builtin.avoid_builtin_multicast);
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
  EXPECT_EQ(addresses(builtin.initialPeersList), std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(addresses(builtin.metatrafficUnicastLocatorList), std::vector<std::string>{"127.0.0.1"});
  EXPECT_DOUBLE_EQ(builtin.discovery_config.leaseDuration_announcementperiod.to_ns() * 1e-9, 0.5);
}

TEST(LocalhostParticipantQos, OtherHostsOnlyWhenAsked) {
  ParticipantOptions options;
  options.interfaces = {"192.168.1.10"};
  options.peers = {"192.168.1.20", "192.168.1.21"};
  options.max_initial_peers_range = 8;
  const auto qos = localhost_participant_qos(options);
  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_EQ(addresses(builtin.initialPeersList),
            (std::vector<std::string>{"127.0.0.1", "192.168.1.20", "192.168.1.21"}));
  EXPECT_EQ(addresses(builtin.metatrafficUnicastLocatorList), (std::vector<std::string>{"127.0.0.1", "192.168.1.10"}));
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  for (const auto& t : qos.transport().user_transports) {
    if (auto* u = dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(t.get())) {
      EXPECT_EQ(u->interfaceWhiteList, (std::vector<std::string>{"127.0.0.1", "192.168.1.10"}));
      EXPECT_EQ(u->maxInitialPeersRange, 8u);
    }
  }
}

TEST(LocalhostParticipantQos, BadAddressesNameTheOption) {
  ParticipantOptions options;
  options.peers = {"robot.local"};
  try {
    localhost_participant_qos(options);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'peers'"));
    EXPECT_THAT(e.what(), HasSubstr("robot.local"));
  }
}

TEST(ParticipantOptions, FromConfigReadsTheDdsTable) {
  const auto config = Config::parse(R"(
[dds]
domain = 7
name = "host"
interfaces = ["10.0.0.2"]
peers = ["10.0.0.3"]
max_initial_peers_range = 16
)",
                                    "test.toml");
  const auto dds = config.section("dds");
  const auto options = ParticipantOptions::from_config(dds);
  EXPECT_EQ(options.domain_id, 7);
  EXPECT_EQ(options.name, "host");
  EXPECT_EQ(options.interfaces, std::vector<std::string>{"10.0.0.2"});
  EXPECT_EQ(options.peers, std::vector<std::string>{"10.0.0.3"});
  EXPECT_EQ(options.max_initial_peers_range, 16);
  EXPECT_NO_THROW(dds.check_all_used());
}

TEST(ParticipantOptions, FromConfigRejectsBadValuesNamingFileAndKey) {
  const auto bad_domain = Config::parse("[dds]\ndomain = 300\n", "bad.toml");
  try {
    ParticipantOptions::from_config(bad_domain.section("dds"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.toml"));
    EXPECT_THAT(e.what(), HasSubstr("domain"));
  }
  const auto bad_peer = Config::parse("[dds]\npeers = [\"300.1.1.1\"]\n", "peer.toml");
  try {
    ParticipantOptions::from_config(bad_peer.section("dds"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("peer.toml"));
    EXPECT_THAT(e.what(), HasSubstr("300.1.1.1"));
  }
  const auto unknown = Config::parse("[dds]\ndomian = 3\n", "typo.toml");
  const auto dds = unknown.section("dds");
  ParticipantOptions::from_config(dds);
  EXPECT_THROW(dds.check_all_used(), Error);
}

TEST(DomainId, ConfiguredThenEnvironmentThenZero) {
  ::unsetenv("CGDA_DOMAIN");
  EXPECT_EQ(resolve_domain_id(std::nullopt), 0);
  ::setenv("CGDA_DOMAIN", "42", 1);
  EXPECT_EQ(resolve_domain_id(std::nullopt), 42);
  EXPECT_EQ(resolve_domain_id(5), 5);
  ::setenv("CGDA_DOMAIN", "4x", 1);
  try {
    resolve_domain_id(std::nullopt);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("CGDA_DOMAIN"));
    EXPECT_THAT(e.what(), HasSubstr("'4x'"));
  }
  ::setenv("CGDA_DOMAIN", "233", 1);
  EXPECT_THROW(resolve_domain_id(std::nullopt), Error);
  ::unsetenv("CGDA_DOMAIN");
  EXPECT_THROW(resolve_domain_id(-1), Error);
  EXPECT_THROW(resolve_domain_id(233), Error);
}

// What a second participant learns about ours by discovery: every locator
// it may use to reach us is loopback UDP or shared memory, none multicast.
class ProxyRecorder : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    if (info.info.m_participantName.to_string() != "under_test") return;
    std::lock_guard lock(mutex);
    for (const auto& l : info.info.metatraffic_locators.unicast) unicast.push_back(l);
    for (const auto& l : info.info.default_locators.unicast) unicast.push_back(l);
    for (const auto& l : info.info.metatraffic_locators.multicast) multicast.push_back(l);
    for (const auto& l : info.info.default_locators.multicast) multicast.push_back(l);
    found = true;
    cv.notify_all();
  }
  std::mutex mutex;
  std::condition_variable cv;
  bool found = false;
  std::vector<rtps::Locator_t> unicast;
  std::vector<rtps::Locator_t> multicast;
};

TEST(Participant, AnnouncesOnlyLoopbackAndSharedMemoryLocators) {
  ParticipantOptions options;
  options.domain_id = test_domain::kParticipantLocators;
  options.name = "under_test";
  Participant participant(options);
  EXPECT_EQ(participant.domain_id(), test_domain::kParticipantLocators);
  EXPECT_FALSE(participant.from_xml_profile());
  ASSERT_NE(participant.native(), nullptr);

  ProxyRecorder recorder;
  ParticipantOptions observer_options;
  observer_options.name = "observer";
  auto* observer = fdds::DomainParticipantFactory::get_instance()->create_participant(
      test_domain::kParticipantLocators, localhost_participant_qos(observer_options), &recorder,
      fdds::StatusMask::none());
  ASSERT_NE(observer, nullptr);
  {
    std::unique_lock lock(recorder.mutex);
    ASSERT_TRUE(recorder.cv.wait_for(lock, std::chrono::seconds(10), [&] { return recorder.found; }))
        << "the observer did not discover the participant within 10 s";
    EXPECT_TRUE(recorder.multicast.empty());
    EXPECT_FALSE(recorder.unicast.empty());
    for (const auto& l : recorder.unicast) {
      if (l.kind == LOCATOR_KIND_SHM) continue;
      EXPECT_EQ(l.kind, LOCATOR_KIND_UDPv4);
      EXPECT_EQ(IPLocator::toIPv4string(l), "127.0.0.1") << "locator " << l;
      EXPECT_FALSE(IPLocator::isMulticast(l)) << "locator " << l;
    }
  }
  fdds::DomainParticipantFactory::get_instance()->delete_participant(observer);
}

// The UDP sockets this process has open: "address:port" of each local end.
std::vector<std::string> own_udp_sockets() {
  std::set<std::string> inodes;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const auto target = std::filesystem::read_symlink(fd.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::vector<std::string> out;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
      fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >> inode;
      if (!inodes.count(inode)) continue;
      const auto colon = local.find(':');
      const std::string hex_ip = local.substr(0, colon);
      const unsigned port = std::stoul(local.substr(colon + 1), nullptr, 16);
      std::string ip;
      if (hex_ip.size() == 8) {  // IPv4, little-endian hex
        const unsigned long v = std::stoul(hex_ip, nullptr, 16);
        ip = std::to_string(v & 0xff) + "." + std::to_string((v >> 8) & 0xff) + "." + std::to_string((v >> 16) & 0xff) +
             "." + std::to_string(v >> 24);
      } else {
        ip = "ipv6:" + hex_ip;
      }
      out.push_back(ip + ":" + std::to_string(port));
    }
  }
  return out;
}

TEST(Participant, OpensSocketsOnLoopbackOnly) {
  ParticipantOptions options;
  options.domain_id = test_domain::kParticipantSockets;
  Participant participant(options);
  const auto sockets = own_udp_sockets();
  ASSERT_FALSE(sockets.empty()) << "the participant opened no UDP socket";
  // 7400 + 250 d is where multicast discovery would listen (bound to any address).
  const std::string multicast_port = ":" + std::to_string(7400 + 250 * test_domain::kParticipantSockets);
  for (const auto& s : sockets) {
    EXPECT_EQ(s.rfind("127.0.0.1:", 0), 0u) << "socket bound to " << s;
    EXPECT_FALSE(s.size() >= multicast_port.size() &&
                 s.compare(s.size() - multicast_port.size(), multicast_port.size(), multicast_port) == 0)
        << "socket on the multicast discovery port: " << s;
  }
}

TEST(Participant, CopiesShareOneParticipant) {
  ParticipantOptions options;
  options.domain_id = test_domain::kParticipantTwoInstances;
  Participant a(options);
  Participant b = a;
  EXPECT_EQ(a.native(), b.native());
  Participant c(options);
  EXPECT_NE(a.native(), c.native());
}

}  // namespace
}  // namespace cgda::dds
