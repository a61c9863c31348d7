// The host's verdict on a run's goals (goal_verdicts, host_report.h): one
// rule for every strategy, the features perceived after the last move aimed
// at a goal within the action's tolerance of it. Driven with hand-made steps,
// so each case says what the world showed and nothing else.
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/host_report.h"

namespace cgda {
namespace {

StepRecord step(int goal, std::vector<double> features) {
  StepRecord s;
  s.move.goal = goal;
  s.features = Eigen::Map<const Eigen::VectorXd>(features.data(), static_cast<Eigen::Index>(features.size()));
  return s;
}

int reached(const std::vector<GoalRecord>& goals) {
  int n = 0;
  for (const auto& g : goals) n += g.reached ? 1 : 0;
  return n;
}

// A wipe: x sweeps 0.1 m a goal while the tool presses 10 N (fz = -10).
// The tool leaves the table at goals 3 and 4 (fz 0): those goals are not
// reached although x is where it should be; the offline count ("every goal
// executed") said 5 of 5.
TEST(GoalVerdicts, AForceLostAlongTheWayIsNotAGoalReached) {
  Eigen::MatrixXd goals(5, 2);
  goals << 0.0, -10, 0.1, -10, 0.2, -10, 0.3, -10, 0.4, -10;
  const Eigen::Vector2d tolerance(0.02, 2.0);  // 2 cm, 2 N
  const std::vector<StepRecord> steps = {step(0, {0.0, -9.5}), step(1, {0.1, -10.4}), step(2, {0.2, 0.0}),
                                         step(3, {0.3, -0.3}), step(4, {0.41, -11.0})};
  const auto v = goal_verdicts(goals, steps, tolerance);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(reached(v), 3);
  EXPECT_TRUE(v[0].reached);
  EXPECT_TRUE(v[1].reached);
  EXPECT_FALSE(v[2].reached);
  EXPECT_FALSE(v[3].reached);
  EXPECT_TRUE(v[4].reached);
  EXPECT_NEAR(v[2].error[1], 10.0, 1e-12);  // perceived - target
  EXPECT_NEAR(v[4].error[0], 0.01, 1e-12);
  EXPECT_EQ(v[3].step, 3);
}

// The last move aimed at a goal decides: a retry that got there counts, one
// that left it does not; a goal no move aimed at is not reached, and a run
// with no motor execution reaches none.
TEST(GoalVerdicts, TheLastMoveAimedAtAGoalDecidesAndNoMoveReachesNothing) {
  Eigen::MatrixXd goals(3, 1);
  goals << 0, 50, 100;
  const Eigen::VectorXd tolerance = Eigen::VectorXd::Constant(1, 5.0);
  const auto v = goal_verdicts(goals, {step(1, {30}), step(1, {48}), step(2, {80}), step(2, {60})}, tolerance);
  EXPECT_EQ(v[0].step, -1);
  EXPECT_FALSE(v[0].reached);
  EXPECT_EQ(v[0].perceived.size(), 0);
  EXPECT_EQ(v[1].step, 1);
  EXPECT_TRUE(v[1].reached);   // the retry got within 5
  EXPECT_FALSE(v[2].reached);  // 80 then 60: the last one decides
  EXPECT_NEAR(v[2].error[0], -40, 1e-12);
  EXPECT_EQ(reached(goal_verdicts(goals, {}, tolerance)), 0);
  // Exactly at the tolerance is within it.
  EXPECT_TRUE(goal_verdicts(goals, {step(1, {55})}, tolerance)[1].reached);
}

}  // namespace
}  // namespace cgda
