// The dds_robot driver takes each stream from one writer: a second writer of a
// joint state stops the run with an error naming the topic and both
// writers; a malformed sample of the robot's own writer is dropped and
// counted with one warning, and only a stream with no valid sample for
// stale_after_s fails.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/error.h"
#include "fake_teo.h"
#include "dds_robot.h"

namespace cgda::dds_robot {
namespace {

using namespace std::chrono_literals;
using testing::AllOf;
using testing::HasSubstr;
using Clock = std::chrono::steady_clock;

// Domains of tests/dds/domain_ids.h's 50..59 range (docs/topics.md).
constexpr int kSecondStateWriter = 55;
constexpr int kMalformedSamples = 56;
constexpr int kResends = 58;

const std::vector<std::string> kArm = {"r_shoulder_pitch", "r_elbow_pitch"};

DdsRobotOptions options(int domain) {
  DdsRobotOptions o;
  o.robot = "teo";  // test::FakeTeo's topics
  o.parts = {{"rightArm", kArm, {-0.85, -0.86}, {0.92, 0.85}}};
  o.camera = "camera";
  o.stale_after_s = 0.25;
  o.startup_timeout_s = 5;
  o.dds.domain_id = domain;
  o.dds.name = "teo_driver_under_test";
  return o;
}

std::vector<test::FakePart> fake_parts() { return {{"rightArm", kArm, {0.0, 0.0}}}; }

TEST(DdsRobot, ASecondStateWriterStopsTheRunNamingTheTopicAndBothWriters) {
  test::FakeTeo robot(kSecondStateWriter, fake_parts());
  DdsRobot driver(options(kSecondStateWriter));
  ASSERT_NO_THROW(driver.perceive());  // one writer: fine

  dds::ParticipantOptions o;
  o.domain_id = kSecondStateWriter;
  o.name = "rogue_state_writer";
  const dds::Participant rogue(o);
  dds::Publisher<msg::JointState> writer(rogue, "teo/rightArm/state", dds::Qos::sensor());
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  std::string error;
  for (auto deadline = Clock::now() + 10s; error.empty() && Clock::now() < deadline;) {
    msg::JointState s;
    s.stamp(dds::now_stamp());
    s.part("rightArm");
    s.names(kArm);
    s.positions({0.5, 0.5});  // a plausible state: refused for who sent it, not for what it says
    writer.write(s);
    try {
      driver.perceive();
      std::this_thread::sleep_for(20ms);
    } catch (const Error& e) {
      error = e.what();
    }
  }
  EXPECT_THAT(error, AllOf(HasSubstr("DDS topic 'teo/rightArm/state'"), HasSubstr("a second writer"),
                           HasSubstr("(participant 'rogue_state_writer')"), HasSubstr("(participant 'fake_teo')")))
      << error;
  // Both writers by GUID too ("prefix|entity"), and it stays an error.
  EXPECT_EQ(std::count(error.begin(), error.end(), '|'), 2) << error;
  EXPECT_THROW(driver.execute(std::vector<double>{0.1, 0.1}, 1), Error);
}

TEST(DdsRobot, OneMalformedSampleIsDroppedWithOneWarningAndOnlyAStaleStreamFails) {
  test::FakeTeo robot(kMalformedSamples, fake_parts());
  DdsRobot driver(options(kMalformedSamples));
  ASSERT_NO_THROW(driver.perceive());

  testing::internal::CaptureStderr();
  msg::Image tiny;  // a 10-byte "640x480" frame
  tiny.stamp(dds::now_stamp());
  tiny.frame("camera");
  tiny.width(640);
  tiny.height(480);
  tiny.encoding("rgb8");
  tiny.data(std::vector<uint8_t>(10, 0));
  robot.inject_image(tiny);
  msg::JointState wrong;  // one joint of two
  wrong.stamp(dds::now_stamp());
  wrong.part("rightArm");
  wrong.names({"r_shoulder_pitch"});
  wrong.positions({0.0});
  robot.inject_state("rightArm", wrong);
  msg::JointState nan = wrong;  // NaN position
  nan.names(kArm);
  nan.positions({0.0, std::nan("")});
  robot.inject_state("rightArm", nan);
  std::this_thread::sleep_for(100ms);
  SensorData sensed;
  EXPECT_NO_THROW(sensed = driver.perceive());
  EXPECT_NO_THROW(sensed = driver.perceive());  // warned once, not at every perception
  const std::string warnings = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(std::isfinite(sensed.joint_positions[1]));
  ASSERT_TRUE(sensed.image.has_value());
  EXPECT_EQ(sensed.image->rgb.size(), 8u * 6 * 3);  // the fake's own frames, never the malformed one
  EXPECT_THAT(warnings, HasSubstr("'teo/camera/rgb': dropped malformed sample 1 (a 640x480 rgb8 frame needs "
                                  "921600 bytes, found 10)"));
  EXPECT_THAT(warnings, HasSubstr("'teo/rightArm/state': dropped malformed sample 1"));
  EXPECT_THAT(warnings, HasSubstr("'teo/rightArm/state': dropped malformed sample 2 (a state where joint "
                                  "'r_elbow_pitch' position is not finite)"));
  EXPECT_EQ(std::count(warnings.begin(), warnings.end(), '\n'), 3) << warnings;

  // Only malformed states for longer than stale_after_s: the stream is stale.
  robot.set_quiet("rightArm", true);
  std::string error;
  for (auto deadline = Clock::now() + 5s; error.empty() && Clock::now() < deadline;) {
    robot.inject_state("rightArm", wrong);
    std::this_thread::sleep_for(10ms);
    try {
      testing::internal::CaptureStderr();
      driver.perceive();
      testing::internal::GetCapturedStderr();
    } catch (const Error& e) {
      testing::internal::GetCapturedStderr();
      error = e.what();
    }
  }
  EXPECT_THAT(error, AllOf(HasSubstr("'teo/rightArm/state' went quiet: last valid sample"),
                           testing::ContainsRegex("malformed sample\\(s\\) dropped \\(1 with a position not finite, "
                                                  "[1-9][0-9]* without a joint of the part\\), the last: a state "
                                                  "without joint 'r_elbow_pitch'")))
      << error;
}

// A robot that held (here: ignored every command for a while, as a robot
// side holding after a liveliness lapse or an e-stop does) gets the target
// again while the driver waits, and the move completes.
TEST(DdsRobot, SendsTheTargetAgainWhileItWaitsForTheRobot) {
  test::FakeTeo robot(kResends, fake_parts());
  auto o = options(kResends);
  o.camera.clear();
  o.settle_timeout_s = 3;
  DdsRobot driver(o);
  driver.perceive();
  robot.set_stuck(true);
  std::thread unstick([&] {
    std::this_thread::sleep_for(600ms);
    robot.set_stuck(false);
  });
  EXPECT_NO_THROW(driver.execute(std::vector<double>{0.1, -0.1}, 1));
  unstick.join();
  const auto arm = robot.positions("rightArm");
  EXPECT_NEAR(arm[0], 0.1, 0.01);
  EXPECT_NEAR(arm[1], -0.1, 0.01);
  // The target went out again (ids still increasing), no other position.
  const auto commands = robot.commands();
  ASSERT_GE(commands.size(), 3u);
  EXPECT_EQ(commands.back().positions, (std::vector<double>{0.1, -0.1}));
  EXPECT_EQ(commands[commands.size() - 2].positions, (std::vector<double>{0.1, -0.1}));
  for (std::size_t k = 1; k < commands.size(); ++k) EXPECT_GT(commands[k].id, commands[k - 1].id);
}

}  // namespace
}  // namespace cgda::dds_robot
