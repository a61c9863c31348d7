#include "cgda/evolution.h"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"

namespace cgda {
namespace {

// A minimal steady-state optimizer: the initial population at once, then one
// random candidate per ask; a generation = `pop` children. Enough to pin down
// what minimize() counts and when it stops.
class RandomSearch final : public Optimizer {
 public:
  explicit RandomSearch(int pop) : pop_(pop) {}
  void start(const Bounds& bounds, std::uint64_t seed) override {
    bounds_ = bounds;
    rng_.seed(seed);
    retarget(true);
  }
  void retarget(bool) override {
    initial_ = true;
    generation_ = 0;
    stagnation_ = 0;
    children_ = 0;
    best_fitness_ = INFINITY;
  }
  const std::vector<Eigen::VectorXd>& ask() override {
    asked_.assign(initial_ ? pop_ : 1, Eigen::VectorXd(bounds_.size()));
    for (auto& c : asked_)
      for (int i = 0; i < bounds_.size(); ++i)
        c[i] = std::uniform_real_distribution<double>(bounds_.lower[i], bounds_.upper[i])(rng_);
    return asked_;
  }
  void tell(std::span<const double> fitness) override {
    for (std::size_t i = 0; i < fitness.size(); ++i)
      if (fitness[i] < candidate_fitness_) candidate_fitness_ = fitness[i], candidate_ = asked_[i];
    if (initial_) {
      initial_ = false;
      end_generation(false);
      return;
    }
    if (++children_ == pop_) children_ = 0, end_generation(true);
  }
  int generation() const override { return generation_; }
  int stagnation() const override { return stagnation_; }
  double best_fitness() const override { return best_fitness_; }
  const Eigen::VectorXd& best() const override { return best_; }

 private:
  void end_generation(bool count) {
    if (count) ++generation_;
    if (candidate_fitness_ < best_fitness_) {
      best_fitness_ = candidate_fitness_, best_ = candidate_, stagnation_ = 0;
    } else if (count) {
      ++stagnation_;
    }
  }
  int pop_;
  Bounds bounds_;
  std::mt19937_64 rng_;
  bool initial_ = true;
  int generation_ = 0, stagnation_ = 0, children_ = 0;
  double best_fitness_ = INFINITY, candidate_fitness_ = INFINITY;
  Eigen::VectorXd best_, candidate_;
  std::vector<Eigen::VectorXd> asked_;
};

Bounds box(int n, double lo, double hi) {
  return {Eigen::VectorXd::Constant(n, lo), Eigen::VectorXd::Constant(n, hi)};
}

TEST(Minimize, CountsPopulationTimesGenerationsPlusOne) {
  RandomSearch opt(10);
  opt.start(box(3, -15, 100), 7);
  // A fitness that never reaches 0 and keeps improving rarely: stops at tc.
  const auto r = minimize(opt, [](const Eigen::VectorXd& g) { return 1.0 + g.squaredNorm(); },
                          {.max_generations = 300, .max_stagnation = 1000, .target_fitness = 0});
  EXPECT_EQ(r.generations, 300);
  EXPECT_EQ(r.evaluations, 10 * (300 + 1));  // the paper's FTE on iron: 3010
}

TEST(Minimize, StopsOnStagnation) {
  RandomSearch opt(10);
  opt.start(box(2, 0, 1), 3);
  const auto r = minimize(opt, [](const Eigen::VectorXd&) { return 5.0; },
                          {.max_generations = 300, .max_stagnation = 3, .target_fitness = 0});
  EXPECT_EQ(r.generations, 3);
  EXPECT_EQ(r.evaluations, 10 * 4);
  EXPECT_EQ(r.fitness, 5.0);
}

TEST(Minimize, StagnationEndsARunOnlyOnceSettled) {
  const auto flat = [](const Eigen::VectorXd&) { return 5.0; };
  const Termination t{.max_generations = 12, .max_stagnation = 3, .target_fitness = 0};
  {
    RandomSearch opt(10);
    opt.start(box(2, 0, 1), 3);
    // Not settled at 5: stagnation does not count, tc does.
    const auto r = minimize(opt, flat, t, [](double best) { return best < 4.0; });
    EXPECT_EQ(r.generations, 12);
    EXPECT_EQ(r.evaluations, 10 * 13);
  }
  {
    RandomSearch opt(10);
    opt.start(box(2, 0, 1), 3);
    const auto r = minimize(opt, flat, t, [](double best) { return best < 6.0; });
    EXPECT_EQ(r.generations, 3);  // settled: tcf as usual
  }
}

TEST(Minimize, StopsWhenTheTargetIsReached) {
  RandomSearch opt(4);
  opt.start(box(1, 0, 1), 3);
  const auto r = minimize(opt, [](const Eigen::VectorXd&) { return 0.0; }, {});
  EXPECT_EQ(r.generations, 0);
  EXPECT_EQ(r.evaluations, 4);
}

TEST(Minimize, ZeroGenerationsEvaluatesOnlyTheInitialPopulation) {
  RandomSearch opt(10);
  opt.start(box(1, 0, 1), 3);
  const auto r = minimize(opt, [](const Eigen::VectorXd& g) { return 1 + g[0]; },
                          {.max_generations = 0, .max_stagnation = 5, .target_fitness = 0});
  EXPECT_EQ(r.evaluations, 10);
  EXPECT_GE(r.fitness, 1.0);
}

TEST(Minimize, ANonFiniteFitnessIsAnErrorNamingTheGenes) {
  RandomSearch opt(3);
  opt.start(box(2, 0, 1), 3);
  try {
    minimize(opt, [](const Eigen::VectorXd&) { return std::nan(""); }, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("not finite"));
  }
}

TEST(Minimize, RejectsNonsenseTermination) {
  RandomSearch opt(3);
  opt.start(box(1, 0, 1), 3);
  EXPECT_THROW(minimize(opt, [](const Eigen::VectorXd&) { return 1.0; }, {.max_generations = -1}), Error);
  EXPECT_THROW(minimize(opt, [](const Eigen::VectorXd&) { return 1.0; }, {.max_stagnation = 0}), Error);
}

}  // namespace
}  // namespace cgda

namespace cgda {
namespace {

TEST(Termination, DividedByRoundsUpAndKeepsAtLeastOneGeneration) {
  const Termination paper{300, 75, 0};
  const auto oet = paper.divided_by(30);  // docs/algorithms.md §4: 10 generations, 3 without improvement
  EXPECT_EQ(oet.max_generations, 10);
  EXPECT_EQ(oet.max_stagnation, 3);
  const auto iet = paper.divided_by(13);
  EXPECT_EQ(iet.max_generations, 24);
  EXPECT_EQ(iet.max_stagnation, 6);
  EXPECT_EQ(Termination({0, 1, 0}).divided_by(5).max_generations, 1);
  EXPECT_THROW(paper.divided_by(0), Error);
}

}  // namespace
}  // namespace cgda
