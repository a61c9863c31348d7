#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/strategy.h"

namespace cgda {
namespace {

TEST(StrategySettings, DefaultsAreThePapers) {
  const auto config = Config::parse("", "strategy.toml");
  const auto s = StrategySettings::read(config);
  EXPECT_EQ(s.termination.max_generations, 300);
  EXPECT_EQ(s.termination.max_stagnation, 75);
  EXPECT_EQ(s.termination.target_fitness, 0.0);
  EXPECT_EQ(s.otc, 30);
  EXPECT_FALSE(s.scale_by.has_value());
  EXPECT_FALSE(s.window.has_value());
  EXPECT_FALSE(s.reinitialise);
  EXPECT_FALSE(s.skip_futile_moves);
  EXPECT_FALSE(s.max_move_deg.has_value());
  EXPECT_FALSE(s.persist_to_goal);
}

TEST(StrategySettings, ReadsEveryKeySoAnyStrategyAcceptsTheTable) {
  const auto config = Config::parse(
      "tc = 100\ntcf = 20\ntarget_fitness = 0.5\notc = 10\nscale_by = 4\nreinitialise = true\nwindow = 2\n"
      "skip_futile_moves = true\nmax_move_deg = 12.5\npersist_to_goal = true\n",
      "strategy.toml");
  const auto s = StrategySettings::read(config);
  EXPECT_NO_THROW(config.check_all_used());
  EXPECT_EQ(s.termination.max_generations, 100);
  EXPECT_EQ(s.termination.max_stagnation, 20);
  EXPECT_EQ(s.otc, 10);
  EXPECT_EQ(s.scale_by, 4);
  EXPECT_EQ(s.window, 2);
  EXPECT_TRUE(s.reinitialise);
  EXPECT_TRUE(s.skip_futile_moves);
  EXPECT_EQ(s.max_move_deg, 12.5);
  EXPECT_TRUE(s.persist_to_goal);
}

TEST(StrategySettings, BadValuesNameTheKey) {
  for (const char* bad : {"otc = 0", "tc = -1", "tcf = 0", "window = 0", "scale_by = 0", "reinitialise = 3",
                          "max_move_deg = 0", "max_move_deg = -3", "max_move_deg = nan", "max_move_deg = inf"}) {
    try {
      StrategySettings::read(Config::parse(bad, "strategy.toml"));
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
