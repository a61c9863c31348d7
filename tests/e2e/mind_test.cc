// Features in the mind, end to end on the real configs: every feature plugin
// can serve mental execution from what the simulator senses, the host picks
// the simulator's state by name unless told otherwise, and a run whose
// features read what the robot or the simulator cannot give is refused when
// it is assembled.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/host.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";

Host host(const std::string& config, std::vector<std::string> overrides) {
  HostOptions options;
  options.overrides = std::move(overrides);
  return Host::from_config(kConfigs / config, options);
}

// A three-goal action model of one feature, in a folder of its own.
std::string model_of(const std::string& feature) {
  const fs::path dir = fs::temp_directory_path() / "cgda-mind-test";
  fs::create_directories(dir);
  const fs::path model = dir / (feature + ".txt");
  std::ofstream(model) << "# features: " << feature << "\n0.0\n-0.5\n-1.0\n";
  return "action.model=\"" + model.string() + "\"";
}

std::string error_of(const std::string& config, std::vector<std::string> overrides) {
  try {
    host(config, std::move(overrides));
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Mind, TheSimulatorsStateServesTheFeaturesItNames) {
  const Host h = host("iron.toml", {});
  ASSERT_EQ(h.feature_paths().size(), 2u);
  EXPECT_TRUE(h.feature_paths()[0].mind_by_simulator);
  EXPECT_TRUE(h.feature_paths()[1].mind_by_simulator);
  EXPECT_EQ(h.feature_paths()[1].names, std::vector<std::string>{"fz"});
  EXPECT_TRUE(h.feature_paths()[1].needs.wrench);
}

// The feature plugins' own code (forward kinematics of the URDF; the wrench
// the simulator senses) in the mind gives the very run the simulator's state
// gives: two independent computations of the same features agree bit for bit.
TEST(Mind, FeaturePluginsInTheMindGiveTheSameRunAsTheSimulatorsState) {
  for (const char* strategy : {"iet", "oet"}) {
    const std::string s = std::string("strategy.plugin=") + strategy;
    Host by_state = host("iron.toml", {s});
    Host by_plugin = host("iron.toml", {s, "features[0].mind=plugin", "features[1].mind=plugin"});
    ASSERT_FALSE(by_plugin.feature_paths()[0].mind_by_simulator);
    ASSERT_FALSE(by_plugin.feature_paths()[1].mind_by_simulator);
    const RunReport a = by_state.run();
    const RunReport b = by_plugin.run();
    ASSERT_FALSE(a.steps.empty()) << strategy;
    EXPECT_EQ(a.evaluations, b.evaluations) << strategy;
    ASSERT_EQ(a.steps.size(), b.steps.size()) << strategy;
    for (std::size_t i = 0; i < a.steps.size(); ++i)
      for (Eigen::Index j = 0; j < a.steps[i].features.size(); ++j)
        EXPECT_EQ(a.steps[i].features[j], b.steps[i].features[j]) << strategy << " step " << i << " feature " << j;
    ASSERT_TRUE(a.discrepancy && b.discrepancy);
    EXPECT_EQ(*a.discrepancy, *b.discrepancy) << strategy;
  }
}

// The issue's own example: a torque axis as the action's feature. Before,
// no strategy could use it ("the mental simulator cannot report feature
// 'tx' from its state"); simbody now reports every wrench axis of its
// sensor, and the two paths agree in the probe states.
TEST(Mind, ATorqueAxisServesTheMind) {
  Host h = host("iron.toml", {model_of("tx"), "action.scales=[1.0]", "action.tolerance=[0.1]", "action.units=[\"N m\"]",
                              "features=[{plugin=\"wrench_axis\",axis=\"tx\"}]", "strategy.plugin=iet"});
  ASSERT_EQ(h.feature_paths().size(), 1u);
  EXPECT_TRUE(h.feature_paths()[0].mind_by_simulator);
  const RunReport r = h.run();
  ASSERT_FALSE(r.steps.empty());
  ASSERT_TRUE(r.discrepancy.has_value());
  EXPECT_TRUE(std::isfinite(*r.discrepancy));
}

// The elbow's position, a feature no simulator names: its plugin serves
// the mind, and OET uses it like any other.
const std::string kElbow =
    "features=[{plugin=\"ee_position\",model=\"teo/teo.urdf\",link=\"r_elbow_pitch_link\","
    "names=[\"elbow_x\",\"elbow_y\",\"elbow_z\"]}]";

std::string elbow_model() {
  const fs::path dir = fs::temp_directory_path() / "cgda-mind-test";
  fs::create_directories(dir);
  const fs::path model = dir / "elbow.txt";
  // The elbow sits near (0.0, -0.35, 0.0) in the iron start pose: ask it to
  // come forward 4 cm and back.
  std::ofstream(model) << "# features: elbow_x elbow_y elbow_z\n0.02 -0.34 -0.05\n0.06 -0.34 -0.05\n0.02 -0.34 -0.05\n";
  return "action.model=\"" + model.string() + "\"";
}

TEST(Mind, AFeatureTheSimulatorDoesNotNameServesTheMindThroughItsPlugin) {
  Host h = host("iron.toml", {elbow_model(), "action.scales=[1.0,1.0,1.0]", "action.tolerance=[0.03,0.03,0.03]", "action.units=[\"m\",\"m\",\"m\"]",
                              kElbow, "strategy.plugin=iet"});
  ASSERT_EQ(h.feature_paths().size(), 1u);
  EXPECT_FALSE(h.feature_paths()[0].mind_by_simulator);
  const RunReport r = h.run();
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.feature_names, (std::vector<std::string>{"elbow_x", "elbow_y", "elbow_z"}));
  ASSERT_TRUE(r.discrepancy.has_value());
  EXPECT_TRUE(std::isfinite(*r.discrepancy));
  EXPECT_GT(r.evaluations, 0);
}

