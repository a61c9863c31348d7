// The dds_robot driver against a scripted fake robot on TEO's topics in
// this process: it converges, times out, refuses out-of-limit targets, stops
// on a stream gone quiet, and never commands a path faster than
// max_velocity. Its options alone: dds_robot_options_test.cc.
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/plugin.h"
#include "cgda/robot.h"
#include "fake_teo.h"
#include "dds_robot.h"

namespace cgda::dds_robot {
namespace {

using namespace std::chrono_literals;
using testing::AllOf;
using testing::HasSubstr;

// One DDS domain per test case (ctest runs them in parallel); plugins/dds_robot owns 150..169.
constexpr int kConverges = 150;
constexpr int kTimesOut = 151;
constexpr int kOutOfLimits = 152;
constexpr int kStale = 153;
constexpr int kNoRobot = 154;
constexpr int kPlugin = 155;
constexpr int kPerceive = 156;
constexpr int kOnlyMalformed = 157;
constexpr int kStopsTheWait = 158;  // apart from kNoRobot: ctest runs the two at once
constexpr int kHold = 43;  // the orderly stops' range, 40..49 (docs/topics.md)

const std::vector<std::string> kRightArm = {"r_shoulder_pitch", "r_shoulder_roll", "r_elbow_pitch"};
const std::vector<std::string> kLeftArm = {"l_shoulder_pitch"};

DdsRobotOptions options(int domain) {
  DdsRobotOptions o;
  o.robot = "teo";  // test::FakeTeo's topics
  o.parts = {{"rightArm", kRightArm, {-0.85, -0.65, -0.86}, {0.92, 0.19, 0.85}},
             {"leftArm", kLeftArm, {-0.84}, {0.98}}};
  o.max_velocity = 1.0;
  o.command_period_s = 0.01;
  o.tolerance = 0.005;
  o.settle_timeout_s = 2;
  o.stale_after_s = 0.25;
  o.startup_timeout_s = 5;
  o.dds.domain_id = domain;
  return o;
}

std::vector<test::FakePart> fake_parts() {
  return {{"rightArm", kRightArm, {0.0, 0.0, 0.0}}, {"leftArm", kLeftArm, {0.1}}};
}

TEST(DdsRobot, ConvergesAlongAVelocityLimitedPath) {
  test::FakeTeo robot(kConverges, fake_parts(), /*speed_rad_s=*/5.0);
  DdsRobot driver(options(kConverges));
  EXPECT_EQ(driver.joint_names(),
            (std::vector<std::string>{"r_shoulder_pitch", "r_shoulder_roll", "r_elbow_pitch", "l_shoulder_pitch"}));
  const std::vector<double> target = {0.3, -0.2, 0.15, 0.1};
  driver.execute(target, 7);

  const auto arm = robot.positions("rightArm");
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(arm[i], target[i], 0.005);
  const auto sensed = driver.perceive();
  ASSERT_EQ(sensed.joint_positions.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(sensed.joint_positions[i], target[i], 0.005);

  // What the robot received: per part, inside the limits, the last one the
  // target, and no faster than max_velocity between setpoints. The move is
  // over once the arm is within the tolerance, which a setpoint just short
  // of the target already gives: the target itself may still be on its
  // way, so wait for it (at most 2 s).
  const auto final_arrived = [&] {
    const auto all = robot.commands();
    return std::any_of(all.begin(), all.end(), [](const test::ReceivedCommand& c) {
      return c.part == "rightArm" && c.positions == std::vector<double>{0.3, -0.2, 0.15};
    });
  };
  for (auto deadline = std::chrono::steady_clock::now() + 2s;
       !final_arrived() && std::chrono::steady_clock::now() < deadline;)
    std::this_thread::sleep_for(5ms);
  std::map<std::string, std::vector<test::ReceivedCommand>> by_part;
  for (const auto& c : robot.commands()) by_part[c.part].push_back(c);
  ASSERT_GE(by_part["rightArm"].size(), 2u);  // a path (0.3 rad at 1 rad/s), not a jump
  ASSERT_FALSE(by_part["leftArm"].empty());
  const auto& right = by_part["rightArm"];
  EXPECT_EQ(right.back().positions, (std::vector<double>{0.3, -0.2, 0.15}));
  EXPECT_EQ(right.back().names, kRightArm);
  // Every command of the move carries the host's move number.
  for (const auto& c : robot.commands()) EXPECT_EQ(c.move, 7u) << "command " << c.id << " on " << c.part;
  for (std::size_t k = 1; k < right.size(); ++k) {
    EXPECT_GT(right[k].id, right[k - 1].id);
    EXPECT_DOUBLE_EQ(right[k].max_velocity, 1.0);
    const double dt = right[k].sent_s - right[k - 1].sent_s;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(right[k].positions[i] - right[k - 1].positions[i]), 1.0 * dt * 1.02 + 1e-4)
          << "setpoint " << k << " joint " << kRightArm[i];
    }
  }
  const auto limits = options(0);
  for (const auto& c : robot.commands()) {
    const auto& part = c.part == "rightArm" ? limits.parts[0] : limits.parts[1];
    for (std::size_t i = 0; i < c.positions.size(); ++i) {
      EXPECT_GE(c.positions[i], part.lower[i]);
      EXPECT_LE(c.positions[i], part.upper[i]);
    }
  }
}

TEST(DdsRobot, TimesOutWhenTheRobotDoesNotGetThere) {
  test::FakeTeo robot(kTimesOut, fake_parts());
  auto o = options(kTimesOut);
  o.settle_timeout_s = 0.3;
  DdsRobot driver(o);
  robot.set_stuck(true);
  try {
    driver.execute(std::vector<double>{0.2, 0.0, 0.0, 0.1}, 1);
    FAIL() << "expected a timeout";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("timed out"));
    EXPECT_THAT(e.what(), HasSubstr("r_shoulder_pitch at 0.0000 rad (target 0.2000"));
    EXPECT_THAT(e.what(), HasSubstr("teo/rightArm/state"));
  }
}

