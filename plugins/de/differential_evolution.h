// Differential evolution, DE/rand/1/bin (Storn & Price), behind the same
// ask/tell Optimizer interface as SST: a generational, batch-asking
// optimizer, which shows that the interface is not SST-shaped.
//
// Config keys ([optimizer] table):
//   population            int >= 4 (three distinct donors besides the
//                         target), default 20
//   differential_weight   F in (0, 2], default 0.5
//   crossover_probability CR in [0, 1], default 0.9
//
// The first ask() after start()/retarget() returns the whole population;
// each later ask() returns one trial vector per individual (a generation),
// and tell() keeps a trial when it is at least as fit as its target.
// Evaluations after G generations = population (G + 1). A trial gene
// outside the bounds is put halfway between its base vector and the bound it
// crossed, so every candidate lies inside the bounds.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "cgda/config.h"
#include "cgda/options.h"
#include "cgda/hall_of_fame.h"

namespace cgda::de {

class DifferentialEvolution final : public HallOfFameOptimizer {
 public:
  explicit DifferentialEvolution(const Config& config);
  static PluginDescription describe();  // its config keys

  void start(const Bounds& bounds, std::uint64_t seed) override;
  void retarget(bool reinitialise = false) override;
  const std::vector<Eigen::VectorXd>& ask() override;
  void tell(std::span<const double> fitness) override;

  int population_size() const { return options_.population; }
  const std::vector<Eigen::VectorXd>& population() const { return population_; }

 private:
  void initialise();
  void make_trials();

  // Every key DE takes, declared once (cgda/options.h).
  struct Options {
    int population = 20;
    double differential_weight = 0.5;
    double crossover_probability = 0.9;
    void visit(Keys& keys);
  };
  Options options_;
  Bounds bounds_;
  std::mt19937_64 rng_;
  bool started_ = false;
  std::vector<Eigen::VectorXd> population_;
  std::vector<double> fitness_;
  std::vector<Eigen::VectorXd> candidates_;
  bool evaluate_all_ = true;
  bool pending_ = false;
};

}  // namespace cgda::de