// ee_position configured for the elbow but keeping the default names: the
// simulator's ee_x is the world's tool, another point. The probe tells them
// apart and the plugin serves the mind, with a warning.
TEST(Mind, ASimulatorNameThatMeansAnotherPointIsNotTrusted) {
  Host h = host("iron.toml",
                {"features=[{plugin=\"ee_position\",model=\"teo/teo.urdf\",link=\"r_elbow_pitch_link\"},"
                 "{plugin=\"wrench_axis\",axis=\"fz\"}]"});
  ASSERT_EQ(h.feature_paths().size(), 2u);
  EXPECT_FALSE(h.feature_paths()[0].mind_by_simulator);
  EXPECT_TRUE(h.feature_paths()[1].mind_by_simulator);
  std::string warnings;
  for (const auto& w : h.warnings()) warnings += w + "\n";
  EXPECT_THAT(warnings, AllOf(HasSubstr("features[0]"), HasSubstr("'ee_x' is"), HasSubstr("the plugin serves the mind")));
}

TEST(Mind, PaintedAreaInTheMindSeesWhatTheSimulatorCounts) {
  // Vision in the mind: every evaluation renders the camera image and finds
  // the painted cells in it. The paint run is the one the state gives.
  Host by_state = host("paint.toml", {"strategy.plugin=iet"});
  Host by_plugin = host("paint.toml", {"strategy.plugin=iet", "features[0].mind=plugin"});
  ASSERT_FALSE(by_plugin.feature_paths()[0].mind_by_simulator);
  EXPECT_TRUE(by_plugin.feature_paths()[0].needs.image);
  const RunReport a = by_state.run();
  const RunReport b = by_plugin.run();
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_TRUE(a.discrepancy && b.discrepancy);
  EXPECT_EQ(*a.discrepancy, *b.discrepancy);
}

