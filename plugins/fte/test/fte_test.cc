#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/plugin.h"
#include "full_trajectory_evolution.h"
#include "steady_state_tournament.h"
#include "strategy_checks.h"
#include "toy_world.h"

namespace cgda::fte {
namespace {

using ::testing::HasSubstr;
using toy::ToyWorld;

sst::SteadyStateTournament sst_default() { return sst::SteadyStateTournament(sst::Parameters{}); }

FullTrajectoryEvolution make(const std::string& toml = {}) {
  return FullTrajectoryEvolution(Config::parse(toml, "strategy.toml"));
}

TEST(FullTrajectoryEvolution, ReachesAPoseTrajectory) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {40, 50}, {60, 70}});
  auto optimizer = sst_default();
  auto context = world.context(optimizer, 3);
  const auto result = make().run(context);
  EXPECT_LT(result.fitness, 0.3);  // seeds 1..10 give 0.06 .. 0.27; a random plan several units
  ASSERT_EQ(world.moves.size(), 3u);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(world.moves[static_cast<std::size_t>(j)].goal, j);
  EXPECT_EQ(world.moves[0].evaluations, result.evaluations);  // offline: all planning before the first move
  EXPECT_EQ(world.moves[1].evaluations, 0);
  // Evaluations follow SST: pop (G + 1), at most tc = 300 generations.
  EXPECT_EQ(result.evaluations % 10, 0);
  EXPECT_LE(result.evaluations, 3010);
  ASSERT_EQ(world.moves.size(), 3u);
  // The plan's prediction of each move: the mind and the toy are alike.
  for (std::size_t i = 0; i < world.moves.size(); ++i)
    EXPECT_NEAR((world.moves[i].predicted - world.perceived[i]).norm(), 0.0, 1e-9) << "move " << i;
  // The mental and the real toy are alike, so what was planned is achieved.
  EXPECT_NEAR(result.fitness, world.moves[0].fitness, 1e-9);
}

TEST(FullTrajectoryEvolution, PathDependentFeatureFromTheInitialStateEachTime) {
  // Painted % depends on the whole path: every candidate must start from the
  // initial (reset) state, or the mental fitness would not be the real one.
  ToyWorld world({"painted", "x"});
  world.set_goals_from_path({{30, 60}, {60, 60}, {90, 30}});
  auto optimizer = sst_default();
  auto context = world.context(optimizer, 1);
  const auto result = make().run(context);
  EXPECT_NEAR(result.fitness, world.moves[0].fitness, 1e-9);
  EXPECT_LT(result.fitness, 2.0);  // seeds 1..10 give 0.0003 .. 1.9 (a cell is 10 %)
  EXPECT_GT(world.perceived.back()[0], 0.0);
  EXPECT_EQ(world.mentals, 2);  // one mental simulator, reset per candidate; one for the plan's prediction
}

TEST(FullTrajectoryEvolution, TerminationCountsGenerations) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {40, 50}});
  auto optimizer = sst_default();
  auto context = world.context(optimizer);
  const auto result = make("tc = 20\ntcf = 20\ntarget_fitness = -1").run(context);
  EXPECT_EQ(result.evaluations, 10 * (20 + 1));
  // A reachable target stops at the first generation end that meets it.
  ToyWorld easy({"x", "y"});
  easy.set_goals_from_path({{20, 30}});
  auto optimizer2 = sst_default();
  auto context2 = easy.context(optimizer2);
  const auto loose = make("target_fitness = 10").run(context2);
  EXPECT_EQ(loose.evaluations, 10);
}

TEST(FullTrajectoryEvolution, RejectsBadConfigAndContext) {
  EXPECT_THROW(make("tc = -1"), Error);
  try {
    make("tcf = 0");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("tcf"));
    EXPECT_THAT(e.what(), HasSubstr("strategy.toml"));
  }
  Context empty;
  EXPECT_THROW(make().run(empty), Error);
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}});
  auto optimizer = sst_default();
  auto context = world.context(optimizer);
  context.scales = Eigen::VectorXd::Ones(5);
  EXPECT_THROW(make().run(context), Error);
}

TEST(FullTrajectoryEvolution, LoadsAsPlugin) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}});
  auto optimizer = sst_default();
  EXPECT_EQ(toy::run_as_plugin("fte", "tc = 2", world, optimizer).evaluations, 30);
}

TEST(FullTrajectoryEvolution, ReadsItsDeclaredKeysOnly) {
  toy::expect_reads_its_declared_keys<FullTrajectoryEvolution>("tc = 300\ntcf = 75\ntarget_fitness = 0.0\n", "scale_by = 2\n");
}

}  // namespace
}  // namespace cgda::fte
