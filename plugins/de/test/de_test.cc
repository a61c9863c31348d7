#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/evolution.h"
#include "cgda/plugin.h"
#include "differential_evolution.h"

namespace cgda::de {
namespace {

using ::testing::HasSubstr;

Bounds box(int n, double lo, double hi) {
  return {Eigen::VectorXd::Constant(n, lo), Eigen::VectorXd::Constant(n, hi)};
}

DifferentialEvolution make(const std::string& toml = {}) {
  return DifferentialEvolution(Config::parse(toml, "de.toml"));
}

double sphere(const Eigen::VectorXd& g) {
  Eigen::VectorXd optimum(g.size());
  for (int i = 0; i < g.size(); ++i) optimum[i] = 10.0 * (i + 1);
  return (g - optimum).squaredNorm();
}

TEST(DifferentialEvolution, MinimisesASphere) {
  auto de = make();
  de.start(box(5, -15, 100), 3);
  const auto r = minimize(de, sphere, {.max_generations = 300, .max_stagnation = 300, .target_fitness = 1e-6});
  EXPECT_LT(r.fitness, 1e-3) << r.best.transpose();
  EXPECT_DOUBLE_EQ(sphere(r.best), r.fitness);
}

TEST(DifferentialEvolution, FindsAnOptimumOnTheBound) {
  auto de = make();
  de.start(box(3, 0, 5), 3);  // optimum (10, 20, 30) lies beyond: best is the corner (5, 5, 5)
  const auto r = minimize(de, sphere, {.max_generations = 200, .max_stagnation = 200, .target_fitness = 0});
  EXPECT_NEAR(r.best[0], 5, 1e-3);
  EXPECT_NEAR(r.best[2], 5, 1e-3);
}

TEST(DifferentialEvolution, AsksGenerationsInBatchesAndCountsThem) {
  auto de = make("population = 8");
  de.start(box(2, -1, 1), 1);
  EXPECT_EQ(de.ask().size(), 8u);
  for (int g : {0, 1, 12}) {
    de.start(box(2, -1, 1), 1);
    const auto r = minimize(de, [](const Eigen::VectorXd& x) { return 1 + x.squaredNorm(); },
                            {.max_generations = g, .max_stagnation = 1000, .target_fitness = 0});
    EXPECT_EQ(r.evaluations, 8L * (g + 1));
    EXPECT_EQ(r.generations, g);
  }
}

TEST(DifferentialEvolution, EveryCandidateStaysInsideTheBounds) {
  auto de = make("differential_weight = 2.0\ncrossover_probability = 1.0");
  const Bounds b{Eigen::Vector3d(-15, 0, 2), Eigen::Vector3d(100, 0.01, 2)};
  de.start(b, 9);
  for (int it = 0; it < 50; ++it) {
    const auto& c = de.ask();
    std::vector<double> f;
    for (const auto& x : c) {
      for (int i = 0; i < 3; ++i) {
        ASSERT_GE(x[i], b.lower[i]);
        ASSERT_LE(x[i], b.upper[i]);
      }
      f.push_back(-x.sum());  // pushes the population against the upper bounds
    }
    de.tell(f);
  }
}

TEST(DifferentialEvolution, SeededRepeatability) {
  const auto run = [](std::uint64_t seed) {
    auto de = make();
    de.start(box(3, -15, 100), seed);
    return minimize(de, sphere, {.max_generations = 10, .max_stagnation = 100, .target_fitness = 0}).best;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4), run(5));
}

TEST(DifferentialEvolution, RetargetKeepsThePopulation) {
  auto de = make();
  de.start(box(2, -15, 100), 2);
  minimize(de, sphere, {.max_generations = 5, .max_stagnation = 100, .target_fitness = 0});
  const auto pop = de.population();
  de.retarget();
  EXPECT_EQ(de.generation(), 0);
  EXPECT_TRUE(std::isinf(de.best_fitness()));
  EXPECT_EQ(de.ask(), pop);
}

TEST(DifferentialEvolution, RejectsBadConfigNamingTheKey) {
  const auto expect_error = [](const std::string& toml, const std::string& key) {
    try {
      make(toml);
      FAIL() << toml;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("de.toml"));
      EXPECT_THAT(e.what(), HasSubstr(key));
    }
  };
  expect_error("population = 3", "population");
  expect_error("population = 0", "population");
  expect_error("differential_weight = 0", "differential_weight");
  expect_error("differential_weight = 2.5", "differential_weight");
  expect_error("crossover_probability = 1.1", "crossover_probability");
  auto de = make();
  EXPECT_THROW(de.start({Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)}, 1), Error);
}

TEST(DifferentialEvolution, LoadsAsPlugin) {
  const PluginLoader loader({CGDA_PLUGIN_DIR});
  const auto de = loader.create<Optimizer>("de", Config::parse("population = 6", "de.toml"));
  de->start(box(2, 0, 1), 1);
  EXPECT_EQ(de->ask().size(), 6u);
}

}  // namespace
}  // namespace cgda::de
