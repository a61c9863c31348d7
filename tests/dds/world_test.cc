// The robot side in the test's own process (cgda::dds::WorldServer: joint
// commands followed at finite speed, ticks, interventions, config errors),
// then the whole DDS path, end to end, with the real binaries and configs:
// cgda-world serves the Simbody world on TEO's topics, cgda-host drives it
// through the teo driver (configs/paint-teo.toml), cgda-echo follows the run
// from outside, cgda-record turns the robot's streams into a demonstration
// that cgda-generalize reads. Each case runs in a network namespace of its
// own when the machine allows it (only `lo`, no multicast: nothing can leak
// and parallel cases cannot hear each other), else on the host's loopback,
// and each on its own DDS domain.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <numeric>
#include <regex>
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
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/world_server.h"
#include "cgda/error.h"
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

// A scratch folder per test case (test_files.h).
fs::path scratch(const std::string& name) { return test::scratch_dir("world_test", name); }
using test::lines_of;
using test::read;
using test::write;

// A world config in the scratch folder (absolute paths into configs/): the
// simbody `world`, TEO's two body parts, and `extra` TOML after them.
void write_world(const fs::path& file, const std::string& world, const std::string& robot_keys,
                 const std::string& extra) {
  write(file, "[simulator]\nplugin = \"simbody\"\nmodel = \"" + (kConfigs / "teo/teo.urdf").string() +
                  "\"\nworld = \"" + (kConfigs / "worlds" / world).string() + "\"\n\n[robot]\n" + robot_keys +
                  "\n[[robot.parts]]\nname = \"trunk\"\njoints = [\"waist_yaw\", \"waist_pitch\"]\n\n"
                  "[[robot.parts]]\nname = \"rightArm\"\njoints = [\"r_shoulder_pitch\", \"r_shoulder_roll\", "
                  "\"r_shoulder_yaw\", \"r_elbow_pitch\", \"r_wrist_yaw\", \"r_wrist_pitch\"]\n\n" +
                  extra);
}

// Runs a shell script on DDS domain `domain`, inside a private network
// namespace when possible; bounded by `timeout_s`.
test::Run run_script(const fs::path& dir, int domain, const std::string& body, int timeout_s) {
  const bool isolated = test::why_no_network_namespace().empty();
  const fs::path script = dir / "run.sh";
  write(script, std::string(isolated ? "ip link set lo up\n" : "") + "export CGDA_DOMAIN=" + std::to_string(domain) +
                    "\ncd " + dir.string() + "\n" + body + "\n");
  std::cout << (isolated ? "[ in a private network namespace ]\n" : "[ on the host's loopback ]\n");
  return test::run(std::string(isolated ? "unshare -n " : "") + "sh " + script.string(), timeout_s);
}

// The rates of cgda-world's final line: "... N joint states a part (R Hz), M images (R Hz) ...".
struct WorldRates {
  double states_hz = 0, images_hz = 0, wrenches_hz = 0;
  int motor_executions = -1;
};

WorldRates world_rates(const std::string& log) {
  WorldRates r;
  std::smatch m;
  const std::regex stopped(
      R"(stopped after [0-9.]+ s: [0-9]+ joint states a part \(([0-9.]+) Hz\), [0-9]+ images \(([0-9.]+) Hz\), )"
      R"([0-9]+ wrenches \(([0-9.]+) Hz\); [0-9]+ commands accepted, [0-9]+ refused; ([0-9]+) motor executions)");
  if (std::regex_search(log, m, stopped)) {
    r.states_hz = std::stod(m[1]);
    r.images_hz = std::stod(m[2]);
    r.wrenches_hz = std::stod(m[3]);
    r.motor_executions = std::stoi(m[4]);
  }
  return r;
}

// The numbers of the moves cgda-world said were over, in its log's order
// ("motor execution K over at ...").
std::vector<int> moves_over(const std::string& log) {
  std::vector<int> out;
  const std::regex over(R"(\] motor execution ([0-9]+) over at )");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), over); it != std::sregex_iterator(); ++it)
    out.push_back(std::stoi((*it)[1]));
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// A feature's final value, by name, from a report's or summary's
// "final_features" list of {name, value, goal}.
double final_value(const json& j, const std::string& name) {
  for (const auto& f : j.at("final_features"))
    if (f.at("name") == name) return f.at("value").get<double>();
  ADD_FAILURE() << "no final feature '" << name << "' in " << j.at("final_features").dump();
  return 0;
}

