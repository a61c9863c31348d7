// cgda-world playing a ros2_control robot ([robot.ros2], docs/ros2.md), seen
// as ROS 2 sees it: peers written here from the standard message definitions
// (idl/ros2_*.idl) with Fast DDS, no ROS 2 installed. In the test's process:
// the wire names, registered types and QoS of every endpoint, a
// JointTrajectory followed point by point at finite speed, malformed
// trajectories refused, config errors. Then the real binaries in a private
// network namespace: cgda-host with the ros2 robot plugin paints the wall
// and irons over the ROS 2 link (configs/paint-ros2.toml, iron-ros2.toml),
// cgda-echo prints the ROS 2 topics, cgda-record records demonstrations from
// /joint_states and /wrench that cgda-generalize reads, and refuses
// malformed ROS 2 samples. The trajectory side holds as cgda-world's own
// command topics do: one controller, held when it goes away or its
// liveliness lapses (SIGKILL of the host mid-trajectory, measured).
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/world_server.h"
#include "cgda/error.h"
#include "cgda/kinematics.h"
#include "domain_ids.h"
#include "process_helpers.h"
#include "test_files.h"

namespace cgda::dds {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::AllOf;
using testing::HasSubstr;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::string kWorld = CGDA_WORLD;
const std::string kHost = CGDA_HOST;
const std::string kEcho = CGDA_ECHO;
const std::string kRecord = CGDA_RECORD;
const std::string kGeneralize = CGDA_GENERALIZE;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";
const std::string kTrajectoryTopic = "rt/joint_trajectory_controller/joint_trajectory";

// A scratch folder per test case (test_files.h).
fs::path scratch(const std::string& name) { return test::scratch_dir("ros2_world_test", name); }
using test::lines_of;
using test::read;
using test::write;

std::vector<double> numbers_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<double> out;
  for (double v; in >> v;) out.push_back(v);
  return out;
}

// A world config in `dir`: `extends` configs/WORLD-world-ros2.toml (copied
// beside it, with the model and world folders linked), plus `extra` TOML.
fs::path ros2_world(const fs::path& dir, const std::string& world, const std::string& extra) {
  for (const std::string& name : {world + "-world.toml", world + "-world-ros2.toml"})
    fs::copy_file(kConfigs / name, dir / name, fs::copy_options::overwrite_existing);
  for (const char* folder : {"teo", "worlds"})
    if (!fs::exists(dir / folder)) fs::create_directory_symlink(kConfigs / folder, dir / folder);
  const fs::path file = dir / "world.toml";
  write(file, "extends = \"" + world + "-world-ros2.toml\"\n" + extra);
  return file;
}

test::Run run_script(const fs::path& dir, int domain, const std::string& body, int timeout_s) {
  const bool isolated = test::why_no_network_namespace().empty();
  const fs::path script = dir / "run.sh";
  write(script, std::string(isolated ? "ip link set lo up\n" : "") + "export CGDA_DOMAIN=" + std::to_string(domain) +
                    "\ncd " + dir.string() + "\n" + body + "\n");
  std::cout << (isolated ? "[ in a private network namespace ]\n" : "[ on the host's loopback ]\n");
  return test::run(std::string(isolated ? "unshare -n " : "") + "sh " + script.string(), timeout_s);
}

WorldServerOptions in_process(int domain, std::ostream& log) {
  WorldServerOptions o;
  o.domain_id = domain;
  o.log = &log;
  return o;
}

ros2_msg::JointTrajectory trajectory(const std::vector<std::string>& joints,
                                     const std::vector<std::pair<std::vector<double>, double>>& points) {
  ros2_msg::JointTrajectory t;
  t.joint_names(joints);
  for (const auto& [positions, time_s] : points) {
    ros2_msg::JointTrajectoryPoint p;
    p.positions(positions);
    p.time_from_start(ros2::to_duration(time_s));
    t.points().push_back(p);
  }
  return t;
}

// The trajectory QoS cgda's ros2 robot plugin offers: ROS 2's default plus
// the liveliness lease cgda-world asks for by default.
Qos controller_qos() {
  Qos q = ros2::default_qos();
  q.liveliness_lease_s = kCommandLease_s;
  return q;
}

using test::spawn;

// Discovery's view of the world's endpoints.
struct Seen {
  std::mutex mutex;
  std::vector<DiscoveredEndpoint> endpoints;
  std::optional<DiscoveredEndpoint> find(const std::string& topic, DiscoveredEndpoint::Kind kind) {
    std::lock_guard lock(mutex);
    for (const auto& e : endpoints)
      if (e.topic == topic && e.kind == kind && e.alive) return e;
    return std::nullopt;
  }
};

