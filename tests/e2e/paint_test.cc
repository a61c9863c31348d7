// configs/paint.toml end to end through the Host library: OET paints the
// wall on the simulated TEO, the report holds what it must, a seed makes a
// run repeatable, and a person painting part of the wall mid-run does not
// spoil the result.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cgda/host.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";

RunReport run(const std::string& config, std::uint64_t seed, std::vector<std::string> overrides = {}) {
  HostOptions options;
  options.seed = seed;
  options.overrides = std::move(overrides);
  return Host::from_config(kConfigs / config, options).run();
}

int painted_column(const RunReport& r) {
  const auto it = std::find(r.feature_names.begin(), r.feature_names.end(), "painted_percent");
  return it == r.feature_names.end() ? -1 : static_cast<int>(it - r.feature_names.begin());
}

// The painted wall at the end, read by name from the report's final features.
// Each goal's verdict, for a failure's message.
std::string report_goals(const RunReport& r) {
  std::string out;
  for (const GoalRecord& g : r.goals)
    out += "goal " + std::to_string(g.goal + 1) + (g.reached ? " reached" : " not reached") +
           (g.error.size() ? " (error " + std::to_string(g.error[0]) + ")" : " (no move)") + "; ";
  return out;
}

double painted(const RunReport& r) {
  const FinalFeature* f = r.final_feature("painted_percent");
  if (f == nullptr) {
    ADD_FAILURE() << "the report has no final painted_percent";
    return 0;
  }
  return f->value;
}

class PaintSeeds : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(PaintSeeds, OetPaintsAtLeastNinetyPercent) {
  const auto report = run("paint.toml", GetParam());
  ASSERT_NE(report.final_feature("painted_percent"), nullptr);
  EXPECT_GE(painted(report), 90.0);  // the paper: 89.58 ± 3.6
  EXPECT_EQ(report.strategy, "oet");
  EXPECT_EQ(report.n_goals, 13);
  EXPECT_LE(report.steps.size(), 30u);  // otc
  // Each step is one short evolution, at most tc/otc = 10 generations of 10;
  // a step whose move is futile (skip_futile_moves) moves nothing, and its
  // evaluations are counted with the next move's. At most otc steps.
  long evaluations = 0;
  for (const auto& step : report.steps) evaluations += step.move.evaluations;
  EXPECT_EQ(evaluations, report.evaluations);
  EXPECT_LE(report.evaluations, 30 * 10 * (10 + 1));
  // The host's verdict (tolerance 5 %): at least 10 of 13; X_1, where the
  // wall starts, is no move's goal, so at most 12. The final goal is one.
  EXPECT_GE(report.goals_reached, 10) << report_goals(report);
  EXPECT_LE(report.goals_reached, 12);
  ASSERT_EQ(report.goals.size(), 13u);
  EXPECT_FALSE(report.goals[0].reached);
  EXPECT_TRUE(report.goals[12].reached) << report_goals(report);
}

INSTANTIATE_TEST_SUITE_P(Seeds, PaintSeeds, ::testing::Values(1, 2, 3));

TEST(Paint, TheSameSeedRepeatsTheRun) {
  const auto a = run("paint.toml", 7), b = run("paint.toml", 7);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].move.joints_rad, b.steps[i].move.joints_rad);
    EXPECT_EQ(a.steps[i].features, b.steps[i].features);
  }
  EXPECT_EQ(a.evaluations, b.evaluations);
}

// [optimizer] threads: a generation's candidates evaluated at once on
// clones give the run of one thread, move for move, for every strategy and
// both optimizers (DE asks for its whole population; SST for its first
// population, then two children at a time).
TEST(Paint, AnyNumberOfEvaluationThreadsGivesTheSameRun) {
  for (const std::string strategy : {"fte", "ie", "iet", "oet"})
    for (const std::string config : {"paint.toml", "paint-de.toml"}) {
      SCOPED_TRACE(strategy + " on " + config);
      const auto one = run(config, 2, {"strategy.plugin=" + strategy});
      const auto three = run(config, 2, {"strategy.plugin=" + strategy, "optimizer.threads=3"});
      EXPECT_GT(one.evaluations, 100);
      EXPECT_EQ(three.evaluations, one.evaluations);
      EXPECT_EQ(three.discrepancy, one.discrepancy);
      ASSERT_EQ(three.steps.size(), one.steps.size());
      for (std::size_t i = 0; i < one.steps.size(); ++i) {
        EXPECT_EQ(three.steps[i].move.joints_rad, one.steps[i].move.joints_rad) << "move " << i + 1;
        EXPECT_EQ(three.steps[i].features, one.steps[i].features) << "move " << i + 1;
      }
    }
}

