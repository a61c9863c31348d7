// configs/reach.toml end to end: an action of the end effector alone (the
// tool's x y z of the iron demonstrations) in a world with no objects. OET
// reaches every goal, and the tool ends where the demonstrations ended.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "cgda/host.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";

TEST(ReachOet, ReachesEveryGoalAndEndsWhereTheDemonstrationsEnded) {
  Host host = Host::from_config(kConfigs / "reach.toml");
  EXPECT_EQ(host.feature_paths().size(), 1u);
  const RunReport r = host.run();
  EXPECT_EQ(r.n_goals, 13);
  // Within 3 cm (the config's tolerance) of every goal a move aimed at;
  // X_1, where the arm starts, is no move's goal.
  ASSERT_EQ(r.goals.size(), 13u);
  EXPECT_EQ(r.goals[0].step, -1);
  for (const GoalRecord& g : r.goals)
    if (g.step >= 0) {
      EXPECT_TRUE(g.reached) << "goal " << g.goal + 1 << ": error " << g.error.transpose();
    }
  EXPECT_GE(r.goals_reached, 11);
  ASSERT_FALSE(r.steps.empty());
  const Eigen::VectorXd last_goal = host.model().goals.row(host.model().n() - 1).transpose();
  const double miss = (r.steps.back().features - last_goal).norm();
  EXPECT_LT(miss, 0.02) << "the tool ends " << miss << " m from X_n";
  ASSERT_TRUE(r.discrepancy.has_value());
  EXPECT_LT(*r.discrepancy, 0.5);
}

}  // namespace
}  // namespace cgda
