#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/plan.h"
#include "cgda/plugin.h"
#include "individual_evolution.h"
#include "steady_state_tournament.h"
#include "strategy_checks.h"
#include "toy_world.h"

namespace cgda::ie {
namespace {

using ::testing::HasSubstr;
using toy::ToyWorld;

IndividualEvolution make(const std::string& toml = {}) {
  return IndividualEvolution(Config::parse(toml, "strategy.toml"));
}

TEST(IndividualEvolution, ReachesEveryPoseGoalFromTheInitialState) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {40, 50}, {60, 70}, {80, 10}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer, 2);
  const auto result = make().run(context);
  ASSERT_EQ(world.moves.size(), 4u);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(world.moves[static_cast<std::size_t>(j)].goal, j);
    EXPECT_LT(world.moves[static_cast<std::size_t>(j)].fitness, 0.05) << "goal " << j;
    EXPECT_LT((world.perceived[static_cast<std::size_t>(j)] - world.model.goal(j)).norm(), 0.05) << "goal " << j;
  }
  EXPECT_LT(result.fitness, 0.2);
  EXPECT_EQ(world.moves[0].evaluations, result.evaluations);  // offline: plan all, then execute
  EXPECT_EQ(world.mentals, 2);  // one for planning, one for the plan's prediction
}

TEST(IndividualEvolution, TerminationIsScaledByTheNumberOfGoals) {
  EXPECT_EQ(make().termination(9).max_generations, 34);  // 300 / 9, rounded up
  EXPECT_EQ(make().termination(9).max_stagnation, 9);  // 75 / 9, rounded up
  EXPECT_EQ(make("scale_by = 1").termination(9).max_generations, 300);
  EXPECT_EQ(make("tcf = 5").termination(13).max_stagnation, 1);  // at least one
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {40, 50}, {60, 70}, {80, 10}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer);
  // tc = tcf = 40 over 4 goals: 10 generations each, 10 (10 + 1) evaluations.
  EXPECT_EQ(make("tc = 40\ntcf = 40\ntarget_fitness = -1").run(context).evaluations, 4 * 110);
}

TEST(IndividualEvolution, RejectsBadConfig) {
  try {
    make("scale_by = 0");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("scale_by"));
  }
  EXPECT_THROW(make("reinitialise = 3"), Error);
  Context empty;
  EXPECT_THROW(make().run(empty), Error);
}

TEST(IndividualEvolution, ExecutePlanRejectsAPlanThatDoesNotFitTheGoals) {
  // cgda/plan.h, shared by the offline strategies: one U_j per goal, or nothing moves.
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {10, 10}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer);
  Plan plan;
  plan.genes = {Eigen::VectorXd::Zero(2)};
  plan.fitness = {0.0};
  try {
    execute_plan(context, plan, "ie");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ie: a plan of 1 moves"));
  }
  EXPECT_TRUE(world.moves.empty());
}

TEST(IndividualEvolution, LoadsAsPlugin) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {10, 10}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  EXPECT_LE(toy::run_as_plugin("ie", "tc = 2\nscale_by = 1", world, optimizer).evaluations, 2 * 30);
}

TEST(IndividualEvolution, ReadsItsDeclaredKeysOnly) {
  toy::expect_reads_its_declared_keys<IndividualEvolution>("tc = 300\ntcf = 75\ntarget_fitness = 0.0\n" "scale_by = 2\nreinitialise = true\n",
                                                           "window = 3\n");
}

}  // namespace
}  // namespace cgda::ie
