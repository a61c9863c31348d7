// The ros2 robot plugin against a fake ros2_control robot in this process
// (fake_ros2_control.h, Fast DDS and the ROS 2 messages only): the wire
// names and QoS of its endpoints, a move to the target by one
// JointTrajectory timed by max_velocity, a stuck robot, refused targets, a
// stream gone quiet or never there, malformed joint states and images from
// the ROS 2 side, the wrench, and loading through the plugin loader.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/kinematics.h"
#include "cgda/plugin.h"
#include "domain_ids.h"
#include "fake_ros2_control.h"
#include "ros2_robot.h"
#include "ros2_streams.h"

namespace cgda::ros2 {
namespace {

namespace msg = dds::ros2_msg;
using namespace std::chrono_literals;
using testing::AllOf;
using testing::HasSubstr;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> kArm = {"r_shoulder_pitch", "r_shoulder_roll", "r_elbow_pitch"};

Ros2Options options(int domain) {
  Ros2Options o;
  o.joints = kArm;
  o.lower = {-0.8, -0.6, -0.8};
  o.upper = {0.9, 0.2, 0.8};
  o.max_velocity = 1.0;
  o.tolerance = 0.002;
  o.settle_timeout_s = 2;
  o.stale_after_s = 0.5;
  o.startup_timeout_s = 5;
  o.dds.domain_id = domain;
  return o;
}

test::FakeOptions fake(int domain) {
  test::FakeOptions f;
  f.domain = domain;
  f.joints = kArm;
  f.extra_joints = {"l_gripper", "head_pan"};  // in /joint_states, not the driver's
  return f;
}

// The message of the cgda::Error `f` throws ("no error" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// Calls f until it throws an error holding `expected` (at most `timeout`:
// samples arrive asynchronously); the last message.
template <class F>
std::string error_with(F&& f, const std::string& expected, std::chrono::duration<double> timeout = 3s) {
  const auto end = Clock::now() + timeout;
  for (;;) {
    std::string e = error_of(f);
    if (e.find(expected) != std::string::npos || Clock::now() > end) return e;
    std::this_thread::sleep_for(10ms);
  }
}

// Expects f to throw an error holding `expected`, soon.
template <class F>
void expect_error(F&& f, const std::string& expected) {
  EXPECT_THAT(error_with(f, expected), HasSubstr(expected));
}

// The endpoints the fake saw of the driver, by topic: "writer TYPE reliable volatile".
struct Seen {
  std::mutex mutex;
  std::map<std::string, std::string> endpoints;
};

TEST(Ros2Robot, MovesByOneTrajectoryTimedByMaxVelocityAndSpeaksRos2OnTheWire) {
  Seen seen;
  auto f = fake(test_domain::kConverges);
  f.on_endpoint = [&seen](const dds::DiscoveredEndpoint& e) {
    if (!e.alive) return;
    std::lock_guard lock(seen.mutex);
    seen.endpoints[e.topic] = std::string(e.kind == dds::DiscoveredEndpoint::Kind::writer ? "writer " : "reader ") +
                              e.type + (e.reliable ? " reliable" : " best_effort") +
                              (e.transient_local ? " transient_local" : " volatile");
  };
  test::FakeRos2Control robot(f);
  Ros2Robot driver(options(test_domain::kConverges));
  EXPECT_EQ(driver.joint_names(), kArm);
  const std::vector<double> target = {0.3, -0.2, 0.15};
  driver.execute(target, 1);

  const auto q = robot.positions();
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(q[i], target[i], 0.002);
  const auto sensed = driver.perceive();
  EXPECT_EQ(sensed.joint_names, kArm);  // the driver's order, not the robot's; extra joints ignored
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(sensed.joint_positions[i], target[i], 0.002);
  EXPECT_GT(sensed.time_s, 1.7e9);  // the JointState header stamp (wall clock)

  // One trajectory: the driver's joints, one positions-only point, the
  // target, time_from_start = farthest joint / max_velocity (0.3 rad at 1 rad/s).
  const auto sent = robot.trajectories();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].joint_names(), kArm);
  ASSERT_EQ(sent[0].points().size(), 1u);
  const auto& point = sent[0].points()[0];
  EXPECT_EQ(point.positions(), target);
  EXPECT_TRUE(point.velocities().empty());
  EXPECT_TRUE(point.accelerations().empty());
  EXPECT_NEAR(dds::ros2::to_seconds(point.time_from_start()), 0.3, 1e-6);
  EXPECT_EQ(sent[0].header().stamp().sec(), 0);  // start on receipt
  EXPECT_EQ(robot.refused(), 0);

