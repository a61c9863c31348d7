#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/evolution.h"
#include "crossover.h"
#include "steady_state_tournament.h"

namespace cgda::sst {
namespace {

using ::testing::HasSubstr;

Bounds box(int n, double lo, double hi) {
  return {Eigen::VectorXd::Constant(n, lo), Eigen::VectorXd::Constant(n, hi)};
}

SteadyStateTournament make(const std::string& toml = {}) {
  return SteadyStateTournament(Config::parse(toml, "optimizer.toml"));
}

double sphere(const Eigen::VectorXd& g) {
  Eigen::VectorXd optimum(g.size());
  for (int i = 0; i < g.size(); ++i) optimum[i] = 10.0 * (i + 1);
  return (g - optimum).squaredNorm();
}

TEST(SteadyStateTournament, DefaultsAreThePapers) {
  const auto sst = make();
  EXPECT_EQ(sst.parameters().population, 10);
  EXPECT_EQ(sst.parameters().tournament, 3);
  EXPECT_DOUBLE_EQ(sst.parameters().mutation_probability, 0.6);
  EXPECT_EQ(sst.parameters().crossovers.size(), 12u);
}

TEST(SteadyStateTournament, AsksThePopulationThenOneChildAtATime) {
  auto sst = make();
  sst.start(box(3, -15, 100), 1);
  ASSERT_EQ(sst.ask().size(), 10u);
  EXPECT_EQ(&sst.ask(), &sst.ask());  // asking again without telling: same candidates
  std::vector<double> f(10, 1.0);
  sst.tell(f);
  EXPECT_EQ(sst.generation(), 0);
  for (int i = 0; i < 25; ++i) {
    ASSERT_EQ(sst.ask().size(), 1u);
    sst.tell(std::vector<double>{2.0});
    EXPECT_EQ(sst.generation(), (i + 1) / 10);
  }
}

TEST(SteadyStateTournament, EvaluationsArePopulationTimesGenerationsPlusOne) {
  for (int generations : {0, 1, 7, 300}) {
    auto sst = make();
    sst.start(box(3, -15, 100), 42);
    const auto r = minimize(sst, [](const Eigen::VectorXd& g) { return 1.0 + sphere(g); },
                            {.max_generations = generations, .max_stagnation = 100000, .target_fitness = 0});
    EXPECT_EQ(r.generations, generations);
    EXPECT_EQ(r.evaluations, 10L * (generations + 1));  // 3010 for tc = 300 (paper, FTE on iron)
  }
  auto sst = make("population = 7\ntournament = 4");
  sst.start(box(2, 0, 1), 3);
  const auto r = minimize(sst, sphere, {.max_generations = 20, .max_stagnation = 1000, .target_fitness = -1});
  EXPECT_EQ(r.evaluations, 7L * 21);
}

TEST(SteadyStateTournament, MinimisesASphereInsideTheBounds) {
  auto sst = make();
  sst.start(box(3, -15, 100), 5);
  const auto r = minimize(sst, sphere, {.max_generations = 300, .max_stagnation = 300, .target_fitness = 0});
  EXPECT_LT(r.fitness, 1.0) << r.best.transpose();
  EXPECT_DOUBLE_EQ(r.fitness, sphere(r.best));
}

TEST(SteadyStateTournament, SameSeedSameTrajectoryOtherSeedAnother) {
  const auto trajectory = [](std::uint64_t seed) {
    auto sst = make();
    sst.start(box(3, -15, 100), seed);
    std::vector<double> out;
    const Fitness f = [&](const Eigen::VectorXd& g) {
      out.insert(out.end(), g.data(), g.data() + g.size());
      return sphere(g);
    };
    minimize(sst, f, {.max_generations = 20, .max_stagnation = 100, .target_fitness = 0});
    return out;
  };
  const auto a = trajectory(11), b = trajectory(11), c = trajectory(12);
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(a, c);
}

TEST(SteadyStateTournament, HallOfFameChangesAtGenerationEndsOnStrictImprovement) {
  auto sst = make();
  sst.start(box(2, 0, 1), 9);
  sst.ask();
  sst.tell(std::vector<double>(10, 5.0));
  EXPECT_EQ(sst.best_fitness(), 5.0);
  EXPECT_EQ(sst.stagnation(), 0);
  // A generation of equal fitness is no improvement.
  for (int i = 0; i < 10; ++i) sst.ask(), sst.tell(std::vector<double>{5.0});
  EXPECT_EQ(sst.generation(), 1);
  EXPECT_EQ(sst.stagnation(), 1);
  // A better child mid-generation shows only when the generation ends.
  sst.ask();
  const Eigen::VectorXd better = sst.ask().front();
  sst.tell(std::vector<double>{1.0});
  for (int i = 0; i < 8; ++i) {
    sst.ask(), sst.tell(std::vector<double>{6.0});
    EXPECT_EQ(sst.best_fitness(), 5.0);
  }
  sst.ask(), sst.tell(std::vector<double>{6.0});
  EXPECT_EQ(sst.generation(), 2);
  EXPECT_EQ(sst.best_fitness(), 1.0);
  EXPECT_EQ(sst.best(), better);
  EXPECT_EQ(sst.stagnation(), 0);
  // Worse generations keep the hall of fame and count stagnation.
  for (int i = 0; i < 30; ++i) sst.ask(), sst.tell(std::vector<double>{9.0});
  EXPECT_EQ(sst.generation(), 5);
  EXPECT_EQ(sst.stagnation(), 3);
  EXPECT_EQ(sst.best_fitness(), 1.0);
}

TEST(SteadyStateTournament, StopsOnStagnationThroughMinimize) {
  auto sst = make();
  sst.start(box(2, 0, 1), 9);
  const auto r = minimize(sst, [](const Eigen::VectorXd&) { return 3.0; },
                          {.max_generations = 300, .max_stagnation = 75, .target_fitness = 0});
  EXPECT_EQ(r.generations, 75);
  EXPECT_EQ(r.evaluations, 10 * 76);
}

TEST(SteadyStateTournament, RetargetKeepsThePopulationAndReevaluatesIt) {
  auto sst = make();
  sst.start(box(3, -15, 100), 4);
  minimize(sst, sphere, {.max_generations = 5, .max_stagnation = 100, .target_fitness = 0});
  const auto before = sst.population();
  sst.retarget();
  EXPECT_EQ(sst.generation(), 0);
  EXPECT_EQ(sst.stagnation(), 0);
  EXPECT_EQ(sst.best_fitness(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(sst.ask(), before);  // the whole population, as it was
  sst.tell(std::vector<double>(10, 2.0));
  EXPECT_EQ(sst.best_fitness(), 2.0);  // the new fitness, not the stale one
  sst.retarget(true);
  EXPECT_NE(sst.ask(), before);  // drawn anew
  for (const auto& g : sst.ask())
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(g[i] >= -15 && g[i] <= 100);
}

TEST(SteadyStateTournament, MutationRedrawsExactlyOneGene) {
  // With the average operator alone the child is the parents' mean, so every
  // difference from a mean of two population members is the mutation's.
  auto sst = make("crossovers = [\"average\"]\nmutation_probability = 1.0");
  sst.start(box(4, 0, 1), 8);
  sst.ask();
  std::vector<double> f(10);
  std::iota(f.begin(), f.end(), 0.0);
  sst.tell(f);
  int mutated_genes[4] = {0, 0, 0, 0};
  for (int it = 0; it < 400; ++it) {
    const auto pop = sst.population();
    const Eigen::VectorXd child = sst.ask().front();
    int best_match = 99, which = -1;
    for (std::size_t a = 0; a < pop.size(); ++a)
      for (std::size_t b = 0; b < pop.size(); ++b) {
        const Eigen::VectorXd mean = 0.5 * (pop[a] + pop[b]);
        int differ = 0, gene = -1;
        for (int i = 0; i < 4; ++i)
          if (std::abs(mean[i] - child[i]) > 1e-12) ++differ, gene = i;
        if (differ < best_match) best_match = differ, which = gene;
      }
    EXPECT_LE(best_match, 1);
    if (best_match == 1) ++mutated_genes[which];
    sst.tell(std::vector<double>{static_cast<double>(it % 13)});
  }
  for (int i = 0; i < 4; ++i) EXPECT_GT(mutated_genes[i], 40) << "gene " << i;  // gene 0 too
}

TEST(SteadyStateTournament, NoMutationNoChangeBeyondTheCrossover) {
  auto sst = make("crossovers = [\"average\"]\nmutation_probability = 0.0");
  sst.start(box(2, 0, 1), 8);
  sst.ask();
  sst.tell(std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  for (int it = 0; it < 50; ++it) {
    const auto pop = sst.population();
    const Eigen::VectorXd child = sst.ask().front();
    bool is_mean = false;
    for (const auto& a : pop)
      for (const auto& b : pop) is_mean |= (0.5 * (a + b) - child).norm() < 1e-12;
    EXPECT_TRUE(is_mean);
    sst.tell(std::vector<double>{0.5});
  }
}

TEST(Crossover, EveryOperatorKeepsEveryGeneInsideTheBoundsGeneZeroIncluded) {
  std::mt19937_64 rng(123);
  Bounds b{Eigen::Vector3d(-15, 0, 50), Eigen::Vector3d(100, 1, 50.5)};
  for (const auto op : all_crossovers()) {
    int gene0_changed = 0;
    std::set<double> gene0_values;
    for (int it = 0; it < 3000; ++it) {
      Eigen::VectorXd p(3), q(3);
      for (int i = 0; i < 3; ++i) {
        const double lo = b.lower[i], hi = b.upper[i];
        // Parents on the bounds half of the time: where operators overshoot.
        const int mode = it % 4;
        p[i] = mode == 0 ? lo : mode == 1 ? hi : std::uniform_real_distribution<double>(lo, hi)(rng);
        q[i] = mode == 0 ? hi : std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      const auto child = crossover(op, p, q, b, {}, rng);
      ASSERT_EQ(child.size(), 3);
      for (int i = 0; i < 3; ++i) {
        ASSERT_TRUE(std::isfinite(child[i])) << to_string(op);
        ASSERT_GE(child[i], b.lower[i]) << to_string(op) << " gene " << i;
        ASSERT_LE(child[i], b.upper[i]) << to_string(op) << " gene " << i;
      }
      if (child[0] != p[0]) ++gene0_changed;
      gene0_values.insert(child[0]);
    }
    EXPECT_GT(gene0_changed, 300) << to_string(op) << ": gene 0 is treated unlike the others";
    EXPECT_GT(gene0_values.size(), 2u) << to_string(op);
  }
}

TEST(Crossover, IdenticalParentsGiveTheSameChild) {
  std::mt19937_64 rng(5);
  const Bounds b = box(3, -15, 100);
  const Eigen::Vector3d p(1, 2, 3);
  for (const auto op : all_crossovers()) EXPECT_EQ(crossover(op, p, p, b, {}, rng), p) << to_string(op);
}

TEST(Crossover, NamesRoundTrip) {
  for (const auto op : all_crossovers()) {
    Crossover back;
    ASSERT_TRUE(parse_crossover(to_string(op), &back));
    EXPECT_EQ(back, op);
  }
  Crossover unused;
  EXPECT_FALSE(parse_crossover("two_point", &unused));
}

void expect_config_error(const std::string& toml, const std::string& key, const std::string& found) {
  try {
    make(toml);
    FAIL() << "expected an error for: " << toml;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("optimizer.toml")) << toml;
    EXPECT_THAT(e.what(), HasSubstr(key)) << toml;
    EXPECT_THAT(e.what(), HasSubstr(found)) << toml;
  }
}

TEST(SteadyStateTournament, RejectsBadConfigNamingTheKey) {
  expect_config_error("population = 0", "population", "found 0");
  expect_config_error("population = 1", "population", "found 1");
  expect_config_error("population = -3", "population", "found -3");
  expect_config_error("population = 10.5", "population", "integer");
  expect_config_error("tournament = 2", "tournament", "found 2");
  expect_config_error("tournament = 11", "tournament", "population = 10");
  expect_config_error("population = 4\ntournament = 5", "tournament", "found 5");
  expect_config_error("mutation_probability = -0.1", "mutation_probability", "[0, 1]");
  expect_config_error("mutation_probability = 1.5", "mutation_probability", "found 1.5");
  expect_config_error("crossovers = []", "crossovers", "at least one");
  expect_config_error("crossovers = [\"sbx\", \"two_point\"]", "crossovers[1]", "two_point");
  expect_config_error("crossovers = [\"sbx\", \"sbx\"]", "crossovers[1]", "twice");
  expect_config_error("sbx_eta = -1", "sbx_eta", "found -1");
  expect_config_error("blx_alpha = -0.5", "blx_alpha", "found -0.5");
}

TEST(SteadyStateTournament, RejectsBadParametersWithoutAConfig) {
  Parameters p;
  p.population = 0;
  EXPECT_THROW(SteadyStateTournament{p}, Error);
}

TEST(SteadyStateTournament, RejectsBadBounds) {
  const auto expect_bounds_error = [](const Bounds& b, const std::string& what) {
    auto sst = make();
    try {
      sst.start(b, 1);
      FAIL() << "expected an error: " << what;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  expect_bounds_error({Eigen::Vector2d(0, 5), Eigen::Vector2d(1, 4)}, "gene 1: expected lower <= upper, found [5, 4]");
  expect_bounds_error({Eigen::Vector2d(0, std::nan("")), Eigen::Vector2d(1, 4)}, "gene 1: expected finite");
  expect_bounds_error({Eigen::Vector2d(0, 0), Eigen::Vector2d(1, INFINITY)}, "expected finite");
  expect_bounds_error({Eigen::VectorXd(0), Eigen::VectorXd(0)}, "size >= 1");
  expect_bounds_error({Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(3)}, "same size");
}

TEST(SteadyStateTournament, RejectsMisuse) {
  auto sst = make();
  EXPECT_THROW(sst.ask(), Error);
  sst.start(box(2, 0, 1), 1);
  EXPECT_THROW(sst.tell(std::vector<double>{1.0}), Error);  // nothing asked
  sst.ask();
  EXPECT_THROW(sst.tell(std::vector<double>{1.0}), Error);  // 10 asked
  std::vector<double> f(10, 1.0);
  f[3] = std::nan("");
  EXPECT_THROW(sst.tell(f), Error);
}

TEST(SteadyStateTournament, DegenerateBoundsHoldTheGene) {
  auto sst = make();
  sst.start({Eigen::Vector2d(3, 0), Eigen::Vector2d(3, 1)}, 1);
  const auto r = minimize(sst, sphere, {.max_generations = 10, .max_stagnation = 100, .target_fitness = 0});
  EXPECT_EQ(r.best[0], 3.0);
}

}  // namespace
}  // namespace cgda::sst

#include "cgda/plugin.h"

namespace cgda::sst {
namespace {

TEST(SteadyStateTournament, LoadsAsPluginAndReportsUnreadKeys) {
  const PluginLoader loader({CGDA_PLUGIN_DIR});
  auto config = Config::parse("population = 6\ntournament = 3\ntournamnet = 4", "optimizer.toml");
  const auto sst = loader.create<Optimizer>("sst", config);
  sst->start(box(2, 0, 1), 1);
  EXPECT_EQ(sst->ask().size(), 6u);
  EXPECT_THROW(config.check_all_used(), Error);  // the misspelt key is reported
}

}  // namespace
}  // namespace cgda::sst
