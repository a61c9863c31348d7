// plugin_table(): plugin tables checked against the reference plugins'
// declarations, and the [strategy] + [strategy.oet] layout: the plugin gets
// its table merged with its own sub-table, other plugins' sub-tables are
// checked and left alone, and a key set for another plugin is an error that
// says where it belongs.
#include "cgda/plugin.h"

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/error.h"
#include "test_files.h"

namespace cgda {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using test::error_of;

const std::filesystem::path kPlugins(CGDA_PLUGIN_DIR);
const std::filesystem::path kTestPlugins = std::filesystem::path(CGDA_BINARY_DIR) / "lib/cgda/test-plugins";

class PluginTableTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"oet", "iet", "fte", "sst", "de", "simulated"})
      if (!std::filesystem::exists(kPlugins / (std::string("libcgda_plugin_") + name + ".so")))
        GTEST_SKIP() << "reference plugin " << name << " not built";
  }
  PluginLoader loader_{{kPlugins}};
};

constexpr const char* kStrategy =
    "[strategy]\n"
    "plugin = \"oet\"\n"
    "tc = 300\n"
    "tcf = 75\n"
    "\n"
    "[strategy.oet]\n"
    "window = 1\n"
    "max_move_deg = 6.0\n"
    "\n"
    "[strategy.iet]\n"
    "scale_by = 4\n";

TEST_F(PluginTableTest, ThePluginReadsItsTableMergedWithItsSubTable) {
  const Config config = Config::parse(kStrategy, "run.toml");
  const Config own = plugin_table(loader_, PluginKind::strategy, config.section("strategy"));
  EXPECT_EQ(own.get_int("tc"), 300);
  EXPECT_EQ(own.get_int("tcf"), 75);
  EXPECT_EQ(own.get_int("window"), 1);
  EXPECT_EQ(own.get_number("max_move_deg"), 6.0);
  EXPECT_FALSE(own.has("scale_by"));  // IET's, in [strategy.iet]
  EXPECT_NO_THROW(config.check_all_used());
  // Errors point into the sub-table.
  EXPECT_THAT(error_of([&] { own.fail("window", "x"); }), HasSubstr("run.toml:7:1: key 'strategy.oet.window'"));
}

TEST_F(PluginTableTest, SwitchingThePluginLeavesTheOtherSubTablesUnread) {
  Config config = Config::parse(kStrategy, "run.toml");
  config.set("strategy.plugin", "iet");
  const Config own = plugin_table(loader_, PluginKind::strategy, config.section("strategy"));
  EXPECT_EQ(own.get_int("scale_by"), 4);
  EXPECT_EQ(own.get_int("tcf"), 75);
  EXPECT_FALSE(own.has("window"));
  own.get_int("tc");
  EXPECT_NO_THROW(config.check_all_used());  // [strategy.oet] is oet's: not unknown to iet
}

TEST_F(PluginTableTest, TheSubTableWins) {
  const Config config =
      Config::parse("[strategy]\nplugin = \"oet\"\ntc = 300\n[strategy.oet]\ntc = 90\n", "run.toml");
  const Config own = plugin_table(loader_, PluginKind::strategy, config.section("strategy"));
  EXPECT_EQ(own.get_int("tc"), 90);
  EXPECT_NO_THROW(config.check_all_used());  // the overridden tc is not an unknown key
}

TEST_F(PluginTableTest, AnotherStrategysKeyInTheTableSaysWhereItBelongs) {
  const Config config = Config::parse("[strategy]\nplugin = \"iet\"\ntc = 300\nwindow = 2\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::strategy, config.section("strategy")); }),
              AllOf(HasSubstr("run.toml:4:1: key 'strategy.window': strategy 'iet' takes no key 'window'"),
                    HasSubstr("(its keys: tc, tcf, target_fitness, scale_by, reinitialise)"),
                    HasSubstr("strategy 'oet' takes it: put it in [strategy.oet]")));
  // The same for a key in the wrong plugin's sub-table.
  const Config wrong = Config::parse("[strategy]\nplugin = \"iet\"\n[strategy.oet]\nscale_by = 2\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::strategy, wrong.section("strategy")); }),
              AllOf(HasSubstr("run.toml:4:1: key 'strategy.oet.scale_by': strategy 'oet' takes no key 'scale_by'"),
                    HasSubstr("put it in [strategy.ie] or [strategy.iet]")));
}