template <class Done>
bool wait_until(Done done, std::chrono::duration<double> timeout) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  while (!done()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

// The world as a ROS 2 node sees it: rt/ topics with the standard types and
// QoS; /joint_states names every URDF joint; the camera frame is rgb8 with
// the right step; a two-point trajectory is followed in order, at finite
// speed, landing on each point; joints it does not name stay; the
// trajectory counts as one motor execution.
TEST(Ros2World, PlaysARos2ControlRobotInProcess) {
  const fs::path dir = scratch("follows");
  std::ostringstream log;
  WorldServer world(Config::load(ros2_world(dir, "paint", "")), in_process(test_domain::kRos2WorldFollows, log));
  EXPECT_THAT(world.describe(), AllOf(HasSubstr("ROS 2: /joint_states"), HasSubstr("/camera/image_raw"),
                                      HasSubstr("/joint_trajectory_controller/joint_trajectory")));

  Seen seen;
  ParticipantOptions options;
  options.domain_id = test_domain::kRos2WorldFollows;
  options.on_endpoint = [&seen](const DiscoveredEndpoint& e) {
    std::lock_guard lock(seen.mutex);
    seen.endpoints.push_back(e);
  };
  Participant node(options);
  std::mutex mutex;
  std::vector<std::vector<double>> positions;  // every joint state received, in order
  std::vector<std::string> names;
  Subscriber<ros2_msg::JointState> states(node, "rt/joint_states", ros2::sensor_data_qos(),
                                          [&](const Received<ros2_msg::JointState>& s) {
                                            std::lock_guard lock(mutex);
                                            names = s.data.name();
                                            positions.push_back(s.data.position());
                                          });
  Subscriber<ros2_msg::Image> images(node, "rt/camera/image_raw", ros2::sensor_data_qos());
  Publisher<ros2_msg::JointTrajectory> commands(node, kTrajectoryTopic, controller_qos());
  world.start();

  // Wire names, types and QoS as ROS 2 has them.
  using Kind = DiscoveredEndpoint::Kind;
  ASSERT_TRUE(wait_until([&] { return seen.find(kTrajectoryTopic, Kind::reader) && seen.find("rt/joint_states", Kind::writer) &&
                                      seen.find("rt/camera/image_raw", Kind::writer); },
                         10s));
  const auto js = *seen.find("rt/joint_states", Kind::writer);
  EXPECT_EQ(js.type, "sensor_msgs::msg::dds_::JointState_");
  EXPECT_FALSE(js.reliable);
  EXPECT_FALSE(js.transient_local);
  const auto image_writer = *seen.find("rt/camera/image_raw", Kind::writer);
  EXPECT_EQ(image_writer.type, "sensor_msgs::msg::dds_::Image_");
  EXPECT_FALSE(image_writer.reliable);
  const auto reader = *seen.find(kTrajectoryTopic, Kind::reader);
  EXPECT_EQ(reader.type, "trajectory_msgs::msg::dds_::JointTrajectory_");
  EXPECT_TRUE(reader.reliable);
  EXPECT_FALSE(reader.transient_local);
  EXPECT_FALSE(seen.find("rt/wrench", Kind::writer)) << "the paint world senses no wrench";

  // /joint_states: every joint of the URDF, by its URDF name.
  ASSERT_TRUE(states.wait_for_newer(0, 10s));
  const auto urdf = RobotModel::load(kConfigs / "teo" / "teo.urdf").joint_names();
  const auto first = states.latest()->data;
  EXPECT_EQ(first.name(), urdf);
  EXPECT_EQ(first.name(), world.joint_names());
  EXPECT_EQ(first.position().size(), urdf.size());
  EXPECT_EQ(first.velocity().size(), urdf.size());
  EXPECT_GT(first.header().stamp().sec(), 1600000000);  // wall clock

  const auto frame = images.wait_for_newer(0, 10s);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->data.encoding(), "rgb8");
  EXPECT_EQ(frame->data.header().frame_id(), "camera");
  EXPECT_EQ(frame->data.step(), frame->data.width() * 3);
  EXPECT_EQ(frame->data.data().size(), static_cast<std::size_t>(frame->data.step()) * frame->data.height());
  EXPECT_GT(frame->data.width(), 0u);

  // A two-point trajectory of two joints.
  const auto q0 = world.joint_positions();
  const auto at = [&](const std::string& j) {
    return static_cast<std::size_t>(std::find(urdf.begin(), urdf.end(), j) - urdf.begin());
  };
  const std::size_t shoulder = at("r_shoulder_pitch"), elbow = at("r_elbow_pitch"), waist = at("waist_yaw");
  const std::vector<double> p1{q0[shoulder] + 0.2, q0[elbow] + 0.1};
  const std::vector<double> p2{q0[shoulder] + 0.3, q0[elbow] + 0.3};
  ASSERT_TRUE(commands.wait_for_matched(1, 10s));
  ASSERT_TRUE(commands.write(trajectory({"r_shoulder_pitch", "r_elbow_pitch"}, {{p1, 0.2}, {p2, 0.5}})));
  ASSERT_TRUE(wait_until([&] {
    const auto q = world.joint_positions();
    return q[shoulder] == p2[0] && q[elbow] == p2[1];
  }, 20s)) << log.str();
  ASSERT_TRUE(wait_until([&] { return world.stats().motor_executions == 1; }, 10s)) << log.str();

  // The next path is the next move; the same path sent again mid-way, timed
  // anew (the ros2 plugin's resend when the arm stopped short, e.g. after a
  // hold), is the same move: counted once.
  const std::vector<double> p3{q0[shoulder], q0[elbow]};
  ASSERT_TRUE(commands.write(trajectory({"r_shoulder_pitch", "r_elbow_pitch"}, {{p3, 0.6}})));
  std::this_thread::sleep_for(150ms);
  ASSERT_TRUE(commands.write(trajectory({"r_shoulder_pitch", "r_elbow_pitch"}, {{p3, 0.45}})));
  ASSERT_TRUE(wait_until([&] {
    const auto q = world.joint_positions();
    return q[shoulder] == p3[0] && q[elbow] == p3[1];
  }, 20s)) << log.str();
  ASSERT_TRUE(wait_until([&] { return world.stats().motor_executions == 2; }, 10s)) << log.str();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(world.stats().motor_executions, 2) << log.str();
  // The same path once the arm has followed it to its end is the host's
  // next move (a retry that chose the same target), even while the world
  // still lets the last one rest: counted, never taken for a resend.
  const std::vector<double> p4{q0[shoulder] + 0.1, q0[elbow]};
  ASSERT_TRUE(commands.write(trajectory({"r_shoulder_pitch", "r_elbow_pitch"}, {{p4, 0.3}})));
  ASSERT_TRUE(wait_until([&] {
    const auto q = world.joint_positions();
    return q[shoulder] == p4[0] && q[elbow] == p4[1];
  }, 20s)) << log.str();
  ASSERT_TRUE(commands.write(trajectory({"r_shoulder_pitch", "r_elbow_pitch"}, {{p4, 0.3}})));
  ASSERT_TRUE(wait_until([&] { return world.stats().motor_executions == 4; }, 10s)) << log.str();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(world.stats().motor_executions, 4) << log.str();
  world.stop();
  EXPECT_EQ(world.joint_positions()[waist], q0[waist]);
  EXPECT_EQ(world.stats().commands_accepted, 5);

  // In order: through p1 (exactly, both joints at once), then p2; on the
  // way a state strictly between the start and p1 (finite speed).
  std::lock_guard lock(mutex);
  EXPECT_EQ(names, urdf);
  std::size_t at_p1 = positions.size(), between = positions.size(), at_p2 = positions.size();
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const double s = positions[k][shoulder], e = positions[k][elbow];
    if (between == positions.size() && s > q0[shoulder] && s < p1[0]) between = k;
    if (at_p1 == positions.size() && s == p1[0] && e == p1[1]) at_p1 = k;
    if (at_p2 == positions.size() && s == p2[0] && e == p2[1]) at_p2 = k;
  }
  EXPECT_LT(between, at_p1);
  EXPECT_LT(at_p1, at_p2) << "the arm did not stop at the first point";
  EXPECT_LT(at_p2, positions.size());
}

