// Two participants in one process exchange samples on loopback with the
// project's three QoS shapes: reliable commands, best-effort sensor streams,
// transient-local progress that a late joiner still receives.
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/error.h"
#include "domain_ids.h"

namespace cgda::dds {
namespace {

using namespace std::chrono_literals;
using testing::HasSubstr;

constexpr auto kWait = 10s;  // bound of every wait: a failure must not hang CI

Participant make(int domain, const std::string& name) {
  ParticipantOptions options;
  options.domain_id = domain;
  options.name = name;
  return Participant(options);
}

msg::JointCommand command(unsigned long long id, double position) {
  msg::JointCommand c;
  c.stamp(now_stamp());
  c.part("rightArm");
  c.id(id);
  c.names({"r_shoulder_pitch", "r_elbow_pitch"});
  c.positions({position, -position});
  c.max_velocity(0.5);
  return c;
}

TEST(DdsExchange, ReliableCommandsAllArriveInOrder) {
  auto robot = make(test_domain::kReliable, "robot");
  auto host = make(test_domain::kReliable, "host");
  std::mutex mutex;
  std::vector<unsigned long long> ids;
  Subscriber<msg::JointCommand> sub(robot, topics::joint_command("teo", "rightArm"), Qos::command(),
                                    [&](const Received<msg::JointCommand>& r) {
                                      std::lock_guard lock(mutex);
                                      ids.push_back(r.data.id());
                                    });
  Publisher<msg::JointCommand> pub(host, topics::joint_command("teo", "rightArm"), Qos::command());
  ASSERT_TRUE(pub.wait_for_matched(1, kWait));
  ASSERT_TRUE(sub.wait_for_matched(1, kWait));
  EXPECT_EQ(pub.matched(), 1);
  EXPECT_EQ(sub.matched(), 1);
  constexpr int kCount = 50;  // < history depth 10 would drop nothing anyway: reliable resends
  for (int i = 1; i <= kCount; ++i) {
    ASSERT_TRUE(pub.write(command(static_cast<unsigned long long>(i), 0.01 * i)));
    if (i % 10 == 0) std::this_thread::sleep_for(5ms);  // keep-last 10: let acknowledgements catch up
  }
  std::uint64_t seen = 0;
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  while (seen < kCount && std::chrono::steady_clock::now() < deadline) {
    seen = sub.wait_for_sample(seen, deadline - std::chrono::steady_clock::now());
  }
  ASSERT_EQ(seen, static_cast<std::uint64_t>(kCount));
  std::lock_guard lock(mutex);
  ASSERT_EQ(ids.size(), static_cast<std::size_t>(kCount));
  for (int i = 0; i < kCount; ++i) EXPECT_EQ(ids[static_cast<std::size_t>(i)], static_cast<unsigned long long>(i + 1));
  const auto latest = sub.latest();
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(latest->index, static_cast<std::uint64_t>(kCount));
  EXPECT_EQ(latest->data.positions(), (std::vector<double>{0.5, -0.5}));
}

TEST(DdsExchange, BestEffortSensorStreamKeepsTheLatest) {
  auto robot = make(test_domain::kBestEffort, "robot");
  auto host = make(test_domain::kBestEffort, "host");
  const auto topic = topics::joint_state("teo", "rightArm");
  Subscriber<msg::JointState> sub(host, topic, Qos::sensor());
  Publisher<msg::JointState> pub(robot, topic, Qos::sensor());
  // Both sides: a best-effort reader drops samples of a writer it has not matched yet.
  ASSERT_TRUE(pub.wait_for_matched(1, kWait));
  ASSERT_TRUE(sub.wait_for_matched(1, kWait));
  EXPECT_FALSE(sub.latest().has_value());
  // A stream: the reader sees (most of) it and its latest sample is the
  // last one written once the stream pauses.
  msg::JointState state;
  state.part("rightArm");
  state.names({"r_shoulder_pitch"});
  for (int i = 1; i <= 20; ++i) {
    state.stamp(now_stamp());
    state.positions({0.1 * i});
    state.command_id(static_cast<unsigned long long>(i));
    ASSERT_TRUE(pub.write(state));
    std::this_thread::sleep_for(2ms);
  }
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  while (std::chrono::steady_clock::now() < deadline) {
    auto latest = sub.latest();
    if (latest && latest->data.command_id() == 20) break;
    sub.wait_for_sample(sub.received(), 100ms);
  }
  const auto latest = sub.latest();
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(latest->data.command_id(), 20u);
  EXPECT_DOUBLE_EQ(latest->data.positions()[0], 2.0);
  EXPECT_GE(sub.received(), 1u);
  EXPECT_LE(sub.received(), 20u);
  EXPECT_LT(latest->age(), kWait);
}

TEST(DdsExchange, TransientLocalLateJoinerGetsTheHistory) {
  auto host = make(test_domain::kLateJoiner, "host");
  Publisher<msg::ExecutionProgress> pub(host, std::string(topics::kProgress), topics::qos_for(topics::kProgress));
  // Published before anybody listens.
  for (int step = 1; step <= 3; ++step) {
    msg::ExecutionProgress p;
    p.stamp(now_stamp());
    p.strategy("oet");
    p.step(static_cast<uint32_t>(step));
    p.goal(step);
    p.n_goals(13);
    ASSERT_TRUE(pub.write(p));
  }
  auto tool = make(test_domain::kLateJoiner, "late_tool");
  std::mutex mutex;
  std::vector<uint32_t> steps;
  Subscriber<msg::ExecutionProgress> sub(tool, std::string(topics::kProgress), topics::qos_for(topics::kProgress),
                                         [&](const Received<msg::ExecutionProgress>& r) {
                                           std::lock_guard lock(mutex);
                                           steps.push_back(r.data.step());
                                         });
  std::uint64_t seen = 0;
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  while (seen < 3 && std::chrono::steady_clock::now() < deadline) {
    seen = sub.wait_for_sample(seen, deadline - std::chrono::steady_clock::now());
  }
  std::lock_guard lock(mutex);
  EXPECT_EQ(steps, (std::vector<uint32_t>{1, 2, 3}));
}

TEST(DdsExchange, VolatileLateJoinerDoesNotGetOldCommands) {
  auto host = make(test_domain::kVolatileMissesHistory, "host");
  Publisher<msg::JointCommand> pub(host, "teo/rightArm/command", Qos::command());
  ASSERT_TRUE(pub.write(command(1, 0.1)));  // nobody listens: gone
  auto robot = make(test_domain::kVolatileMissesHistory, "robot");
  Subscriber<msg::JointCommand> sub(robot, "teo/rightArm/command", Qos::command());
  ASSERT_TRUE(pub.wait_for_matched(1, kWait));
  ASSERT_TRUE(sub.wait_for_matched(1, kWait));
  ASSERT_TRUE(pub.write(command(2, 0.2)));
  const auto latest = sub.wait_for_newer(0, kWait);
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(latest->data.id(), 2u);  // not the command sent before the robot joined
  EXPECT_EQ(latest->index, 1u);
}

TEST(DdsExchange, CameraFramesCrossIntact) {
  auto robot = make(test_domain::kImage, "camera");
  auto host = make(test_domain::kImage, "host");
  const auto topic = topics::image("teo", "camera");
  Subscriber<msg::Image> sub(host, topic, Qos::sensor());
  Publisher<msg::Image> pub(robot, topic, Qos::sensor());
  ASSERT_TRUE(pub.wait_for_matched(1, kWait));
  ASSERT_TRUE(sub.wait_for_matched(1, kWait));
  msg::Image image;
  image.width(640);
  image.height(480);
  image.encoding("rgb8");
  std::vector<uint8_t> data(640 * 480 * 3);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>((i * 31) ^ (i >> 11));
  image.data(data);
  // Best-effort: a frame may be lost; resend until one arrives.
  std::optional<Received<msg::Image>> got;
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  while (!got && std::chrono::steady_clock::now() < deadline) {
    image.stamp(now_stamp());
    ASSERT_TRUE(pub.write(image));
    got = sub.wait_for_newer(0, 200ms);
  }
  ASSERT_TRUE(got.has_value()) << "no 640x480 frame arrived within 10 s";
  EXPECT_EQ(got->data.width(), 640u);
  EXPECT_EQ(got->data.height(), 480u);
  EXPECT_EQ(got->data.data(), data);
}

TEST(DdsExchange, OneTopicOneTypeInAParticipant) {
  auto p = make(test_domain::kTypeMismatch, "p");
  Publisher<msg::JointState> state(p, "teo/rightArm/state", Qos::sensor());
  Subscriber<msg::JointState> same(p, "teo/rightArm/state", Qos::sensor());  // same type: shared topic
  try {
    Publisher<msg::Wrench> wrong(p, "teo/rightArm/state", Qos::sensor());
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("teo/rightArm/state"));
    EXPECT_THAT(e.what(), HasSubstr("cgda::msg::JointState"));
    EXPECT_THAT(e.what(), HasSubstr("cgda::msg::Wrench"));
  }
  try {
    Publisher<msg::Wrench> bad(p, "teo/jr3/wrench", Qos{false, false, 0});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("depth"));
  }
}

