// configs/iron.toml end to end through the Host library: OET on the
// simulated TEO descends onto the board, presses about 30 N (goal 5 of the
// generalized iron action) and ends at the final goal; the mental simulator
// predicts exactly what the simulated robot perceives; FTE and IET run the
// same config (cgda-experiment compares them).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "cgda/host.h"
#include "cgda/recognition.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";

RunReport run(std::vector<std::string> overrides = {}, std::optional<std::uint64_t> seed = std::nullopt) {
  HostOptions options;
  options.seed = seed;
  options.overrides = std::move(overrides);
  return Host::from_config(kConfigs / "iron.toml", options).run();
}

int column(const RunReport& r, const std::string& name) {
  const auto it = std::find(r.feature_names.begin(), r.feature_names.end(), name);
  return it == r.feature_names.end() ? -1 : static_cast<int>(it - r.feature_names.begin());
}

double most_negative_fz(const RunReport& r) {
  const int fz = column(r, "fz");
  double lowest = INFINITY;
  for (const auto& step : r.steps) lowest = std::min(lowest, step.features[fz]);
  return lowest;
}

// The shipped options (chosen on seeds 21-40) press to -25 N or lower in 17
// of seeds 1-20 (docs/results.md); of seeds 1-5 four do (seed 1 reaches
// -22 N), and every run makes contact and presses at least 20 N.
TEST(IronOet, PressesAboutThirtyNewtonsAndReachesTheFinalGoal) {
  int pressed = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto report = run({}, seed);
    EXPECT_EQ(report.strategy, "oet");
    EXPECT_EQ(report.n_goals, 9);
    ASSERT_EQ(column(report, "fz"), 3);
    ASSERT_FALSE(report.steps.empty());
    EXPECT_LE(report.steps.size(), 30u) << "seed " << seed;  // otc
    // The demonstrated press is goal 5, fz = -30 N.
    EXPECT_LE(most_negative_fz(report), -20.0) << "seed " << seed;
    const bool pressed_at_goal_5 = std::any_of(report.steps.begin(), report.steps.end(), [](const StepRecord& s) {
      return s.move.goal == 5 && s.features[3] <= -25.0;
    });
    if (pressed_at_goal_5) ++pressed;
    // The host's verdict (3 cm, 10 N): the final goal is reached and OET
    // stopped before otc. Goal 7, the press's release (Fz -11.9 N), is not:
    // the iron has left the board there (Fz +5.8 N, no contact), which the
    // old count ("the last perception localizes at X_9": 9 of 9) hid.
    ASSERT_EQ(report.goals.size(), 9u);
    EXPECT_TRUE(report.goals[8].reached) << "seed " << seed;
    EXPECT_FALSE(report.goals[6].reached) << "seed " << seed;
    EXPECT_GE(report.goals_reached, 5) << "seed " << seed;
    EXPECT_EQ(report.steps.back().move.goal, 8) << "seed " << seed;
    // Window 1: every goal is aimed at in order, none skipped.
    for (std::size_t k = 1; k < report.steps.size(); ++k) {
      EXPECT_GE(report.steps[k].move.goal, report.steps[k - 1].move.goal);
      EXPECT_LE(report.steps[k].move.goal, report.steps[k - 1].move.goal + 1);
    }
    ASSERT_TRUE(report.discrepancy.has_value());
    EXPECT_TRUE(std::isfinite(*report.discrepancy));
  }
  EXPECT_GE(pressed, 4);
}

TEST(IronOet, TheMentalSimulatorPredictsWhatTheRobotPerceives) {
  // Mental and simulated robot share the world: the fitness each move was
  // chosen for is the distance of what the robot perceived after it.
  const auto report = run({}, 2);
  const Host host = Host::from_config(kConfigs / "iron.toml");
  const Eigen::VectorXd scales = Eigen::Vector4d(1, 1, 1, 300);
  ASSERT_FALSE(report.steps.empty());
  for (const auto& step : report.steps)
    EXPECT_NEAR(point_distance(step.features, host.model().goal(step.move.goal), scales), step.move.fitness, 1e-9)
        << "goal " << step.move.goal;
  // At the start the sensor reads what the demonstrations' JR3 read out of
  // contact, and it is back to that after lifting off.
  EXPECT_DOUBLE_EQ(report.steps.back().features[3], 5.8);
}

TEST(IronOffline, FteAndIetRunTheSameConfig) {
  const auto fte = run({"strategy.plugin=fte"});
  EXPECT_EQ(fte.strategy, "fte");
  EXPECT_EQ(fte.evaluations, 3010);  // 10 + 300 generations of 10: the paper's figure
  EXPECT_EQ(fte.steps.size(), 9u);   // one motor execution per goal after planning
  ASSERT_TRUE(fte.discrepancy.has_value());
  EXPECT_LT(*fte.discrepancy, 2.0);
  const auto iet = run({"strategy.plugin=iet"});
  EXPECT_EQ(iet.strategy, "iet");
  EXPECT_EQ(iet.steps.size(), 9u);
  EXPECT_GT(iet.evaluations, 9 * 10);
  EXPECT_LE(iet.evaluations, 9 * (10 + 34 * 10));  // tc / n = 34 generations a goal at most
  ASSERT_TRUE(iet.discrepancy.has_value());
  EXPECT_LT(*iet.discrepancy, 2.0);
  // Offline strategies have one planning gap before the whole trajectory.
  EXPECT_GT(fte.rit_s.front(), 0.0);
}

// DE's whole population evaluated on two threads at once (fte_bench
// measures what that saves): the same plan as on one.
TEST(IronOffline, FteWithDeOnTwoThreadsPlansWhatOneThreadPlans) {
  const auto one = run({"strategy.plugin=fte", "optimizer.plugin=de"});
  const auto two = run({"strategy.plugin=fte", "optimizer.plugin=de", "optimizer.threads=2"});
  EXPECT_EQ(one.evaluations, 3010);
  EXPECT_EQ(two.evaluations, one.evaluations);
  EXPECT_EQ(two.discrepancy, one.discrepancy);
  ASSERT_EQ(two.steps.size(), one.steps.size());
  for (std::size_t i = 0; i < one.steps.size(); ++i)
    EXPECT_EQ(two.steps[i].move.joints_rad, one.steps[i].move.joints_rad) << "move " << i + 1;
}

}  // namespace
}  // namespace cgda
