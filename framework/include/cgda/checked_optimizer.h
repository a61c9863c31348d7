// The contract of an optimizer plugin, checked once for every plugin: the
// host wraps each optimizer it loads in a CheckedOptimizer, in the manner of
// pagmo2's algorithm and problem wrappers, so that a plugin's mistake is a
// cgda::Error naming the plugin at the call that made it, never a silent
// candidate outside the gene bounds or a fitness given to the wrong one.
// Checked: finite, non-inverted bounds of at least one gene (start); at
// least one candidate per ask(), each of the bounds' dimension, finite and
// inside them; one finite fitness per asked candidate (tell), asked before
// told; the best inside the bounds. Evaluations are counted here too.
#pragma once

#include <memory>
#include <string>

#include "cgda/optimizer.h"

namespace cgda {

class CheckedOptimizer final : public Optimizer {
 public:
  // `name` is how messages name the plugin (e.g. "optimizer 'sst'").
  CheckedOptimizer(std::shared_ptr<Optimizer> inner, std::string name);

  void start(const Bounds& bounds, std::uint64_t seed) override;
  void retarget(bool reinitialise = false) override;
  const std::vector<Eigen::VectorXd>& ask() override;
  void tell(std::span<const double> fitness) override;
  int generation() const override { return inner_->generation(); }
  int stagnation() const override { return inner_->stagnation(); }
  double best_fitness() const override { return inner_->best_fitness(); }
  const Eigen::VectorXd& best() const override;

  // Fitnesses told since construction.
  long evaluations() const { return evaluations_; }
  Optimizer& inner() { return *inner_; }

 private:
  std::shared_ptr<Optimizer> inner_;
  std::string name_;
  Bounds bounds_;
  bool started_ = false;
  std::size_t asked_ = 0;  // candidates of the last ask() not yet told
  long evaluations_ = 0;
  long told_ = 0;          // tell() calls since start()
};

}  // namespace cgda