// Malformed trajectories from the ROS 2 side are refused, each with a clear
// warning, and the arm does not move; no NaN reaches the simulator. The
// sender has ROS 2's default QoS (no liveliness lease), which the world
// takes with trajectory_lease_s = 0.
TEST(Ros2World, RefusesMalformedTrajectoriesInProcess) {
  const fs::path dir = scratch("refuses");
  std::ostringstream log;
  WorldServer world(Config::load(ros2_world(dir, "paint", "[robot.ros2]\ntrajectory_lease_s = 0\n")),
                    in_process(test_domain::kRos2WorldRefuses, log));
  EXPECT_THAT(world.describe(), HasSubstr("no liveliness lease: ROS 2's default"));
  ParticipantOptions options;
  options.domain_id = test_domain::kRos2WorldRefuses;
  Participant node(options);
  Publisher<ros2_msg::JointTrajectory> commands(node, kTrajectoryTopic, ros2::default_qos());
  world.start();
  ASSERT_TRUE(commands.wait_for_matched(1, 10s));
  const auto q0 = world.joint_positions();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  commands.write(trajectory({"elbow"}, {{{0.1}, 1.0}}));
  commands.write(trajectory({"r_elbow_pitch", "r_shoulder_pitch"}, {{{0.1}, 1.0}}));
  commands.write(trajectory({"r_elbow_pitch"}, {{{nan}, 1.0}}));
  commands.write(trajectory({"r_elbow_pitch"}, {{{0.1}, 1.0}, {{0.2}, 0.5}}));
  commands.write(trajectory({"r_elbow_pitch", "r_elbow_pitch"}, {{{0.1, 0.1}, 1.0}}));
  ASSERT_TRUE(wait_until([&] { return world.stats().commands_refused == 5; }, 10s)) << log.str();
  std::this_thread::sleep_for(100ms);
  world.stop();
  EXPECT_EQ(world.joint_positions(), q0);
  EXPECT_EQ(world.stats().commands_accepted, 0);
  EXPECT_EQ(world.stats().motor_executions, 0);
  EXPECT_THAT(log.str(), AllOf(HasSubstr("refused: joint 'elbow' is not a joint of this robot"),
                               HasSubstr("point 0 has 1 positions for 2 joint_names"),
                               HasSubstr("point 0: the position of joint 'r_elbow_pitch' is not finite"),
                               HasSubstr("point 1: time_from_start 0.5 s is before the previous point's 1 s"),
                               HasSubstr("joint 'r_elbow_pitch' is named twice")))
      << log.str();
}