TEST_F(PluginTableTest, AMisspeltKeyGetsADidYouMean) {
  const Config config = Config::parse("[strategy]\nplugin = \"oet\"\n[strategy.oet]\nwindw = 2\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::strategy, config.section("strategy")); }),
              AllOf(HasSubstr("run.toml:4:1: key 'strategy.oet.windw'"), HasSubstr("did you mean 'window'?")));
  // Also in a sub-table of a plugin that is not running.
  const Config other = Config::parse("[strategy]\nplugin = \"fte\"\n[strategy.oet]\nwindw = 2\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::strategy, other.section("strategy")); }),
              AllOf(HasSubstr("key 'strategy.oet.windw': strategy 'oet' takes no key 'windw'"),
                    HasSubstr("did you mean 'window'?")));
}

TEST_F(PluginTableTest, ASubTableThatNamesNoPluginIsRefused) {
  const Config config = Config::parse("[strategy]\nplugin = \"oet\"\n[strategy.oets]\nwindow = 2\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::strategy, config.section("strategy")); }),
              AllOf(HasSubstr("run.toml:3:1: key 'strategy.oets': names no strategy plugin"),
                    HasSubstr("fte, gmr, ie, iet, oet"), HasSubstr("did you mean 'oet'?")));
  const Config kind = Config::parse("[optimizer]\nplugin = \"sst\"\n[optimizer.oet]\nwindow = 2\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::optimizer, kind.section("optimizer")); }),
              HasSubstr("key 'optimizer.oet': 'oet' is a strategy plugin, not an optimizer plugin"));
  const Config named = Config::parse("[strategy]\nplugin = \"oet\"\n[strategy.oet]\nplugin = \"iet\"\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::strategy, named.section("strategy")); }),
              HasSubstr("key 'strategy.oet.plugin': the plugin is chosen by 'strategy.plugin'"));
}

TEST_F(PluginTableTest, ATableThePluginDeclaresIsItsKey) {
  // The simulated robot's [robot.simulator] names no robot plugin: it is a
  // key of type table that the robot declares.
  const Config config = Config::parse(
      "[robot]\nplugin = \"simulated\"\n[robot.simulator]\nplugin = \"simbody\"\nmodel = \"m\"\n", "run.toml");
  const Config own = plugin_table(loader_, PluginKind::robot, config.section("robot"));
  EXPECT_TRUE(own.has("simulator"));
  const Config teo = Config::parse("[robot]\nplugin = \"teo\"\n[robot.simulator]\nplugin = \"simbody\"\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::robot, teo.section("robot")); }),
              AllOf(HasSubstr("key 'robot.simulator': names no robot plugin"),
                    HasSubstr("robot 'teo' takes no table 'simulator'")));
}

TEST_F(PluginTableTest, OptimizerSubTablesLetThePluginBeSwitched) {
  Config config = Config::parse(
      "[optimizer]\nplugin = \"sst\"\npopulation = 10\n[optimizer.sst]\ntournament = 3\n", "run.toml");
  config.set("optimizer.plugin", "de");
  const Config own = plugin_table(loader_, PluginKind::optimizer, config.section("optimizer"));
  EXPECT_EQ(own.get_int("population"), 10);
  EXPECT_NO_THROW(config.check_all_used());
  const Config flat = Config::parse("[optimizer]\nplugin = \"de\"\ntournament = 3\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::optimizer, flat.section("optimizer")); }),
              AllOf(HasSubstr("run.toml:3:1: key 'optimizer.tournament': optimizer 'de' takes no key 'tournament'"),
                    HasSubstr("optimizer 'sst' takes it: put it in [optimizer.sst]")));
}

TEST_F(PluginTableTest, FeatureKeysBelongInTheirOwnTable) {
  if (!std::filesystem::exists(kPlugins / "libcgda_plugin_wrench_axis.so")) GTEST_SKIP() << "features not built";
  const Config config = Config::parse("[[features]]\nplugin = \"wrench_axis\"\nmodel = \"teo.urdf\"\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::feature, config.get_tables("features")[0]); }),
              AllOf(HasSubstr("run.toml:3:1: key 'features[0].model': feature 'wrench_axis' takes no key 'model'"),
                    HasSubstr("(its keys: axis)"),
                    HasSubstr("feature 'ee_position' takes it: put it in a [[features]] table with plugin = "
                              "\"ee_position\"")));
}

TEST_F(PluginTableTest, AnUnknownPluginIsTheLoadersError) {
  const Config config = Config::parse("[strategy]\nplugin = \"oat\"\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::strategy, config.section("strategy")); }),
              AllOf(HasSubstr("run.toml:2:1: key 'strategy.plugin'"), HasSubstr("no strategy plugin named 'oat'"),
                    HasSubstr("did you mean 'oet'?")));
}

}  // namespace
}  // namespace cgda
