// The ros2 plugin end to end, with the real binaries: fake_ros2_control
// (a ros2_control robot written with Fast DDS and the ROS 2 messages) in one
// process, cgda-host with configs/reach-ros2.toml in another. OET reaches
// every goal of reach as the simulated robot does (reach.toml); the fake's
// discovery log shows the wire: ROS 2 topic and type names and the QoS of
// every endpoint. ROS_DOMAIN_ID picks the domain when CGDA_DOMAIN is unset,
// and malformed joint states from the robot end the run with a clear error,
// not a crash. Each case runs in a private network namespace when the
// machine allows it (only `lo`: nothing leaks, parallel cases cannot hear
// each other), else on the host's loopback, each on its own DDS domain.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "domain_ids.h"

namespace cgda::ros2 {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::HasSubstr;
using testing::Not;

const std::string kHost = CGDA_HOST;
const std::string kFake = CGDA_FAKE_ROS2_CONTROL;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";
// TEO's movable joints (reach-ros2.toml drives every one of the URDF's), the
// reach world's start pose (worlds/reach.toml initial_deg) and a joint of
// another arm the driver must ignore.
const std::string kFakeArgs =
    " --joints waist_yaw,waist_pitch,r_shoulder_pitch,r_shoulder_roll,r_shoulder_yaw,r_elbow_pitch,r_wrist_yaw,"
    "r_wrist_pitch --initial-deg 0,0,-5.1,-31.2,30,55,45,0 --extra l_shoulder_pitch --duration 60";

struct Run {
  int exit_code = -1;
  std::string output;
};

// A shell script, bounded by `timeout`, inside a private network namespace
// when possible; output and exit code captured.
Run run_script(const fs::path& dir, const std::string& body, int timeout_s) {
  const bool isolated = std::system("unshare -n sh -c 'ip link set lo up' > /dev/null 2>&1") == 0;
  const fs::path script = dir / "run.sh";
  std::ofstream(script) << (isolated ? "ip link set lo up\n" : "") << "cd " << dir.string() << "\n" << body << "\n";
  std::cout << (isolated ? "[ in a private network namespace ]\n" : "[ on the host's loopback ]\n");
  const std::string command = "timeout -k 2 " + std::to_string(timeout_s) + " " + (isolated ? "unshare -n " : "") +
                              "sh " + script.string() + " 2>&1";
  Run r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(CGDA_BINARY_DIR) / "tests" / "ros2" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Ros2Run, OetReachesEveryGoalOnAFakeRos2ControlRobotAndTheWireIsRos2s) {
  const fs::path dir = scratch("oet_run");
  const std::string script =
      kHost + " --config " + (kConfigs / "reach.toml").string() + " --no-dds --quiet --report embedded.json || exit 11\n" +
      "export CGDA_DOMAIN=" + std::to_string(test_domain::kOetRun) + "\n" + kFake + kFakeArgs +
      " > fake.log 2>&1 & f=$!\n" + kHost + " --config " + (kConfigs / "reach-ros2.toml").string() +
      " --set robot.max_velocity=2 --set robot.tolerance=0.000001 --report ros2.json > host.log 2>&1; h=$?\n"
      "kill -TERM $f; wait $f; echo \"fake exit $?\"\necho \"host exit $h\"\n";
  const auto result = run_script(dir, script, 90);
  const std::string host_log = read(dir / "host.log"), fake_log = read(dir / "fake.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << fake_log;
  EXPECT_THAT(result.output, HasSubstr("fake exit 0")) << fake_log;

  const json ros2 = json::parse(read(dir / "ros2.json"));
  const json embedded = json::parse(read(dir / "embedded.json"));
  std::cout << "reach over ROS 2 conventions: " << ros2.at("steps").size() << " motor executions, "
            << ros2.at("goals_reached") << " goals reached, discrepancy " << ros2.at("discrepancy") << " (simulated robot "
            << embedded.at("discrepancy") << "), wall time " << ros2.at("wall_time_s") << " s\n";
  EXPECT_EQ(ros2.at("strategy"), "oet");
  EXPECT_EQ(ros2.at("goals_reached"), embedded.at("goals_reached")) << host_log;  // the same verdict as on the simulated robot
  EXPECT_GE(ros2.at("goals_reached").get<int>(), 11) << host_log;  // within 3 cm of every goal but X_1 and X_2, which no move aims at
  // The fake lands on each target like the simulated robot: the same run.
  // A move counts as over within `tolerance` (1e-6 rad here) of the target,
  // so the palm may be perceived up to ~1e-5 m (8 joints, < 1 m of arm) off.
  ASSERT_EQ(ros2.at("steps").size(), embedded.at("steps").size()) << host_log;
  for (std::size_t i = 0; i < ros2.at("steps").size(); ++i)
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_NEAR(ros2.at("steps")[i].at("features")[k].get<double>(),
                  embedded.at("steps")[i].at("features")[k].get<double>(), 1e-5)
          << "move " << i;
  // One trajectory a motor execution, none refused by the controller.
  EXPECT_THAT(fake_log, HasSubstr("fake_ros2_control: " + std::to_string(ros2.at("steps").size()) +
                                  " trajectories followed, 0 refused"));

  // The wire, as the robot side's discovery saw it: ROS 2 topic and type
  // names; the driver reads joint states best effort (the sensor-data
  // profile) and commands reliably, both volatile; the robot's endpoints
  // have ROS 2's default QoS. Nothing else of the driver's.
  EXPECT_THAT(fake_log, HasSubstr("endpoint reader rt/joint_states sensor_msgs::msg::dds_::JointState_ best_effort volatile"));
  EXPECT_THAT(fake_log, HasSubstr("endpoint writer rt/joint_trajectory_controller/joint_trajectory "
                                  "trajectory_msgs::msg::dds_::JointTrajectory_ reliable volatile"));
  EXPECT_THAT(fake_log, HasSubstr("endpoint writer rt/joint_states sensor_msgs::msg::dds_::JointState_ reliable volatile"));
  EXPECT_THAT(fake_log, HasSubstr("endpoint reader rt/joint_trajectory_controller/joint_trajectory "
                                  "trajectory_msgs::msg::dds_::JointTrajectory_ reliable volatile"));
  std::istringstream lines(fake_log);
  int rt_endpoints = 0;
  // The host's run also goes to ROS 2 tools as std_msgs/String (rt/cgda/*), apart.
  for (std::string line; std::getline(lines, line);)
    rt_endpoints += line.rfind("endpoint", 0) == 0 && line.find(" rt/") != std::string::npos &&
                    line.find(" rt/cgda/") == std::string::npos;
  EXPECT_EQ(rt_endpoints, 4) << fake_log;
  EXPECT_THAT(fake_log, HasSubstr("endpoint writer rt/cgda/summary std_msgs::msg::dds_::String_ reliable transient_local"));
}

TEST(Ros2Run, RosDomainIdPicksTheDomainAndMalformedJointStatesEndTheRunCleanly) {
  const fs::path dir = scratch("domain_and_malformed");
  const std::string domain = std::to_string(test_domain::kRosDomainId);
  // The robot on ROS_DOMAIN_ID's domain; cgda-host with no CGDA_DOMAIN.
  const std::string script =
      "unset CGDA_DOMAIN\nexport ROS_DOMAIN_ID=" + domain + "\n" + kFake + kFakeArgs + " > fake.log 2>&1 & f=$!\n" +
      kHost + " --config " + (kConfigs / "reach-ros2.toml").string() +
      " --set robot.max_velocity=2 --set strategy.tc=40 --no-dds --report ros2.json > host.log 2>&1; h=$?\n"
      "kill -TERM $f; wait $f\necho \"host exit $h\"\n"
      // A robot whose joint states turn malformed after its second move.
      + kFake + kFakeArgs + " --malformed counts --malformed-after 2 > fake-counts.log 2>&1 & f=$!\n" + kHost +
      " --config " + (kConfigs / "reach-ros2.toml").string() +
      " --set robot.max_velocity=2 --no-dds > counts.log 2>&1; echo \"counts exit $?\"\n"
      "kill -TERM $f; wait $f\n" +
      kFake + kFakeArgs + " --malformed nan --malformed-after 1 > fake-nan.log 2>&1 & f=$!\n" + kHost + " --config " +
      (kConfigs / "reach-ros2.toml").string() + " --set robot.max_velocity=2 --no-dds > nan.log 2>&1; echo \"nan exit $?\"\n"
      "kill -TERM $f; wait $f\n";
  const auto result = run_script(dir, script, 90);
  const std::string host_log = read(dir / "host.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << read(dir / "fake.log");
  EXPECT_GT(json::parse(read(dir / "ros2.json")).at("steps").size(), 0u);

  // A clear error naming the topic, exit status 1: no crash, no hang.
  const std::string counts = read(dir / "counts.log"), nan = read(dir / "nan.log");
  EXPECT_THAT(result.output, HasSubstr("counts exit 1")) << counts;
  EXPECT_THAT(counts, HasSubstr("'/joint_states' (DDS topic rt/joint_states) sent a JointState with 9 names but 8 positions"));
  EXPECT_THAT(result.output, HasSubstr("nan exit 1")) << nan;
  EXPECT_THAT(nan, HasSubstr("a JointState with joint 'waist_yaw' at nan (not a finite position)"));
  EXPECT_THAT(counts + nan, Not(HasSubstr("Segmentation")));
}

}  // namespace
}  // namespace cgda::ros2