TEST(DdsExchange, DiscoveryReportsRemoteEndpointsWithTheirQos) {
  std::mutex mutex;
  std::vector<DiscoveredEndpoint> seen;
  ParticipantOptions options;
  options.domain_id = test_domain::kDiscovery;
  options.name = "observer";
  options.on_endpoint = [&](const DiscoveredEndpoint& e) {
    std::lock_guard lock(mutex);
    seen.push_back(e);
  };
  Participant observer(options);
  {
    auto robot = make(test_domain::kDiscovery, "robot");
    Publisher<msg::Wrench> wrench(robot, topics::wrench("teo", "jr3"), Qos::sensor());
    Subscriber<msg::JointCommand> commands(robot, topics::joint_command("teo", "rightArm"), Qos::command());
    const auto deadline = std::chrono::steady_clock::now() + kWait;
    auto count_alive = [&] {
      std::lock_guard lock(mutex);
      int n = 0;
      for (const auto& e : seen) n += e.alive ? 1 : 0;
      return n;
    };
    while (count_alive() < 2 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(20ms);
    std::lock_guard lock(mutex);
    ASSERT_GE(seen.size(), 2u);
    bool writer = false;
    bool reader = false;
    for (const auto& e : seen) {
      if (e.kind == DiscoveredEndpoint::Kind::writer && e.topic == "teo/jr3/wrench") {
        writer = true;
        EXPECT_EQ(e.type, "cgda::msg::Wrench");
        EXPECT_FALSE(e.reliable);
        EXPECT_FALSE(e.transient_local);
      }
      if (e.kind == DiscoveredEndpoint::Kind::reader && e.topic == "teo/rightArm/command") {
        reader = true;
        EXPECT_EQ(e.type, "cgda::msg::JointCommand");
        EXPECT_TRUE(e.reliable);
      }
    }
    EXPECT_TRUE(writer);
    EXPECT_TRUE(reader);
  }
  // The robot left: its endpoints are reported gone.
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  auto gone = [&] {
    std::lock_guard lock(mutex);
    int n = 0;
    for (const auto& e : seen) n += e.alive ? 0 : 1;
    return n;
  };
  while (gone() < 2 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(20ms);
  EXPECT_GE(gone(), 2);
}

TEST(DdsExchange, ArrivalTimeShowsAStreamGoneQuiet) {
  auto robot = make(test_domain::kStale, "robot");
  auto host = make(test_domain::kStale, "host");
  Subscriber<msg::Wrench> sub(host, "teo/jr3/wrench", Qos::sensor());
  {
    Publisher<msg::Wrench> pub(robot, "teo/jr3/wrench", Qos::sensor());
    ASSERT_TRUE(pub.wait_for_matched(1, kWait));
    msg::Wrench w;
    w.fz(-30);
    std::optional<Received<msg::Wrench>> got;
    const auto deadline = std::chrono::steady_clock::now() + kWait;
    while (!got && std::chrono::steady_clock::now() < deadline) {
      pub.write(w);
      got = sub.wait_for_newer(0, 100ms);
    }
    ASSERT_TRUE(got.has_value());
    EXPECT_DOUBLE_EQ(got->data.fz(), -30);
  }
  // The writer is gone; no new sample arrives and the latest one ages.
  const auto before = sub.received();
  std::this_thread::sleep_for(150ms);
  EXPECT_EQ(sub.received(), before);
  EXPECT_FALSE(sub.wait_for_newer(before, 50ms).has_value());
  ASSERT_TRUE(sub.latest().has_value());
  EXPECT_GE(sub.latest()->age(), 150ms);
}

}  // namespace
}  // namespace cgda::dds
