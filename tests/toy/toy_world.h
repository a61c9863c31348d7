// A strategy test bench over the toy simulator: an action model, a gene map
// for q0 and q1, a "real" world (its own ToySimulator, never the mental one)
// and a cgda::Context whose mental execution, perception and motor
// execution all run on toys. It records every motor execution.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cgda/strategy.h"
#include "toy_simulator.h"

namespace cgda::toy {

class ToyWorld {
 public:
  // `features`: the action model's features (names the toy reports), `toml`:
  // the toy simulator's config for both worlds.
  explicit ToyWorld(std::vector<std::string> features, const std::string& toml = {});

  // Genes in [lower, upper] deg drive q0 and q1.
  void set_gene_bounds(double lower_deg, double upper_deg);
  // Goals X_j = the toy's features after moving through `path_deg` (rows of
  // q0 q1 [deg]) from the initial state: reachable by construction.
  void set_goals_from_path(const std::vector<std::vector<double>>& path_deg);
  void set_goals(const Eigen::MatrixXd& goals);  // n x m

  Context context(Optimizer& optimizer, std::uint64_t seed = 1);

  // Features in the model's order for a toy state.
  Eigen::VectorXd features_of(const ToySimulator& sim) const;

  ActionModel model;
  GeneMap genes;
  ToySimulator real;
  std::vector<Move> moves;              // every motor execution asked for
  std::vector<Eigen::VectorXd> perceived;  // features after each one
  int perceptions = 0;                  // calls of perceive()
  int mentals = 0;                      // mental simulators made
  // Runs after the k-th motor execution (1-based), before perception: the
  // world changing under the robot's feet.
  std::function<void(int k, ToySimulator& real)> after_move;

 private:
  Perception perceive();
  Config config_;
};

// Helper: a toy's state after moving from its initial state through `path_deg`.
ToySimulator run_path(const Config& toy_config, const std::vector<std::vector<double>>& path_deg);

}  // namespace cgda::toy
