// Tables I and II (table.md, table.csv), and the words and statistics the
// table and the plots share.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/atomic_file.h"
#include "cgda/error.h"
#include "cgda/experiment.h"
#include "experiment_internal.h"

namespace cgda::experiment {
namespace internal {

void Stat::add(std::optional<double> v) {
  if (v && std::isfinite(*v))
    values.push_back(*v);
  else
    ++missing;
}

double Stat::mean() const { return std::accumulate(values.begin(), values.end(), 0.0) / values.size(); }

double Stat::sd() const {
  if (values.size() < 2) return 0;
  const double m = mean();
  double s = 0;
  for (double v : values) s += (v - m) * (v - m);
  return std::sqrt(s / (values.size() - 1));
}

int feature_index(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::string join(const std::vector<std::string>& items, const char* sep) {
  return fmt::format("{}", fmt::join(items, sep));
}

std::vector<std::string> shown_features(const std::vector<std::string>& asked, const std::vector<std::string>& names,
                                        const std::filesystem::path& what) {
  if (asked.empty()) return names;
  for (const auto& name : asked)
    if (feature_index(names, name) < 0)
      throw Error(fmt::format("--features {}: {} has no feature '{}' (its features: {})", join(asked, ","),
                              what.string(), name, join(names)));
  return asked;
}

std::string labelled(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : fmt::format("{} [{}]", name, unit);
}

std::string display_name(const std::string& plugin) {
  std::string out = plugin;
  for (char& ch : out) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return out;
}

std::string seed_range(std::uint64_t first, int repetitions) {
  if (repetitions == 1) return fmt::format("seed {}", first);
  return fmt::format("seeds {}\u2013{}", first, first + static_cast<std::uint64_t>(repetitions) - 1);
}

std::vector<std::string> tabulated(const Plan& plan, const Outcome& outcome) {
  std::vector<std::string> out;
  for (const auto& strategy : plan.strategies)
    if (const auto it = outcome.runs.find(strategy); it != outcome.runs.end() && !it->second.empty())
      out.push_back(strategy);
  return out;
}

}  // namespace internal

using namespace internal;

namespace {

// The line that says a stop cut the table short: which runs it cut (side by
// side, several may have been running), or that it came between two runs.
std::string incomplete(const Outcome& outcome, std::size_t finished) {
  const std::string when = outcome.stopped.empty() ? std::string("between two runs")
                                                   : "during " + join(outcome.stopped, " and ");
  return fmt::format("**Incomplete:** stopped by {} {}. The table holds the {} run{} that finished, of {} asked{}.\n\n",
                     outcome.stop_reason, when, finished, finished == 1 ? "" : "s", outcome.asked,
                     outcome.stopped.empty()              ? ""
                     : outcome.stopped.size() == 1 ? "; the cut-short run's report is kept in runs/, marked incomplete"
                                                   : "; the cut-short runs' reports are kept in runs/, marked incomplete");
}

}  // namespace

Table tabulate(const Plan& plan, const Outcome& outcome) {
  // Tables I and II: mean ± sd per strategy. A feature's column holds its
  // final value; its stats are keyed apart from the fixed columns, so a
  // feature may be named like one of them. table.csv keeps the
  // machine-readable names, table.md the readable ones.
  const auto unit_of = [&](const std::string& name) {
    const int i = feature_index(outcome.model.feature_names, name);
    return i >= 0 && i < static_cast<int>(outcome.units.size()) ? outcome.units[static_cast<std::size_t>(i)] : std::string();
  };
  const std::vector<std::string> fixed = {"evaluations", "fitness", "discrepancy", "rit_s", "rit_median_s",
                                          "goals_reached"};
  const std::vector<std::string> fixed_headers = {"Evaluations",  "Fitness f",      "DTW discrepancy",
                                                  "RIT mean [s]", "RIT median [s]", "Goals reached"};
  // Then, per feature, the mean and the largest |error| over the goals
  // (the host's verdict records, GoalRecord): the whole trajectory,
  // where the final value alone hides a force lost along the way.
  std::vector<std::string> columns = fixed;
  columns.insert(columns.end(), outcome.features.begin(), outcome.features.end());
  const std::size_t errors_from = columns.size();
  std::vector<std::string> error_feature;  // the feature of each error column
  for (const auto& name : outcome.features)
    for (const char* what : {"abs_error_mean", "abs_error_max"}) {
      columns.push_back(name + "_" + what);
      error_feature.push_back(name);
    }
  const auto key_of = [&](std::size_t c) {
    return c < fixed.size() ? columns[c] : (c < errors_from ? "feature:" : "error:") + columns[c];
  };
  const auto header_of = [&](std::size_t c) {
    if (c < fixed.size()) return fixed_headers[c];
    if (c < errors_from) return labelled(columns[c], unit_of(columns[c]));
    const std::string& name = error_feature[c - errors_from];
    return labelled(name + ((c - errors_from) % 2 == 0 ? " mean \\|error\\|" : " max \\|error\\|"), unit_of(name));
  };
  const std::string seeds = seed_range(plan.first_seed, plan.repetitions);
  std::ostringstream md, csv;
  md << fmt::format("# {}: {} repetition{} per strategy (mean ± sd)\n\n", outcome.action, plan.repetitions,
                    plan.repetitions == 1 ? "" : "s");
  if (const std::size_t finished = outcome.finished(); finished < outcome.asked)
    md << incomplete(outcome, finished);
  md << "| Strategy |";
  csv << "strategy";
  for (std::size_t c = 0; c < columns.size(); ++c)
    md << " " << header_of(c) << " |", csv << "," << columns[c] << "_mean," << columns[c] << "_sd";
  md << "\n| --- |";
  for (std::size_t i = 0; i < columns.size(); ++i) md << " --- |";
  md << "\n";
  csv << "\n";
  for (const auto& strategy : tabulated(plan, outcome)) {
    std::map<std::string, Stat> stats;
    for (const auto& report : outcome.runs.at(strategy)) {
      const RitStats rit = rit_stats(report);
      stats["evaluations"].values.push_back(static_cast<double>(report.evaluations));
      stats["fitness"].values.push_back(report.fitness);
      stats["discrepancy"].add(report.discrepancy);
      stats["rit_s"].values.push_back(rit.mean_s);
      stats["rit_median_s"].values.push_back(rit.median_s);
      stats["goals_reached"].values.push_back(report.goals_reached);
      for (const auto& name : outcome.features) {
        const FinalFeature* f = report.final_feature(name);
        stats["feature:" + name].add(f ? std::optional<double>(f->value) : std::nullopt);
        // Over the goals a move aimed at (the others have no error to give).
        const int i = feature_index(report.feature_names, name);
        double sum = 0, largest = 0;
        int n = 0;
        for (const GoalRecord& g : report.goals) {
          if (i < 0 || g.error.size() <= i) continue;
          sum += std::abs(g.error[i]);
          largest = std::max(largest, std::abs(g.error[i]));
          ++n;
        }
        stats["error:" + name + "_abs_error_mean"].add(n ? std::optional<double>(sum / n) : std::nullopt);
        stats["error:" + name + "_abs_error_max"].add(n ? std::optional<double>(largest) : std::nullopt);
      }
    }
    md << "| " << display_name(strategy) << " |";
    csv << strategy;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const auto& s = stats[key_of(c)];
      // Evaluations are counts: whole numbers; RIT in seconds, 4 decimals.
      const bool is_fixed = c < fixed.size();
      const int digits = is_fixed && columns[c] == "evaluations" ? 0
                         : is_fixed && columns[c].starts_with("rit") ? 4
                                                                     : 2;
      // A run without the value (no motor execution, so nothing perceived
      // to compare) is left out and said, never averaged in as NaN.
      if (s.values.empty()) {
        md << " n/a |";
        csv << ",,";
        continue;
      }
      // Halves round away from zero (1530.5 evaluations: 1531), not to even.
      const auto shown = [digits](double v) { return digits == 0 ? std::round(v) : v; };
      md << fmt::format(" {:.{}f} ± {:.{}f}", shown(s.mean()), digits, shown(s.sd()), digits);
      if (s.missing > 0) md << fmt::format(" ({} of {} runs)", s.values.size(), s.values.size() + s.missing);
      md << " |";
      csv << fmt::format(",{:.9g},{:.9g}", s.mean(), s.sd());
    }
    md << "\n";
    csv << "\n";
  }
  md << fmt::format("\nRuns: {} (`--first-seed {}`, `--repetitions {}`), the same seeds for every strategy. Config: "
                    "`{}`{}.\n",
                    seeds, plan.first_seed, plan.repetitions, plan.config.string(),
                    plan.overrides.empty() ? "" : fmt::format(", with `--set {}`", join(plan.overrides, "`, `--set ")));
  for (const auto& [strategy, sets] : plan.strategy_overrides)
    if (!sets.empty())
      md << fmt::format("{} with `--set {}`.\n", display_name(strategy), join(sets, "`, `--set "));
  if (!plan.note.empty()) md << "\n" << plan.note << "\n";
  md << "\nRIT: mean (and median) Real Iteration Time of a run's planning gaps (the time before a motor "
        "execution that evaluations were spent on), motion time excluded, averaged over the runs. DTW "
        "discrepancy: DTW of the perceived feature trajectory against the action model. Fitness f: what the "
        "strategy reports as its final fitness. A feature's column: its value perceived after the last motor "
        "execution. Goals reached: the goals whose features, perceived after the last move aimed at them, are "
        "all within the action's tolerance of them (docs/algorithms.md §7). Mean and max \\|error\\|: a "
        "feature's |perceived - goal| over the goals a move aimed at, per run.\n";
  return {md.str(), csv.str()};
}

Written write_outputs(const Plan& plan, const Outcome& outcome) {
  Written out{tabulate(plan, outcome), {"table.md", "table.csv"}};
  write_file_atomically(plan.out / "table.md", out.table.markdown, "the table");
  write_file_atomically(plan.out / "table.csv", out.table.csv, "the table");
  for (auto& name : write_plots(plan, outcome)) out.files.push_back(std::move(name));
  return out;
}

}  // namespace cgda::experiment
