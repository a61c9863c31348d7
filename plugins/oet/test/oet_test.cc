#include <set>
#include <span>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/plugin.h"
#include "cgda/recognition.h"
#include "online_evolved_trajectories.h"
#include "steady_state_tournament.h"
#include "strategy_checks.h"
#include "toy_world.h"

namespace cgda::oet {
namespace {

using ::testing::HasSubstr;
using toy::ToyWorld;

OnlineEvolvedTrajectories make(const std::string& toml = {}) {
  return OnlineEvolvedTrajectories(Config::parse(toml, "strategy.toml"));
}

std::vector<int> goals_of(const ToyWorld& world) {
  std::vector<int> out;
  for (const auto& m : world.moves) out.push_back(m.goal);
  return out;
}

TEST(OnlineEvolvedTrajectories, ReadsItsOwnKeysAndDeclaresThem) {
  const auto config = Config::parse(
      "tc = 100\ntcf = 20\ntarget_fitness = 0.5\notc = 10\nreinitialise = true\nwindow = 2\n"
      "skip_futile_moves = true\nreinitialise_on_retry = true\npersist_to_goal = true\nmax_move_deg = 12.5\n",
      "strategy.toml");
  const auto oet = OnlineEvolvedTrajectories(config);
  EXPECT_NO_THROW(config.check_all_used());
  EXPECT_EQ(oet.otc(), 10);
  EXPECT_EQ(oet.termination().max_generations, 10);
  const auto description = OnlineEvolvedTrajectories::describe();
  for (const auto& key : config.present_keys()) EXPECT_NE(find_key(description, key), nullptr) << key;
  EXPECT_EQ(description.keys.size(), config.present_keys().size());
}

TEST(OnlineEvolvedTrajectories, BadValuesNameTheKey) {
  for (const char* bad : {"otc = 0", "window = 0", "reinitialise = 3", "max_move_deg = 0", "max_move_deg = -3",
                          "max_move_deg = nan", "max_move_deg = inf", "persist_to_goal = 1"}) {
    try {
      make(bad);
      FAIL() << bad;
    } catch (const Error& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find(' '));
      EXPECT_THAT(e.what(), HasSubstr(key)) << bad;
      EXPECT_THAT(e.what(), HasSubstr("strategy.toml:1")) << bad;
    }
  }
}

TEST(OnlineEvolvedTrajectories, TerminationIsScaledByOtc) {
  EXPECT_EQ(make().termination().max_generations, 10);  // paper §V: 300 / 30
  EXPECT_EQ(make().termination().max_stagnation, 3);    // 75 / 30 rounded up: docs/algorithms.md §4
  EXPECT_EQ(make("otc = 500").termination().max_generations, 1);  // at least one
  EXPECT_EQ(make("otc = 500").termination().max_stagnation, 1);
}

TEST(OnlineEvolvedTrajectories, ReachesTheFinalPoseGoalAndStops) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {40, 50}, {60, 70}, {80, 10}, {90, 40}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer, 5);
  const auto result = make("target_fitness = 0.01").run(context);
  ASSERT_FALSE(world.moves.empty());
  EXPECT_LE(world.moves.size(), 30u);
  // It stopped because the last perception localizes at X_{n-1} (eq. 5),
  // well before otc = 30 motor executions.
  EXPECT_EQ(localize(world.perceived.back(), world.model.goals), 4);
  EXPECT_LT(point_distance(world.perceived.back(), world.model.goal(4)), 0.2);
  EXPECT_EQ(world.moves.back().goal, 4);
  EXPECT_LT(world.moves.size(), 10u) << ::testing::PrintToString(goals_of(world));
  long sum = 0;
  for (const auto& m : world.moves) {
    EXPECT_EQ(m.evaluations % 10, 0);
    EXPECT_LE(m.evaluations, 10 * (10 + 1));  // at most tc / otc = 10 generations a step
    sum += m.evaluations;
  }
  EXPECT_EQ(result.evaluations, sum);
  // Each move carries the mind's prediction; the toy's mind and world are
  // alike, so the world shows what the mind predicted.
  for (std::size_t i = 0; i < world.moves.size(); ++i) {
    ASSERT_EQ(world.moves[i].predicted.size(), 2) << "move " << i;
    EXPECT_NEAR((world.moves[i].predicted - world.perceived[i]).norm(), 0.0, 1e-9) << "move " << i;
  }
  EXPECT_EQ(world.perceptions, 1 + static_cast<int>(world.moves.size()));  // P_0, then one per move
  EXPECT_EQ(world.mentals, 1);  // one synced simulator, cloned per candidate
}

