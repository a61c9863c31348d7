// configs/paint-paper.toml and configs/iron-paper.toml: OET's plain loop of
// the paper (Alg. 7), the rows "OET (paper's loop)" of docs/results.md. Every
// OET option that is not in the paper is off or absent, the candidate
// fitness is the paper's (point_metric l1), the rest of each config is its
// shipped twin's.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "cgda/config.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";

// What OET reads: [strategy] merged with [strategy.oet].
Config oet_table(const std::string& file) {
  return Config::load(kConfigs / file).section("strategy").merged_with("oet");
}

class PaperConfig : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperConfig, EveryOetOptionNotInThePaperIsOff) {
  const Config oet = oet_table(GetParam());
  EXPECT_EQ(oet.get_string("plugin"), "oet");
  for (const char* key : {"skip_futile_moves", "reinitialise_on_retry", "persist_to_goal", "reinitialise"})
    EXPECT_FALSE(oet.get_bool(key, false)) << key;
  EXPECT_FALSE(oet.has("window"));        // localization over every goal ahead (eq. 5)
  EXPECT_FALSE(oet.has("max_move_deg"));  // every step searches the whole gene range
  EXPECT_EQ(oet.get_int("otc", 30), 30);
  EXPECT_EQ(oet.get_int("tc"), 300);
  EXPECT_EQ(oet.get_int("tcf"), 75);
  // The paper's candidate fitness: the recognition of one point, L1.
  EXPECT_EQ(Config::load(kConfigs / GetParam()).section("action").get_string("point_metric"), "l1");
}

INSTANTIATE_TEST_SUITE_P(Configs, PaperConfig, ::testing::Values("paint-paper.toml", "iron-paper.toml"),
                         [](const auto& param_info) { const std::string file = param_info.param;
                           return file.substr(0, file.find('-')); });

// The shipped configs do use options (else the two rows would be one).
TEST(PaperConfig, TheShippedConfigsSetOptions) {
  EXPECT_TRUE(oet_table("paint.toml").get_bool("skip_futile_moves", false));
  EXPECT_TRUE(oet_table("iron.toml").has("max_move_deg"));
  for (const char* file : {"paint.toml", "iron.toml"})
    EXPECT_FALSE(Config::load(kConfigs / file).section("action").has("point_metric")) << file;
}

// iron-paper.toml is written whole (a variant cannot remove a key): apart
// from the comments and [strategy.oet] it is iron.toml.
TEST(PaperConfig, IronPaperIsIronWithoutItsOetTable) {
  toml::table shipped = toml::parse_file((kConfigs / "iron.toml").string());
  const toml::table paper = toml::parse_file((kConfigs / "iron-paper.toml").string());
  ASSERT_TRUE(shipped["strategy"]["oet"].is_table());
  shipped["strategy"].as_table()->erase("oet");
  // ... and its point_metric: l1 there, the reference's l2 (the default) here.
  EXPECT_FALSE(shipped["action"]["point_metric"]);
  toml::table paper_l2 = paper;
  ASSERT_EQ(paper_l2["action"]["point_metric"].value_or(std::string()), "l1");
  paper_l2["action"].as_table()->erase("point_metric");
  EXPECT_EQ(shipped, paper_l2);
}

}  // namespace
}  // namespace cgda