TEST(Paint, TheReportHasEveryField) {
  const auto report = run("paint.toml", 1);
  const auto json = nlohmann::json::parse(to_json(report));
  for (const char* key : {"action", "strategy", "evaluations", "discrepancy", "final_features", "rit_s", "n_goals",
                          "goals_reached", "steps"})
    EXPECT_TRUE(json.contains(key)) << key;
  EXPECT_EQ(json["action"], "paint");
  EXPECT_EQ(json["n_goals"], 13);
  ASSERT_EQ(json["steps"].size(), report.steps.size());
  ASSERT_EQ(json["rit_s"].size(), report.steps.size());
  long evaluations = 0;
  for (std::size_t i = 0; i < report.steps.size(); ++i) {
    const auto& step = json["steps"][i];
    // Goals are numbered 1..n in the report, as on the console and cgda/progress.
    EXPECT_EQ(step["goal"].get<int>(), report.steps[i].move.goal + 1);
    for (const char* key : {"goal", "joints_rad", "features", "evaluations", "fitness", "rit_s"})
      EXPECT_TRUE(step.contains(key)) << key;
    EXPECT_EQ(step["features"].size(), 1u);
    EXPECT_GE(step["rit_s"].get<double>(), 0.0);
    evaluations += step["evaluations"].get<long>();
  }
  EXPECT_EQ(json["evaluations"].get<long>(), evaluations);
  const RitStats rit = rit_stats(report);
  EXPECT_GT(rit.gaps, 0);
  EXPECT_DOUBLE_EQ(json["rit_mean_s"].get<double>(), rit.mean_s);
  EXPECT_DOUBLE_EQ(json["rit_median_s"].get<double>(), rit.median_s);
  // The final features: one object per feature, the last perceived value
  // against the model's last goal.
  ASSERT_EQ(json["final_features"].size(), 1u);
  const auto& last = json["final_features"][0];
  EXPECT_EQ(last["name"], "painted_percent");
  EXPECT_DOUBLE_EQ(last["value"].get<double>(), report.steps.back().features[0]);
  const auto model = read_action_model(kConfigs / "models" / "paint.txt");
  EXPECT_DOUBLE_EQ(last["goal"].get<double>(), model.goals(model.n() - 1, 0));
  EXPECT_LE(json["goals_reached"].get<int>(), 13);
}

