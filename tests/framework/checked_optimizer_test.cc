// CheckedOptimizer: the ask/tell contract every optimizer plugin is held to,
// against optimizers that break one rule each.
#include "cgda/checked_optimizer.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/evolution.h"

namespace cgda {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// A grid search that can be told to misbehave.
class Faulty final : public Optimizer {
 public:
  enum class Fault { none, empty, wrong_dimension, outside_bounds, nan_gene, best_outside };
  explicit Faulty(Fault fault) : fault_(fault) {}
  void start(const Bounds& bounds, std::uint64_t) override {
    bounds_ = bounds;
    retarget();
  }
  void retarget(bool = false) override {
    generation_ = -1;
    best_fitness_ = std::numeric_limits<double>::infinity();
  }
  const std::vector<Eigen::VectorXd>& ask() override {
    asked_.assign(3, (bounds_.lower + bounds_.upper) / 2);
    asked_[1] = bounds_.lower;
    asked_[2] = bounds_.upper;
    if (fault_ == Fault::empty) asked_.clear();
    if (fault_ == Fault::wrong_dimension) asked_[1].resize(bounds_.size() + 1);
    if (fault_ == Fault::outside_bounds) asked_[2][0] = bounds_.upper[0] + 1e-9;
    if (fault_ == Fault::nan_gene) asked_[0][0] = std::nan("");
    return asked_;
  }
  void tell(std::span<const double> fitness) override {
    for (std::size_t i = 0; i < fitness.size(); ++i)
      if (fitness[i] < best_fitness_) best_fitness_ = fitness[i], best_ = asked_[i];
    if (fault_ == Fault::best_outside) best_ = bounds_.lower.array() - 1.0;
    ++generation_;
  }
  int generation() const override { return generation_; }
  int stagnation() const override { return 0; }
  double best_fitness() const override { return best_fitness_; }
  const Eigen::VectorXd& best() const override { return best_; }

 private:
  Fault fault_;
  Bounds bounds_;
  int generation_ = -1;
  double best_fitness_ = 0;
  Eigen::VectorXd best_;
  std::vector<Eigen::VectorXd> asked_;
};

const Bounds kBounds{Eigen::Vector2d(-1, 0), Eigen::Vector2d(1, 2)};

std::string error_of_run(Faulty::Fault fault) {
  CheckedOptimizer o(std::make_shared<Faulty>(fault), "optimizer 'faulty'");
  try {
    o.start(kBounds, 1);
    minimize(o, [](const Eigen::VectorXd& g) { return g.squaredNorm(); }, {.max_generations = 2, .max_stagnation = 5});
    o.best();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(CheckedOptimizer, AWellBehavedOptimizerRunsAndIsCounted) {
  CheckedOptimizer o(std::make_shared<Faulty>(Faulty::Fault::none), "optimizer 'grid'");
  o.start(kBounds, 1);
  const EvolutionResult r =
      minimize(o, [](const Eigen::VectorXd& g) { return g.squaredNorm(); }, {.max_generations = 2, .max_stagnation = 5});
  EXPECT_EQ(r.evaluations, 9);  // generations 0, 1, 2 of three candidates
  EXPECT_EQ(o.evaluations(), 9);
  EXPECT_EQ(o.best(), Eigen::Vector2d(0, 1));
}

TEST(CheckedOptimizer, EachBrokenRuleNamesThePluginAndTheRule) {
  EXPECT_THAT(error_of_run(Faulty::Fault::empty), AllOf(HasSubstr("optimizer 'faulty'"), HasSubstr("no candidate")));
  EXPECT_THAT(error_of_run(Faulty::Fault::wrong_dimension),
              AllOf(HasSubstr("optimizer 'faulty'"), HasSubstr("candidate 1 with 3 genes, expected 2")));
  EXPECT_THAT(error_of_run(Faulty::Fault::outside_bounds),
              AllOf(HasSubstr("candidate 2 with gene 0"), HasSubstr("outside its bounds [-1, 1]")));
  EXPECT_THAT(error_of_run(Faulty::Fault::nan_gene), AllOf(HasSubstr("candidate 0 with gene 0 = nan")));
  EXPECT_THAT(error_of_run(Faulty::Fault::best_outside), AllOf(HasSubstr("best() has gene 0 = -2")));
}

TEST(CheckedOptimizer, BoundsAndTellsAreChecked) {
  CheckedOptimizer o(std::make_shared<Faulty>(Faulty::Fault::none), "optimizer 'grid'");
  EXPECT_THROW(o.ask(), Error);  // before start()
  EXPECT_THROW(o.start(Bounds{Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)}, 1), Error);  // inverted
  EXPECT_THROW(o.start(Bounds{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, INFINITY)}, 1), Error);
  EXPECT_THROW(o.start(Bounds{Eigen::VectorXd(0), Eigen::VectorXd(0)}, 1), Error);  // no gene
  o.start(kBounds, 1);
  const double one = 1.0;
  EXPECT_THROW(o.tell(std::span<const double>(&one, 1)), Error);  // nothing asked
  o.ask();
  const double two[2] = {1.0, 2.0};
  try {
    o.tell(two);
    FAIL() << "two fitnesses for three candidates accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("2 fitness values for the 3 candidates asked"));
  }
  const double bad[3] = {1.0, NAN, 2.0};
  EXPECT_THROW(o.tell(bad), Error);
  EXPECT_EQ(o.evaluations(), 0);
}

}  // namespace
}  // namespace cgda
