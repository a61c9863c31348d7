#include "cgda/evolution.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <random>
#include <thread>

#include <fmt/format.h>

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

// Batch evaluation (BatchEvaluator): shares of one ask() on workers of their own.

std::vector<Eigen::VectorXd> candidates(int count) {
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < count; ++i) out.push_back(Eigen::VectorXd::Constant(2, 0.5 * i));
  return out;
}

// A worker that notices being used by two threads at once, and knows which
// candidates it evaluated.
struct Worker {
  std::atomic<bool> busy{false};
  std::atomic<int> overlaps{0};
  std::vector<double> seen;
};

TEST(BatchEvaluator, EachWorkerTakesOneContiguousShareAndTheScoresAreInOrder) {
  for (const int threads : {1, 2, 3, 8}) {
    std::vector<std::shared_ptr<Worker>> made;
    BatchEvaluator evaluate(
        [&]() -> Fitness {
          auto w = std::make_shared<Worker>();
          made.push_back(w);
          return [w](const Eigen::VectorXd& u) {
            if (w->busy.exchange(true)) ++w->overlaps;
            w->seen.push_back(u[0]);
            const double f = u.squaredNorm();
            w->busy = false;
            return f;
          };
        },
        threads);
    std::vector<double> scores;
    for (int batch = 0; batch < 3; ++batch) {
      evaluate.evaluate(candidates(10), scores);
      ASSERT_EQ(scores.size(), 10u);
      for (int i = 0; i < 10; ++i) EXPECT_DOUBLE_EQ(scores[static_cast<std::size_t>(i)], 2 * 0.25 * i * i);
    }
    // At most one worker per candidate, made once and kept.
    ASSERT_EQ(made.size(), static_cast<std::size_t>(std::min(threads, 10))) << threads << " threads";
    std::vector<double> all;
    for (const auto& w : made) {
      EXPECT_EQ(w->overlaps, 0) << "a worker was used by two threads at once";
      // Three batches of the same share: each share is contiguous.
      const std::size_t share = w->seen.size() / 3;
      ASSERT_EQ(w->seen.size(), 3 * share);
      for (std::size_t k = 1; k < share; ++k) EXPECT_DOUBLE_EQ(w->seen[k], w->seen[k - 1] + 0.5);
      all.insert(all.end(), w->seen.begin(), w->seen.begin() + static_cast<std::ptrdiff_t>(share));
    }
    std::sort(all.begin(), all.end());
    ASSERT_EQ(all.size(), 10u) << "every candidate evaluated once per batch";
    for (int i = 0; i < 10; ++i) EXPECT_DOUBLE_EQ(all[static_cast<std::size_t>(i)], 0.5 * i);
  }
}

TEST(BatchEvaluator, TwoThreadsEvaluateAtOnce) {
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: nothing runs at once";
  // Each of the two shares waits until both are inside: only two threads at
  // once get past it. A bounded wait, so that a serial evaluation fails the
  // test instead of hanging it.
  std::mutex m;
  std::condition_variable cv;
  int inside = 0;
  bool timed_out = false;
  BatchEvaluator evaluate(
      [&]() -> Fitness {
        return [&](const Eigen::VectorXd& u) {
          std::unique_lock lock(m);
          ++inside;
          cv.notify_all();
          if (!cv.wait_for(lock, std::chrono::seconds(30), [&] { return inside >= 2; })) timed_out = true;
          return u[0];
        };
      },
      2);
  std::vector<double> scores;
  evaluate.evaluate(candidates(2), scores);
  EXPECT_FALSE(timed_out) << "the two candidates were not evaluated at once";
  EXPECT_EQ(inside, 2);
}

TEST(BatchEvaluator, TheErrorOfTheFirstFailingCandidateIsRethrown) {
  for (const int threads : {1, 3}) {
    BatchEvaluator evaluate(
        [] {
          return Fitness([](const Eigen::VectorXd& u) -> double {
            if (u[0] == 1.0 || u[0] == 4.0) throw Error(fmt::format("candidate at {}", u[0]));
            return 0.0;
          });
        },
        threads);
    std::vector<double> scores;
    try {
      evaluate.evaluate(candidates(10), scores);
      FAIL() << "expected an error";
    } catch (const Error& e) {
      EXPECT_STREQ(e.what(), "candidate at 1") << threads << " threads";
    }
  }
  EXPECT_THROW(BatchEvaluator([] { return Fitness([](const Eigen::VectorXd&) { return 0.0; }); }, 0), Error);
}

TEST(BatchEvaluator, MinimizeGivesTheSameRunOnAnyNumberOfThreads) {
  const auto run = [](int threads) {
    RandomSearch opt(12);
    opt.start(box(3, -1, 1), 7);
    BatchEvaluator evaluate([] { return Fitness([](const Eigen::VectorXd& u) { return (u.array() - 0.3).abs().sum(); }); },
                            threads);
    return minimize(opt, evaluate, {.max_generations = 20, .max_stagnation = 5});
  };
  const EvolutionResult one = run(1);
  EXPECT_GT(one.evaluations, 12);
  for (const int threads : {2, 4}) {
    const EvolutionResult many = run(threads);
    EXPECT_EQ(many.evaluations, one.evaluations);
    EXPECT_EQ(many.generations, one.generations);
    EXPECT_EQ(many.fitness, one.fitness);
    EXPECT_EQ(many.best, one.best);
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
