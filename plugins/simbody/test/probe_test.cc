// cgda-probe (docs/cli.md) as a user runs it: the mind at a known pose of
// the iron run (its board is a compliant_surface) against the simulator's
// own figures, force against depth on the table world's rigid_box against
// SimbodySimulator::press, and the exit codes and messages of what a user
// gets wrong.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "arm_pose.h"
#include "simbody_simulator.h"
#include "test_files.h"

namespace cgda::sim {
namespace {

namespace fs = std::filesystem;
using test::kDeg;
const fs::path kRepo = CGDA_SOURCE_DIR;
const fs::path kProbe = fs::path(CGDA_BINARY_DIR) / "bin" / "cgda-probe";
const fs::path kIron = kRepo / "configs/iron.toml";
const fs::path kTable = kRepo / "tests/data/probe/table.toml";

cgda::test::CommandResult probe(const std::vector<std::string>& args) {
  std::string cmd = cgda::test::shell_quote(kProbe.string());
  for (const auto& a : args) cmd += " " + cgda::test::shell_quote(a);
  const fs::path dir = fs::temp_directory_path() / ("cgda_probe_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto r = cgda::test::run_command(cmd, dir);
  fs::remove_all(dir);
  return r;
}

TEST(SimbodyProbe, HelpAndVersionExitZero) {
  const auto help = probe({"--help"});
  EXPECT_EQ(help.status, 0) << help.err;
  for (const char* o : {"--config", "--urdf", "--joints", "--deg", "--press", "--depths", "--tool", "--json"})
    EXPECT_NE(help.out.find(o), std::string::npos) << o;
  const auto version = probe({"--version"});
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("cgda-probe ", 0), 0u) << version.out;
}

// --urdf: the model as cgda reads it, against the URDF's own text: TEO's 8
// revolute joints with their limits in degrees, its one chain, and a
// continuous joint taken as one turn each way. Links come from the file in
// document order; the simulator builds the same chain.
TEST(SimbodyProbe, AUrdfIsCheckedAndItsJointsChainsAndMassesPrinted) {
  const auto r = probe({"--urdf", (kRepo / "configs/teo/teo.urdf").string(), "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["root"], "waist");
  ASSERT_EQ(j["joints"].size(), 8u);
  EXPECT_EQ(j["joints"][5]["name"], "r_elbow_pitch");
  EXPECT_EQ(j["joints"][5]["type"], "revolute");
  // Its <limit> in configs/teo/teo.urdf, in degrees.
  EXPECT_NEAR(j["joints"][5]["lower_rad"].get<double>() / kDeg, -10.0, 1e-3);
  EXPECT_NEAR(j["joints"][5]["upper_rad"].get<double>() / kDeg, 100.0, 1e-3);
  ASSERT_EQ(j["chains"].size(), 1u);
  EXPECT_EQ(j["chains"][0]["to"], "r_wrist_pitch_link");
  EXPECT_EQ(j["chains"][0]["joints"].size(), 8u);
  const SimbodySimulator sim(kRepo / "configs/teo/teo.urdf", kRepo / "configs/worlds/paint.toml", false);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(j["chains"][0]["joints"][k], sim.joint_names()[k]);

  const fs::path dir = fs::temp_directory_path() / ("cgda_probe_urdf_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string urdf = cgda::test::read_file(kRepo / "configs/teo/teo.urdf");
  const std::string revolute = "<joint name=\"r_wrist_yaw\" type=\"revolute\">";
  ASSERT_NE(urdf.find(revolute), std::string::npos);
  urdf.replace(urdf.find(revolute), revolute.size(), "<joint name=\"r_wrist_yaw\" type=\"continuous\">");
  std::ofstream(dir / "continuous.urdf") << urdf;
  const auto c = probe({"--urdf", (dir / "continuous.urdf").string()});
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_THAT(c.out, testing::HasSubstr("| r_wrist_yaw | continuous | r_elbow_pitch_link -> r_wrist_yaw_link | "
                                        "[0, 0, -1] | -180.00 | 180.00 |"));
  const auto missing = probe({"--urdf", (dir / "none.urdf").string()});
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.err, testing::HasSubstr("none.urdf"));
  const auto both = probe({"--urdf", (dir / "continuous.urdf").string(), "--config", kIron.string()});
  EXPECT_EQ(both.status, 2);
  fs::remove_all(dir);
}

// The iron's pressing posture: what the mind computes there is what the
// simbody simulator of the same world gives at the same joints, in degrees
// or radians, by gene joints or every joint.
TEST(SimbodyProbe, APoseOfTheIronRunGivesTheMindsFeaturesAndContactForce) {
  const auto r = probe({"--config", kIron.string(), "--joints=-15,-23,26", "--deg", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);

  SimbodySimulator sim(kRepo / "configs/teo/teo.urdf", kRepo / "configs/worlds/iron.toml");
  const std::vector<double> q = test::arm(sim, -15, -23, 26);  // the other joints as [genes] holds them: the world's start
  sim.move(q);
  const Eigen::Vector3d p = sim.tool_position();
  const Wrench w = sim.wrench();

  EXPECT_EQ(j["feature_order"], (std::vector<std::string>{"ee_x", "ee_y", "ee_z", "fz"}));
  EXPECT_NEAR(j["features"]["ee_x"].get<double>(), p.x(), 1e-9);
  EXPECT_NEAR(j["features"]["ee_y"].get<double>(), p.y(), 1e-9);
  EXPECT_NEAR(j["features"]["ee_z"].get<double>(), p.z(), 1e-9);
  EXPECT_NEAR(j["features"]["fz"].get<double>(), w[2], 1e-9);
  EXPECT_LT(w[2], -10.0);  // the posture presses the board: the hand pushes down
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["tool"]["xyz_m"][k].get<double>(), p[k], 1e-12);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(j["wrench"][k].get<double>(), w[static_cast<std::size_t>(k)], 1e-9);
  EXPECT_NEAR(j["contact_force_n"][2].get<double>(), w[2] - sim.world().sensor->force_offset.z(), 1e-9);
  EXPECT_TRUE(j["inside_limits"].get<bool>());
  EXPECT_TRUE(j["reach"].is_null());  // the iron world has no [reach]
  ASSERT_EQ(j["joints"].size(), q.size());
  for (std::size_t k = 0; k < q.size(); ++k) EXPECT_NEAR(j["joints"][k]["value_deg"].get<double>(), q[k] / kDeg, 1e-9);

  // The same pose in radians, and as every joint of the simulator.
  std::string rad = fmt::format("--joints={},{},{}", -15 * kDeg, -23 * kDeg, 26 * kDeg), all = "--joints=";
  for (std::size_t k = 0; k < q.size(); ++k) all += fmt::format("{}{}", k ? "," : "", q[k]);
  for (const std::string& joints : {rad, all}) {
    const auto again = probe({"--config", kIron.string(), joints, "--json"});
    ASSERT_EQ(again.status, 0) << again.err;
    const auto k = nlohmann::json::parse(again.out);
    EXPECT_NEAR(k["features"]["fz"].get<double>(), w[2], 1e-9) << joints;
    EXPECT_NEAR(k["features"]["ee_z"].get<double>(), p.z(), 1e-12) << joints;
  }

  // The text: tables a user reads.
  const auto text = probe({"--config", kIron.string(), "--joints=-15,-23,26", "--deg"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("| fz | "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("inside the joint limits: yes"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("the world has no [reach] table"), std::string::npos) << text.out;
}

TEST(SimbodyProbe, APoseOutsideTheLimitsOrTheReachBoxIsSaidSo) {
  const auto iron = probe({"--config", kIron.string(), "--joints=-80,-23,26", "--deg", "--json"});
  ASSERT_EQ(iron.status, 0) << iron.err;
  EXPECT_FALSE(nlohmann::json::parse(iron.out)["inside_limits"].get<bool>());
  // The paint world has a [reach] box: shoulder pitch [-45, 15] deg.
  const auto paint = probe({"--config", (kRepo / "configs/paint.toml").string(), "--joints=30,-30,50", "--deg"});
  ASSERT_EQ(paint.status, 0) << paint.err;
  EXPECT_NE(paint.out.find("inside the reach box: no (r_shoulder_pitch 30.000 not in [-45, 15] deg)"), std::string::npos)
      << paint.out;
  EXPECT_NE(paint.out.find("| painted_percent | "), std::string::npos) << paint.out;
  EXPECT_NE(paint.out.find("the world has no wrist sensor"), std::string::npos) << paint.out;
}

TEST(SimbodyProbe, PressingTheTableGivesTheSimulatorsForceAgainstDepth) {
  const auto r = probe({"--config", kTable.string(), "--press", "table", "--depths", "0:0.05:0.005", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["type"], "rigid_box");
  EXPECT_EQ(j["tool"], "sole");
  SimbodySimulator sim(kRepo / "configs/teo/teo.urdf", kRepo / "tests/data/probe/table-world.toml");
  std::vector<double> depths;
  for (int k = 0; k <= 10; ++k) depths.push_back(0.005 * k);
  const auto press = sim.press("table", depths);
  ASSERT_EQ(j["samples"].size(), depths.size());
  for (std::size_t k = 0; k < depths.size(); ++k) {
    EXPECT_NEAR(j["samples"][k]["depth_m"].get<double>(), depths[k], 1e-12);
    EXPECT_NEAR(j["samples"][k]["force_n"].get<double>(), press.samples[k].normal_n, 1e-9);
    if (k > 0) {
      EXPECT_GT(j["samples"][k]["force_n"].get<double>(), j["samples"][k - 1]["force_n"].get<double>());
    }
  }
  // The text is a Markdown table, one row per depth.
  const auto text = probe({"--config", kTable.string(), "--press", "table", "--depths", "0:0.01:0.005"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find(fmt::format("| 5.0 | {:.3f} |", press.samples[1].normal_n)), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("| depth [mm] | force [N] |"), std::string::npos) << text.out;
}

// Usage errors exit 2 and name the option and what was wrong.
TEST(SimbodyProbe, WrongInputExitsTwoNamingWhatIsWrong) {
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::string iron = kIron.string(), table = kTable.string();
  const std::vector<Case> cases = {
      {{"--config", iron, "--joints=1,2"},
       "--joints: expected 3 values (the gene joints r_shoulder_pitch, r_shoulder_roll, r_elbow_pitch) or 8"},
      {{"--config", iron, "--joints=1,x,2"}, "--joints: expected comma-separated finite numbers, found 'x'"},
      {{"--config", table, "--press", "desk"}, "--press desk: world "},
      {{"--config", table, "--press", "desk"}, "has no object named 'desk'; its objects: table, ball, sole"},
      {{"--config", table, "--press", "sole"}, "is fixed to link 'r_wrist_pitch_link'"},
      {{"--config", (kRepo / "configs/paint.toml").string(), "--press", "wall"}, "has no contact shape"},
      {{"--config", table, "--press", "table", "--depths", "0:0.05"}, "--depths: expected START:STOP:STEP"},
      {{"--config", table, "--press", "table", "--depths", "0:0.05:0"}, "--depths: expected STOP >= START and STEP > 0"},
      {{"--config", table, "--press", "table", "--depths", "0.05:0:0.01"}, "--depths: expected STOP >= START"},
      {{"--config", table, "--press", "table", "--depths", "0:0.05:1e-9"}, "--depths: expected at most 10000 depths"},
      {{"--config", table, "--press", "table", "--depths", "a:b:c"}, "--depths: expected START:STOP:STEP"},
      {{"--config", table, "--press", "ball", "--tool", "table"}, "object 'table' (rigid_box) has no contact sphere to press with"},
      {{"--config", iron}, "expected --joints or --press"},
      {{"--config", iron, "--joints=1,2,3", "--press", "board"}, "excludes"},
      {{"--config", iron, "--press", "board", "--deg"}, "--deg requires --joints"},
      {{"--joints=1,2,3"}, "--config is required"},
      {{"--config", "no-such.toml", "--press", "board"}, "no-such.toml"},
      {{"--config", iron, "--press", "board", "--frobnicate"}, "unknown option '--frobnicate'"},
  };
  for (const Case& c : cases) {
    std::string line;
    for (const auto& a : c.args) line += a + " ";
    SCOPED_TRACE(line);
    const auto r = probe(c.args);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(r.err.rfind("cgda-probe: error: ", 0), 0u) << r.err;
  }
}

}  // namespace
}  // namespace cgda::sim
