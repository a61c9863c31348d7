// random_search: an optimizer plugin that samples the bounds uniformly.
// A template: it shows the whole contract of an optimizer plugin (config keys
// read in the constructor, errors as cgda::Error, ask/tell, generations,
// stagnation and the hall of fame) in the fewest lines.
#include <limits>
#include <random>

#include <cgda/error.h>
#include <cgda/options.h>
#include <cgda/optimizer.h>

namespace {

class RandomSearch final : public cgda::Optimizer {
 public:
  // Every key, declared once (cgda/options.h): the member holds the
  // default, visit() names the key with its meaning and range. The same
  // visit reads the config (the host reports keys nobody read as unknown)
  // and declares the keys for describe().
  struct Options {
    int samples = 10;
    void visit(cgda::Keys& keys) {
      keys("samples", samples, "candidates per generation", {.min = 1, .max = 100000});
    }
  };

  explicit RandomSearch(const cgda::Config& config) : samples_(cgda::read_keys<Options>(config).samples) {}

  // The host checks a config against this before the plugin is made, and
  // `cgda-host --describe random_search` prints it.
  static cgda::PluginDescription describe() {
    return {"Samples the bounds uniformly (a plugin template)", cgda::declared_keys<Options>(), {}};
  }

  void start(const cgda::Bounds& bounds, std::uint64_t seed) override {
    for (int i = 0; i < bounds.size(); ++i)
      cgda::require(bounds.lower[i] < bounds.upper[i], "random_search: bounds of gene " + std::to_string(i) +
                                                           " are inverted or empty");
    bounds_ = bounds;
    rng_.seed(seed);
    retarget(true);
  }

  void retarget(bool) override {
    generation_ = -1;  // the first tell() completes generation 0
    stagnation_ = 0;
    best_fitness_ = std::numeric_limits<double>::infinity();
  }

  // One generation = `samples` uniform draws.
  const std::vector<Eigen::VectorXd>& ask() override {
    asked_.resize(static_cast<std::size_t>(samples_));
    for (auto& c : asked_) {
      c.resize(bounds_.size());
      for (int i = 0; i < bounds_.size(); ++i)
        c[i] = std::uniform_real_distribution<double>(bounds_.lower[i], bounds_.upper[i])(rng_);
    }
    return asked_;
  }

  void tell(std::span<const double> fitness) override {
    bool improved = false;
    for (std::size_t i = 0; i < fitness.size(); ++i)
      if (fitness[i] < best_fitness_) best_fitness_ = fitness[i], best_ = asked_[i], improved = true;
    ++generation_;
    stagnation_ = improved ? 0 : stagnation_ + 1;
  }

  int generation() const override { return generation_; }
  int stagnation() const override { return stagnation_; }
  double best_fitness() const override { return best_fitness_; }
  const Eigen::VectorXd& best() const override { return best_; }

 private:
  int samples_;
  cgda::Bounds bounds_;
  std::mt19937_64 rng_;
  int generation_ = -1, stagnation_ = 0;
  double best_fitness_ = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_;
  std::vector<Eigen::VectorXd> asked_;
};

}  // namespace

CGDA_PLUGIN(Optimizer, RandomSearch, "random_search", "1.0.0")
