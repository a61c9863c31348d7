// Grids of options and the choice of one on seeds of its own: the axes
// (--grid KEY=V1,V2,...), their combinations, seed ranges, what a
// combination is chosen by, and the table of a grid.
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/atomic_file.h"
#include "cgda/error.h"
#include "cgda/experiment.h"
#include "experiment_internal.h"

namespace cgda::experiment {

using namespace internal;

namespace {

// A strategy's finished runs, or none.
const std::vector<RunReport>* runs_of(const Outcome& outcome, const std::string& strategy) {
  const auto it = outcome.runs.find(strategy);
  return it == outcome.runs.end() || it->second.empty() ? nullptr : &it->second;
}

std::optional<double> column(const RunReport& report, Criterion criterion) {
  switch (criterion) {
    case Criterion::discrepancy: return report.discrepancy;
    case Criterion::evaluations: return static_cast<double>(report.evaluations);
    case Criterion::goals_reached: return static_cast<double>(report.goals_reached);
  }
  return std::nullopt;
}

}  // namespace

GridAxis GridAxis::parse(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(fmt::format("--grid {}: expected KEY=V1,V2,... (e.g. strategy.oet.max_move_deg=4,6,10)", text));
  GridAxis axis;
  axis.key = text.substr(0, eq);
  // Values split at commas outside quotes and brackets, so that a string or
  // a list may be one value: window=1,2 or names=["a","b"],["c","d"].
  std::string value;
  int depth = 0;
  bool quoted = false;
  for (std::size_t i = eq + 1; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : ',';
    if (c == '"') quoted = !quoted;
    if (!quoted && (c == '[' || c == '{')) ++depth;
    if (!quoted && (c == ']' || c == '}')) --depth;
    if (c == ',' && !quoted && depth == 0) {
      if (value.empty())
        throw Error(fmt::format("--grid {}: value {} of '{}' is empty", text, axis.values.size() + 1, axis.key));
      for (const auto& seen : axis.values)
        if (seen == value) throw Error(fmt::format("--grid {}: '{}' is given twice", text, value));
      axis.values.push_back(value);
      value.clear();
    } else {
      value += c;
    }
  }
  return axis;
}

std::vector<std::vector<std::string>> combinations(const std::vector<GridAxis>& axes) {
  std::vector<std::vector<std::string>> out = {{}};
  for (const auto& axis : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& partial : out)
      for (const auto& value : axis.values) {
        auto combination = partial;
        combination.push_back(axis.key + "=" + value);
        next.push_back(std::move(combination));
      }
    out = std::move(next);
  }
  return out;
}

Seeds Seeds::parse(const std::string& text, const std::string& flag) {
  const auto fail = [&] {
    throw Error(fmt::format("{} {}: expected a seed range FIRST-LAST (e.g. 21-40) or one seed", flag, text));
  };
  const auto number = [&](const std::string& digits) {
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 18) fail();
    return std::stoull(digits);
  };
  const auto dash = text.find('-');
  Seeds seeds;
  seeds.first = number(text.substr(0, dash));
  const std::uint64_t last = dash == std::string::npos ? seeds.first : number(text.substr(dash + 1));
  if (last < seeds.first)
    throw Error(fmt::format("{} {}: the last seed {} comes before the first {}", flag, text, last, seeds.first));
  if (last - seeds.first >= 1000)
    throw Error(fmt::format("{} {}: {} seeds; expected at most 1000", flag, text, last - seeds.first + 1));
  seeds.count = static_cast<int>(last - seeds.first + 1);
  return seeds;
}

Criterion parse_criterion(const std::string& name) {
  if (name == "discrepancy") return Criterion::discrepancy;
  if (name == "evaluations") return Criterion::evaluations;
  if (name == "goals_reached") return Criterion::goals_reached;
  throw Error(fmt::format("--select-by {}: expected discrepancy, evaluations or goals_reached", name));
}

std::string describe(Criterion criterion) {
  switch (criterion) {
    case Criterion::discrepancy: return "the lowest mean DTW discrepancy";
    case Criterion::evaluations: return "the fewest evaluations on average";
    case Criterion::goals_reached: return "the most goals reached on average";
  }
  return {};
}