TEST(Ros2World, ConfigErrorsNameTheFileAndTheKeyInProcess) {
  const fs::path dir = scratch("config_errors");
  std::ostringstream log;
  const auto error_of = [&](const std::string& extra) {
    try {
      WorldServer world(Config::load(ros2_world(dir, "paint", extra)),
                        in_process(test_domain::kRos2WorldConfigErrors, log));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of("[robot.ros2]\njoint_states_topic = \"/joint states\"\n"),
              AllOf(HasSubstr(".toml:"), HasSubstr("robot.ros2.joint_states_topic"), HasSubstr("/joint states")));
  EXPECT_THAT(error_of("[robot.ros2]\ntrajectory_topic = \"\"\n"),
              AllOf(HasSubstr("robot.ros2.trajectory_topic"), HasSubstr("empty")));
  EXPECT_THAT(error_of("[robot.ros2]\ntrajectory = \"/x\"\n"), HasSubstr("robot.ros2.trajectory"));
}

// One controller, as on cgda-world's own command topics: the first writer's
// trajectories are followed; a second writer's are dropped, with a warning
// naming both; a writer with ROS 2's default QoS (no liveliness lease)
// cannot match the default world, which says so. When the controller goes
// away mid-trajectory the arm is held short of the trajectory's end and the
// rest of it is not resumed; the next controller moves it again.
TEST(Ros2World, FollowsOneControllerAndHoldsWhenItGoesAway) {
  const int domain = test_domain::kRos2WorldOneController;
  const fs::path dir = scratch("one_controller");
  std::ostringstream log;
  WorldServer world(Config::load(ros2_world(dir, "paint", "")), in_process(domain, log));
  EXPECT_THAT(world.describe(), HasSubstr("from one controller (liveliness lease 0.15 s)"));
  const auto names = world.joint_names();
  const auto at = [&](const std::string& j) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), j) - names.begin());
  };
  const std::size_t shoulder = at("r_shoulder_pitch"), elbow = at("r_elbow_pitch");
  const auto node = [domain](const std::string& name) {
    ParticipantOptions o;
    o.domain_id = domain;
    o.name = name;
    return std::make_unique<Participant>(o);
  };
  auto a_node = node("controller_a");
  auto b_node = node("controller_b");
  auto ros2_default = node("ros2_default");
  auto a = std::make_unique<Publisher<ros2_msg::JointTrajectory>>(*a_node, kTrajectoryTopic, controller_qos());
  world.start();
  const auto q0 = world.joint_positions();
  ASSERT_TRUE(a->wait_for_matched(1, 10s));
  // Slow: 0.5 rad in 5 s, so that it is cut off well before its end.
  const double far = q0[shoulder] + 0.5;
  ASSERT_TRUE(a->write(trajectory({"r_shoulder_pitch"}, {{{far}, 5.0}})));
  ASSERT_TRUE(wait_until([&] { return world.joint_positions()[shoulder] > q0[shoulder] + 0.02; }, 10s)) << log.str();

  // A second controller: matched, and what it sends is not obeyed.
  Publisher<ros2_msg::JointTrajectory> b(*b_node, kTrajectoryTopic, controller_qos());
  ASSERT_TRUE(b.wait_for_matched(1, 10s));
  ASSERT_TRUE(b.write(trajectory({"r_elbow_pitch"}, {{{q0[elbow] + 0.3}, 0.3}})));
  // ROS 2's default QoS offers no lease: it cannot match this world.
  Publisher<ros2_msg::JointTrajectory> plain(*ros2_default, kTrajectoryTopic, ros2::default_qos());
  std::this_thread::sleep_for(600ms);
  EXPECT_EQ(plain.matched(), 0);
  EXPECT_EQ(world.joint_positions()[elbow], q0[elbow]) << "a second controller moved the arm";
  EXPECT_EQ(world.stats().holds, 0);

  // The controller goes away: held where it could stop, short of `far`.
  a.reset();
  ASSERT_TRUE(wait_until([&] { return world.stats().holding; }, 5s)) << log.str();
  double last = world.joint_positions()[shoulder];
  for (auto still = Clock::now();; std::this_thread::sleep_for(2ms)) {
    const double now = world.joint_positions()[shoulder];
    if (now != last) {
      last = now;
      still = Clock::now();
    } else if (Clock::now() - still > 300ms) {
      break;
    }
  }
  std::this_thread::sleep_for(300ms);
  const double held = world.joint_positions()[shoulder];
  EXPECT_EQ(held, last) << "the rest of the trajectory was resumed";
  EXPECT_LT(held, far - 0.1);
  EXPECT_GT(held, q0[shoulder]);

  // The next controller (the first to send now) moves the arm again.
  ASSERT_TRUE(b.write(trajectory({"r_elbow_pitch"}, {{{q0[elbow] + 0.3}, 0.3}})));
  ASSERT_TRUE(wait_until([&] { return world.joint_positions()[elbow] == q0[elbow] + 0.3; }, 10s)) << log.str();
  world.stop();
  EXPECT_FALSE(world.stats().holding);
  EXPECT_EQ(world.stats().holds, 1);
  EXPECT_EQ(world.joint_positions()[shoulder], held);
  EXPECT_THAT(log.str(),
              AllOf(HasSubstr("a second writer"), HasSubstr("(participant 'controller_b')"),
                    HasSubstr("(participant 'controller_a')"), HasSubstr("its trajectories are refused"),
                    HasSubstr("offers a liveliness that this reader cannot take"), HasSubstr("went away"),
                    HasSubstr("holding at"), HasSubstr("moving again")))
      << log.str();
}

