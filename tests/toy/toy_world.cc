#include "toy_world.h"

#include <algorithm>
#include <numbers>

#include "cgda/error.h"

namespace cgda::toy {

ToyWorld::ToyWorld(std::vector<std::string> features, const std::string& toml)
    : real(Config::parse(toml, "toy.toml")), config_(Config::parse(toml, "toy.toml")) {
  model.feature_names = std::move(features);
  set_gene_bounds(-15, 100);
}

void ToyWorld::set_gene_bounds(double lower_deg, double upper_deg) {
  genes = GeneMap({GeneJoint{"q0", 1, 0, lower_deg, upper_deg}, GeneJoint{"q1", 1, 0, lower_deg, upper_deg}},
                  {"q0", "q1"}, {0.0, 0.0});
}

ToySimulator run_path(const Config& toy_config, const std::vector<std::vector<double>>& path_deg) {
  ToySimulator sim(toy_config);
  for (const auto& p : path_deg) {
    const std::vector<double> q = {p.at(0) * std::numbers::pi / 180, p.at(1) * std::numbers::pi / 180};
    sim.move(q);
  }
  return sim;
}

void ToyWorld::set_goals_from_path(const std::vector<std::vector<double>>& path_deg) {
  Eigen::MatrixXd goals(static_cast<Eigen::Index>(path_deg.size()), static_cast<Eigen::Index>(model.feature_names.size()));
  for (std::size_t j = 0; j < path_deg.size(); ++j) {
    const std::vector<std::vector<double>> prefix(path_deg.begin(), path_deg.begin() + static_cast<long>(j) + 1);
    goals.row(static_cast<Eigen::Index>(j)) = features_of(run_path(config_, prefix)).transpose();
  }
  set_goals(goals);
}

void ToyWorld::set_goals(const Eigen::MatrixXd& goals) {
  require(goals.cols() == static_cast<Eigen::Index>(model.feature_names.size()), "toy world: goal width");
  model.goals = goals;
}

Eigen::VectorXd ToyWorld::features_of(const ToySimulator& sim) const {
  const auto names = sim.feature_names();
  std::vector<double> raw(names.size());
  sim.features(raw);
  Eigen::VectorXd out(static_cast<Eigen::Index>(model.feature_names.size()));
  for (std::size_t i = 0; i < model.feature_names.size(); ++i) {
    const auto it = std::find(names.begin(), names.end(), model.feature_names[i]);
    require(it != names.end(), "toy world: unknown feature " + model.feature_names[i]);
    out[static_cast<Eigen::Index>(i)] = raw[static_cast<std::size_t>(it - names.begin())];
  }
  return out;
}

Perception ToyWorld::perceive() {
  ++perceptions;
  return {real.sense_sensors(), features_of(real)};
}

Context ToyWorld::context(Optimizer& optimizer, std::uint64_t seed) {
  Context c;
  c.model = &model;
  c.scales = Eigen::VectorXd::Ones(model.m());
  c.genes = &genes;
  c.optimizer = &optimizer;
  c.seed = seed;
  c.mental = [this] {
    ++mentals;
    return std::make_unique<MentalExecution>(std::make_shared<ToySimulator>(config_), model.feature_names);
  };
  c.perceive = [this] { return perceive(); };
  c.execute = [this](const Move& move) {
    moves.push_back(move);
    real.move(move.joints_rad);
    if (after_move) after_move(static_cast<int>(moves.size()), real);
    auto p = perceive();
    perceived.push_back(p.features);
    return p;
  };
  return c;
}

}  // namespace cgda::toy
