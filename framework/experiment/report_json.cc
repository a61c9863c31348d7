// A run report's JSON read back (the inverse of cgda::to_json): how the
// reports of runs made in other processes reach the table. Numbers are
// written shortest-exact, so they read back to the same doubles; null (a
// non-finite number, or no value) reads as NaN or as empty.
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cgda/error.h"
#include "cgda/experiment.h"

namespace cgda::experiment {
namespace {

using nlohmann::json;

double number(const json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

std::vector<double> numbers(const json& j) {
  std::vector<double> out;
  if (j.is_null()) return out;
  for (const auto& v : j) out.push_back(number(v));
  return out;
}

Eigen::VectorXd vector(const json& j) {
  const auto v = numbers(j);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// {"name": value, ...} in the model's order; null: empty.
Eigen::VectorXd by_name(const json& j, const std::vector<std::string>& names) {
  if (j.is_null()) return {};
  Eigen::VectorXd out(static_cast<Eigen::Index>(names.size()));
  for (std::size_t i = 0; i < names.size(); ++i) out[static_cast<Eigen::Index>(i)] = number(j.at(names[i]));
  return out;
}

}  // namespace

RunReport parse_report(const std::string& text, const std::string& what) {
  try {
    const json j = json::parse(text);
    RunReport r;
    r.action = j.at("action").get<std::string>();
    r.strategy = j.at("strategy").get<std::string>();
    r.config = j.at("config").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.complete = j.at("complete").get<bool>();
    if (!j.at("error").is_null()) r.error = j.at("error").get<std::string>();
    r.warnings = j.at("warnings").get<std::vector<std::string>>();
    r.feature_names = j.at("feature_names").get<std::vector<std::string>>();
    r.n_goals = j.at("n_goals").get<int>();
    r.goals_reached = j.at("goals_reached").get<int>();
    r.tolerance = numbers(j.at("tolerance"));
    for (const auto& g : j.at("goals")) {
      GoalRecord goal;
      goal.goal = g.at("goal").get<int>() - 1;
      goal.step = g.at("step").is_null() ? -1 : g.at("step").get<int>() - 1;
      goal.target = by_name(g.at("target"), r.feature_names);
      goal.perceived = by_name(g.at("perceived"), r.feature_names);
      goal.error = by_name(g.at("error"), r.feature_names);
      goal.reached = g.at("reached").get<bool>();
      r.goals.push_back(std::move(goal));
    }
    r.evaluations = j.at("evaluations").get<long>();
    r.fitness = number(j.at("fitness"));
    if (!j.at("discrepancy").is_null()) r.discrepancy = j.at("discrepancy").get<double>();
    for (const auto& f : j.at("final_features"))
      r.final_features.push_back({f.at("name").get<std::string>(), number(f.at("value")), number(f.at("goal"))});
    r.wall_time_s = number(j.at("wall_time_s"));
    r.rit_s = numbers(j.at("rit_s"));
    for (const auto& s : j.at("steps")) {
      StepRecord step;
      step.move.goal = s.at("goal").get<int>() - 1;
      step.move.joints_rad = numbers(s.at("joints_rad"));
      step.features = vector(s.at("features"));
      step.move.predicted = vector(s.at("predicted"));
      step.divergence = vector(s.at("divergence"));
      step.move.evaluations = s.at("evaluations").get<long>();
      step.move.fitness = number(s.at("fitness"));
      step.rit_s = number(s.at("rit_s"));
      r.steps.push_back(std::move(step));
    }
    return r;
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: not a run report: {}", what, e.what()));
  }
}

}  // namespace cgda::experiment