// SIGKILL of cgda-host (ros2 robot plugin) in the middle of a trajectory:
// without a hold the world would follow the trajectory it has to its end.
// Its liveliness lease lapses and the arm is held; the times from the kill
// to holding and to motion stopped are printed.
TEST(CgdaWorldRos2, HoldsWhenTheHostIsKilledMidTrajectory) {
  const int domain = test_domain::kRos2WorldHostKilled;
  const fs::path dir = scratch("host_killed");
  std::ostringstream log;
  Config config = Config::load(ros2_world(dir, "paint", ""));
  config.set("robot.progress_period_s", "0");
  WorldServer world(std::move(config), in_process(domain, log));
  world.start();
  // Slow moves (0.2 rad/s), so that the kill comes mid-trajectory.
  const pid_t host = spawn({kHost, "--config", (kConfigs / "paint-ros2.toml").string(), "--no-dds", "--quiet",
                            "--domain", std::to_string(domain), "--set", "robot.max_velocity=0.2"});
  ASSERT_GT(host, 0);
  ASSERT_TRUE(wait_until([&] { return world.stats().commands_accepted >= 1; }, 60s)) << log.str();
  bool moving = false;
  for (auto deadline = Clock::now() + 10s; !moving && Clock::now() < deadline;) {
    const auto q = world.joint_positions();
    std::this_thread::sleep_for(20ms);
    moving = world.joint_positions() != q;
  }
  ASSERT_TRUE(moving) << log.str();
  const auto ticks = world.stats().ticks;
  const auto killed = Clock::now();
  ASSERT_EQ(kill(host, SIGKILL), 0);
  int status = 0;
  waitpid(host, &status, 0);
  const auto [hold_s, hold_ticks, stopped_s] = test::hold_times(world, killed, ticks);
  std::cout << "ROS 2 mode, cgda-host SIGKILL to holding: " << hold_s * 1e3 << " ms (" << hold_ticks
            << " world ticks); to motion stopped: " << stopped_s * 1e3 << " ms\n";
  world.stop();
  const std::string text = log.str();
  // Held within 1 s of the world's running (200 ticks at paint-world.toml's
  // 200 Hz), the lease being 0.15 s: counted in ticks, so that a world
  // thread the machine did not run (its "a tick took" warning) is not a
  // late hold.
  ASSERT_GE(hold_ticks, 0) << text;
  EXPECT_LT(hold_ticks, 200) << text;
  ASSERT_GE(stopped_s, 0) << text;
  EXPECT_EQ(world.stats().holds, 1);
  EXPECT_THAT(text, AllOf(HasSubstr("lost its liveliness (lease 0.15 s)"), HasSubstr("held: the arm stopped"))) << text;
}