TEST(OnlineEvolvedTrajectories, AtMostOtcMotorExecutionsWithExactEvaluations) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{0, 10}, {10, 20}, {20, 30}, {30, 40}, {40, 50}, {50, 60}, {60, 70}, {70, 80}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer);
  const auto result = make("otc = 3\ntc = 30\ntcf = 30\ntarget_fitness = -1").run(context);
  ASSERT_EQ(world.moves.size(), 3u);
  for (const auto& m : world.moves) EXPECT_EQ(m.evaluations, 10 * (10 + 1));  // retarget re-evaluates, then 10 gens
  EXPECT_EQ(result.evaluations, 3 * 110);
  // Each step aims at the goal after the one it localized.
  EXPECT_EQ(world.moves[0].goal, 1);
  for (std::size_t k = 1; k < 3; ++k) EXPECT_GT(world.moves[k].goal, world.moves[k - 1].goal - 1);
}

// Paint 10 cells over q0 in [0, 90] deg; goals 20, 40, ... 100 % painted.
ToyWorld paint_world() {
  ToyWorld world({"painted"});
  Eigen::MatrixXd goals(5, 1);
  goals << 20, 40, 60, 80, 100;
  world.set_goals(goals);
  return world;
}

TEST(OnlineEvolvedTrajectories, PaintsTheWallStepByStep) {
  auto world = paint_world();
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer, 3);
  make().run(context);
  ASSERT_FALSE(world.moves.empty());
  EXPECT_EQ(world.perceived.back()[0], 100.0);
  // P_0 = 0 % localizes at X_0 (20 %), so the first move aims at X_1.
  EXPECT_EQ(world.moves.front().goal, 1);
  EXPECT_GE(world.moves.size(), 3u);  // 40, 60, 80, 100: a goal a step when all goes well
}

// On paint a move can be futile: one that paints no new cell leaves the
// world where it was. With skip_futile_moves none is executed; without it,
// some are (the test would be empty otherwise).
int futile_moves(const std::string& toml, std::uint64_t seed) {
  auto world = paint_world();
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer, seed);
  make(toml).run(context);
  EXPECT_FALSE(world.moves.empty());
  int futile = 0;
  for (std::size_t k = 1; k < world.perceived.size(); ++k)
    if (world.perceived[k][0] <= world.perceived[k - 1][0]) ++futile;
  return futile;
}

TEST(OnlineEvolvedTrajectories, SkipFutileMovesExecutesOnlyMovesThatPaint) {
  int without = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    without += futile_moves("tcf = 30", seed);
    EXPECT_EQ(futile_moves("tcf = 30\nskip_futile_moves = true", seed), 0) << "seed " << seed;
  }
  EXPECT_GT(without, 0);
}

// persist_to_goal: tcf ends a step only once its best move would reach its
// goal (nearer X_{j+1} than half the way from X_j: 10 points on this wall);
// otherwise the step runs to tc/otc = 10 generations (110 evaluations).
// Counts the steps that gave up early on a move that would not get there.
int early_misses(const std::string& toml, std::uint64_t seed) {
  auto world = paint_world();
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer, seed);
  make(toml).run(context);
  int misses = 0;
  for (const auto& m : world.moves)
    if (m.evaluations < 110 && m.fitness >= 10.0) ++misses;
  return misses;
}

TEST(OnlineEvolvedTrajectories, PersistToGoalKeepsSearchingAMoveThatFallsShort) {
  int without = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    without += early_misses("tcf = 3\notc = 30\nwindow = 1", seed);
    EXPECT_EQ(early_misses("tcf = 3\notc = 30\nwindow = 1\npersist_to_goal = true", seed), 0) << "seed " << seed;
  }
  EXPECT_GT(without, 0);
}

TEST(OnlineEvolvedTrajectories, MaxMoveDegKeepsEachMoveNearThePerceivedPose) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{10, 15}, {20, 25}, {30, 30}, {35, 40}, {45, 50}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer, 4);
  make("max_move_deg = 8\ntarget_fitness = 0.01").run(context);
  ASSERT_FALSE(world.moves.empty());
  const auto& names = world.genes.joint_names();
  // The toy arm starts with q0 = q1 = 0 and ends each move at its target.
  Eigen::VectorXd pose = Eigen::VectorXd::Zero(2);
  for (const auto& m : world.moves) {
    const Eigen::VectorXd target = world.genes.from_joints(names, m.joints_rad);
    EXPECT_LE((target - pose).cwiseAbs().maxCoeff(), 8 + 1e-9) << "move to goal " << m.goal;
    pose = target;
  }
  // Steps of at most 8 deg still get there (the goals lie 5-10 deg apart):
  // the last perception localizes at the final goal (eq. 5).
  EXPECT_EQ(localize(world.perceived.back(), world.model.goals), 4);
  EXPECT_LT(world.moves.size(), 30u);
}