double criterion_value(const Outcome& outcome, const std::string& strategy, Criterion criterion) {
  const auto* runs = runs_of(outcome, strategy);
  if (runs == nullptr) return std::numeric_limits<double>::quiet_NaN();
  Stat s;
  for (const auto& report : *runs) s.add(column(report, criterion));
  return s.values.empty() ? std::numeric_limits<double>::quiet_NaN() : s.mean();
}

Table grid_table(const Plan& plan, const std::vector<GridAxis>& axes, const std::vector<GridRow>& rows,
                 const std::map<std::string, std::size_t>& chosen, const std::string& title) {
  std::ostringstream md, csv;
  md << "# " << title << "\n\n| # |";
  csv << "combination";
  for (const auto& axis : axes) md << " `" << axis.key << "` |", csv << "," << axis.key;
  md << " Strategy | Evaluations | DTW discrepancy | Goals reached |" << (chosen.empty() ? "" : " Chosen |") << "\n|";
  csv << ",strategy,evaluations_mean,evaluations_sd,discrepancy_mean,discrepancy_sd,goals_reached_mean,"
         "goals_reached_sd"
      << (chosen.empty() ? "" : ",chosen") << "\n";
  for (std::size_t c = 0; c < axes.size() + 5 + (chosen.empty() ? 0 : 1); ++c) md << " --- |";
  md << "\n";
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (const auto& strategy : plan.strategies) {
      const auto* runs = rows[k].outcome ? runs_of(*rows[k].outcome, strategy) : nullptr;
      md << "| " << k + 1 << " |";
      csv << k + 1;
      for (const auto& set : rows[k].overrides) {
        const std::string value = set.substr(set.find('=') + 1);
        md << " " << value << " |";
        csv << "," << (value.find(',') == std::string::npos ? value : "\"" + value + "\"");
      }
      md << " " << display_name(strategy) << " |";
      csv << "," << strategy;
      for (const Criterion criterion : {Criterion::evaluations, Criterion::discrepancy, Criterion::goals_reached}) {
        Stat s;
        if (runs != nullptr)
          for (const auto& report : *runs) s.add(column(report, criterion));
        if (s.values.empty()) {
          md << " n/a |";
          csv << ",,";
          continue;
        }
        const int digits = criterion == Criterion::evaluations ? 0 : 2;
        md << fmt::format(" {:.{}f} ± {:.{}f} |", s.mean(), digits, s.sd(), digits);
        csv << fmt::format(",{:.9g},{:.9g}", s.mean(), s.sd());
      }
      if (!chosen.empty()) {
        const auto it = chosen.find(strategy);
        const bool is = it != chosen.end() && it->second == k;
        md << (is ? " **chosen** |" : " |");
        csv << (is ? ",1" : ",0");
      }
      md << "\n";
      csv << "\n";
    }
  md << fmt::format("\nRuns: {} per combination and strategy. Config: `{}`{}.\n",
                    seed_range(plan.first_seed, plan.repetitions), plan.config.string(),
                    plan.overrides.empty() ? "" : fmt::format(", with `--set {}`", join(plan.overrides, "`, `--set ")));
  return {md.str(), csv.str()};
}

}  // namespace cgda::experiment