std::size_t index_of(const std::vector<std::string>& names, const std::string& name) {
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

// A world in this process, on the framework's localhost-only participant
// and a domain of the test's own.
WorldServerOptions in_process(int domain, std::ostream& log) {
  WorldServerOptions o;
  o.domain_id = domain;
  o.log = &log;
  return o;
}

// The right arm's command as the teo driver sends one: every joint of the part.
msg::JointCommand arm_command(unsigned long long id, const std::vector<std::string>& joints,
                              std::vector<double> positions, double max_velocity) {
  msg::JointCommand c;
  c.stamp(now_stamp());
  c.part("rightArm");
  c.id(id);
  c.names(joints);
  c.positions(std::move(positions));
  c.max_velocity(max_velocity);
  return c;
}

// A command on teo/rightArm/command moves the world's arm there at the
// command's joint speed (not at once), the states say so with the command's
// id, the move counts as one motor execution once the arm has rested, and a
// command naming a joint of another part is refused and counted.
TEST(WorldServer, FollowsJointCommandsAtFiniteSpeedInProcess) {
  const fs::path dir = scratch("in_process_follows");
  write_world(dir / "world.toml", "paint.toml", "max_velocity = 4.0\nprogress_period_s = 0\n", "");
  std::ostringstream log;
  WorldServer world(Config::load(dir / "world.toml"), in_process(test_domain::kWorldServerFollows, log));
  EXPECT_EQ(world.domain_id(), test_domain::kWorldServerFollows);
  EXPECT_THAT(world.describe(), AllOf(HasSubstr("teo/rightArm/state"), HasSubstr("teo/camera/rgb")));
  const auto names = world.joint_names();
  const std::vector<std::string> arm = {"r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw",
                                        "r_elbow_pitch",    "r_wrist_yaw",     "r_wrist_pitch"};
  const std::vector<double> start = world.joint_positions();
  std::vector<double> target;
  for (const auto& joint : arm) target.push_back(start[index_of(names, joint)]);
  const std::size_t elbow = 3;
  target[elbow] += 0.3;  // [rad], inside the elbow's limits from rest

  ParticipantOptions options;
  options.domain_id = test_domain::kWorldServerFollows;
  options.name = "world_test";
  const Participant host(options);
  Subscriber<msg::JointState> states(host, "teo/rightArm/state", Qos::sensor());
  Publisher<msg::JointCommand> commands(host, "teo/rightArm/command", Qos::command());
  world.start();
  ASSERT_TRUE(commands.wait_for_matched(1, 10s));
  ASSERT_TRUE(states.wait_for_newer(0, 10s).has_value());

  // 0.3 rad at 1 rad/s (the command's speed; the world's own limit is 4).
  const auto sent = Clock::now();
  ASSERT_TRUE(commands.write(arm_command(7, arm, target, 1.0)));
  double arrived_s = -1;
  for (auto deadline = sent + 10s; Clock::now() < deadline; std::this_thread::sleep_for(5ms)) {
    const auto s = states.latest();
    if (s && s->data.command_id() == 7 && s->data.positions().size() == arm.size() &&
        s->data.positions()[elbow] == target[elbow]) {
      arrived_s = std::chrono::duration<double>(Clock::now() - sent).count();
      break;
    }
  }
  ASSERT_GE(arrived_s, 0) << "the state never reached the command; world log:\n" << log.str();
  EXPECT_GE(arrived_s, 0.25);  // not a jump: 0.3 rad at 1 rad/s
  EXPECT_EQ(world.joint_positions()[index_of(names, "r_elbow_pitch")], target[elbow]);
  EXPECT_EQ(world.joint_positions()[index_of(names, "waist_yaw")], start[index_of(names, "waist_yaw")]);

  // The move ends rest_s (0.1 s) after the arm arrived at the last command.
  for (auto deadline = Clock::now() + 5s; world.stats().motor_executions < 1 && Clock::now() < deadline;)
    std::this_thread::sleep_for(10ms);
  EXPECT_EQ(world.stats().motor_executions, 1) << log.str();

  ASSERT_TRUE(commands.write(arm_command(8, {"waist_yaw"}, {0.1}, 1.0)));
  for (auto deadline = Clock::now() + 5s; world.stats().commands_refused < 1 && Clock::now() < deadline;)
    std::this_thread::sleep_for(10ms);
  // The refusal is logged by the next tick.
  const auto refused_at = world.stats().ticks;
  for (auto deadline = Clock::now() + 5s; world.stats().ticks < refused_at + 2 && Clock::now() < deadline;)
    std::this_thread::sleep_for(5ms);
  world.stop();
  const WorldStats stats = world.stats();
  EXPECT_EQ(stats.commands_accepted, 1);
  EXPECT_EQ(stats.commands_refused, 1);
  EXPECT_EQ(world.joint_positions()[index_of(names, "waist_yaw")], start[index_of(names, "waist_yaw")]);
  EXPECT_GT(stats.images, 0);
  EXPECT_THAT(log.str(), HasSubstr("command 8 on 'teo/rightArm/command' refused: joint 'waist_yaw' is not in body "
                                   "part 'rightArm'"));
  EXPECT_THAT(log.str(), HasSubstr("motor execution 1 over at"));
  EXPECT_THAT(log.str(), HasSubstr("1 commands accepted, 1 refused; 1 motor executions"));
}

// run(N) serves N ticks in the caller's thread and goes on where it left;
// an at_time_s intervention (a push) applies at its tick and moves the
// world's arm, which the states then publish.
TEST(WorldServer, RunsTickByTickAndAppliesATimedIntervention) {
  const fs::path dir = scratch("in_process_ticks");
  write_world(dir / "world.toml", "iron.toml", "progress_period_s = 0\nstate_rate_hz = 100\n",
              "[[interventions]]\nat_time_s = 0.0\nwhat = \"push_joint\"\njoint = \"r_elbow_pitch\"\n"
              "delta_deg = 20.0\n");
  std::ostringstream log;
  WorldServer world(Config::load(dir / "world.toml"), in_process(test_domain::kWorldServerTicks, log));
  EXPECT_THAT(world.describe(), HasSubstr("teo/jr3/wrench"));  // the iron world senses a wrench
  const std::size_t elbow = index_of(world.joint_names(), "r_elbow_pitch");
  const double before = world.joint_positions()[elbow];

  ParticipantOptions options;
  options.domain_id = test_domain::kWorldServerTicks;
  const Participant reader(options);
  Subscriber<msg::JointState> states(reader, "teo/rightArm/state", Qos::sensor());

  const auto t0 = Clock::now();
  world.run(10);
  const double took_s = std::chrono::duration<double>(Clock::now() - t0).count();
  WorldStats stats = world.stats();
  EXPECT_EQ(stats.ticks, 10);
  EXPECT_GE(took_s, 0.08);  // paced at 100 Hz: nine periods between ten ticks
  EXPECT_EQ(stats.interventions, 1);
  EXPECT_EQ(stats.wrenches, 10);
  const double pushed = world.joint_positions()[elbow];
  EXPECT_NEAR(pushed - before, 20.0 * std::numbers::pi / 180.0, 1e-3);
  EXPECT_THAT(log.str(), HasSubstr("intervention \"push_joint\" at 0.000 s (due at 0 s)"));

  // Discovery takes a moment: tick (paced, 0.1 s a call) until the reader
  // has a state, for at most 10 s.
  for (auto deadline = Clock::now() + 10s; !states.latest() && Clock::now() < deadline;) world.run(10);
  const auto state = states.latest();
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ(state->data.positions()[3], pushed);  // the push stays: no command came
  const auto ticks = world.stats().ticks;
  world.run(5);
  stats = world.stats();
  EXPECT_EQ(stats.ticks, ticks + 5);
  EXPECT_EQ(stats.interventions, 1);  // once
  EXPECT_EQ(stats.commands_accepted, 0);
}

// A log that keeps the world's thread 0.3 s on the first line that
// names an intervention: a stand-in for any part of a tick that blocks.
class StallingLog : public std::stringbuf {
 protected:
  int sync() override {
    if (!stalled_ && str().find("intervention") != std::string::npos) {
      stalled_ = true;
      std::this_thread::sleep_for(300ms);
    }
    return 0;
  }

 private:
  bool stalled_ = false;
};

// A tick far longer than its period is a warning naming the part of the
// tick that took the time; the ticks before and after it are not.
TEST(WorldServer, ATickFarLongerThanItsPeriodIsAWarningNamingThePart) {
  const fs::path dir = scratch("in_process_stall");
  write_world(dir / "world.toml", "paint.toml", "progress_period_s = 0\nstate_rate_hz = 100\n",
              "[[interventions]]\nat_time_s = 0.05\nwhat = \"push_joint\"\njoint = \"r_elbow_pitch\"\n"
              "delta_deg = 5.0\n");
  StallingLog buffer;
  std::ostream log(&buffer);
  log << std::unitbuf;  // every write syncs
  WorldServer world(Config::load(dir / "world.toml"), in_process(test_domain::kWorldServerStall, log));
  world.run(20);
  const std::string text = buffer.str();
  const std::regex warning(
      R"(warning: a tick took 0\.3\d\d s at 0\.0[5-9]\d s \(commands and interventions 0\.3\d\d s, )"
      R"(motion 0\.0\d\d s, sensing 0\.\d+ s, publishing 0\.\d+ s\); the arm was not driven meanwhile)");
  EXPECT_TRUE(std::regex_search(text, warning)) << text;
  std::size_t warnings = 0;
  for (auto at = text.find("a tick took"); at != std::string::npos; at = text.find("a tick took", at + 1)) ++warnings;
  EXPECT_EQ(warnings, 1u) << text;
  EXPECT_EQ(world.stats().interventions, 1);
}

// A config error is a cgda::Error when the world is made, naming the file
// and the key (the binary's exit status for it: ConfigErrorsNameTheFileAndTheKey).
TEST(WorldServer, ConfigErrorsNameTheFileAndTheKeyInProcess) {
  const fs::path dir = scratch("in_process_errors");
  std::ostringstream log;
  auto error_of = [&](const fs::path& file) {
    try {
      WorldServer world(Config::load(file), in_process(test_domain::kWorldServerErrors, log));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  write_world(dir / "bad.toml", "paint.toml", "",
              "[[interventions]]\nafter_step = 1\nwhat = \"paint_cell\"\ncells = [1]\n");
  EXPECT_THAT(error_of(dir / "bad.toml"), AllOf(HasSubstr("bad.toml"), HasSubstr("unknown intervention 'paint_cell'")));
  write_world(dir / "rate.toml", "paint.toml", "state_rate_hz = 0.5\n", "");
  EXPECT_THAT(error_of(dir / "rate.toml"),
              AllOf(HasSubstr("rate.toml:"), HasSubstr("robot.state_rate_hz"), HasSubstr("[1, 2000]")));

  write(dir / "joint.toml", "[simulator]\nplugin = \"simbody\"\nmodel = \"" + (kConfigs / "teo/teo.urdf").string() +
                                "\"\nworld = \"" + (kConfigs / "worlds/paint.toml").string() +
                                "\"\n[robot]\n[[robot.parts]]\nname = \"rightArm\"\njoints = [\"r_elbow\"]\n");
  EXPECT_THAT(error_of(dir / "joint.toml"),
              AllOf(HasSubstr("joint.toml:8:"), HasSubstr("robot.parts[0].joints"),
                    HasSubstr("joint 'r_elbow' is not a joint of the world")));
  write(dir / "parts.toml", "[simulator]\nplugin = \"simbody\"\nmodel = \"" + (kConfigs / "teo/teo.urdf").string() +
                                "\"\nworld = \"" + (kConfigs / "worlds/paint.toml").string() + "\"\n[robot]\n");
  EXPECT_THAT(error_of(dir / "parts.toml"),
              AllOf(HasSubstr("parts.toml"), HasSubstr("covering the world's joints (waist_yaw")));
  EXPECT_EQ(log.str(), "");  // nothing ran
}

// The host's painted % over DDS against the embedded default, the run
// followed with cgda-echo from outside; the world stops cleanly on SIGTERM.
TEST(CgdaWorld, PaintOverDdsPaintsAsMuchAsTheEmbeddedDefaultAndIsFollowedWithEcho) {
  const fs::path dir = scratch("paint");
  // Joint speeds (driver 2 rad/s, world 4 rad/s) keep the motion short in CI.
  const std::string script =
      kHost + " --config " + (kConfigs / "paint.toml").string() +
      " --no-dds --quiet --report embedded.json || exit 11\n" +
      kWorld + " --config " + (kConfigs / "paint-world.toml").string() +
      " --set robot.max_velocity=4 --set robot.progress_period_s=0 > world.log 2>&1 & w=$!\n" +
      kEcho + " cgda/progress --count 30 --duration 50 > progress.jsonl 2> echo.log & p=$!\n" +
      kEcho + " cgda/summary --count 1 --duration 50 > summary.jsonl 2>> echo.log & s=$!\n" +
      kEcho + " cgda/action_model --count 1 --duration 50 > model.jsonl 2>> echo.log & m=$!\n" +
      kHost + " --config " + (kConfigs / "paint-teo.toml").string() +
      " --set robot.max_velocity=2 --report teo.json > host.log 2>&1; h=$?\n" +
      "wait $s; wait $m; sleep 1; kill $p 2>/dev/null; wait $p\n"
      "kill -TERM $w; wait $w; echo \"world exit $?\"\n"
      "echo \"host exit $h\"\n";
  const auto result = run_script(dir, test_domain::kWorldPaint, script, 55);
  const std::string host_log = read(dir / "host.log"), world_log = read(dir / "world.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << world_log;
  EXPECT_THAT(result.output, HasSubstr("world exit 0")) << result.output << world_log;

  const json embedded = json::parse(read(dir / "embedded.json"));
  const json teo = json::parse(read(dir / "teo.json"));
  const double painted_embedded = final_value(embedded, "painted_percent");
  const double painted_dds = final_value(teo, "painted_percent");
  std::vector<double> rit;
  for (const auto& r : teo.at("rit_s")) rit.push_back(r.get<double>());
  const WorldRates rates = world_rates(world_log);
  std::cout << "painted over DDS " << painted_dds << " %, embedded " << painted_embedded << " %; "
            << teo.at("steps").size() << " motor executions; median RIT " << median(rit) * 1e3 << " ms; world "
            << rates.states_hz << " joint states/s a part, " << rates.images_hz << " images/s\n";
  // The same strategy, seed and world; perception over DDS (a camera frame
  // of its own noise) may steer OET a little differently.
  EXPECT_GE(painted_dds, 80.0) << host_log;
  EXPECT_NEAR(painted_dds, painted_embedded, 10.0) << host_log;
  EXPECT_EQ(teo.at("strategy"), "oet");

  // The stream rates (>= 100 joint states/s, >= 10 images/s by design) are
  // printed above, not asserted: a loaded CI machine must not fail a timing.
  EXPECT_GT(rates.states_hz, 0.0) << world_log;
  EXPECT_GT(rates.images_hz, 0.0) << world_log;
  // The robot side's moves are the host's, by number: 1, 2, ... each once.
  EXPECT_EQ(rates.motor_executions, static_cast<int>(teo.at("steps").size())) << world_log;
  std::vector<int> expected_moves(teo.at("steps").size());
  std::iota(expected_moves.begin(), expected_moves.end(), 1);
  EXPECT_EQ(moves_over(world_log), expected_moves) << world_log;

  // cgda-echo saw the run: one progress sample per motor execution, in
  // order, the summary and the action model.
  const auto progress = lines_of(read(dir / "progress.jsonl"));
  ASSERT_EQ(progress.size(), teo.at("steps").size()) << read(dir / "echo.log");
  for (std::size_t i = 0; i < progress.size(); ++i) {
    const json p = json::parse(progress[i]);
    EXPECT_EQ(p.at("step").get<int>(), static_cast<int>(i) + 1);
    EXPECT_EQ(p.at("strategy"), "oet");
    EXPECT_EQ(p.at("feature_names")[0], "painted_percent");
    EXPECT_DOUBLE_EQ(p.at("features")[0].get<double>(),
                     teo.at("steps")[i].at("features")[0].get<double>());
  }
  const auto summary = lines_of(read(dir / "summary.jsonl"));
  ASSERT_EQ(summary.size(), 1u) << read(dir / "echo.log");
  const json s = json::parse(summary[0]);
  EXPECT_DOUBLE_EQ(final_value(s, "painted_percent"), painted_dds);
  EXPECT_EQ(s.at("evaluations").get<long>(), teo.at("evaluations").get<long>());
  const auto model = lines_of(read(dir / "model.jsonl"));
  ASSERT_EQ(model.size(), 1u);
  EXPECT_EQ(json::parse(model[0]).at("n").get<int>(), 13);  // the paper's n for paint
}

// Iron over DDS: the JR3 wrench and the arm's joints come from cgda-world,
// the strategy is iron.toml's (iron-teo.toml extends it). It presses and
// ends at the final goal like the embedded run.
TEST(CgdaWorld, IronOverDdsPressesAndReachesTheFinalGoal) {
  const fs::path dir = scratch("iron");
  const std::string script =
      kHost + " --config " + (kConfigs / "iron.toml").string() + " --no-dds --quiet --report embedded.json || exit 11\n" +
      kWorld + " --config " + (kConfigs / "iron-world.toml").string() +
      " --set robot.max_velocity=4 --set robot.progress_period_s=0 > world.log 2>&1 & w=$!\n" + kHost +
      " --config " + (kConfigs / "iron-teo.toml").string() +
      " --set robot.max_velocity=2 --no-dds --report teo.json > host.log 2>&1; h=$?\n"
      "kill -TERM $w; wait $w\necho \"host exit $h\"\n";
  const auto result = run_script(dir, test_domain::kWorldIron, script, 50);
  const std::string host_log = read(dir / "host.log"), world_log = read(dir / "world.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << world_log;
  const json teo = json::parse(read(dir / "teo.json"));
  const json embedded = json::parse(read(dir / "embedded.json"));
  double fz_min = 1e9;
  for (const auto& s : teo.at("steps")) fz_min = std::min(fz_min, s.at("features")[3].get<double>());
  std::cout << "iron over DDS: " << teo.at("steps").size() << " motor executions, lowest Fz " << fz_min
            << " N, discrepancy " << teo.at("discrepancy") << " (embedded " << embedded.at("discrepancy") << ")\n";
  // The host's verdict (iron.toml's 3 cm, 10 N): the final goal is reached.
  EXPECT_TRUE(teo.at("goals").back().at("reached").get<bool>()) << host_log;
  EXPECT_GE(teo.at("goals_reached").get<int>(), 5) << host_log;
  EXPECT_LE(fz_min, -15.0) << host_log;  // in contact, pressing (the goal: -30 N)
  // The embedded run and this one agree until the first contact (the world
  // moves in ticks, the simulated robot in sub-steps; contact is path-
  // dependent): the first three moves are the same.
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(teo.at("steps")[i].at("joints_rad"), embedded.at("steps")[i].at("joints_rad")) << "move " << i;
}

// A person paints the whole wall once the second move is over: the host
// perceives it (through the camera image over DDS) and OET, localizing at
// the final goal, stops early.
TEST(CgdaWorld, AnInterventionInTheWorldMidRunIsPerceivedByTheHost) {
  const fs::path dir = scratch("intervention");
  std::string all_cells;
  for (int c = 0; c < 64; ++c) all_cells += (c ? ", " : "") + std::to_string(c);
  write_world(dir / "world.toml", "paint.toml", "max_velocity = 4.0\nprogress_period_s = 0\n",
              "[[interventions]]\nafter_step = 2\nwhat = \"paint_cells\"\ncells = [" + all_cells + "]\n");
  const std::string script = kWorld + " --config world.toml > world.log 2>&1 & w=$!\n" + kHost + " --config " +
                             (kConfigs / "paint-teo.toml").string() +
                             " --set robot.max_velocity=2 --no-dds --report teo.json > host.log 2>&1; h=$?\n"
                             "kill -TERM $w; wait $w\necho \"host exit $h\"\n";
  const auto result = run_script(dir, test_domain::kWorldIntervention, script, 50);
  const std::string host_log = read(dir / "host.log"), world_log = read(dir / "world.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << world_log;
  EXPECT_THAT(world_log, HasSubstr("intervention \"paint_cells\" after motor execution 2")) << world_log;

  const json steps = json::parse(read(dir / "teo.json")).at("steps");
  ASSERT_GE(steps.size(), 3u) << host_log;
  std::vector<double> painted;
  for (const auto& s : steps) painted.push_back(s.at("features")[0].get<double>());
  std::cout << "painted % perceived after each move:";
  for (double p : painted) std::cout << " " << p;
  std::cout << "\n";
  // Before: what two moves of the brush paint. The world applies it when the
  // next move starts, so the host perceives it after its third move.
  EXPECT_LT(painted[0], 40.0) << host_log;
  EXPECT_LT(painted[1], 50.0) << host_log;
  EXPECT_GE(painted[2], 95.0) << host_log;
  // Adapted: perceived at the final goal, OET has nothing left to do there
  // and stops long before its 30 moves.
  EXPECT_LT(steps.size(), 10u) << host_log;
}

// A demonstration recorded from the robot's streams (the arm pushed by a
// person half-way) becomes an action model with cgda-generalize.
TEST(CgdaWorld, ARecordedDemonstrationGeneralizes) {
  const fs::path dir = scratch("record");
  write_world(dir / "world.toml", "iron.toml", "progress_period_s = 0\n",
              "[[interventions]]\nat_time_s = 3.0\nwhat = \"push_joint\"\njoint = \"r_elbow_pitch\"\n"
              "delta_deg = 40.0\n");
  const std::string script =
      kWorld + " --config world.toml --duration 12 > world.log 2>&1 & w=$!\n" + kRecord + " --features " +
      (kConfigs / "iron-teo.toml").string() + " --rate 10 --duration 4 --out demo.csv 2> record.log || exit 12\n" +
      kRecord + " --topic teo/jr3/wrench --count 5 --out wrench.csv 2>> record.log || exit 13\n" + kRecord +
      " --topic teo/rightArm/state --count 3 --rate 20 --out arm.csv 2>> record.log || exit 14\n" +
      "kill -TERM $w; wait $w\n" + kGeneralize +
      " --tmin 1 --names ee_x,ee_y,ee_z,fz --out model.txt \"demo.csv:2,3,4,5\" 2> generalize.log || exit 15\n"
      "echo done\n";
  const auto result = run_script(dir, test_domain::kWorldRecord, script, 40);
  ASSERT_THAT(result.output, HasSubstr("done")) << result.output << read(dir / "world.log") << read(dir / "record.log")
                                                << read(dir / "generalize.log");
  EXPECT_THAT(read(dir / "record.log"), HasSubstr("columns: id time ee_x ee_y ee_z fz"));

  // docs/algorithms.md §1: id, timestamp [s], the values; ids and times increase.
  const auto demo = lines_of(read(dir / "demo.csv"));
  ASSERT_GE(demo.size(), 30u);  // 4 s at 10 Hz
  double previous_t = -1;
  {
    std::istringstream first(demo.front());
    double id = 0, t = -1;
    first >> id >> t;
    EXPECT_EQ(t, 0.0) << demo.front();
  }
  for (const auto& line : demo) {
    std::istringstream in(line);
    std::vector<double> f;
    for (double v; in >> v;) f.push_back(v);
    ASSERT_EQ(f.size(), 6u) << line;
    if (previous_t >= 0) {
      EXPECT_GT(f[1], previous_t) << line;
    }
    EXPECT_LT(f[1], 10.0) << line;  // from the first sample (--epoch-times: wall-clock stamps)
    previous_t = f[1];
  }

  // The model: n = floor(ceil(4 s) / 1 s) = 4 goals of 4 features; the push
  // moved the end-effector between the first goal and the last.
  std::vector<std::vector<double>> goals;
  for (const auto& line : lines_of(read(dir / "model.txt"))) {
    if (line[0] == '#') continue;
    std::istringstream in(line);
    std::vector<double> row;
    for (double v; in >> v;) row.push_back(v);
    goals.push_back(row);
  }
  ASSERT_EQ(goals.size(), 4u) << read(dir / "model.txt");
  ASSERT_EQ(goals.front().size(), 4u);
  const double moved = std::hypot(goals.back()[0] - goals.front()[0], goals.back()[1] - goals.front()[1],
                                  goals.back()[2] - goals.front()[2]);
  EXPECT_GT(moved, 0.05) << read(dir / "model.txt");

  // --topic: the wrench as the jr3 files have it (Fx Fy Fz Tx Ty Tz), joint positions of a part.
  const auto wrench = lines_of(read(dir / "wrench.csv"));
  ASSERT_EQ(wrench.size(), 5u);
  for (const auto& line : wrench) {
    std::istringstream in(line);
    int fields = 0;
    for (double v; in >> v;) ++fields;
    EXPECT_EQ(fields, 8) << line;
  }
  const auto arm = lines_of(read(dir / "arm.csv"));
  ASSERT_EQ(arm.size(), 3u);
  std::istringstream first(arm[0]);
  int fields = 0;
  for (double v; first >> v;) ++fields;
  EXPECT_EQ(fields, 8) << arm[0];  // id, time, six right-arm joints
}

// --domain beats CGDA_DOMAIN (and a config's [dds] domain) in every DDS tool:
// the script's environment says kDomainEnv, the command lines kDomainFlag.
TEST(DdsTools, DomainFlagTakesPrecedenceOverTheEnvironment) {
  const fs::path dir = scratch("domain");
  const std::string flag = std::to_string(test_domain::kDomainFlag);
  const std::string script =
      kWorld + " --config " + (kConfigs / "paint-world.toml").string() + " --domain " + flag +
      " --duration 6 > world.log 2>&1 & w=$!\n" +
      kRecord + " --topic teo/rightArm/state --count 3 --duration 5 -d " + flag + " > record.txt 2> record.log\n" +
      "echo \"record exit $?\"\n" + kHost + " --config " + (kConfigs / "reach.toml").string() +
      " --check --set dds.domain=5 --domain " + flag + " > host.log 2>&1; echo \"host exit $?\"\n" +
      "wait $w; echo \"world exit $?\"\n" +
      "CGDA_DOMAIN=abc " + kEcho + " --list --duration 0.5 --domain " + flag + " > /dev/null 2>&1; echo \"bad env exit $?\"\n" +
      kEcho + " --list --domain 233 2>&1; echo \"bad flag exit $?\"\n";
  const auto result = run_script(dir, test_domain::kDomainEnv, script, 50);
  const std::string world_log = read(dir / "world.log");
  EXPECT_THAT(world_log, HasSubstr("serving on DDS domain " + flag + ":")) << world_log;
  EXPECT_THAT(result.output, HasSubstr("record exit 0")) << result.output << read(dir / "record.log");
  EXPECT_THAT(result.output, HasSubstr("host exit 0")) << result.output << read(dir / "host.log");
  EXPECT_THAT(read(dir / "host.log"), HasSubstr("  dds        domain " + flag + "\n"));
  EXPECT_THAT(result.output, HasSubstr("world exit 0")) << result.output << world_log;
  // --domain set: a bad CGDA_DOMAIN is not read (the list is empty: exit 1, not 2).
  EXPECT_THAT(result.output, HasSubstr("bad env exit 1")) << result.output;
  EXPECT_THAT(result.output, AllOf(HasSubstr("--domain"), HasSubstr("bad flag exit 2"))) << result.output;
}

TEST(CgdaWorld, ConfigErrorsNameTheFileAndTheKey) {
  const fs::path dir = scratch("errors");
  const std::string config = (kConfigs / "paint-world.toml").string();
  auto typo = test::run(kWorld + " --config " + config + " --set robot.max_velocty=3 --duration 1", 20);
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
  EXPECT_THAT(typo.output, HasSubstr("max_velocty")) << typo.output;
  EXPECT_THAT(typo.output, HasSubstr("unknown key")) << typo.output;

  // The other config errors are checked in-process (WorldServer.ConfigErrors...):
  // here only that one reaches the exit status with its file.
  write(dir / "joint.toml", "[simulator]\nplugin = \"simbody\"\nmodel = \"" + (kConfigs / "teo/teo.urdf").string() +
                                "\"\nworld = \"" + (kConfigs / "worlds/paint.toml").string() +
                                "\"\n[robot]\n[[robot.parts]]\nname = \"rightArm\"\njoints = [\"r_elbow\"]\n");
  auto joint = test::run(kWorld + " --config " + (dir / "joint.toml").string() + " --duration 1", 20);
  EXPECT_EQ(joint.exit_code, 2) << joint.output;
  EXPECT_THAT(joint.output, HasSubstr("joint.toml")) << joint.output;
  EXPECT_THAT(joint.output, HasSubstr("joint 'r_elbow' is not a joint of the world")) << joint.output;

  auto help = test::run(kWorld + " --help", 10);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("--duration"));
}

}  // namespace
}  // namespace cgda::dds