// Each step draws a new population with max_move_deg; its seed must not be
// another run's: seed + step would make run s+1 replay run s one step
// shifted, and the runs of an experiment would not be independent.
class SeedRecorder final : public Optimizer {
 public:
  void start(const Bounds& bounds, std::uint64_t seed) override {
    seeds.push_back(seed);
    sst_.start(bounds, seed);
  }
  void retarget(bool reinitialise) override { sst_.retarget(reinitialise); }
  const std::vector<Eigen::VectorXd>& ask() override { return sst_.ask(); }
  void tell(std::span<const double> fitness) override { sst_.tell(fitness); }
  int generation() const override { return sst_.generation(); }
  int stagnation() const override { return sst_.stagnation(); }
  double best_fitness() const override { return sst_.best_fitness(); }
  const Eigen::VectorXd& best() const override { return sst_.best(); }
  std::vector<std::uint64_t> seeds;

 private:
  sst::SteadyStateTournament sst_{sst::Parameters{}};
};

TEST(OnlineEvolvedTrajectories, StepSeedsDoNotRepeatAcrossRunSeeds) {
  std::set<std::uint64_t> seen;
  std::size_t steps = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    ToyWorld world({"x", "y"});
    world.set_goals_from_path({{10, 15}, {20, 25}, {30, 30}, {35, 40}, {45, 50}});
    SeedRecorder optimizer;
    auto context = world.context(optimizer, seed);
    make("max_move_deg = 8\notc = 6\ntarget_fitness = -1").run(context);
    ASSERT_EQ(optimizer.seeds.size(), 6u);  // a new population every step
    seen.insert(optimizer.seeds.begin(), optimizer.seeds.end());
    steps += optimizer.seeds.size();
  }
  EXPECT_EQ(seen.size(), steps);
}

TEST(OnlineEvolvedTrajectories, AdaptsWhenSomeoneElsePaintsPartOfTheWall) {
  auto world = paint_world();
  // After the first motor execution a person paints cells 0..7 (80 %).
  world.after_move = [](int k, toy::ToySimulator& real) {
    if (k == 1) real.intervene("paint_cells", Config::parse("cells = [0, 1, 2, 3, 4, 5, 6, 7]", "intervention"));
  };
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer, 3);
  make().run(context);
  // Localization skips the goals already done: the next move aims at X_4.
  ASSERT_EQ(world.moves.size(), 2u) << ::testing::PrintToString(goals_of(world));
  EXPECT_EQ(world.moves[1].goal, 4);
  EXPECT_EQ(world.perceived.back()[0], 100.0);
  // The mind was synced to the painted cells: it planned the last two cells,
  // not the whole wall.
  EXPECT_EQ(world.moves[1].fitness, 0.0);
}

TEST(OnlineEvolvedTrajectories, AdaptsWhenTheArmIsPushed) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {40, 50}, {60, 70}});
  world.after_move = [](int k, toy::ToySimulator& real) {
    if (k == 1) real.intervene("push_joint", Config::parse("joint = \"q0\"\ndelta_deg = -60", "intervention"));
  };
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer, 2);
  make("target_fitness = 0.01").run(context);
  EXPECT_LT(point_distance(world.perceived.back(), world.model.goal(2)), 0.05);
}

TEST(OnlineEvolvedTrajectories, NothingToDoWhenAlreadyAtTheFinalGoal) {
  ToyWorld world({"x", "y"});
  Eigen::MatrixXd goals(1, 2);
  goals << 2, 0;  // the initial pose
  world.set_goals(goals);
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer);
  const auto result = make().run(context);
  EXPECT_EQ(result.evaluations, 0);
  EXPECT_TRUE(world.moves.empty());
  EXPECT_EQ(result.fitness, 0.0);
}

TEST(OnlineEvolvedTrajectories, ReinitialiseDrawsANewPopulationEachStep) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{0, 10}, {10, 20}, {20, 30}, {30, 40}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer);
  make("otc = 2\nreinitialise = true\ntc = 20").run(context);
  EXPECT_EQ(world.moves.size(), 2u);
}