// configs/paint-world-ros2.toml + configs/paint-ros2.toml, the two-terminal
// run of docs/ros2.md: OET paints the wall over the ROS 2 link to all goals
// reached; cgda-echo sees the ROS 2 topics as a ROS 2 tool would, and the
// run summary as a std_msgs/String JSON line on /cgda/summary.
TEST(CgdaWorldRos2, PaintOverTheRos2LinkReachesEveryGoal) {
  const fs::path dir = scratch("paint");
  const std::string script =
      kWorld + " --config " + (kConfigs / "paint-world-ros2.toml").string() +
      " --set robot.max_velocity=4 --set robot.progress_period_s=0 > world.log 2>&1 & w=$!\n" +
      kEcho + " /cgda/summary --count 1 --duration 80 > summary.jsonl 2> echo.log & s=$!\n" +
      kEcho + " /joint_states --count 1 --duration 20 > joint_states.jsonl 2>> echo.log\n" +
      kEcho + " --list --duration 2 > list.txt 2>> echo.log\n" +
      kHost + " --config " + (kConfigs / "paint-ros2.toml").string() +
      " --set robot.max_velocity=2 --report ros2.json > host.log 2>&1; h=$?\n"
      "wait $s\nkill -TERM $w; wait $w; echo \"world exit $?\"\necho \"host exit $h\"\n";
  const auto result = run_script(dir, test_domain::kRos2PaintRun, script, 90);
  const std::string host_log = read(dir / "host.log"), world_log = read(dir / "world.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << world_log;
  EXPECT_THAT(result.output, HasSubstr("world exit 0")) << world_log;
  const json report = json::parse(read(dir / "ros2.json"));
  double painted = 0;
  for (const auto& f : report.at("final_features"))
    if (f.at("name") == "painted_percent") painted = f.at("value").get<double>();
  std::cout << "painted over ROS 2 " << painted << " %, " << report.at("steps").size() << " motor executions, "
            << report.at("goals_reached") << " goals reached\n";
  // The host's verdict (paint.toml's 5 %): at least 10 of 13, as embedded.
  EXPECT_GE(report.at("goals_reached").get<int>(), 10) << host_log;
  EXPECT_GE(painted, 80.0) << host_log;
  EXPECT_THAT(world_log, HasSubstr(std::to_string(report.at("steps").size()) + " motor executions")) << world_log;

  const auto summary = lines_of(read(dir / "summary.jsonl"));
  ASSERT_EQ(summary.size(), 1u) << read(dir / "echo.log");
  const json line = json::parse(json::parse(summary[0]).at("data").get<std::string>());
  EXPECT_EQ(line.at("goals_reached"), report.at("goals_reached"));
  EXPECT_EQ(line.at("evaluations"), report.at("evaluations"));

  const auto js = lines_of(read(dir / "joint_states.jsonl"));
  ASSERT_EQ(js.size(), 1u) << read(dir / "echo.log");
  const json state = json::parse(js[0]);
  EXPECT_EQ(state.at("name").size(), 8u);
  EXPECT_EQ(state.at("name")[0], "waist_yaw");
  EXPECT_GT(state.at("header").at("stamp").at("sec").get<long>(), 1600000000);

  const std::string list = read(dir / "list.txt");
  EXPECT_THAT(list, AllOf(HasSubstr("rt/joint_states\tsensor_msgs::msg::dds_::JointState_"),
                          HasSubstr("ROS 2: /joint_states sensor_msgs/msg/JointState"),
                          HasSubstr("ROS 2: /camera/image_raw sensor_msgs/msg/Image")))
      << list;
}

// Iron over the ROS 2 link: the wrench as geometry_msgs/WrenchStamped.
TEST(CgdaWorldRos2, IronOverTheRos2LinkPressesAndReachesTheFinalGoal) {
  const fs::path dir = scratch("iron");
  const std::string script =
      kWorld + " --config " + (kConfigs / "iron-world-ros2.toml").string() +
      " --set robot.max_velocity=4 --set robot.progress_period_s=0 > world.log 2>&1 & w=$!\n" + kHost +
      " --config " + (kConfigs / "iron-ros2.toml").string() +
      " --set robot.max_velocity=2 --no-dds --report ros2.json > host.log 2>&1; h=$?\n"
      "kill -TERM $w; wait $w\necho \"host exit $h\"\n";
  const auto result = run_script(dir, test_domain::kRos2IronRun, script, 80);
  const std::string host_log = read(dir / "host.log"), world_log = read(dir / "world.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << world_log;
  const json report = json::parse(read(dir / "ros2.json"));
  double fz_min = 1e9;
  for (const auto& s : report.at("steps")) fz_min = std::min(fz_min, s.at("features")[3].get<double>());
  std::cout << "iron over ROS 2: " << report.at("steps").size() << " motor executions, lowest Fz " << fz_min
            << " N\n";
  // The host's verdict (iron.toml's 3 cm, 10 N): the final goal is reached;
  // the press's release (goal 7) is not, as in the embedded run.
  EXPECT_TRUE(report.at("goals").back().at("reached").get<bool>()) << host_log;
  EXPECT_GE(report.at("goals_reached").get<int>(), 5) << host_log;
  EXPECT_LE(fz_min, -15.0) << host_log;
}

// Demonstrations from ROS 2 topics: raw joints of /joint_states, the end
// effector through the URDF (--ee-link, and a ros2 run config's
// ee_position), the wrench of /wrench; cgda-generalize reads them.
TEST(CgdaRecordRos2, RecordsJointStatesEndEffectorAndWrenchIntoDemonstrations) {
  const fs::path dir = scratch("record");
  const fs::path world = ros2_world(dir, "iron",
                                    "\n[[interventions]]\nat_time_s = 2.0\nwhat = \"push_joint\"\n"
                                    "joint = \"r_elbow_pitch\"\ndelta_deg = 40.0\n");
  const std::string urdf = (kConfigs / "teo" / "teo.urdf").string();
  const std::string script =
      kWorld + " --config " + world.string() + " --set robot.progress_period_s=0 --duration 14 > world.log 2>&1 & w=$!\n" +
      kRecord + " --features " + (kConfigs / "iron-ros2.toml").string() +
      " --rate 10 --duration 4 --out demo.csv 2> record.log || exit 12\n" +
      kRecord + " --topic /joint_states --count 5 --out joints.csv 2>> record.log || exit 13\n" +
      kRecord + " --topic /joint_states --urdf " + urdf +
      " --ee-link r_wrist_pitch_link --count 3 --out ee.csv 2>> record.log || exit 14\n" + kRecord +
      " --topic /joint_states --urdf " + urdf +
      " --ee-link r_wrist_pitch_link --ee-xyz 0,0,-0.1 --count 1 --out tip.csv 2>> record.log || exit 17\n" +
      kRecord + " --topic /wrench --count 5 --out wrench.csv 2>> record.log || exit 15\n" +
      kRecord + " --topic /camera/image_raw --count 1 2>> bad.log; echo \"no camera exit $?\"\n" +
      "kill -TERM $w; wait $w\n" + kGeneralize +
      " --tmin 1 --names ee_x,ee_y,ee_z,fz --out model.txt \"demo.csv:2,3,4,5\" 2> generalize.log || exit 16\n"
      "echo done\n";
  const auto result = run_script(dir, test_domain::kRos2Record, script, 60);
  const std::string record_log = read(dir / "record.log");
  ASSERT_THAT(result.output, HasSubstr("done")) << result.output << read(dir / "world.log") << record_log
                                                << read(dir / "generalize.log");
  EXPECT_THAT(record_log, AllOf(HasSubstr("columns: id time ee_x ee_y ee_z fz"),
                                HasSubstr("columns: id time waist_yaw waist_pitch r_shoulder_pitch"),
                                HasSubstr("columns: id time ee_x ee_y ee_z\n"),
                                HasSubstr("columns: id time fx fy fz tx ty tz")));
  // The iron world has no camera: no writer of /camera/image_raw, a clear error.
  EXPECT_THAT(result.output, HasSubstr("no camera exit 1"));
  EXPECT_THAT(read(dir / "bad.log"), HasSubstr("no writer of '/camera/image_raw' (DDS topic rt/camera/image_raw)"));

  const auto demo = lines_of(read(dir / "demo.csv"));
  ASSERT_GE(demo.size(), 30u);
  for (const auto& line : demo) {
    const auto f = numbers_of(line);
    ASSERT_EQ(f.size(), 6u) << line;
    EXPECT_LT(f[1], 10.0) << "times from the first sample: " << line;
  }
  EXPECT_EQ(numbers_of(demo.front())[1], 0.0);
  std::vector<std::vector<double>> goals;
  for (const auto& line : lines_of(read(dir / "model.txt")))
    if (line[0] != '#') goals.push_back(numbers_of(line));
  ASSERT_EQ(goals.size(), 4u) << read(dir / "model.txt");
  const double moved = std::hypot(goals.back()[0] - goals.front()[0], goals.back()[1] - goals.front()[1],
                                  goals.back()[2] - goals.front()[2]);
  EXPECT_GT(moved, 0.05) << "the push moved the end effector: " << read(dir / "model.txt");

  const auto joints = lines_of(read(dir / "joints.csv"));
  ASSERT_EQ(joints.size(), 5u);
  EXPECT_EQ(numbers_of(joints[0]).size(), 10u);  // id, time, 8 joints
  const auto ee = lines_of(read(dir / "ee.csv"));
  ASSERT_EQ(ee.size(), 3u);
  const auto x = numbers_of(ee[0]);
  ASSERT_EQ(x.size(), 5u);
  EXPECT_GT(std::hypot(x[2], x[3], x[4]), 0.1);  // the wrist, away from the root
  // 10 cm along the wrist's -z, the arm at rest since the push: the same
  // link, the point 0.1 m from its origin.
  const auto tip = numbers_of(lines_of(read(dir / "tip.csv")).at(0));
  const auto last = numbers_of(ee.back());
  EXPECT_NEAR(std::hypot(tip[2] - last[2], tip[3] - last[3], tip[4] - last[4]), 0.1, 1e-6);
  const auto wrench = lines_of(read(dir / "wrench.csv"));
  ASSERT_EQ(wrench.size(), 5u);
  EXPECT_EQ(numbers_of(wrench[0]).size(), 8u);
}

// Bad input from the ROS 2 side: a JointState whose name and position counts
// differ, or with a NaN position, is left out with a warning naming the
// topic; the good samples are recorded, no NaN reaches the file.
TEST(CgdaRecordRos2, LeavesOutMalformedJointStates) {
  const fs::path dir = scratch("record_bad");
  ParticipantOptions options;
  options.domain_id = test_domain::kRos2RecordBadInput;
  Participant robot(options);
  Publisher<ros2_msg::JointState> states(robot, "rt/joint_states", ros2::sensor_data_qos());
  std::atomic<bool> done{false};
  std::thread publisher([&] {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; !done; ++k) {
      ros2_msg::JointState s;
      s.header().stamp(ros2::now_time());
      s.name({"a", "b"});
      if (k % 3 == 0) s.position({0.1 * k, 0.2});
      if (k % 3 == 1) s.position({0.1});
      if (k % 3 == 2) s.position({nan, 0.2});
      states.write(s);
      std::this_thread::sleep_for(20ms);
    }
  });
  const auto result = test::run("cd " + dir.string() + " && " + kRecord + " --topic /joint_states --count 4 --domain " +
                                    std::to_string(test_domain::kRos2RecordBadInput) + " --out joints.csv",
                                20);
  done = true;
  publisher.join();
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, AllOf(HasSubstr("'/joint_states': left out a JointState with 2 names but 1 positions"),
                                   HasSubstr("left out a JointState whose position of joint 'a' is not finite"),
                                   HasSubstr("columns: id time a b")));
  const auto lines = lines_of(read(dir / "joints.csv"));
  ASSERT_EQ(lines.size(), 4u);
  for (const auto& line : lines) {
    EXPECT_THAT(line, testing::Not(HasSubstr("nan"))) << line;
    EXPECT_EQ(numbers_of(line).size(), 4u) << line;
  }
}

