// The robot side that holds (cgda::dds::WorldServer in this process, as
// cgda-world runs it; docs/dds.md "The robot-side contract"): commands come
// from one controller with ids that strictly increase; the world holds on
// the e-stop and when its controller is killed (SIGKILL: its liveliness
// lease runs out), and the time from the kill to motion stopped is measured
// and printed. A controller that merely computes (writes nothing) stays
// alive. Each case on a DDS domain of its own (domain_ids.h).
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/dds/world_server.h"
#include "domain_ids.h"
#include "process_helpers.h"

namespace cgda::dds {
namespace {

namespace fs = std::filesystem;
using testing::AllOf;
using testing::HasSubstr;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";
const std::vector<std::string> kArm = {"r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw",
                                       "r_elbow_pitch",    "r_wrist_yaw",     "r_wrist_pitch"};

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The paint world of configs/paint-world.toml, with `keys` set, on `domain`.
struct World {
  World(int domain, const std::vector<std::pair<std::string, std::string>>& keys) {
    Config config = Config::load(kConfigs / "paint-world.toml");
    for (const auto& [key, value] : keys) config.set(key, value);
    WorldServerOptions o;
    o.domain_id = domain;
    o.log = &log;
    server = std::make_unique<WorldServer>(std::move(config), o);
    elbow = static_cast<std::size_t>(std::find(server->joint_names().begin(), server->joint_names().end(),
                                               "r_elbow_pitch") -
                                     server->joint_names().begin());
  }
  double elbow_position() const { return server->joint_positions()[elbow]; }
  // Waits until the stats say so (at most `timeout`).
  template <class Pred>
  bool wait(Pred pred, std::chrono::duration<double> timeout = 10s) const {
    for (auto deadline = Clock::now() + timeout; Clock::now() < deadline; std::this_thread::sleep_for(2ms))
      if (pred(server->stats())) return true;
    return pred(server->stats());
  }
  // Polls the elbow every millisecond until it has not changed for `quiet`
  // (at most `timeout`): the time of its last change since `from` [s], or
  // -1 if it never stood still.
  double stopped_after(Clock::time_point from, std::chrono::duration<double> quiet = 0.3s,
                       std::chrono::duration<double> timeout = 5s) const {
    double last = elbow_position();
    auto changed = Clock::now();
    for (auto deadline = from + timeout; Clock::now() < deadline; std::this_thread::sleep_for(1ms)) {
      const double now = elbow_position();
      if (now != last) {
        last = now;
        changed = Clock::now();
      } else if (Clock::now() - changed >= quiet) {
        return std::chrono::duration<double>(changed - from).count();
      }
    }
    return -1;
  }

