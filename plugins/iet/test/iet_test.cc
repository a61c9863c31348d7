#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/plugin.h"
#include "cgda/recognition.h"
#include "incrementally_evolved_trajectories.h"
#include "steady_state_tournament.h"
#include "strategy_checks.h"
#include "toy_world.h"

namespace cgda::iet {
namespace {

using ::testing::HasSubstr;
using toy::ToyWorld;

IncrementallyEvolvedTrajectories make(const std::string& toml = {}) {
  return IncrementallyEvolvedTrajectories(Config::parse(toml, "strategy.toml"));
}

TEST(IncrementallyEvolvedTrajectories, FollowsAPathDependentTrajectory) {
  // Painted % depends on the moves before: each candidate must run after the
  // chosen prefix for the plan to come true in the world.
  ToyWorld world({"painted", "x"});
  world.set_goals_from_path({{30, 60}, {60, 60}, {90, 30}, {40, 80}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer, 4);
  const auto result = make().run(context);
  ASSERT_EQ(world.moves.size(), 4u);
  for (int j = 0; j < 4; ++j) {
    const auto& move = world.moves[static_cast<std::size_t>(j)];
    EXPECT_EQ(move.goal, j);
    // What the mind planned from its prefix is what the world shows.
    EXPECT_NEAR(point_distance(world.perceived[static_cast<std::size_t>(j)], world.model.goal(j)), move.fitness, 1e-9);
    EXPECT_LT(move.fitness, 0.1) << "goal " << j;
  }
  EXPECT_LT(result.fitness, 0.5);
  EXPECT_EQ(world.mentals, 2);  // one prefix simulator, cloned per candidate, never replayed; one for the prediction
}

TEST(IncrementallyEvolvedTrajectories, EvaluationsFollowTheScaledTermination) {
  EXPECT_EQ(make().termination(9).max_generations, 34);  // paper §V: 300 / n, rounded up
  EXPECT_EQ(make().termination(9).max_stagnation, 9);    // 75 / n, rounded up
  EXPECT_EQ(make("scale_by = 3").termination(9).max_generations, 100);
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {40, 50}, {60, 70}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer);
  const auto result = make("tc = 30\ntcf = 30\ntarget_fitness = -1").run(context);
  EXPECT_EQ(result.evaluations, 3 * 10 * (10 + 1));
  EXPECT_EQ(world.moves[0].evaluations, result.evaluations);
}

TEST(IncrementallyEvolvedTrajectories, RejectsBadConfigAndContext) {
  EXPECT_THROW(make("tc = -3"), Error);
  EXPECT_THROW(make("scale_by = -1"), Error);
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer);
  context.optimizer = nullptr;
  try {
    make().run(context);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("optimizer"));
  }
}

TEST(IncrementallyEvolvedTrajectories, LoadsAsPlugin) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {10, 10}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  EXPECT_LE(toy::run_as_plugin("iet", "tc = 4\nreinitialise = true", world, optimizer).evaluations, 2 * 30);
}

TEST(IncrementallyEvolvedTrajectories, ReadsItsDeclaredKeysOnly) {
  toy::expect_reads_its_declared_keys<IncrementallyEvolvedTrajectories>(
      "tc = 300\ntcf = 75\ntarget_fitness = 0.0\n" "scale_by = 2\nreinitialise = true\n", "otc = 30\n");
}

}  // namespace
}  // namespace cgda::iet