namespace cgda::experiment {

GridResult run_grid(const GridPlan& grid, const std::function<void(Runner*)>& current) {
  const bool selecting = grid.select.has_value();
  require(!grid.axes.empty(), "a grid needs at least one --grid axis");
  require(selecting == grid.report.has_value(), "--select-seeds and --report-seeds go together");
  if (selecting && grid.select->overlaps(*grid.report))
    throw Error(fmt::format("--select-seeds {}-{} and --report-seeds {}-{} overlap: a choice must not be made on "
                            "the seeds it is reported on",
                            grid.select->first, grid.select->last(), grid.report->first, grid.report->last()));
  const auto combos = combinations(grid.axes);
  const std::string folder = selecting ? "selection" : "grid";
  // Every combination's plan, each checked (its hosts made) before any runs.
  std::vector<Plan> plans;
  std::vector<std::unique_ptr<Runner>> runners;
  for (std::size_t k = 0; k < combos.size(); ++k) {
    Plan p = grid.plan;
    p.overrides.insert(p.overrides.end(), combos[k].begin(), combos[k].end());
    if (selecting) p.first_seed = grid.select->first, p.repetitions = grid.select->count;
    p.out = grid.plan.out / folder / std::to_string(k + 1);
    p.intervention.clear();
    plans.push_back(p);
    runners.push_back(std::make_unique<Runner>(p));
  }
  GridResult result;
  std::vector<Outcome> outcomes;
  outcomes.reserve(combos.size());
  for (std::size_t k = 0; k < combos.size(); ++k) {
    if (plans[k].progress != nullptr)
      *plans[k].progress << fmt::format("== combination {}/{}: {}\n", k + 1, combos.size(), join(combos[k]));
    current(runners[k].get());
    Outcome outcome = runners[k]->run();
    current(nullptr);
    if (outcome.finished() > 0) write_outputs(plans[k], outcome);
    if (!outcome.complete()) {
      result.complete = false;
      result.stop_reason = outcome.stop_reason;
      return result;
    }
    outcomes.push_back(std::move(outcome));
  }
  Plan summary_plan = plans.front();
  summary_plan.overrides = grid.plan.overrides;
  std::vector<GridRow> rows;
  for (std::size_t k = 0; k < combos.size(); ++k) rows.push_back({combos[k], &outcomes[k]});
  // The choice: per strategy, the best combination by the criterion; ties
  // (FTE under a grid of OET's keys) go to the first.
  std::map<std::string, std::size_t> chosen;
  if (selecting)
    for (const auto& strategy : grid.plan.strategies) {
      std::optional<std::size_t> best;
      double best_value = 0;
      for (std::size_t k = 0; k < combos.size(); ++k) {
        const double v = criterion_value(outcomes[k], strategy, grid.criterion);
        if (std::isnan(v)) continue;
        const bool better = grid.criterion == Criterion::goals_reached ? v > best_value : v < best_value;
        if (!best || better) best = k, best_value = v;
      }
      if (!best)
        throw Error(fmt::format("--select-by {}: no run of {} has one; nothing to choose by",
                                grid.criterion == Criterion::discrepancy ? "discrepancy" : "it", strategy));
      chosen[strategy] = *best;
    }
  const std::string title =
      selecting ? fmt::format("Selection: every combination on {}, chosen by {}",
                              seed_range(grid.select->first, grid.select->count), describe(grid.criterion))
                : fmt::format("Grid: {} combination{}", combos.size(), combos.size() == 1 ? "" : "s");
  const Table summary = grid_table(summary_plan, grid.axes, rows, chosen, title);
  write_file_atomically(grid.plan.out / (folder + ".md"), summary.markdown, "the grid's table");
  write_file_atomically(grid.plan.out / (folder + ".csv"), summary.csv, "the grid's table");
  result.written = {folder + ".md", folder + ".csv", folder + "/"};
  result.table = summary.markdown;
  if (!selecting) return result;

  // The choice on the report seeds, and nothing else.
  Plan final_plan = grid.plan;
  final_plan.first_seed = grid.report->first;
  final_plan.repetitions = grid.report->count;
  std::vector<std::string> lines;
  for (const auto& [strategy, k] : chosen) {
    final_plan.strategy_overrides[strategy] = combos[k];
    lines.push_back(fmt::format("{}: combination {} ({})", display_name(strategy), k + 1, join(combos[k])));
  }
  final_plan.note = fmt::format(
      "Options chosen on other seeds: every combination of the grid ({}) was run on {}, and for each "
      "strategy the one with {} was kept (selection.md): {}. This table reports those choices on {} only.",
      join([&] {
        std::vector<std::string> axes;
        for (const auto& axis : grid.axes) axes.push_back(fmt::format("`{}` in {{{}}}", axis.key, join(axis.values)));
        return axes;
      }()),
      seed_range(grid.select->first, grid.select->count), describe(grid.criterion), join(lines, "; "),
      seed_range(grid.report->first, grid.report->count));
  Runner runner(final_plan);
  if (final_plan.progress != nullptr) *final_plan.progress << "== the choice on the report seeds\n";
  current(&runner);
  const Outcome outcome = runner.run();
  current(nullptr);
  if (outcome.finished() == 0 || !outcome.complete()) {
    result.complete = false;
    result.stop_reason = outcome.stop_reason;
    if (outcome.finished() == 0) return result;
  }
  Written written = write_outputs(final_plan, outcome);
  result.written.insert(result.written.begin(), written.files.begin(), written.files.end());
  result.written.push_back("runs/");
  result.table = std::move(written.table.markdown);
  return result;
}

}  // namespace cgda::experiment