  // A short move is given min_duration_s.
  driver.execute(std::vector<double>{0.3, -0.2, 0.16}, 1);
  ASSERT_EQ(robot.trajectories().size(), 2u);
  EXPECT_NEAR(dds::ros2::to_seconds(robot.trajectories()[1].points()[0].time_from_start()), 0.1, 1e-6);

  // The wire: ROS 2 topic names and type names, ROS 2's QoS.
  std::lock_guard lock(seen.mutex);
  EXPECT_EQ(seen.endpoints["rt/joint_trajectory_controller/joint_trajectory"],
            "writer trajectory_msgs::msg::dds_::JointTrajectory_ reliable volatile");
  EXPECT_EQ(seen.endpoints["rt/joint_states"], "reader sensor_msgs::msg::dds_::JointState_ best_effort volatile");
  EXPECT_EQ(seen.endpoints.size(), 2u);  // no wrench or image configured: no other endpoint
  EXPECT_EQ(dds::ros2::default_qos(), (dds::Qos{true, false, 10}));
  EXPECT_EQ(dds::ros2::sensor_data_qos(), (dds::Qos{false, false, 5}));
}

TEST(Ros2Robot, TimesOutNamingTheTopicWhenTheRobotDoesNotMove) {
  test::FakeRos2Control robot(fake(test_domain::kTimesOut));
  robot.set_stuck(true);
  auto o = options(test_domain::kTimesOut);
  o.settle_timeout_s = 0.3;
  Ros2Robot driver(o);
  const auto t0 = Clock::now();
  const std::string e = error_of([&] { driver.execute(std::vector<double>{0.2, 0.0, 0.0}, 1); });
  EXPECT_THAT(e, HasSubstr("timed out"));
  EXPECT_THAT(e, HasSubstr("'/joint_states' (DDS topic rt/joint_states)"));
  EXPECT_THAT(e, HasSubstr("r_shoulder_pitch at 0.0000 rad (target 0.2000)"));
  EXPECT_THAT(e, HasSubstr("/joint_trajectory_controller/joint_trajectory"));
  // It waited for time_from_start (0.2 s) and settle_timeout_s, not forever.
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0);
}

// A robot side that stopped short (it held, and waits for a new trajectory)
// is sent the same point again once the trajectory's time is over and the
// joints have not moved for a while: the same positions, timed anew.
TEST(Ros2Robot, ResendsTheTrajectoryWhenTheArmStoppedShort) {
  test::FakeRos2Control robot(fake(test_domain::kResends));
  robot.set_stuck(true);
  auto o = options(test_domain::kResends);
  o.settle_timeout_s = 1.5;
  Ros2Robot driver(o);
  std::thread unstick([&] {
    std::this_thread::sleep_for(900ms);
    robot.set_stuck(false);
  });
  driver.execute(std::vector<double>{0.2, 0.0, 0.0}, 1);
  unstick.join();
  const auto sent = robot.trajectories();
  ASSERT_GE(sent.size(), 2u);
  for (const auto& t : sent) {
    ASSERT_EQ(t.points().size(), 1u);
    EXPECT_EQ(t.points()[0].positions(), (std::vector<double>{0.2, 0.0, 0.0}));
  }
  EXPECT_NEAR(robot.positions()[0], 0.2, 1e-3);
}

