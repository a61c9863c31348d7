// cgda-jog against cgda-world, alone in a network namespace of their own:
// driven under tmux as a person would, its keys move the simulated arm's
// joint by the step asked and the tool point along the axis asked (checked
// on the joint states cgda-echo reads, through the world's own kinematics);
// driven by a script, its lines do the same, say what they sent, and
// refuse what is not a command.
#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cgda/config.h"
#include "cgda/plugin.h"
#include "cgda/simulator.h"
#include "domain_ids.h"
#include "process_helpers.h"
#include "test_files.h"

namespace cgda::dds {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;
const std::string kSource = CGDA_SOURCE_DIR;
const std::string kWorldConfig = kSource + "/configs/paint-world.toml";
constexpr double kDeg = M_PI / 180;

// The last JointState sample cgda-echo wrote into `file`.
json state_in(const std::filesystem::path& file) {
  const auto lines = test::lines_of(test::read(file));
  if (lines.empty()) return json::object();
  return json::parse(lines.back());
}

double joint_of(const json& state, const std::string& joint) {
  const auto& names = state.at("names");
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == joint) return state.at("positions")[k].get<double>();
  ADD_FAILURE() << "no joint " << joint << " in " << state.dump();
  return NAN;
}

// The tool point of the world's own mind at the right arm's joints of `state`.
Eigen::Vector3d tool_at(const json& state) {
  const Config config = Config::load(kWorldConfig);
  const Config table = config.section("simulator");
  const auto sim = PluginLoader({std::filesystem::path(CGDA_PLUGIN_DIR)}).create<Simulator>("simbody", table);
  SensorData d;
  for (std::size_t k = 0; k < state.at("names").size(); ++k) {
    d.joint_names.push_back(state.at("names")[k]);
    d.joint_positions.push_back(state.at("positions")[k]);
  }
  sim->sync(d);
  std::vector<double> f(sim->feature_names().size());
  sim->features(f);
  return {f[0], f[1], f[2]};  // ee_x, ee_y, ee_z
}

std::string script_head(const std::filesystem::path& dir, int domain) {
  return fmt::format(
      "set -u\n"
      "cd {dir}\n"
      "ip link set lo up\n"
      "{bin}/bin/cgda-world --config {world} --domain {domain} >world.out 2>&1 &\n"
      "wpid=$!\n"
      "echo_state() {{ {bin}/bin/cgda-echo -d {domain} -n 1 -t 20 teo/rightArm/state > $1 2>>echo.err; }}\n",
      fmt::arg("dir", dir.string()), fmt::arg("bin", CGDA_BINARY_DIR), fmt::arg("world", kWorldConfig),
      fmt::arg("domain", domain));
}

TEST(CgdaJog, UnderTmuxItsKeysMoveAJointAndTheToolByTheirSteps) {
  if (const std::string why = test::why_no_network_namespace(); !why.empty()) GTEST_SKIP() << why;
  if (test::run("command -v tmux", 5).exit_code != 0) GTEST_SKIP() << "tmux is not installed (scripts/install-deps.sh)";
  const auto dir = test::scratch_dir("jog", "tmux");
  const std::string tmux = "tmux -L cgda_jog_test -f /dev/null";
  const std::string script =
      script_head(dir, test_domain::kJogTmux) +
      fmt::format(
          "{tmux} new-session -d -x 110 -y 32 '{bin}/bin/cgda-jog --config {world} --domain {domain} --part rightArm "
          "2>jog.err'\n"
          "for i in $(seq 200); do {tmux} capture-pane -p | grep -q 'tool  x' && break; sleep 0.1; done\n"
          "sleep 0.5\n"
          "echo_state before.json\n"
          "{tmux} send-keys 3 + + +\n"
          "sleep 2\n"
          "echo_state joint.json\n"
          "{tmux} send-keys z\n"
          "sleep 2\n"
          "echo_state tool.json\n"
          "{tmux} capture-pane -p > pane.txt\n"
          "{tmux} send-keys q\n"
          "sleep 0.5\n"
          "{tmux} kill-server 2>/dev/null\n"
          "kill $wpid; wait $wpid\n",
          fmt::arg("tmux", tmux), fmt::arg("bin", CGDA_BINARY_DIR), fmt::arg("world", kWorldConfig),
          fmt::arg("domain", test_domain::kJogTmux));
  test::write(dir / "jog.sh", script);
  const auto r = test::run("unshare -n sh " + (dir / "jog.sh").string(), 90);
  const std::string logs = r.output + test::read(dir / "world.out") + test::read(dir / "jog.err") +
                           test::read(dir / "echo.err") + test::read(dir / "pane.txt");
  const json before = state_in(dir / "before.json"), joint = state_in(dir / "joint.json"),
             tool = state_in(dir / "tool.json");
  ASSERT_TRUE(before.contains("positions")) << logs;
  ASSERT_TRUE(tool.contains("positions")) << logs;
  // Joint 3 of the right arm, r_shoulder_yaw, three steps of 2 degrees.
  EXPECT_NEAR(joint_of(joint, "r_shoulder_yaw") - joint_of(before, "r_shoulder_yaw"), 6 * kDeg, 0.05 * kDeg) << logs;
  EXPECT_NEAR(joint_of(joint, "r_elbow_pitch"), joint_of(before, "r_elbow_pitch"), 1e-6);
  // Then the tool 10 mm up, and nowhere else.
  const Eigen::Vector3d moved = tool_at(tool) - tool_at(joint);
  EXPECT_NEAR(moved.z(), 0.010, 0.0005) << moved.transpose() << "\n" << logs;
  EXPECT_NEAR(moved.x(), 0, 0.0005) << moved.transpose();
  EXPECT_NEAR(moved.y(), 0, 0.0005) << moved.transpose();
  // What the person saw: the part, its joints, the last step sent.
  const std::string pane = test::read(dir / "pane.txt");
  EXPECT_THAT(pane, HasSubstr("cgda-jog  rightArm on DDS domain"));
  EXPECT_THAT(pane, HasSubstr("> 3 r_shoulder_yaw"));
  EXPECT_THAT(pane, HasSubstr("last: sent tool +0 +0 +10 mm"));
}