// The brush and the wrist stand between the head camera and the wall while
// they paint it: a real camera would see them, not the cells behind, and the
// simulated one reads the cells through them. The run says so, naming the
// wall and the links, with a share of the wall that a brush of TEO's size
// can hide (a few percent to a few tens).
TEST(Paint, TheArmHidingTheWallFromTheCameraIsSaid) {
  const auto report = run("paint.toml", 1);
  std::vector<std::string> said;
  for (const std::string& w : report.warnings)
    if (w.find("stood between the camera and object 'wall'") != std::string::npos) said.push_back(w);
  ASSERT_EQ(said.size(), 1u) << ::testing::PrintToString(report.warnings);
  EXPECT_NE(said[0].find("the arm (tool"), std::string::npos) << said[0];
  const std::regex share(R"(in (\d+) of (\d+) perceptions, hiding up to (\d+\.\d)% of it)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(said[0], m, share)) << said[0];
  EXPECT_GT(std::stoi(m[1]), 0);
  EXPECT_EQ(std::stoul(m[2]), report.steps.size());
  EXPECT_GT(std::stod(m[3]), 1.0);
  EXPECT_LT(std::stod(m[3]), 40.0);
  // In JSON too, with the rest of the report's warnings.
  const auto json = nlohmann::json::parse(to_json(report));
  EXPECT_NE(json["warnings"].dump().find("object 'wall'"), std::string::npos);
}

TEST(Paint, AnInterventionMidRunIsPerceivedAndTheWallStillGetsPainted) {
  const auto undisturbed = run("paint.toml", 1);
  const auto disturbed = run("paint-intervention.toml", 1);
  const int f = painted_column(disturbed);
  ASSERT_GE(f, 0);
  ASSERT_GT(disturbed.steps.size(), 4u);
  // The person painted 16 cells (25 %) after move 4; the robot had painted
  // some of them already. Move 4's perception shows it ...
  EXPECT_GE(disturbed.steps[3].features[f] - undisturbed.steps[3].features[f], 12.5);
  // ... and OET localizes further along the action (eq. 5): its next move
  // aims at least two goals beyond the undisturbed run's.
  EXPECT_GE(disturbed.steps[4].move.goal, undisturbed.steps[4].move.goal + 2);
  EXPECT_GE(painted(disturbed), 90.0);
  EXPECT_GE(painted(disturbed), painted(undisturbed) - 5.0);
}

// The robot's wall and camera stand 1 cm and 1-2 deg away from where the
// mind has them (paint-misplaced.toml): an offline plan paints other cells
// than it predicted, OET sees the wall after each move and replans.
TEST(Paint, OnAMisplacedWallOetStillPaintsAndOfflinePlansFallShort) {
  const auto oet = run("paint-misplaced.toml", 1);
  const auto iet = run("paint-misplaced.toml", 1, {"strategy.plugin=iet"});
  const auto fte = run("paint-misplaced.toml", 1, {"strategy.plugin=fte"});
  EXPECT_GE(painted(oet), 85.0);
  EXPECT_GT(painted(oet), painted(iet) + 10.0);
  EXPECT_GT(painted(oet), painted(fte) + 10.0);
  // IET's plan reached its goals in the mind (fitness per goal); executed on
  // the real wall, the perceived trajectory is far from it.
  ASSERT_TRUE(oet.discrepancy && iet.discrepancy && fte.discrepancy);
  EXPECT_LT(*oet.discrepancy, *iet.discrepancy);
  EXPECT_LT(*oet.discrepancy, *fte.discrepancy);
}

TEST(Paint, OfflineStrategiesRunTheSameConfig) {
  for (const char* strategy : {"fte", "iet", "ie"}) {
    const auto report = run("paint.toml", 1, {std::string("strategy.plugin=") + strategy});
    EXPECT_EQ(report.strategy, strategy);
    ASSERT_EQ(report.steps.size(), 13u) << strategy;  // one motor execution per goal, after planning
    EXPECT_GT(report.steps.front().move.evaluations, 0) << strategy;
    EXPECT_TRUE(report.discrepancy.has_value());
  }
}

// The console's progress: a move that aims at the goal the previous one
// aimed at says "(retry)", exactly as often as the report shows it; OET's
// fitness is its discrepancy, printed once; RIT as mean and median.
TEST(PaintOet, TheProgressLinesMarkEveryRetryAndNameRitOnce) {
  std::ostringstream progress;
  HostOptions options;
  options.progress = &progress;
  const RunReport r = Host::from_config(kConfigs / "paint.toml", options).run();
  int retries = 0;
  for (std::size_t i = 1; i < r.steps.size(); ++i) retries += r.steps[i].move.goal == r.steps[i - 1].move.goal;
  ASSERT_GT(retries, 0) << "seed 1 of paint.toml retries a goal; the check needs one";
  int marked = 0;
  std::string line, done;
  std::istringstream lines(progress.str());
  while (std::getline(lines, line)) {
    marked += line.find(" (retry)  evals ") != std::string::npos;
    if (line.rfind("[oet] done:", 0) == 0) done = line;
  }
  EXPECT_EQ(marked, retries) << progress.str();
  ASSERT_TRUE(r.discrepancy.has_value());
  EXPECT_EQ(r.fitness, *r.discrepancy);
  EXPECT_EQ(done.find(", fitness "), std::string::npos) << done;
  EXPECT_NE(done.find(", discrepancy "), std::string::npos) << done;
  EXPECT_NE(done.find(", RIT mean "), std::string::npos) << done;
  EXPECT_NE(done.find(" ms, median "), std::string::npos) << done;
}

}  // namespace
}  // namespace cgda
