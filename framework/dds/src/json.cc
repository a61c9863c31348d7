#include "cgda/dds/json.h"

#include <cmath>

namespace cgda::msg {

namespace {

// JSON has no NaN or infinity: nlohmann writes them as null, which is what
// a reader should see for a value that is not a number.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json numbers(const std::vector<double>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : v) out.push_back(number(x));
  return out;
}

}  // namespace

void to_json(nlohmann::json& j, const Time& v) { j = {{"sec", v.sec()}, {"nanosec", v.nanosec()}}; }

void to_json(nlohmann::json& j, const JointState& v) {
  j = {{"stamp", v.stamp()},        {"part", v.part()},
       {"names", v.names()},        {"positions", numbers(v.positions())},
       {"velocities", numbers(v.velocities())}, {"command_id", v.command_id()},
       {"controller", v.controller()},          {"refusing", v.refusing()}};
}

void to_json(nlohmann::json& j, const JointCommand& v) {
  j = {{"stamp", v.stamp()}, {"part", v.part()},   {"id", v.id()}, {"move", v.move()},
       {"names", v.names()}, {"positions", numbers(v.positions())}, {"max_velocity", number(v.max_velocity())}};
}

void to_json(nlohmann::json& j, const Wrench& v) {
  j = {{"stamp", v.stamp()}, {"frame", v.frame()}, {"fx", number(v.fx())}, {"fy", number(v.fy())},
       {"fz", number(v.fz())}, {"tx", number(v.tx())}, {"ty", number(v.ty())}, {"tz", number(v.tz())}};
}

void to_json(nlohmann::json& j, const Image& v) {
  j = {{"stamp", v.stamp()},   {"frame", v.frame()},       {"width", v.width()},
       {"height", v.height()}, {"encoding", v.encoding()}, {"data_bytes", v.data().size()}};
}

void to_json(nlohmann::json& j, const FeatureVector& v) {
  j = {{"stamp", v.stamp()}, {"names", v.names()}, {"values", numbers(v.values())}};
}

void to_json(nlohmann::json& j, const ExecutionProgress& v) {
  j = {{"stamp", v.stamp()},
       {"action", v.action()},
       {"strategy", v.strategy()},
       {"step", v.step()},
       {"goal", v.goal()},
       {"n_goals", v.n_goals()},
       {"evaluations", v.evaluations()},
       {"step_evaluations", v.step_evaluations()},
       {"fitness", number(v.fitness())},
       {"rit_s", number(v.rit_s())},
       {"feature_names", v.feature_names()},
       {"features", numbers(v.features())},
       {"divergence", numbers(v.divergence())}};
}

void to_json(nlohmann::json& j, const MoveTarget& v) {
  j = {{"stamp", v.stamp()}, {"move", v.move()}, {"goal", v.goal()}, {"names", v.names()},
       {"positions", numbers(v.positions())}};
}

void to_json(nlohmann::json& j, const WorldState& v) {
  nlohmann::json estimates = nlohmann::json::object();
  for (const auto& e : v.estimates()) estimates[e.name()] = numbers(e.values());
  j = {{"stamp", v.stamp()}, {"estimates", std::move(estimates)}};
}

void to_json(nlohmann::json& j, const FinalFeature& v) {
  j = {{"name", v.name()}, {"value", number(v.value())}, {"goal", number(v.goal())}};
}

void to_json(nlohmann::json& j, const RunSummary& v) {
  j = {{"stamp", v.stamp()},
       {"action", v.action()},
       {"strategy", v.strategy()},
       {"evaluations", v.evaluations()},
       {"fitness", number(v.fitness())},
       {"discrepancy", number(v.discrepancy())},
       {"goals_reached", v.goals_reached()},
       {"n_goals", v.n_goals()},
       {"final_features", v.final_features()},
       {"mean_rit_s", number(v.mean_rit_s())},
       {"median_rit_s", number(v.median_rit_s())},
       {"complete", v.complete()},
       {"error", v.error()}};
}

void to_json(nlohmann::json& j, const ActionModel& v) {
  j = {{"stamp", v.stamp()}, {"action", v.action()}, {"feature_names", v.feature_names()},
       {"scales", numbers(v.scales())}, {"n", v.n()}, {"m", v.m()}, {"goals", numbers(v.goals())}};
}

}  // namespace cgda::msg

namespace cgda::dds {

std::string json_line(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace cgda::dds