  std::ostringstream log;  // written by the world's thread; read after stop()
  std::unique_ptr<WorldServer> server;
  std::size_t elbow = 0;
};

Participant participant(int domain, const std::string& name) {
  ParticipantOptions o;
  o.domain_id = domain;
  o.name = name;
  return Participant(o);
}

msg::JointCommand elbow_command(unsigned long long id, double position, double max_velocity) {
  msg::JointCommand c;
  c.stamp(now_stamp());
  c.part("rightArm");
  c.id(id);
  c.names({"r_elbow_pitch"});
  c.positions({position});
  c.max_velocity(max_velocity);
  return c;
}

using test::spawn;

// Commands from one controller: a second writer's commands are refused
// (logged naming both), and ids strictly increase: 0, a repeat and a step
// back are refused, logged, not obeyed (the state's command_id, the
// sender's only answer, stays at the last accepted id).
TEST(WorldHolds, CommandsFromOneControllerWithIncreasingIds) {
  const int domain = test_domain::kWorldOneController;
  World world(domain, {{"robot.progress_period_s", "0"}});
  const double start = world.elbow_position();
  const Participant a = participant(domain, "controller_a"), b = participant(domain, "controller_b");
  Subscriber<msg::JointState> states(a, "teo/rightArm/state", Qos::sensor());
  Publisher<msg::JointCommand> first(a, "teo/rightArm/command", Qos::command());
  world.server->start();
  ASSERT_TRUE(first.wait_for_matched(1, 10s));
  ASSERT_TRUE(first.write(elbow_command(5, start + 0.05, 1.0)));
  ASSERT_TRUE(world.wait([](const WorldStats& s) { return s.commands_accepted == 1; }));

  Publisher<msg::JointCommand> second(b, "teo/rightArm/command", Qos::command());
  ASSERT_TRUE(second.wait_for_matched(1, 10s));
  std::int64_t refused = 0;
  auto refuse = [&](Publisher<msg::JointCommand>& from, msg::JointCommand c) {
    ASSERT_TRUE(from.write(c));
    ++refused;
    ASSERT_TRUE(world.wait([&](const WorldStats& s) { return s.commands_refused == refused; }))
        << "command " << c.id() << "\n" << world.log.str();
    const auto ticks = world.server->stats().ticks;  // logged by the next tick
    world.wait([&](const WorldStats& s) { return s.ticks >= ticks + 2; });
  };
  refuse(second, elbow_command(9, start - 0.3, 1.0));
  refuse(first, elbow_command(5, start - 0.3, 1.0));
  refuse(first, elbow_command(3, start - 0.3, 1.0));
  refuse(first, elbow_command(0, start - 0.3, 1.0));
  ASSERT_TRUE(first.write(elbow_command(6, start + 0.1, 1.0)));
  ASSERT_TRUE(world.wait([](const WorldStats& s) { return s.commands_accepted == 2; }));
  bool there = false;
  for (auto deadline = Clock::now() + 5s; !there && Clock::now() < deadline; std::this_thread::sleep_for(5ms)) {
    const auto s = states.latest();
    there = s && s->data.command_id() == 6 && s->data.positions()[3] == start + 0.1;
  }
  world.server->stop();
  const std::string log = world.log.str();
  EXPECT_TRUE(there) << log;  // never start - 0.3: no refused command was obeyed
  EXPECT_EQ(world.server->stats().commands_refused, 4);
  EXPECT_THAT(log, AllOf(HasSubstr("DDS topic 'teo/rightArm/command': a second writer"),
                         HasSubstr("(participant 'controller_b')"), HasSubstr("(participant 'controller_a')"),
                         HasSubstr("its commands are refused")))
      << log;
  EXPECT_THAT(log, HasSubstr("command 5 on 'teo/rightArm/command' refused: id 5 repeats the last accepted id"));
  EXPECT_THAT(log, HasSubstr("command 3 on 'teo/rightArm/command' refused: id 3 goes back (the last accepted id is 5)"));
  EXPECT_THAT(log, HasSubstr("command 0 on 'teo/rightArm/command' refused: id 0 is not a command id"));
}

// The e-stop, from any writer: the arm stops and holds; commands are
// refused while it is engaged; after the release the arm still holds until
// a new command.
TEST(WorldHolds, OnTheEstopUntilReleasedAndCommandedAgain) {
  const int domain = test_domain::kWorldEstop;
  World world(domain, {{"robot.progress_period_s", "0"}});
  const double start = world.elbow_position();
  const Participant host = participant(domain, "controller"), op = participant(domain, "operator");
  Publisher<msg::JointCommand> commands(host, "teo/rightArm/command", Qos::command());
  Publisher<msg::EmergencyStop> estop(op, topics::estop("teo"), Qos::estop());
  world.server->start();
  ASSERT_TRUE(commands.wait_for_matched(1, 10s));
  ASSERT_TRUE(estop.wait_for_matched(1, 10s));
  ASSERT_TRUE(commands.write(elbow_command(1, start + 0.6, 0.3)));  // 2 s of motion
  for (auto deadline = Clock::now() + 5s; std::abs(world.elbow_position() - start) < 0.05 && Clock::now() < deadline;)
    std::this_thread::sleep_for(2ms);
  ASSERT_GE(std::abs(world.elbow_position() - start), 0.05) << world.log.str();

  msg::EmergencyStop stop;
  stop.stamp(now_stamp());
  stop.engaged(true);
  stop.source("test operator");
  const auto sent = Clock::now();
  ASSERT_TRUE(estop.write(stop));
  const double stopped_s = world.stopped_after(sent);
  std::cout << "e-stop to motion stopped: " << stopped_s * 1e3 << " ms\n";
  ASSERT_GE(stopped_s, 0) << world.log.str();
  EXPECT_LT(stopped_s, 1.0);
  const double held = world.elbow_position();
  EXPECT_LT(held, start + 0.5);  // stopped on the way
  EXPECT_TRUE(world.server->stats().holding);

  ASSERT_TRUE(commands.write(elbow_command(2, start + 0.6, 0.3)));
  ASSERT_TRUE(world.wait([](const WorldStats& s) { return s.commands_refused == 1; }));
  stop.engaged(false);
  ASSERT_TRUE(estop.write(stop));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(world.elbow_position(), held);  // released, but still holding: no new command yet
  ASSERT_TRUE(commands.write(elbow_command(3, held - 0.05, 0.3)));
  for (auto deadline = Clock::now() + 5s; world.elbow_position() != held - 0.05 && Clock::now() < deadline;)
    std::this_thread::sleep_for(5ms);
  world.server->stop();
  const std::string log = world.log.str();
  EXPECT_EQ(world.elbow_position(), held - 0.05) << log;
  EXPECT_THAT(log, AllOf(HasSubstr("holding at"), HasSubstr("e-stop 'test operator' from"),
                         HasSubstr("(participant 'operator')"), HasSubstr("held: the arm stopped")))
      << log;
  EXPECT_THAT(log, HasSubstr("command 2 on 'teo/rightArm/command' refused: the e-stop is engaged"));
  EXPECT_THAT(log, HasSubstr("e-stop released by 'test operator'"));
  EXPECT_THAT(log, HasSubstr("command 3 on 'teo/rightArm/command': moving again"));
}

// A controller that sends one command and then only computes (writes
// nothing) stays alive: the arm goes on for longer than the lease. Killed
// (SIGKILL), its liveliness runs out and the world holds; the time from the
// kill to motion stopped is printed. A new controller is then obeyed.
TEST(WorldHolds, WhenItsControllerIsKilledAndNotWhileItIsIdle) {
  const int domain = test_domain::kWorldLivelinessHold;
  World world(domain, {{"robot.progress_period_s", "0"}});
  const double start = world.elbow_position();
  world.server->start();
  const double target = start + 0.6;
  const pid_t peer = spawn({CGDA_DDS_PEER, "command", "teo/rightArm/command", "--domain", std::to_string(domain),
                            "--joint", "r_elbow_pitch", "--position", std::to_string(target), "--max-velocity",
                            "0.25", "--duration", "30"});
  ASSERT_GT(peer, 0);
  ASSERT_TRUE(world.wait([](const WorldStats& s) { return s.commands_accepted == 1; }, 15s)) << world.log.str();
  const auto commanded = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(4 * kCommandLease_s));
  EXPECT_FALSE(world.server->stats().holding) << world.log.str();
  const double before = world.elbow_position();
  std::this_thread::sleep_for(20ms);
  EXPECT_NE(world.elbow_position(), before) << "the arm stopped while its controller was alive\n" << world.log.str();
  EXPECT_GT(seconds_since(commanded), 4 * kCommandLease_s);

