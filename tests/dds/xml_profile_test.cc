// With FASTRTPS_DEFAULT_PROFILES_FILE set, the XML profile decides how the
// participant is made (the way to reach other hosts without code). Its own
// executable: Fast DDS reads the profiles file once per process.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/subscriber.h"
#include "cgda/error.h"
#include "domain_ids.h"

namespace cgda::dds {
namespace {

using namespace std::chrono_literals;
using testing::HasSubstr;

// A loopback-only profile written in XML (default and by name).
constexpr const char* kProfiles = R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <maxInitialPeersRange>16</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="loopback" is_default_profile="true">
      <rtps>
        <name>from_xml</name>
        <userTransports><transport_id>udp_loopback</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)";

TEST(DdsXmlProfile, TheProfileDecides) {
  const auto file = std::filesystem::path(CGDA_BINARY_DIR) / "tests" / "dds" / "xml_profile_test.xml";
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << kProfiles;
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", file.c_str(), 1);

  ParticipantOptions by_default;
  by_default.domain_id = test_domain::kXmlProfile;
  EXPECT_TRUE(uses_xml_profile(by_default));
  Participant a(by_default);
  EXPECT_TRUE(a.from_xml_profile());
  const auto qos = a.native()->get_qos();
  EXPECT_EQ(qos.name().to_string(), "from_xml");  // the XML's, not the options'
  EXPECT_FALSE(qos.transport().use_builtin_transports);

  ParticipantOptions by_name = by_default;
  by_name.profile = "loopback";
  Participant b(by_name);
  Subscriber<msg::Wrench> sub(b, "teo/jr3/wrench", Qos::command());
  Publisher<msg::Wrench> pub(a, "teo/jr3/wrench", Qos::command());
  ASSERT_TRUE(pub.wait_for_matched(1, 10s));
  ASSERT_TRUE(sub.wait_for_matched(1, 10s));
  msg::Wrench w;
  w.fz(-3);
  ASSERT_TRUE(pub.write(w));
  const auto got = sub.wait_for_newer(0, 10s);
  ASSERT_TRUE(got.has_value());
  EXPECT_DOUBLE_EQ(got->data.fz(), -3);

  ParticipantOptions missing = by_default;
  missing.profile = "no_such_profile";
  try {
    Participant c(missing);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'no_such_profile'"));
  }
  ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
}

}  // namespace
}  // namespace cgda::dds
