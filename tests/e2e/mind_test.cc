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

// A feature the simulator does not know (the wrench's torque about x) is
// served in the mind by its plugin: before, no strategy could use it ("the
// mental simulator cannot report feature 'tx' from its state").
TEST(Mind, AFeatureTheSimulatorDoesNotNameServesTheMindThroughItsPlugin) {
  Host h = host("iron.toml", {model_of("tx"), "action.scales=[1.0]",
                              "features=[{plugin=\"wrench_axis\",axis=\"tx\"}]", "strategy.plugin=iet"});
  ASSERT_EQ(h.feature_paths().size(), 1u);
  EXPECT_FALSE(h.feature_paths()[0].mind_by_simulator);
  const RunReport r = h.run();
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.feature_names, std::vector<std::string>{"tx"});
  ASSERT_TRUE(r.discrepancy.has_value());
  EXPECT_TRUE(std::isfinite(*r.discrepancy));
  EXPECT_GT(r.evaluations, 0);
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

TEST(Mind, AskingForTheSimulatorsStateItDoesNotHaveIsAnError) {
  const std::string e = error_of("iron.toml", {"features=[{plugin=\"wrench_axis\",axis=\"tx\",mind=\"simulator\"}]",
                                               "action.scales=[1.0]", model_of("tx")});
  EXPECT_THAT(e, AllOf(HasSubstr("features[0].mind"), HasSubstr("does not report (tx)"), HasSubstr("fz")));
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