// A demonstration starts when the arm starts to move: samples that stay
// within --from-motion of the first one are not written, the times count
// from the first line written, and --header names the columns so that
// cgda-generalize can take them by name; --ee-xyz records a point on the
// link rather than its origin.
TEST(CgdaRecordRos2, StartsAtTheFirstMotionWithTimesFromZeroAndAHeader) {
  const fs::path dir = scratch("record_motion");
  ParticipantOptions options;
  options.domain_id = test_domain::kRos2RecordFromMotion;
  Participant robot(options);
  Publisher<ros2_msg::JointState> states(robot, "rt/joint_states", ros2::sensor_data_qos());
  std::atomic<bool> done{false};
  std::atomic<int> published{0};
  std::thread publisher([&] {
    // Still at 0.2 rad for 40 samples (0.8 s), then 0.01 rad more each sample.
    for (int k = 0; !done; ++k) {
      ros2_msg::JointState s;
      s.header().stamp(ros2::now_time());
      s.name({"a", "b"});
      s.position({k < 40 ? 0.2 : 0.2 + 0.01 * (k - 39), -0.5});
      states.write(s);
      ++published;
      std::this_thread::sleep_for(20ms);
    }
  });
  const auto result = test::run("cd " + dir.string() + " && " + kRecord +
                                    " --topic /joint_states --from-motion 0.025 --header --count 5 --domain " +
                                    std::to_string(test_domain::kRos2RecordFromMotion) + " --out joints.csv",
                                20);
  done = true;
  publisher.join();
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto lines = lines_of(read(dir / "joints.csv"));
  ASSERT_EQ(lines.size(), 6u) << read(dir / "joints.csv");
  EXPECT_EQ(lines[0], "id time a b");
  double previous = -1;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto f = numbers_of(lines[k]);
    ASSERT_EQ(f.size(), 4u) << lines[k];
    EXPECT_EQ(f[0], static_cast<double>(k));
    EXPECT_GT(f[1], previous) << lines[k];
    EXPECT_LT(f[1], 1.0) << "times from the first line, not the epoch: " << lines[k];
    // 0.2 + 0.01 j: the first beyond 0.025 of 0.2 is 0.23 (j = 3).
    EXPECT_NEAR(f[2], 0.2 + 0.01 * static_cast<double>(k + 2), 1e-9) << lines[k];
    previous = f[1];
  }
  EXPECT_EQ(numbers_of(lines[1])[1], 0.0);
  // The generalizer takes the columns by name from the header.
  const auto model = test::run("cd " + dir.string() + " && " + kGeneralize +
                                   " --tmin 0.5 --names a --out model.txt 'joints.csv:a' 2>&1",
                               20);
  ASSERT_EQ(model.exit_code, 0) << model.output;
  // Its goals begin where the motion did, past the still 0.2 rad.
  for (const auto& line : lines_of(read(dir / "model.txt")))
    if (line[0] != '#') {
      EXPECT_GT(numbers_of(line).at(0), 0.225) << line;
    }
}

}  // namespace
}  // namespace cgda::dds
