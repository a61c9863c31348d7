#include "cgda/host_report.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cgda/atomic_file.h"

namespace cgda {
namespace {

// JSON by hand: the report is small and flat, and libcgda stays free of a
// JSON dependency. Numbers are printed shortest-exact; non-finite as null.
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
          out += c;
    }
  }
  return out + "\"";
}

std::string number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

std::string number(const std::optional<double>& v) { return v ? number(*v) : "null"; }

template <class Range, class F>
std::string array(const Range& range, F&& item) {
  std::string out = "[";
  bool first = true;
  for (const auto& v : range) {
    out += (first ? "" : ", ") + item(v);
    first = false;
  }
  return out + "]";
}

std::vector<double> values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// {"name": value, ...} in model order; null when `v` is empty.
std::string by_name(const std::vector<std::string>& names, const Eigen::VectorXd& v) {
  if (v.size() == 0) return "null";
  std::string out = "{";
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    const auto k = static_cast<std::size_t>(j);
    out += fmt::format("{}{}: {}", j == 0 ? "" : ", ",
                       quote(k < names.size() ? names[k] : fmt::format("feature_{}", j)), number(v[j]));
  }
  return out + "}";
}

}  // namespace

std::vector<GoalRecord> goal_verdicts(const Eigen::MatrixXd& goals, const std::vector<StepRecord>& steps,
                                      const Eigen::VectorXd& tolerance) {
  std::vector<GoalRecord> out(static_cast<std::size_t>(goals.rows()));
  for (Eigen::Index j = 0; j < goals.rows(); ++j) {
    GoalRecord& g = out[static_cast<std::size_t>(j)];
    g.goal = static_cast<int>(j);
    g.target = goals.row(j).transpose();
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const int j = steps[i].move.goal;
    if (j >= 0 && j < goals.rows()) out[static_cast<std::size_t>(j)].step = static_cast<int>(i);
  }
  for (GoalRecord& g : out) {
    if (g.step < 0) continue;
    g.perceived = steps[static_cast<std::size_t>(g.step)].features;
    if (g.perceived.size() != g.target.size()) continue;  // not a perception of this model: not reached
    g.error = g.perceived - g.target;
    g.reached = tolerance.size() == g.error.size() && (g.error.array().abs() <= tolerance.array()).all();
  }
  return out;
}

const FinalFeature* RunReport::final_feature(std::string_view name) const {
  for (const FinalFeature& f : final_features)
    if (f.name == name) return &f;
  return nullptr;
}

RitStats rit_stats(const RunReport& report) {
  std::vector<double> gaps;
  for (const StepRecord& step : report.steps)
    if (step.move.evaluations > 0) gaps.push_back(step.rit_s);
  RitStats out;
  out.gaps = static_cast<int>(gaps.size());
  if (gaps.empty()) return out;
  for (const double g : gaps) out.mean_s += g;
  out.mean_s /= static_cast<double>(gaps.size());
  std::sort(gaps.begin(), gaps.end());
  const std::size_t h = gaps.size() / 2;
  out.median_s = gaps.size() % 2 ? gaps[h] : 0.5 * (gaps[h - 1] + gaps[h]);
  return out;
}

std::string to_json(const RunReport& r) {
  auto num = [](double v) { return number(v); };
  std::string out = "{\n";
  out += fmt::format("  \"action\": {},\n", quote(r.action));
  out += fmt::format("  \"strategy\": {},\n", quote(r.strategy));
  out += fmt::format("  \"config\": {},\n", quote(r.config));
  out += fmt::format("  \"seed\": {},\n", r.seed);
  out += fmt::format("  \"complete\": {},\n", r.complete ? "true" : "false");
  out += fmt::format("  \"error\": {},\n", r.complete ? "null" : quote(r.error));
  out += fmt::format("  \"warnings\": {},\n", array(r.warnings, quote));
  out += fmt::format("  \"feature_names\": {},\n", array(r.feature_names, quote));
  out += fmt::format("  \"n_goals\": {},\n", r.n_goals);
  out += fmt::format("  \"goals_reached\": {},\n", r.goals_reached);
  out += fmt::format("  \"tolerance\": {},\n", array(r.tolerance, num));
  out += "  \"goals\": [";
  for (std::size_t i = 0; i < r.goals.size(); ++i) {
    const GoalRecord& g = r.goals[i];
    out += fmt::format("{}\n    {{\"goal\": {}, \"step\": {}, \"target\": {}, \"perceived\": {}, \"error\": {}, "
                       "\"reached\": {}}}",
                       i == 0 ? "" : ",", g.goal + 1, g.step < 0 ? "null" : std::to_string(g.step + 1),
                       by_name(r.feature_names, g.target), by_name(r.feature_names, g.perceived),
                       by_name(r.feature_names, g.error), g.reached ? "true" : "false");
  }
  out += r.goals.empty() ? "],\n" : "\n  ],\n";
  out += fmt::format("  \"evaluations\": {},\n", r.evaluations);
  out += fmt::format("  \"fitness\": {},\n", number(r.fitness));
  out += fmt::format("  \"discrepancy\": {},\n", number(r.discrepancy));
  out += fmt::format("  \"final_features\": {},\n", array(r.final_features, [](const FinalFeature& f) {
                       return fmt::format("{{\"name\": {}, \"value\": {}, \"goal\": {}}}", quote(f.name),
                                          number(f.value), number(f.goal));
                     }));
  out += fmt::format("  \"wall_time_s\": {},\n", number(r.wall_time_s));
  out += fmt::format("  \"rit_s\": {},\n", array(r.rit_s, num));
  const RitStats rit = rit_stats(r);
  out += fmt::format("  \"rit_mean_s\": {},\n  \"rit_median_s\": {},\n", number(rit.mean_s), number(rit.median_s));
  out += "  \"steps\": [";
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const StepRecord& s = r.steps[i];
    const auto maybe = [&](const Eigen::VectorXd& v) { return v.size() ? array(values(v), num) : "null"; };
    out += fmt::format(
        "{}\n    {{\"goal\": {}, \"joints_rad\": {}, \"features\": {}, \"predicted\": {}, \"divergence\": {}, "
        "\"evaluations\": {}, \"fitness\": {}, \"rit_s\": {}}}",
        i == 0 ? "" : ",", s.move.goal + 1, array(s.move.joints_rad, num), array(values(s.features), num),
        maybe(s.move.predicted), maybe(s.divergence), s.move.evaluations, number(s.move.fitness), number(s.rit_s));
  }
  out += r.steps.empty() ? "]\n" : "\n  ]\n";
  out += "}\n";
  return out;
}

std::string to_json_line(const RunReport& r, const std::string& run, std::size_t index, double time_s) {
  const StepRecord& s = r.steps.at(index - 1);
  return fmt::format(
      "{{\"run\": {}, \"step\": {}, \"goal\": {}, \"joints_rad\": {}, \"features\": {}, \"divergence\": {}, "
      "\"evaluations\": {}, \"fitness\": {}, \"rit_s\": {}, \"time_s\": {}}}",
      quote(run), index, s.move.goal + 1, array(s.move.joints_rad, [](double v) { return number(v); }),
      by_name(r.feature_names, s.features), by_name(r.feature_names, s.divergence), s.move.evaluations,
      number(s.move.fitness), number(s.rit_s), number(time_s));
}

void write_report(const RunReport& report, const std::filesystem::path& file) {
  write_file_atomically(file, to_json(report), "the run report");
}

}  // namespace cgda
