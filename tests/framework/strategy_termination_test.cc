#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/plan.h"
#include "cgda/strategy.h"
#include "test_files.h"

namespace cgda {
namespace {

using ::testing::HasSubstr;
using test::error_of;

TEST(ReadTermination, DefaultsAreThePapers) {
  const auto config = Config::parse("", "strategy.toml");
  const Termination t = read_termination(config);
  EXPECT_EQ(t.max_generations, 300);
  EXPECT_EQ(t.max_stagnation, 75);
  EXPECT_EQ(t.target_fitness, 0.0);
}

TEST(ReadTermination, ReadsOnlyTheTerminationKeys) {
  const auto config = Config::parse("tc = 100\ntcf = 20\ntarget_fitness = 0.5\nwindow = 2\n", "strategy.toml");
  const Termination t = read_termination(config);
  EXPECT_EQ(t.max_generations, 100);
  EXPECT_EQ(t.max_stagnation, 20);
  EXPECT_EQ(t.target_fitness, 0.5);
  // A strategy's own keys are the strategy's to read: left unread here.
  EXPECT_THAT(error_of([&] { config.check_all_used(); }), HasSubstr("key 'window': unknown key"));
}

TEST(ReadTermination, DeclaresWhatItReads) {
  std::vector<std::string> names;
  for (const auto& k : termination_keys()) names.push_back(k.name);
  EXPECT_EQ(names, (std::vector<std::string>{"tc", "tcf", "target_fitness"}));
  EXPECT_EQ(termination_keys()[0].default_value, "300");
  EXPECT_EQ(termination_keys()[1].default_value, "75");
}

TEST(GoalByGoalOptions, ReadsScaleByAndReinitialise) {
  const auto defaults = read_keys<GoalByGoalOptions>(Config::parse("", "strategy.toml"));
  EXPECT_FALSE(defaults.scale_by.has_value());
  EXPECT_FALSE(defaults.reinitialise);
  EXPECT_EQ(defaults.per_goal(10).max_generations, 30);  // tc / n
  const auto config = Config::parse("tc = 100\nscale_by = 4\nreinitialise = true\n", "strategy.toml");
  const auto o = read_keys<GoalByGoalOptions>(config);
  EXPECT_NO_THROW(config.check_all_used());
  EXPECT_EQ(o.scale_by, 4);
  EXPECT_TRUE(o.reinitialise);
  EXPECT_EQ(o.per_goal(10).max_generations, 25);
}

TEST(ReadTermination, BadValuesNameTheKey) {
  for (const char* bad : {"tc = -1", "tcf = 0", "target_fitness = \"x\"", "scale_by = 0", "reinitialise = 3"}) {
    try {
      read_keys<GoalByGoalOptions>(Config::parse(bad, "strategy.toml"));
      FAIL() << bad;
    } catch (const Error& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find(' '));
      EXPECT_THAT(e.what(), ::testing::HasSubstr(key)) << bad;
      EXPECT_THAT(e.what(), ::testing::HasSubstr("strategy.toml:1")) << bad;
    }
  }
}

TEST(CheckContext, NamesTheStrategyAndWhatIsMissing) {
  Context empty;
  try {
    check_context(empty, "fte");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("fte: the context lacks"));
  }
}

}  // namespace
}  // namespace cgda
