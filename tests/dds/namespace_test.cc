// Separate processes find each other with the default participant, on the
// host's loopback and inside a network namespace of their own
// (`unshare -n`): there only `lo` exists, it has no multicast, and nothing
// can leave the machine — a participant that relied on multicast discovery
// (Fast DDS defaults) would find nobody.
#include <algorithm>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "domain_ids.h"
#include "process_helpers.h"

namespace cgda::dds {
namespace {

using testing::HasSubstr;

const std::string kPeer = CGDA_DDS_PEER;
const std::string kEcho = CGDA_ECHO;

std::string peers(int domain, const std::string& topic) {
  const std::string d = " --domain " + std::to_string(domain) + " --duration 10";
  // The receiver runs in the background; the publisher stops once it left.
  return kPeer + " receive " + topic + d + " --count 5 & r=$!; " + kPeer + " publish " + topic + d +
         " >/dev/null; wait $r";
}

TEST(DdsProcesses, TwoProcessesOnHostLoopback) {
  const auto result = test::run(peers(test_domain::kTwoProcesses, "teo/rightArm/state"));
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("received "));  // at least 5: the exit code says so
}

TEST(DdsNetworkNamespace, OnlyLoopbackAndNoMulticastThere) {
  if (auto why = test::why_no_network_namespace(); !why.empty()) GTEST_SKIP() << why;
  const auto result = test::run("unshare -n sh -c \"ip link set lo up; ip -o link\"", 10);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  // One interface, lo, without the MULTICAST flag: what the test below relies on.
  EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("lo:"));
  EXPECT_THAT(result.output, testing::Not(HasSubstr("MULTICAST"))) << result.output;
}

TEST(DdsNetworkNamespace, DefaultParticipantsDiscoverEachOtherWithoutMulticast) {
  if (auto why = test::why_no_network_namespace(); !why.empty()) GTEST_SKIP() << why;
  const auto result =
      test::run("unshare -n sh -c \"ip link set lo up; " + peers(test_domain::kNamespace, "teo/rightArm/state") + "\"");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("received "));  // at least 5: the exit code says so
}

TEST(DdsNetworkNamespace, EchoPrintsSamplesAsJsonLines) {
  if (auto why = test::why_no_network_namespace(); !why.empty()) GTEST_SKIP() << why;
  const std::string d = " --domain " + std::to_string(test_domain::kNamespaceEcho);
  const std::string inner = "ip link set lo up; " + kPeer + " publish teo/leftArm/state" + d +
                            " --duration 10 >/dev/null & p=$!; " + kEcho + " teo/leftArm/state" + d +
                            " --count 3 --duration 10; e=$?; wait $p; exit $e";
  const auto result = test::run("unshare -n sh -c \"" + inner + "\"");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::istringstream lines(result.output);
  std::string line;
  int samples = 0;
  unsigned long long previous_id = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);  // every line is one JSON object
    EXPECT_EQ(j.at("part"), "rightArm");         // what the peer publishes
    EXPECT_EQ(j.at("names")[0], "r_shoulder_pitch");
    const auto id = j.at("command_id").get<unsigned long long>();
    EXPECT_GT(id, previous_id);
    previous_id = id;
    ++samples;
  }
  EXPECT_EQ(samples, 3) << result.output;
}

}  // namespace
}  // namespace cgda::dds