// Vision in the mind on three threads: each worker's clone renders with
// noise of its own, restarted with the state it copies, so the run is the
// one of one thread (with a shared generator it would depend on which
// clone rendered first).
TEST(Mind, VisionInTheMindOnThreeThreadsGivesTheRunOfOne) {
  for (const char* strategy : {"oet"}) {
    const std::string s = std::string("strategy.plugin=") + strategy;
    const RunReport one = host("paint-de.toml", {s, "features[0].mind=plugin"}).run();
    const RunReport three = host("paint-de.toml", {s, "features[0].mind=plugin", "optimizer.threads=3"}).run();
    EXPECT_GT(one.evaluations, 100) << strategy;
    EXPECT_EQ(three.evaluations, one.evaluations) << strategy;
    ASSERT_EQ(three.steps.size(), one.steps.size()) << strategy;
    for (std::size_t i = 0; i < one.steps.size(); ++i)
      EXPECT_EQ(three.steps[i].move.joints_rad, one.steps[i].move.joints_rad) << strategy << " move " << i + 1;
    ASSERT_TRUE(one.discrepancy && three.discrepancy);
    EXPECT_EQ(*three.discrepancy, *one.discrepancy) << strategy;
  }
}

// A vision plugin that misreads paint (it never finds a cell saturated
// enough) agrees with the simulator on a clean wall and disagrees as soon
// as the brush paints: the probe's moves are chosen to paint, so it is
// caught at assembly, said, and serves the mind; the shipped one agrees.
TEST(Mind, AVisionPluginThatMisreadsPaintIsCaughtByAProbeStateWithPaint) {
  Host misreads = host("paint.toml", {"features[0].saturation_threshold=254"});
  ASSERT_EQ(misreads.feature_paths().size(), 1u);
  EXPECT_FALSE(misreads.feature_paths()[0].mind_by_simulator);
  std::string warnings;
  for (const auto& w : misreads.warnings()) warnings += w + "\n";
  EXPECT_THAT(warnings, AllOf(HasSubstr("features[0].plugin"), HasSubstr("'painted_percent' is"),
                              HasSubstr("but 0 by the plugin after probe move"), HasSubstr("the plugin serves the mind")));
  Host shipped = host("paint.toml", {});
  EXPECT_TRUE(shipped.feature_paths()[0].mind_by_simulator);
  for (const auto& w : shipped.warnings()) EXPECT_THAT(w, ::testing::Not(HasSubstr("'painted_percent' is")));
}

TEST(Mind, AskingForTheSimulatorsStateItDoesNotHaveIsAnError) {
  std::string elbow = kElbow;
  elbow.insert(elbow.size() - 2, ",mind=\"simulator\"");
  const std::string e =
      error_of("iron.toml", {elbow_model(), "action.scales=[1.0,1.0,1.0]", "action.tolerance=[0.03,0.03,0.03]", "action.units=[\"m\",\"m\",\"m\"]", elbow});
  EXPECT_THAT(e, AllOf(HasSubstr("features[0].mind"), HasSubstr("does not report (elbow_x, elbow_y, elbow_z)"),
                       HasSubstr("fz")));
}

TEST(Mind, AFeatureReadingWhatTheRobotDoesNotGiveIsRefusedAtAssembly) {
  // The paint world has no force/torque sensor.
  const std::string e = error_of("paint.toml", {"features=[{plugin=\"wrench_axis\",axis=\"fz\"}]", model_of("fz")});
  EXPECT_THAT(e, AllOf(HasSubstr("features[0]"), HasSubstr("wrench_axis"), HasSubstr("reads a wrench"),
                       HasSubstr("robot 'simulated' does not give")));
}

TEST(Mind, AMindValueOutsideTheChoicesNamesThem) {
  const std::string e = error_of("iron.toml", {"features[1].mind=\"brain\""});
  EXPECT_THAT(e, AllOf(HasSubstr("features[1].mind"), HasSubstr("auto"), HasSubstr("plugin")));
}

}  // namespace
}  // namespace cgda
