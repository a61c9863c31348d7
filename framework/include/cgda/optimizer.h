// Optimizer plugin: minimises a fitness over bounded genes, driven step by
// step by a strategy through ask/tell. The strategy (through minimize() in
// cgda/evolution.h) evaluates candidates, counts evaluations and decides
// termination from generation(), stagnation() and best_fitness().
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "cgda/plugin.h"

namespace cgda {

struct Bounds {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  int size() const { return static_cast<int>(lower.size()); }
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;

  // Allocates and randomly initialises the population inside `bounds`.
  // Inverted or non-finite bounds are a cgda::Error.
  virtual void start(const Bounds& bounds, std::uint64_t seed) = 0;
  // The fitness function changed (OET's next goal): stored fitnesses are
  // stale. Keeps the population (and its memory); the next ask() re-evaluates
  // it; generation, stagnation and best are reset. With reinitialise, the
  // population is drawn anew first.
  virtual void retarget(bool reinitialise = false) = 0;

  // Candidates to evaluate next (at least one), each inside the bounds.
  virtual const std::vector<Eigen::VectorXd>& ask() = 0;
  // One finite fitness per asked candidate, in order.
  virtual void tell(std::span<const double> fitness) = 0;

  // Completed generations since start()/retarget() (0 after the initial
  // population is evaluated), generations since the best last strictly
  // improved, and the best so far (hall of fame, updated at generation ends).
  virtual int generation() const = 0;
  virtual int stagnation() const = 0;
  virtual double best_fitness() const = 0;
  virtual const Eigen::VectorXd& best() const = 0;
};

}  // namespace cgda