TEST(Ros2Robot, NeverCommandsOutsideTheJointLimits) {
  test::FakeRos2Control robot(fake(test_domain::kRefuses));
  Ros2Robot driver(options(test_domain::kRefuses));
  EXPECT_THAT(error_of([&] { driver.execute(std::vector<double>{0.3, 0.5, 0.0}, 1); }),
              HasSubstr("'r_shoulder_roll' is 0.5 rad, outside its limits [-0.6, 0.2] rad; nothing was sent"));
  EXPECT_THAT(error_of([&] { driver.execute(std::vector<double>{std::nan(""), 0.0, 0.0}, 1); }),
              HasSubstr("'r_shoulder_pitch' is not finite; nothing was sent"));
  EXPECT_THAT(error_of([&] { driver.execute(std::vector<double>{0.1, 0.0}, 1); }), HasSubstr("expected 3 joint targets"));
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(robot.trajectories().empty());
  EXPECT_EQ(robot.refused(), 0);
  // At a limit (within a rounding of it) is commanded at the limit.
  driver.execute(std::vector<double>{0.9 + 1e-12, 0.0, -0.8}, 1);
  ASSERT_EQ(robot.trajectories().size(), 1u);
  EXPECT_EQ(robot.trajectories()[0].points()[0].positions(), (std::vector<double>{0.9, 0.0, -0.8}));
}

TEST(Ros2Robot, AStreamGoneQuietIsAnErrorNamingTheTopic) {
  test::FakeRos2Control robot(fake(test_domain::kStale));
  auto o = options(test_domain::kStale);
  o.stale_after_s = 0.2;
  Ros2Robot driver(o);
  driver.perceive();
  robot.set_publishing(false);
  const std::string e = error_with([&] { driver.perceive(); }, "went quiet");
  EXPECT_THAT(e, HasSubstr("the joint state stream '/joint_states' (DDS topic rt/joint_states) went quiet"));
  EXPECT_THAT(error_of([&] { driver.execute(std::vector<double>{0.1, 0.0, 0.0}, 1); }), HasSubstr("went quiet"));
  EXPECT_TRUE(robot.trajectories().empty());
}

TEST(Ros2Robot, NoRobotIsAnErrorNamingTheTopicAndTheDomain) {
  auto o = options(test_domain::kNoRobot);
  o.startup_timeout_s = 0.3;
  Ros2Robot driver(o);  // made without a robot: `cgda-host --check` needs none
  const std::string e = error_of([&] { driver.perceive(); });
  EXPECT_THAT(e, HasSubstr("no JointState on '/joint_states' (DDS topic rt/joint_states)"));
  EXPECT_THAT(e, HasSubstr("DDS domain 64"));

  // A robot without one of the joints: named.
  auto f = fake(test_domain::kNoRobot);
  f.joints = {"r_shoulder_pitch", "r_shoulder_roll"};
  test::FakeRos2Control robot(f);
  Ros2Robot again(o);
  EXPECT_THAT(error_of([&] { again.perceive(); }), HasSubstr("names joint(s) r_elbow_pitch"));
}

// A stop while the plugin waits for a ROS 2 side that is not there
// (hold(), as the host calls it from its signal thread) ends the wait with
// the stop's error, not the start-up timeout's 30 s later.
TEST(Ros2Robot, AStopEndsTheStartUpWait) {
  auto o = options(test_domain::kStopsTheWait);
  o.startup_timeout_s = 30;
  Ros2Robot driver(o);
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    driver.hold();
  });
  const std::string e = error_of([&] { driver.perceive(); });
  stopper.join();
  EXPECT_THAT(e, HasSubstr("ros2: motor execution stopped: the robot was told to hold"));
  EXPECT_THAT(e, testing::Not(HasSubstr("startup_timeout_s")));
}

TEST(Ros2Robot, MalformedJointStatesAreRefusedWithAClearError) {
  test::FakeRos2Control robot(fake(test_domain::kBadJointStates));
  Ros2Robot driver(options(test_domain::kBadJointStates));
  driver.perceive();

  msg::JointState counts;
  counts.name(kArm);
  counts.position({0.1, 0.2});
  robot.publish_raw(counts);
  expect_error([&] { driver.perceive(); },
               "'/joint_states' (DDS topic rt/joint_states) sent a JointState with 3 names but 2 positions");

  msg::JointState nan;
  nan.name(kArm);
  nan.position({0.1, std::numeric_limits<double>::quiet_NaN(), 0.0});
  robot.publish_raw(nan);
  expect_error([&] { driver.perceive(); },
               "a JointState with joint 'r_shoulder_roll' at nan (not a finite position)");
  // The refused samples changed nothing: the next perception is the robot's.
  const auto sensed = driver.perceive();
  for (double v : sensed.joint_positions) EXPECT_EQ(v, 0.0);

  // A move under way is stopped by one.
  std::thread bad([&] {
    std::this_thread::sleep_for(50ms);
    robot.publish_raw(counts);
  });
  robot.set_stuck(true);
  EXPECT_THAT(error_of([&] { driver.execute(std::vector<double>{0.5, 0.0, 0.0}, 1); }), HasSubstr("3 names but 2 positions"));
  bad.join();
}

