// Steady State Tournament (SST), the paper's back-end optimizer (docs/algorithms.md §5),
// behind the ask/tell Optimizer interface.
//
// Config keys ([optimizer] table):
//   population           int >= 2, default 10
//   tournament           int in [3, population], default 3: the worst of the
//                        tournament is replaced by a child of two others, so
//                        three is the least that means anything (draws are
//                        with replacement, as in the reference back-end)
//   mutation_probability in [0, 1], default 0.6 (the individual mutation
//                        probability, ECF's mutation.indprob)
//   crossovers           list of operator names (see crossover.h), default all
//   sbx_eta (1), blx_alpha (0.5), blx_ab_alpha (0.75), blx_ab_beta (0.25)
//
// Semantics: the first ask() after start()/retarget() returns the whole
// population; after that, each ask() returns one child. A generation is
// `population` children; the hall of fame is updated at generation ends on
// strict improvement. Evaluations after G generations = population (G + 1).
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "cgda/config.h"
#include "cgda/hall_of_fame.h"
#include "crossover.h"

namespace cgda::sst {

struct Parameters {
  int population = 10;
  int tournament = 3;
  double mutation_probability = 0.6;
  std::vector<Crossover> crossovers = all_crossovers();
  CrossoverParameters crossover;
};

class SteadyStateTournament final : public HallOfFameOptimizer {
 public:
  explicit SteadyStateTournament(const Config& config);  // validates every key
  static PluginDescription describe();  // its config keys
  explicit SteadyStateTournament(Parameters parameters);  // validates too

  void start(const Bounds& bounds, std::uint64_t seed) override;
  void retarget(bool reinitialise = false) override;
  const std::vector<Eigen::VectorXd>& ask() override;
  void tell(std::span<const double> fitness) override;

  const Parameters& parameters() const { return parameters_; }
  // The current population and its fitness (infinite until evaluated).
  const std::vector<Eigen::VectorXd>& population() const { return population_; }
  const std::vector<double>& fitness() const { return fitness_; }

 private:
  void initialise();
  void make_child();

  Parameters parameters_;
  Bounds bounds_;
  std::mt19937_64 rng_;
  bool started_ = false;
  std::vector<Eigen::VectorXd> population_;
  std::vector<double> fitness_;
  bool evaluate_all_ = true;   // next ask() is the whole population
  bool pending_ = false;       // asked, not yet told
  int replace_ = -1;           // population slot the pending child replaces
  std::vector<Eigen::VectorXd> candidates_;
  int children_ = 0;           // children in the current generation
};

}  // namespace cgda::sst
