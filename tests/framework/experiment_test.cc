// cgda/experiment.h's pieces that need no process: a report read back from
// its JSON, grid axes and their combinations, seed ranges.
#include "cgda/experiment.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/host.h"
#include "cgda/host_report.h"
#include "test_files.h"

namespace cgda::experiment {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test::error_of;

// The reports of other processes reach the table through their JSON: read
// back, a real run's report writes the same JSON again, to the last digit.
TEST(ReportJson, ARunReportReadsBackToTheSameJson) {
  for (const char* config : {"paint.toml", "iron.toml"}) {
    const RunReport report = Host::from_config(fs::path(CGDA_SOURCE_DIR) / "configs" / config).run();
    ASSERT_GT(report.steps.size(), 1u);
    const std::string text = to_json(report);
    const RunReport back = parse_report(text, config);
    EXPECT_EQ(to_json(back), text) << config;
    EXPECT_EQ(back.steps.back().features, report.steps.back().features);
    EXPECT_EQ(back.discrepancy, report.discrepancy);
  }
  EXPECT_THAT(error_of([] { parse_report("{\"action\": 3}", "oet run 2/3"); }),
              HasSubstr("oet run 2/3: not a run report"));
  EXPECT_THAT(error_of([] { parse_report("", "oet run 2/3"); }), HasSubstr("oet run 2/3: not a run report"));
}

TEST(Grid, AxesCombineTheLastFastest) {
  const auto a = GridAxis::parse("strategy.oet.window=1,2");
  EXPECT_EQ(a.key, "strategy.oet.window");
  EXPECT_EQ(a.values, (std::vector<std::string>{"1", "2"}));
  // A string or a list is one value, commas and all.
  EXPECT_EQ(GridAxis::parse("action.units=[\"m\",\"N\"],[\"mm\",\"N\"]").values,
            (std::vector<std::string>{"[\"m\",\"N\"]", "[\"mm\",\"N\"]"}));
  const auto combos = combinations({a, GridAxis::parse("k=x,y,z")});
  ASSERT_EQ(combos.size(), 6u);
  EXPECT_EQ(combos[0], (std::vector<std::string>{"strategy.oet.window=1", "k=x"}));
  EXPECT_EQ(combos[1], (std::vector<std::string>{"strategy.oet.window=1", "k=y"}));
  EXPECT_EQ(combos[5], (std::vector<std::string>{"strategy.oet.window=2", "k=z"}));
  EXPECT_THAT(error_of([] { GridAxis::parse("=1,2"); }), HasSubstr("expected KEY=V1,V2"));
  EXPECT_THAT(error_of([] { GridAxis::parse("k=1,1"); }), HasSubstr("'1' is given twice"));
  EXPECT_THAT(error_of([] { GridAxis::parse("k="); }), HasSubstr("value 1 of 'k' is empty"));
}

TEST(Grid, SeedRanges) {
  const Seeds s = Seeds::parse("21-40", "--select-seeds");
  EXPECT_EQ(s.first, 21u);
  EXPECT_EQ(s.count, 20);
  EXPECT_EQ(s.last(), 40u);
  EXPECT_EQ(Seeds::parse("7", "--report-seeds").count, 1);
  EXPECT_TRUE(s.overlaps(Seeds::parse("40-45", "x")));
  EXPECT_FALSE(s.overlaps(Seeds::parse("1-20", "x")));
  EXPECT_THAT(error_of([] { Seeds::parse("a-b", "--select-seeds"); }), HasSubstr("--select-seeds a-b: expected"));
  EXPECT_THAT(error_of([] { Seeds::parse("1-5000", "--select-seeds"); }), HasSubstr("expected at most 1000"));
}

}  // namespace
}  // namespace cgda::experiment