TEST(DdsRobot, RefusesTargetsOutsideTheJointLimits) {
  test::FakeTeo robot(kOutOfLimits, fake_parts());
  DdsRobot driver(options(kOutOfLimits));
  const auto before = robot.commands().size();
  try {
    driver.execute(std::vector<double>{0.0, 0.5, 0.0, 0.1}, 1);  // shoulder roll upper limit 0.19
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("r_shoulder_roll"));
    EXPECT_THAT(e.what(), HasSubstr("0.5 rad"));
    EXPECT_THAT(e.what(), HasSubstr("[-0.65, 0.19]"));
    EXPECT_THAT(e.what(), HasSubstr("nothing was sent"));
  }
  EXPECT_THROW(driver.execute(std::vector<double>{0.0, 0.0, std::nan(""), 0.1}, 1), Error);
  EXPECT_THROW(driver.execute(std::vector<double>{0.0, 0.0}, 1), Error);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(robot.commands().size(), before);
}

TEST(DdsRobot, StopsWhenAStateStreamGoesQuiet) {
  test::FakeTeo robot(kStale, fake_parts(), /*speed_rad_s=*/0.05);  // slow: the move lasts
  DdsRobot driver(options(kStale));
  std::thread silence([&] {
    // Quiet once the move is under way (the driver connected and commands),
    // not at a fixed time: on a loaded machine discovery alone can take
    // longer, and a stream quiet from the start is the "no robot" case.
    for (auto deadline = std::chrono::steady_clock::now() + 10s;
         robot.commands().empty() && std::chrono::steady_clock::now() < deadline;)
      std::this_thread::sleep_for(5ms);
    std::this_thread::sleep_for(150ms);
    robot.set_quiet("leftArm", true);
  });
  try {
    driver.execute(std::vector<double>{0.5, 0.0, 0.0, 0.1}, 1);
    silence.join();
    FAIL() << "expected the quiet stream to stop the move";
  } catch (const Error& e) {
    silence.join();
    EXPECT_THAT(e.what(), HasSubstr("'teo/leftArm/state' went quiet"));
  }
  try {
    driver.perceive();
    FAIL() << "expected perception to refuse a stale state";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("teo/leftArm/state"));
  }
  robot.set_quiet("leftArm", false);
  std::this_thread::sleep_for(50ms);
  EXPECT_NO_THROW(driver.perceive());  // the stream is back
}