  const auto killed = Clock::now();
  ASSERT_EQ(kill(peer, SIGKILL), 0);
  int status = 0;
  waitpid(peer, &status, 0);
  const double stopped_s = world.stopped_after(killed);
  std::cout << "controller SIGKILL to motion stopped: " << stopped_s * 1e3 << " ms (lease " << kCommandLease_s * 1e3
            << " ms)\n";
  ASSERT_GE(stopped_s, 0) << world.log.str();
  EXPECT_LT(stopped_s, 1.0);
  EXPECT_LT(world.elbow_position(), target - 0.1);  // stopped on the way
  EXPECT_TRUE(world.server->stats().holding);
  EXPECT_EQ(world.server->stats().holds, 1);

  // A new controller (its own ids from 1) is obeyed.
  const Participant next = participant(domain, "next_controller");
  Publisher<msg::JointCommand> commands(next, "teo/rightArm/command", Qos::command());
  ASSERT_TRUE(commands.wait_for_matched(1, 10s));
  const double held = world.elbow_position();
  ASSERT_TRUE(commands.write(elbow_command(1, held - 0.05, 0.5)));
  for (auto deadline = Clock::now() + 5s; world.elbow_position() != held - 0.05 && Clock::now() < deadline;)
    std::this_thread::sleep_for(5ms);
  world.server->stop();
  const std::string log = world.log.str();
  EXPECT_EQ(world.elbow_position(), held - 0.05) << log;
  EXPECT_THAT(log, AllOf(HasSubstr("lost its liveliness"), HasSubstr("(participant 'cgda_dds_peer_command')"),
                         HasSubstr("held: the arm stopped")))
      << log;
}

// cgda-host driving the world (configs/paint-teo.toml) is killed mid-move:
// the world holds; the time from the SIGKILL to motion stopped is printed.
TEST(WorldHolds, WhenTheHostIsKilledMidMove) {
  const int domain = test_domain::kWorldHostKilled;
  World world(domain, {{"robot.progress_period_s", "0"}});
  world.server->start();
  const pid_t host = spawn({CGDA_HOST, "--config", (kConfigs / "paint-teo.toml").string(), "--no-dds", "--quiet",
                            "--domain", std::to_string(domain)});
  ASSERT_GT(host, 0);
  // Mid-move: a few commands in, and the arm moving.
  ASSERT_TRUE(world.wait([](const WorldStats& s) { return s.commands_accepted >= 40; }, 30s)) << world.log.str();
  bool moving = false;
  for (auto deadline = Clock::now() + 10s; !moving && Clock::now() < deadline;) {
    const auto q = world.server->joint_positions();
    std::this_thread::sleep_for(3ms);
    moving = world.server->joint_positions() != q;
  }
  ASSERT_TRUE(moving) << world.log.str();
  const auto ticks = world.server->stats().ticks;
  const auto killed = Clock::now();
  ASSERT_EQ(kill(host, SIGKILL), 0);
  int status = 0;
  waitpid(host, &status, 0);
  // Any joint: the whole arm stops. The world follows only the setpoints
  // it has, so motion stops once it reaches the last one; the hold (the
  // host's liveliness lost) comes within the lease and keeps it there.
  const auto [hold_s, hold_ticks, stopped_s] = test::hold_times(*world.server, killed, ticks);
  std::cout << "cgda-host SIGKILL to motion stopped: " << stopped_s * 1e3 << " ms; to holding: " << hold_s * 1e3
            << " ms (" << hold_ticks << " world ticks)\n";
  world.server->stop();
  const std::string log = world.log.str();
  // Within 1 s of the world's running (200 ticks at 200 Hz); counted in
  // ticks, so that a world thread the machine did not run is not a late hold.
  ASSERT_GE(hold_ticks, 0) << log;
  EXPECT_LT(hold_ticks, 200) << log;
  ASSERT_GE(stopped_s, 0) << log;
  EXPECT_TRUE(world.server->stats().holding);
  EXPECT_THAT(log, AllOf(HasSubstr("(participant 'cgda_teo_driver')"), HasSubstr("held: the arm stopped"))) << log;
}

// A host whose commands the world does not obey says why at its motion
// timeout, in the world's own words (JointState.refusing, .controller):
// first the engaged e-stop and who engaged it, then, once it is released,
// another controller that holds the arm.
TEST(WorldHolds, AHostWhoseCommandsAreNotObeyedSaysWhyAtTheTimeout) {
  const int domain = test_domain::kWorldNotObeyed;
  World world(domain, {{"robot.progress_period_s", "0"}});
  const Participant op = participant(domain, "operator"), other = participant(domain, "other_controller");
  Publisher<msg::EmergencyStop> estop(op, topics::estop("teo"), Qos::estop());
  Subscriber<msg::JointState> states(op, topics::joint_state("teo", "rightArm"), Qos::sensor());
  world.server->start();
  ASSERT_TRUE(estop.wait_for_matched(1, 10s));
  msg::EmergencyStop stop;
  stop.stamp(now_stamp());
  stop.engaged(true);
  stop.source("test operator");
  ASSERT_TRUE(estop.write(stop));
  ASSERT_TRUE(world.wait([](const WorldStats& s) { return s.holding; })) << world.log.str();
  const auto refusing = [&] {
    const auto latest = states.wait_for_newer(states.received(), 5s);
    return latest ? latest->data.refusing() : std::string("(no state)");
  };
  EXPECT_THAT(refusing(), AllOf(HasSubstr("the e-stop is engaged (teo/estop) by 'test operator' from "),
                                HasSubstr("(participant 'operator')")));

  const std::string host = std::string(CGDA_HOST) + " --config " + (kConfigs / "paint-teo.toml").string() +
                           " --no-dds --quiet --domain " + std::to_string(domain) +
                           " --set robot.settle_timeout_s=1";
  const auto estopped = test::run(host, 60);
  EXPECT_NE(estopped.exit_code, 0) << estopped.output;
  EXPECT_THAT(estopped.output,
              AllOf(HasSubstr("teo: motor execution timed out 1 s after the path ended"),
                    HasSubstr("the robot side refuses every command on 'teo/rightArm/command': the e-stop is "
                              "engaged (teo/estop) by 'test operator'")))
      << estopped.output;

  // Released; another controller takes the arm first and stays.
  stop.stamp(now_stamp());
  stop.engaged(false);
  ASSERT_TRUE(estop.write(stop));
  for (auto deadline = Clock::now() + 5s; !refusing().empty() && Clock::now() < deadline;) {
  }
  EXPECT_EQ(refusing(), "");
  Publisher<msg::JointCommand> commands(other, "teo/rightArm/command", Qos::command());
  ASSERT_TRUE(commands.wait_for_matched(1, 10s));
  ASSERT_TRUE(commands.write(elbow_command(1, world.elbow_position(), 0.5)));
  ASSERT_TRUE(world.wait([](const WorldStats& s) { return s.commands_accepted >= 1; })) << world.log.str();
  const auto latest = states.wait_for_newer(states.received(), 5s);
  ASSERT_TRUE(latest.has_value());
  EXPECT_THAT(latest->data.controller(), HasSubstr("(participant 'other_controller')"));
  const auto taken = test::run(host, 60);
  EXPECT_NE(taken.exit_code, 0) << taken.output;
  EXPECT_THAT(taken.output, AllOf(HasSubstr("teo: motor execution timed out 1 s after the path ended"),
                                  HasSubstr("the robot side follows another controller on 'teo/rightArm/command', "),
                                  HasSubstr("(participant 'other_controller'), not this host's writer ")))
      << taken.output;
  world.server->stop();
}

// cgda-estop engages and releases the e-stop from the command line; with no
// reader of the topic it says so and exits 1.
TEST(WorldHolds, CgdaEstopEngagesAndReleases) {
  const int domain = test_domain::kWorldEstopTool;
  World world(domain, {{"robot.progress_period_s", "0"}});
  world.server->start();
  const std::string tool = std::string(CGDA_ESTOP) + " --domain " + std::to_string(domain);
  const auto engaged = test::run(tool + " --source tool_test", 20);
  EXPECT_EQ(engaged.exit_code, 0) << engaged.output;
  EXPECT_THAT(engaged.output, HasSubstr("teo/estop engaged"));
  EXPECT_TRUE(world.wait([](const WorldStats& s) { return s.holding; }, 5s)) << world.log.str();
  const auto released = test::run(tool + " --release", 20);
  EXPECT_EQ(released.exit_code, 0) << released.output;
  const auto nobody = test::run(tool + " --robot nobody --timeout 0.5", 20);
  EXPECT_EQ(nobody.exit_code, 1) << nobody.output;
  EXPECT_THAT(nobody.output, HasSubstr("nobody reads 'nobody/estop'"));
  const auto ticks = world.server->stats().ticks;
  world.wait([&](const WorldStats& s) { return s.ticks >= ticks + 2; });
  world.server->stop();
  EXPECT_THAT(world.log.str(), AllOf(HasSubstr("e-stop 'tool_test' from"), HasSubstr("(participant 'cgda_estop')"),
                                     HasSubstr("e-stop released by 'cgda-estop'")))
      << world.log.str();
}

}  // namespace
}  // namespace cgda::dds
