// Optimizer plugin "testoptimizer": seeded random search (a population drawn
// uniformly in the bounds every generation), enough to drive a strategy.
#include <cmath>
#include <limits>
#include <random>

#include "cgda/optimizer.h"
#include "toy_world.h"

namespace cgda::test {
namespace {

class TestOptimizer final : public Optimizer {
 public:
  explicit TestOptimizer(const Config& config) : population_(config.get_int_as<int>("population", 8, 1, 10000)) {}

  static PluginDescription describe() {
    return {"Seeded random search (test-only)",
            {{"population", "integer", "8", "", "candidates per generation, 1 to 10000", false}},
            {}};
  }

  void start(const Bounds& bounds, std::uint64_t seed) override {
    require(bounds.lower.size() == bounds.upper.size() && bounds.size() > 0, "testoptimizer: bad bounds");
    for (int i = 0; i < bounds.size(); ++i)
      require(std::isfinite(bounds.lower[i]) && std::isfinite(bounds.upper[i]) && bounds.lower[i] <= bounds.upper[i],
              "testoptimizer: inverted or non-finite bounds");
    bounds_ = bounds;
    rng_.seed(seed);
    retarget(true);
  }
  void retarget(bool) override {
    generation_ = -1;
    stagnation_ = 0;
    best_fitness_ = std::numeric_limits<double>::infinity();
    best_ = bounds_.lower;
    draw();
  }
  const std::vector<Eigen::VectorXd>& ask() override { return candidates_; }
  void tell(std::span<const double> fitness) override {
    require(fitness.size() == candidates_.size(), "testoptimizer: one fitness per candidate");
    bool improved = false;
    for (std::size_t i = 0; i < fitness.size(); ++i) {
      if (fitness[i] < best_fitness_) {
        best_fitness_ = fitness[i];
        best_ = candidates_[i];
        improved = true;
      }
    }
    ++generation_;
    stagnation_ = improved ? 0 : stagnation_ + 1;
    draw();
  }
  int generation() const override { return generation_; }
  int stagnation() const override { return stagnation_; }
  double best_fitness() const override { return best_fitness_; }
  const Eigen::VectorXd& best() const override { return best_; }

 private:
  void draw() {
    candidates_.assign(static_cast<std::size_t>(population_), Eigen::VectorXd(bounds_.size()));
    for (auto& c : candidates_)
      for (int i = 0; i < bounds_.size(); ++i)
        c[i] = std::uniform_real_distribution<double>(bounds_.lower[i], bounds_.upper[i])(rng_);
  }

  int population_;
  Bounds bounds_;
  std::mt19937_64 rng_;
  std::vector<Eigen::VectorXd> candidates_;
  Eigen::VectorXd best_;
  double best_fitness_ = std::numeric_limits<double>::infinity();
  int generation_ = -1;
  int stagnation_ = 0;
};

}  // namespace
}  // namespace cgda::test

CGDA_PLUGIN(Optimizer, cgda::test::TestOptimizer, "testoptimizer", "0.1.0")