// hold() from another thread mid-move: the pending execute() throws that it
// was stopped, the last command is where the arm was (not the target), the
// arm stays there, and later moves are refused without a command.
TEST(DdsRobot, HoldStopsAMoveWhereTheRobotIs) {
  test::FakeTeo robot(kHold, fake_parts(), /*speed_rad_s=*/5.0);
  DdsRobot driver(options(kHold));  // 1 rad/s: the 0.8 rad move takes 0.8 s
  std::thread stopper([&] {
    for (auto deadline = std::chrono::steady_clock::now() + 10s;
         robot.commands().empty() && std::chrono::steady_clock::now() < deadline;)
      std::this_thread::sleep_for(5ms);
    std::this_thread::sleep_for(200ms);
    driver.hold();
  });
  try {
    driver.execute(std::vector<double>{0.8, 0.0, 0.0, 0.1}, 1);
    stopper.join();
    FAIL() << "expected hold() to stop the move";
  } catch (const Error& e) {
    stopper.join();
    EXPECT_THAT(e.what(), HasSubstr("motor execution stopped"));
  }
  std::vector<double> last;
  for (const auto& c : robot.commands())
    if (c.part == "rightArm") last = c.positions;
  ASSERT_EQ(last.size(), 3u);
  EXPECT_GT(last[0], 0.05);  // the arm had moved...
  EXPECT_LT(last[0], 0.7);   // ...and was stopped short of the 0.8 rad target
  std::this_thread::sleep_for(300ms);
  const double held = robot.positions("rightArm")[0];
  EXPECT_NEAR(held, last[0], 0.02);
  const std::size_t sent = robot.commands().size();
  try {
    driver.execute(std::vector<double>{0.8, 0.0, 0.0, 0.1}, 1);
    FAIL() << "expected a held robot to refuse a move";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("motor execution stopped"));
  }
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(robot.commands().size(), sent);
  EXPECT_NEAR(robot.positions("rightArm")[0], held, 1e-9);
  driver.hold();  // again: harmless
}

TEST(DdsRobot, NoRobotIsAnErrorNamingTheTopic) {
  auto o = options(kNoRobot);
  o.startup_timeout_s = 0.3;
  // Made without a robot (cgda-host --check needs no robot side) ...
  DdsRobot driver(o);
  EXPECT_EQ(driver.joint_names().size(), 4u);
  // ... the first use waits for it and says which stream is missing.
  try {
    driver.perceive();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no joint state on 'teo/rightArm/state'"));
    EXPECT_THAT(e.what(), HasSubstr("domain 154"));
  }
}

// A stop while the driver waits for a robot side that is not there (hold(),
// as the host calls it from its signal thread) ends the wait with the
// stop's error, not the start-up timeout's 30 s later.
TEST(DdsRobot, AStopEndsTheStartUpWait) {
  auto o = options(kStopsTheWait);
  o.startup_timeout_s = 30;
  DdsRobot driver(o);
  const auto started = std::chrono::steady_clock::now();
  std::thread stopper([&] {
    std::this_thread::sleep_for(300ms);
    driver.hold();
  });
  std::string error;
  try {
    driver.perceive();
  } catch (const Error& e) {
    error = e.what();
  }
  stopper.join();
  std::cout << "stopped after " << std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()
            << " s\n";
  EXPECT_THAT(error, HasSubstr("motor execution stopped: the robot was told to hold"));
  EXPECT_THAT(error, testing::Not(HasSubstr("startup_timeout_s")));
}