// SST that records the reinitialise flag of every retarget().
class RecordingOptimizer final : public Optimizer {
 public:
  void start(const Bounds& bounds, std::uint64_t seed) override { inner_.start(bounds, seed); }
  void retarget(bool reinitialise) override {
    retargets.push_back(reinitialise);
    inner_.retarget(reinitialise);
  }
  const std::vector<Eigen::VectorXd>& ask() override { return inner_.ask(); }
  void tell(std::span<const double> fitness) override { inner_.tell(fitness); }
  int generation() const override { return inner_.generation(); }
  int stagnation() const override { return inner_.stagnation(); }
  double best_fitness() const override { return inner_.best_fitness(); }
  const Eigen::VectorXd& best() const override { return inner_.best(); }
  std::vector<bool> retargets;

 private:
  sst::SteadyStateTournament inner_{sst::Parameters{}};
};

TEST(OnlineEvolvedTrajectories, ARetryDrawsANewPopulationOnlyWhenAsked) {
  // X_1 is X_0 again: a perception is never nearer X_1 than X_0 (ties go to
  // the lower index, eq. 5), so with window 1 every move is a retry of goal 1.
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{10, 10}, {10, 10}, {40, 50}});
  RecordingOptimizer optimizer;
  auto context = world.context(optimizer);
  make("otc = 4\nwindow = 1\nreinitialise_on_retry = true").run(context);
  EXPECT_EQ(goals_of(world), (std::vector<int>{1, 1, 1, 1}));
  EXPECT_EQ(optimizer.retargets, (std::vector<bool>{true, true, true}));
  // Off (the default, the paper's loop): the population is carried over.
  ToyWorld paper({"x", "y"});
  paper.set_goals_from_path({{10, 10}, {10, 10}, {40, 50}});
  RecordingOptimizer carried;
  auto paper_context = paper.context(carried);
  make("otc = 4\nwindow = 1").run(paper_context);
  EXPECT_EQ(carried.retargets, (std::vector<bool>{false, false, false}));
}

TEST(OnlineEvolvedTrajectories, OnlyRetriesDrawANewPopulation) {
  // A reachable path: a move that accomplishes its goal moves on with the
  // carried-over population; one that does not is retried with a new one.
  for (std::uint64_t seed : {1, 2, 3}) {
    ToyWorld world({"x", "y"});
    world.set_goals_from_path({{0, 10}, {10, 20}, {20, 30}, {30, 40}, {40, 50}, {50, 60}});
    RecordingOptimizer optimizer;
    auto context = world.context(optimizer, seed);
    make("window = 1\nreinitialise_on_retry = true").run(context);
    ASSERT_EQ(optimizer.retargets.size() + 1, world.moves.size());
    for (std::size_t k = 1; k < world.moves.size(); ++k)
      EXPECT_EQ(optimizer.retargets[k - 1], world.moves[k].goal == world.moves[k - 1].goal) << "move " << k;
  }
}

TEST(OnlineEvolvedTrajectories, RejectsBadConfigAndContext) {
  for (const auto* toml : {"otc = 0", "otc = -2", "window = 0", "tcf = 0", "reinitialise = \"yes\""}) {
    try {
      make(toml);
      FAIL() << toml;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("strategy.toml")) << toml;
    }
  }
  try {
    make("otc = 0");
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("otc"));
    EXPECT_THAT(e.what(), HasSubstr("found 0"));
  }
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {40, 50}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  auto context = world.context(optimizer);
  context.perceive = nullptr;
  EXPECT_THROW(make().run(context), Error);
}

TEST(OnlineEvolvedTrajectories, LoadsAsPlugin) {
  ToyWorld world({"x", "y"});
  world.set_goals_from_path({{20, 30}, {40, 50}, {60, 70}});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  toy::run_as_plugin("oet", "otc = 2\nwindow = 1", world, optimizer);
  EXPECT_LE(world.moves.size(), 2u);
}

TEST(OnlineEvolvedTrajectories, ReadsItsDeclaredKeysOnly) {
  toy::expect_reads_its_declared_keys<OnlineEvolvedTrajectories>(
      "tc = 300\ntcf = 75\ntarget_fitness = 0.0\n" "otc = 30\nreinitialise = false\nwindow = 3\nskip_futile_moves = false\n"
      "reinitialise_on_retry = true\npersist_to_goal = false\nmax_move_deg = 6.0\n", "scale_by = 2\n");
}

}  // namespace
}  // namespace cgda::oet