msg::Image frame(const std::string& encoding, unsigned width, unsigned height, unsigned step, std::size_t bytes) {
  msg::Image f;
  f.width(width);
  f.height(height);
  f.encoding(encoding);
  f.step(step);
  std::vector<std::uint8_t> data(bytes);
  for (std::size_t i = 0; i < bytes; ++i) data[i] = static_cast<std::uint8_t>(i);
  f.data(std::move(data));
  return f;
}

TEST(Ros2Streams, ImagesRgb8AndBgr8BecomeRgbAndBadOnesAreRefused) {
  const auto rgb = image_from_ros(frame("rgb8", 2, 2, 6, 12), "'/cam'");
  EXPECT_EQ(rgb.width, 2);
  EXPECT_EQ(rgb.rgb, (std::vector<std::uint8_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  const auto bgr = image_from_ros(frame("bgr8", 1, 2, 4, 8), "'/cam'");  // rows padded to 4 bytes
  EXPECT_EQ(bgr.rgb, (std::vector<std::uint8_t>{2, 1, 0, 6, 5, 4}));
  EXPECT_THAT(error_of([] { image_from_ros(frame("rgb8", 4, 2, 8, 16), "'/cam'"); }),
              HasSubstr("'/cam': a 4x2 rgb8 image with step 8 (a row needs at least 12 bytes)"));
  EXPECT_THAT(error_of([] { image_from_ros(frame("rgb8", 4, 2, 12, 20), "'/cam'"); }),
              HasSubstr("with step 12 needs 24 bytes, found 20"));
  EXPECT_THAT(error_of([] { image_from_ros(frame("mono8", 4, 2, 4, 8), "'/cam'"); }),
              HasSubstr("expected an image encoded 'rgb8' or 'bgr8', found 'mono8'"));
  EXPECT_THAT(error_of([] { image_from_ros(frame("rgb8", 0, 2, 0, 0), "'/cam'"); }), HasSubstr("a 0x2 image"));
}

// A camera publishing its current frame at 50 Hz, as a camera node does
// (one sample could be sent before the reader has matched it).
class FakeCamera {
 public:
  FakeCamera(const dds::Participant& participant, const std::string& topic, msg::Image first)
      : writer_(participant, topic, dds::ros2::default_qos()), frame_(std::move(first)) {
    thread_ = std::thread([this] {
      while (!stop_) {
        {
          std::lock_guard lock(mutex_);
          writer_.write(frame_);
        }
        std::this_thread::sleep_for(20ms);
      }
    });
  }
  ~FakeCamera() {
    stop_ = true;
    thread_.join();
  }
  void show(msg::Image frame) {
    std::lock_guard lock(mutex_);
    frame_ = std::move(frame);
  }

 private:
  dds::Publisher<msg::Image> writer_;
  std::mutex mutex_;
  msg::Image frame_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(Ros2Robot, ReadsTheCameraAndTheWrenchAndRefusesABadFrame) {
  auto f = fake(test_domain::kCameraAndWrench);
  f.wrench_topic = "/ft_sensor/wrench";
  test::FakeRos2Control robot(f);
  FakeCamera camera(robot.participant(), "rt/camera/image_raw", frame("bgr8", 2, 1, 6, 6));
  auto o = options(test_domain::kCameraAndWrench);
  o.wrench_topic = "/ft_sensor/wrench";
  o.image_topic = "/camera/image_raw";
  Ros2Robot driver(o);
  EXPECT_TRUE(driver.provides().wrench);
  EXPECT_TRUE(driver.provides().image);
  const auto sensed = driver.perceive();
  ASSERT_TRUE(sensed.image.has_value());
  EXPECT_EQ(sensed.image->rgb, (std::vector<std::uint8_t>{2, 1, 0, 5, 4, 3}));
  ASSERT_TRUE(sensed.wrench.has_value());
  EXPECT_EQ(*sensed.wrench, (Wrench{0, 0, -2.5, 0.25, 0, 0}));

  camera.show(frame("rgb8", 4, 2, 8, 16));
  expect_error([&] { driver.perceive(); },
               "'/camera/image_raw' (DDS topic rt/camera/image_raw): a 4x2 rgb8 image with step 8");
  camera.show(frame("rgb8", 4, 2, 12, 23));
  expect_error([&] { driver.perceive(); },
               "needs 24 bytes, found 23");
}

TEST(Ros2Plugin, LoadsFromAConfigWithTheUrdfsJointsAndDrives) {
  test::FakeRos2Control robot(fake(test_domain::kPlugin));
  const auto config = Config::parse(R"(
urdf = ")" CGDA_SOURCE_DIR R"(/configs/teo/teo.urdf"
joints = ["r_shoulder_pitch", "r_shoulder_roll", "r_elbow_pitch"]
max_velocity = 2.0
tolerance = 0.002
[dds]
domain = 67
)",
                                    "ros2.toml");
  PluginLoader loader({CGDA_PLUGIN_DIR});
  auto driver = loader.create<Robot>("ros2", config);
  ASSERT_NE(driver, nullptr);
  EXPECT_NO_THROW(config.check_all_used());
  driver->execute(std::vector<double>{0.1, -0.1, 0.2}, 1);
  EXPECT_NEAR(driver->perceive().joint_positions[2], 0.2, 0.002);
  // The URDF's limits: TEO's r_elbow_pitch stops short of 2 rad.
  EXPECT_THAT(error_of([&] { driver->execute(std::vector<double>{0.1, -0.1, 2.0}, 1); }),
              HasSubstr("outside its limits"));
}

TEST(Ros2Options, ConfigErrorsNameTheKey) {
  auto message = [](const std::string& toml) {
    return error_of([&] { Ros2Options::from_config(Config::parse(toml, "robot.toml")); });
  };
  EXPECT_THAT(message("max_velocity = 1.0\n"), HasSubstr("joints"));
  EXPECT_THAT(message("joints = [\"a\"]\n"), HasSubstr("lower"));
  EXPECT_THAT(message("joints = [\"a\", \"b\"]\nlower = [0.0]\nupper = [1.0, 1.0]\n"), HasSubstr("expected 2 limits"));
  EXPECT_THAT(message("joints = [\"a\", \"a\"]\nlower = [0.0, 0.0]\nupper = [1.0, 1.0]\n"), HasSubstr("listed twice"));
  EXPECT_THAT(message("joints = [\"a\"]\nlower = [1.0]\nupper = [0.0]\n"), HasSubstr("lower <= upper"));
  EXPECT_THAT(message("joints = [\"a\"]\nlower = [0.0]\nupper = [1.0]\njoint_states_topic = \"/a//b\"\n"),
              AllOf(HasSubstr("robot.toml"), HasSubstr("joint_states_topic"), HasSubstr("'//'")));
  EXPECT_THAT(message("joints = [\"a\"]\nlower = [0.0]\nupper = [1.0]\ntrajectory_topic = \"\"\n"),
              HasSubstr("trajectory_topic"));
  EXPECT_THAT(message("urdf = \"" CGDA_SOURCE_DIR "/configs/teo/teo.urdf\"\njoints = [\"r_nose_yaw\"]\n"),
              HasSubstr("r_nose_yaw"));
  const auto urdf_all = Ros2Options::from_config(
      Config::parse("urdf = \"" CGDA_SOURCE_DIR "/configs/teo/teo.urdf\"\n", "robot.toml"));
  const auto model = RobotModel::load(CGDA_SOURCE_DIR "/configs/teo/teo.urdf");
  EXPECT_EQ(urdf_all.joints, model.joint_names());  // every movable joint, the URDF's order
  ASSERT_EQ(urdf_all.lower.size(), model.joint_names().size());
  EXPECT_EQ(urdf_all.lower[0], model.joint_limits()[0].first);
  const auto typo = Config::parse("joints = [\"a\"]\nlower = [0.0]\nupper = [1.0]\nmax_velocty = 1.0\n", "robot.toml");
  Ros2Options::from_config(typo);
  EXPECT_THROW(typo.check_all_used(), Error);
}

}  // namespace
}  // namespace cgda::ros2