// A robot side that runs but sends only states this driver cannot take
// (one joint of three, or three names with two positions): the start-up
// timeout says what came, counted by cause, and why the last was dropped,
// not "is the robot side running?".
TEST(DdsRobot, OnlyMalformedStatesAreNamedAtTheStartUpTimeout) {
  auto o = options(kOnlyMalformed);
  o.startup_timeout_s = 1.0;
  dds::ParticipantOptions po;
  po.domain_id = kOnlyMalformed;
  dds::Participant robot(po);
  dds::Publisher<msg::JointState> states(robot, dds::topics::joint_state("teo", "rightArm"), dds::Qos::sensor());
  std::atomic<bool> done{false};
  std::thread sender([&] {
    for (int k = 0; !done; ++k) {
      msg::JointState wrong;
      wrong.stamp(dds::now_stamp());
      wrong.part("rightArm");
      if (k % 2 == 0) {
        wrong.names({"r_shoulder_pitch"});
        wrong.positions({0.0});
      } else {
        wrong.names(kRightArm);
        wrong.positions({0.0, 0.0});
      }
      states.write(wrong);
      std::this_thread::sleep_for(10ms);
    }
  });
  DdsRobot driver(o);
  std::string error;
  try {
    driver.perceive();
  } catch (const Error& e) {
    error = e.what();
  }
  done = true;
  sender.join();
  EXPECT_THAT(error, AllOf(HasSubstr("no valid joint state on 'teo/rightArm/state' within startup_timeout_s = 1 s"),
                           testing::ContainsRegex("sample\\(s\\) arrived and were dropped as malformed \\([1-9][0-9]* "
                                                  "with names and positions of different lengths, [1-9][0-9]* "
                                                  "without a joint of the part\\), the last: "),
                           testing::Not(HasSubstr("is the robot side running"))));
}

TEST(DdsRobot, PerceivesWrenchAndImage) {
  test::FakeTeo robot(kPerceive, fake_parts());
  auto o = options(kPerceive);
  o.wrench_sensor = "jr3";
  o.camera = "camera";
  DdsRobot driver(o);
  const auto sensed = driver.perceive();
  ASSERT_TRUE(sensed.wrench.has_value());
  EXPECT_DOUBLE_EQ((*sensed.wrench)[2], -12.5);
  ASSERT_TRUE(sensed.image.has_value());
  EXPECT_EQ(sensed.image->width, 8);
  EXPECT_EQ(sensed.image->height, 6);
  EXPECT_EQ(sensed.image->rgb.size(), 8u * 6 * 3);
  EXPECT_EQ(sensed.joint_names, driver.joint_names());
  EXPECT_NEAR(sensed.joint_positions[3], 0.1, 1e-12);
  EXPECT_GT(sensed.time_s, 1e9);  // a wall-clock stamp
}

TEST(TeoPlugin, LoadsAndDrivesThroughThePluginLoader) {
  test::FakeTeo robot(kPlugin, fake_parts());
  const auto config = Config::parse(R"(
max_velocity = 2.0
tolerance = 0.005
[dds]
domain = 155
[[parts]]
name = "rightArm"
joints = ["r_shoulder_pitch", "r_shoulder_roll", "r_elbow_pitch"]
lower = [-0.85, -0.65, -0.86]
upper = [0.92, 0.19, 0.85]
)",
                                    "teo.toml");
  PluginLoader loader({CGDA_PLUGIN_DIR});
  auto driver = loader.create<Robot>("teo", config);
  ASSERT_NE(driver, nullptr);
  EXPECT_NO_THROW(config.check_all_used());
  driver->execute(std::vector<double>{0.1, -0.1, 0.2}, 1);
  const auto sensed = driver->perceive();
  EXPECT_NEAR(sensed.joint_positions[2], 0.2, 0.005);
}

}  // namespace
}  // namespace cgda::dds_robot
