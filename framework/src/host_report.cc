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

}  // namespace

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
  out += fmt::format("  \"feature_names\": {},\n", array(r.feature_names, quote));
  out += fmt::format("  \"n_goals\": {},\n", r.n_goals);
  out += fmt::format("  \"goals_reached\": {},\n", r.goals_reached);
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
    std::vector<double> features(s.features.data(), s.features.data() + s.features.size());
    out += fmt::format(
        "{}\n    {{\"goal\": {}, \"joints_rad\": {}, \"features\": {}, \"evaluations\": {}, \"fitness\": {}, "
        "\"rit_s\": {}}}",
        i == 0 ? "" : ",", s.move.goal + 1, array(s.move.joints_rad, num), array(features, num), s.move.evaluations,
        number(s.move.fitness), number(s.rit_s));
  }
  out += r.steps.empty() ? "]\n" : "\n  ]\n";
  out += "}\n";
  return out;
}

std::string to_json_line(const RunReport& r, const std::string& run, std::size_t index, double time_s) {
  const StepRecord& s = r.steps.at(index - 1);
  std::string features = "{";
  for (Eigen::Index j = 0; j < s.features.size(); ++j) {
    const std::size_t k = static_cast<std::size_t>(j);
    features += fmt::format("{}{}: {}", j == 0 ? "" : ", ",
                            quote(k < r.feature_names.size() ? r.feature_names[k] : fmt::format("feature_{}", j)),
                            number(s.features[j]));
  }
  features += "}";
  return fmt::format(
      "{{\"run\": {}, \"step\": {}, \"goal\": {}, \"joints_rad\": {}, \"features\": {}, \"evaluations\": {}, "
      "\"fitness\": {}, \"rit_s\": {}, \"time_s\": {}}}",
      quote(run), index, s.move.goal + 1, array(s.move.joints_rad, [](double v) { return number(v); }), features,
      s.move.evaluations, number(s.move.fitness), number(s.rit_s), number(time_s));
}

void write_report(const RunReport& report, const std::filesystem::path& file) {
  write_file_atomically(file, to_json(report), "the run report");
}

}  // namespace cgda
