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

// A key in both the shared table and the plugin's own sub-table is said
// twice: an error naming both places, never one value silently ignored.
TEST_F(PluginTableTest, AKeyInBothTheTableAndTheSubTableIsAnErrorNamingBoth) {
  const Config config =
      Config::parse("[strategy]\nplugin = \"oet\"\ntc = 300\n[strategy.oet]\ntc = 90\n", "run.toml");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::strategy, config.section("strategy")); }),
              AllOf(HasSubstr("run.toml:3:1: key 'strategy.tc': also given as 'strategy.oet.tc'"),
                    HasSubstr("(run.toml:5:1: key 'strategy.oet.tc')"), HasSubstr("give the key in one table")));
  // A sub-table of a plugin that does not run holds its own keys: no clash.
  const Config other =
      Config::parse("[strategy]\nplugin = \"iet\"\ntc = 300\n[strategy.oet]\ntc = 90\n", "run.toml");
  EXPECT_EQ(plugin_table(loader_, PluginKind::strategy, other.section("strategy")).get_int("tc"), 300);
}

// The same after `extends`: the files make one config first.
TEST_F(PluginTableTest, AKeyInBothTablesAcrossExtendsIsAnError) {
  const test::TempDir dir;
  dir.write("base.toml", "[optimizer]\nplugin = \"sst\"\n[optimizer.sst]\ntournament = 3\n");
  const Config config =
      Config::load(dir.write("run.toml", "extends = \"base.toml\"\n[optimizer]\ntournament = 4\n"));
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::optimizer, config.section("optimizer")); }),
              AllOf(HasSubstr("key 'optimizer.tournament': also given as 'optimizer.sst.tournament'"),
                    HasSubstr("base.toml")));
}

// A --set of one copy is this run's word: it wins and is checked like any
// value, so an out-of-range --set is refused, never ignored.
TEST_F(PluginTableTest, ASetOfTheSharedKeyWinsOverTheSubTableAndIsChecked) {
  const char* text = "[optimizer]\nplugin = \"sst\"\n[optimizer.sst]\ntournament = 3\n";
  Config config = Config::parse(text, "run.toml");
  config.set("optimizer.tournament", "4");
  const Config own = plugin_table(loader_, PluginKind::optimizer, config.section("optimizer"));
  EXPECT_EQ(own.get_int("tournament"), 4);
  EXPECT_NO_THROW(config.check_all_used());

  Config bad = Config::parse(text, "run.toml");
  bad.set("optimizer.tournament", "-1");
  const Config bad_own = plugin_table(loader_, PluginKind::optimizer, bad.section("optimizer"));
  EXPECT_THAT(error_of([&] { bad_own.get_int("tournament", 2, 2, 1000); }),
              AllOf(HasSubstr("--set optimizer.tournament"), HasSubstr("-1")));

  // A --set of the sub-table's copy wins over the shared one.
  Config own_set = Config::parse("[optimizer]\nplugin = \"sst\"\ntournament = 3\n", "run.toml");
  own_set.set("optimizer.sst.tournament", "5");
  EXPECT_EQ(plugin_table(loader_, PluginKind::optimizer, own_set.section("optimizer")).get_int("tournament"), 5);
  EXPECT_NO_THROW(own_set.check_all_used());

  // Both given with --set: said twice again.
  Config both = Config::parse(text, "run.toml");
  both.set("optimizer.tournament", "4");
  both.set("optimizer.sst.tournament", "5");
  EXPECT_THAT(error_of([&] { plugin_table(loader_, PluginKind::optimizer, both.section("optimizer")); }),
              AllOf(HasSubstr("--set optimizer.tournament: also given as 'optimizer.sst.tournament' (--set "),
                    HasSubstr("or --set it once")));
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