TEST(CgdaJog, AScriptsLinesSayWhatTheySentAndRefuseTheRest) {
  if (const std::string why = test::why_no_network_namespace(); !why.empty()) GTEST_SKIP() << why;
  const auto dir = test::scratch_dir("jog", "script");
  const std::string script =
      script_head(dir, test_domain::kJogScript) +
      fmt::format(
          "echo_state before.json\n"
          "printf 'joint 4 -5\\njoint 1 500\\nwave\\njoint 9 1\\n' | {bin}/bin/cgda-jog --config {world} --domain "
          "{domain} > jog.out 2>jog.err\n"
          "echo \"exit $?\" >> jog.out\n"
          "sleep 3\n"
          "echo_state after.json\n"
          "kill $wpid; wait $wpid\n",
          fmt::arg("bin", CGDA_BINARY_DIR), fmt::arg("world", kWorldConfig), fmt::arg("domain", test_domain::kJogScript));
  test::write(dir / "jog.sh", script);
  const auto r = test::run("unshare -n sh " + (dir / "jog.sh").string(), 90);
  const std::string out = test::read(dir / "jog.out");
  const std::string logs = r.output + out + test::read(dir / "jog.err") + test::read(dir / "world.out");
  EXPECT_THAT(out, HasSubstr("sent: r_elbow_pitch -5.0 deg\n")) << logs;
  EXPECT_THAT(out, HasSubstr("sent: r_shoulder_pitch +500.0 deg (at the limit of r_shoulder_pitch)\n")) << logs;
  EXPECT_THAT(out, HasSubstr("refused: not a command: 'wave'")) << logs;
  EXPECT_THAT(out, HasSubstr("refused: not a command: 'joint 9 1'")) << logs;
  EXPECT_THAT(out, HasSubstr("exit 0")) << logs;
  const json before = state_in(dir / "before.json"), after = state_in(dir / "after.json");
  ASSERT_TRUE(after.contains("positions")) << logs;
  EXPECT_NEAR(joint_of(after, "r_elbow_pitch") - joint_of(before, "r_elbow_pitch"), -5 * kDeg, 0.05 * kDeg) << logs;
  // The shoulder went to its upper limit (the URDF's), not 500 degrees on.
  const Config config = Config::load(kWorldConfig);
  const auto sim =
      PluginLoader({std::filesystem::path(CGDA_PLUGIN_DIR)}).create<Simulator>("simbody", config.section("simulator"));
  const auto names = sim->joint_names();
  const auto at = std::find(names.begin(), names.end(), "r_shoulder_pitch") - names.begin();
  EXPECT_NEAR(joint_of(after, "r_shoulder_pitch"), sim->joint_limits()[static_cast<std::size_t>(at)].second, 1e-3)
      << logs;
}

}  // namespace
}  // namespace cgda::dds
