// cgda-experiment: reproduces the paper's Tables I and II. Runs each strategy
// R times with different seeds on one config, writes table.md (readable
// headers, the seeds and config named) and table.csv (mean and standard
// deviation of each column), one JSON report per run, and plots as SVG and
// PNG: the generalized action against the goals each strategy achieved (the
// paper's Fig. 4: mean ± sd over the runs as bands, the first run as a line,
// its retries as rings) and, with --intervention, the features over the
// moves of an OET run that a person disturbs against an undisturbed one, the
// intervention's moment marked. The tables give each feature's final value
// in a column headed by its name (and its unit, from [action] units); the
// tool knows no feature by name. A signal (signal_stop.h) stops the run in
// progress in order, its report kept and marked incomplete; no run starts
// after it, and the table and plots are made of the runs finished, the
// table marked incomplete; the exit status is 128 + the signal's number.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli.h"
#include "signal_stop.h"
#include "cgda/atomic_file.h"
#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/input_file.h"
#include "cgda/host.h"
#include "cgda/plot.h"

namespace fs = std::filesystem;

namespace {

struct Stat {
  std::vector<double> values;
  int missing = 0;  // runs without this value (no motor execution: no discrepancy)
  void add(std::optional<double> v) {
    if (v && std::isfinite(*v))
      values.push_back(*v);
    else
      ++missing;
  }
  double mean() const { return std::accumulate(values.begin(), values.end(), 0.0) / values.size(); }
  double sd() const {  // sample standard deviation, as the paper's "± sd"
    if (values.size() < 2) return 0;
    const double m = mean();
    double s = 0;
    for (double v : values) s += (v - m) * (v - m);
    return std::sqrt(s / (values.size() - 1));
  }
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

int feature_index(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  return fmt::format("{}", fmt::join(items, sep));
}

// The features the tables and the intervention plot show: those --features
// names (each must be the action's), else all of the action's, in order.
std::vector<std::string> shown_features(const std::vector<std::string>& asked, const std::vector<std::string>& names,
                                        const std::string& what) {
  if (asked.empty()) return names;
  for (const auto& name : asked)
    if (feature_index(names, name) < 0)
      throw cgda::Error(fmt::format("--features {}: {} has no feature '{}' (its features: {})", join(asked, ","), what,
                                    name, join(names)));
  return asked;
}

// A column or axis label: the feature's name and, when the action gives
// one ([action] units), its unit.
std::string labelled(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : fmt::format("{} [{}]", name, unit);
}

// How tables and legends name a strategy plugin: "oet" -> "OET".
std::string display_name(const std::string& plugin) {
  std::string out = plugin;
  for (char& ch : out) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return out;
}

// "seed 1" or "seeds 1–20".
std::string seed_range(std::uint64_t first, int repetitions) {
  if (repetitions == 1) return fmt::format("seed {}", first);
  return fmt::format("seeds {}\u2013{}", first, first + static_cast<std::uint64_t>(repetitions) - 1);
}

// Feature f of a run at each goal j: its value after the last move aimed at
// goal j, or at an earlier one when the run went past j without aiming at
// it (OET's localization may skip goals); none before the run's first
// move's goal and after the furthest goal it aimed at.
std::vector<std::optional<double>> at_goals(const cgda::RunReport& report, int f, int n) {
  std::vector<std::optional<double>> last(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n));
  int furthest = -1;
  for (const auto& step : report.steps)
    if (step.move.goal >= 0 && step.move.goal < n) {
      last[static_cast<std::size_t>(step.move.goal)] = step.features[f];
      furthest = std::max(furthest, step.move.goal);
    }
  std::optional<double> carried;
  for (int j = 0; j <= furthest; ++j) {
    if (last[static_cast<std::size_t>(j)]) carried = last[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(j)] = carried;
  }
  return out;
}

// A run's retries, as rings: the moves that did not advance the goal (the
// next move aimed at the same goal), feature f after each, at x_of(move).
template <class X>
cgda::plot::Series retries(const cgda::RunReport& report, int f, X x_of) {
  cgda::plot::Series s{"", {}, {}, cgda::plot::color(0), true, false};
  s.line = false;
  s.hollow = true;
  for (std::size_t i = 0; i + 1 < report.steps.size(); ++i)
    if (report.steps[i + 1].move.goal == report.steps[i].move.goal)
      s.x.push_back(x_of(i, report.steps[i])), s.y.push_back(report.steps[i].features[f]);
  return s;
}

// When the intervention config's robot is disturbed: the after_step of each
// [[robot.interventions]] (the simulated robot's table), in order; none if
// the config has no such table.
std::vector<int> intervention_moments(const cgda::Config& config) {
  std::vector<int> out;
  if (!config.has("robot")) return out;
  const cgda::Config robot = config.section("robot");
  if (!robot.has("interventions")) return out;
  for (const auto& table : robot.get_tables("interventions"))
    if (table.has("after_step")) out.push_back(table.get_int_as<int>("after_step", 1, 1, 1000000));
  return out;
}

// The run of one host at a time, with every stop signal wired to it: a
// signal stops the run in progress (Host::request_stop holds the robot; the
// run ends at its next check), and one that came between runs stops the
// next at once. run() gives the report, or nullopt when the run was
// stopped (host.report() then holds the incomplete one). Made after the
// SignalStop and gone before it: its destructor unhooks the callback.
class StoppableRuns {
 public:
  explicit StoppableRuns(cgda::cli::SignalStop& signals) : signals_(signals) {
    signals_.on_stop([this](const std::string& reason) {
      std::lock_guard lock(mutex_);
      if (running_ != nullptr) running_->request_stop(reason);
    });
  }
  ~StoppableRuns() { signals_.on_stop(nullptr); }
  StoppableRuns(const StoppableRuns&) = delete;
  StoppableRuns& operator=(const StoppableRuns&) = delete;

  bool stopped() const { return signals_.signal() != 0; }
  std::string reason() const { return cgda::cli::SignalStop::name(signals_.signal()); }

  std::optional<cgda::RunReport> run(cgda::Host& host) {
    {
      std::lock_guard lock(mutex_);
      running_ = &host;
      if (stopped()) host.request_stop(reason());
    }
    std::optional<cgda::RunReport> report;
    try {
      report = host.run();
    } catch (...) {
      release();
      if (!host.stop_requested()) throw;  // the run's own failure, not a stop
      return std::nullopt;
    }
    release();
    return report;
  }

 private:
  void release() {
    std::lock_guard lock(mutex_);
    running_ = nullptr;
  }
  cgda::cli::SignalStop& signals_;
  std::mutex mutex_;
  cgda::Host* running_ = nullptr;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cgda-experiment: run strategies repeatedly on one action and tabulate them (the paper's "
               "Tables I and II, Fig. 4)"};
  cgda::cli::setup(app, "cgda-experiment");
  std::string config_file, strategies_arg = "fte,iet,oet", out_dir, intervention_file, features_arg;
  int repetitions = 3;
  std::uint64_t first_seed = 1;
  std::vector<std::string> overrides;
  bool quiet = false;
  app.add_option("--config,-c", config_file, "run config (e.g. configs/paint.toml)")->required()->check(CLI::ExistingFile);
  app.add_option("--strategies", strategies_arg, "comma-separated strategy plugins")->capture_default_str();
  app.add_option("--repetitions,-r", repetitions, "runs per strategy, seeds first-seed, first-seed+1, ...")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--first-seed", first_seed, "seed of the first repetition")->capture_default_str();
  app.add_option("--out,-o", out_dir, "output folder (created)")->required();
  app.add_option("--set", overrides, "override a config key for every run: KEY=VALUE (repeatable)");
  app.add_option("--intervention", intervention_file,
                 "a config whose robot is disturbed mid-run (e.g. configs/paint-intervention.toml): run its "
                 "strategy once and plot its features over the moves against an undisturbed run")
      ->check(CLI::ExistingFile);
  app.add_option("--features", features_arg,
                 "comma-separated features of the action to tabulate (final value, one column each) and to "
                 "plot with --intervention; default: all");
  app.add_flag("--quiet,-q", quiet, "no progress lines, only the table");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;

  try {
    const auto strategies = split(strategies_arg, ',');
    const auto asked_features = split(features_arg, ',');
    if (strategies.empty()) throw cgda::Error("--strategies: expected at least one strategy, found none");
    // A strategy named twice would be two rows of the same runs.
    for (std::size_t i = 0; i < strategies.size(); ++i)
      if (std::find(strategies.begin(), strategies.begin() + static_cast<long>(i), strategies[i]) !=
          strategies.begin() + static_cast<long>(i))
        throw cgda::Error(fmt::format("--strategies {}: '{}' is named twice", strategies_arg, strategies[i]));
    // The seeds are the table's: --set run.seed would be overridden by
    // --first-seed for every run, so it is refused, not silently dropped.
    for (const auto& kv : overrides)
      if (kv.rfind("run.seed=", 0) == 0)
        throw cgda::Error(fmt::format("--set {}: the runs' seeds are --first-seed and --repetitions (seeds "
                                      "first-seed, first-seed+1, ...); give --first-seed instead",
                                      kv));
    // No output may be one of the inputs (the config, the intervention
    // config): every file this run writes, checked before the first run.
    std::vector<fs::path> outputs;
    {
      std::vector<fs::path> inputs = {config_file};
      if (!intervention_file.empty()) inputs.push_back(intervention_file);
      for (const char* name : {"table.md", "table.csv", "goals.png", "goals.svg", "mind.png", "mind.svg",
                               "intervention.png", "intervention.svg"})
        outputs.push_back(fs::path(out_dir) / name);
      outputs.push_back(fs::path(out_dir) / "runs" / "intervention.json");
      for (const auto& strategy : strategies)
        for (int r = 0; r < repetitions; ++r)
          outputs.push_back(fs::path(out_dir) / "runs" / fmt::format("{}-{}.json", strategy, r + 1));
      for (const auto& output : outputs) cgda::check_not_an_input(output, inputs, "an experiment output");
    }

    // From here on a signal stops the experiment in order (see the top).
    cgda::cli::SignalStop signals("cgda-experiment",
                                  "stopping (the run in progress ends, its report kept; the table is made of the "
                                  "runs finished; send it again to exit at once)");
    StoppableRuns stoppable(signals);
    std::string stopped_during;  // "oet run 2/3" once a stop cut a run short

    // The options of repetition r (0-based) of `strategy` ("" keeps the
    // config's: the intervention's runs).
    const auto options_for = [&](const std::string& strategy, int r) {
      cgda::HostOptions options;
      options.overrides = overrides;
      if (!strategy.empty()) options.overrides.push_back("strategy.plugin=" + strategy);
      options.seed = first_seed + static_cast<std::uint64_t>(r);
      options.progress = quiet ? nullptr : &std::cerr;
      return options;
    };
    // Every strategy, the intervention config and --features are checked
    // before the first run: a typo in the last strategy is an error now
    // (exit 2), not after the runs of the others. Each host is made and let
    // go (no robot is moved by making one); the runs make their own.
    std::vector<std::string> features;  // the tables' feature columns
    for (const auto& strategy : strategies) {
      const auto host = cgda::Host::from_config(config_file, options_for(strategy, 0));
      if (features.empty()) features = shown_features(asked_features, host.model().feature_names, config_file);
    }
    if (!intervention_file.empty()) {
      const auto host = cgda::Host::from_config(intervention_file, options_for("", 0));
      shown_features(asked_features, host.model().feature_names, intervention_file);
    }
    // Every file those hosts read (the model, the world, the URDF, ...):
    // no output may be one of them either.
    for (const auto& output : outputs) cgda::check_not_an_input(output, cgda::inputs_read(), "an experiment output");

    std::map<std::string, std::vector<cgda::RunReport>> runs;
    cgda::ActionModel model;
    std::vector<std::string> units;  // [action] units, as the host read them
    std::string action;
    for (const auto& strategy : strategies) {
      for (int r = 0; r < repetitions && stopped_during.empty(); ++r) {
        const cgda::HostOptions options = options_for(strategy, r);
        auto host = cgda::Host::from_config(config_file, options);
        model = host.model();
        units = host.units();
        action = host.action_name();
        std::cerr << fmt::format("== {} {} run {}/{} (seed {})\n", action, strategy, r + 1, repetitions,
                                 *options.seed);
        auto report = stoppable.run(host);
        // Made once the first run has a record to keep: a refused config
        // leaves no empty output folders behind.
        fs::create_directories(fs::path(out_dir) / "runs");
        const fs::path file = fs::path(out_dir) / "runs" / fmt::format("{}-{}.json", strategy, r + 1);
        if (!report) {
          // Cut short: its record is kept (marked incomplete), not tabulated.
          cgda::write_report(host.report(), file);
          stopped_during = fmt::format("{} run {}/{}", strategy, r + 1, repetitions);
          std::cerr << fmt::format("cgda-experiment: {}: {} stopped; its report {} is kept, marked incomplete\n",
                                   stoppable.reason(), stopped_during, file.string());
          break;
        }
        cgda::write_report(*report, file);
        runs[strategy].push_back(std::move(*report));
      }
      if (!stopped_during.empty()) break;
    }
    if (runs.empty()) {
      // A stop before any run finished: no table to make.
      std::cerr << fmt::format("cgda-experiment: {}: stopped before the first run finished; no table written\n",
                               stoppable.reason());
      return 128 + signals.signal();
    }
    const bool table_incomplete = !stopped_during.empty();
    // What the tables and plots hold: the strategies with a run finished.
    std::vector<std::string> tabulated;
    std::size_t runs_finished = 0;
    for (const auto& strategy : strategies)
      if (const auto it = runs.find(strategy); it != runs.end() && !it->second.empty()) {
        tabulated.push_back(strategy);
        runs_finished += it->second.size();
      }

    // Tables I and II: mean ± sd per strategy. A feature's column holds its
    // final value; its stats are keyed apart from the fixed columns, so a
    // feature may be named like one of them. table.csv keeps the
    // machine-readable names, table.md the readable ones.
    const auto unit_of = [&](const std::string& name) {
      const int i = feature_index(model.feature_names, name);
      return i >= 0 && i < static_cast<int>(units.size()) ? units[static_cast<std::size_t>(i)] : std::string();
    };
    const std::vector<std::string> fixed = {"evaluations", "fitness", "discrepancy", "rit_s", "rit_median_s",
                                            "goals_reached"};
    const std::vector<std::string> fixed_headers = {"Evaluations",  "Fitness f",      "DTW discrepancy",
                                                    "RIT mean [s]", "RIT median [s]", "Goals reached"};
    // Then, per feature, the mean and the largest |error| over the goals
    // (the host's verdict records, cgda::GoalRecord): the whole trajectory,
    // where the final value alone hides a force lost along the way.
    std::vector<std::string> columns = fixed;
    columns.insert(columns.end(), features.begin(), features.end());
    const std::size_t errors_from = columns.size();
    std::vector<std::string> error_feature;  // the feature of each error column
    for (const auto& name : features)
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
    const std::string seeds = seed_range(first_seed, repetitions);
    std::ostringstream md, csv;
    md << fmt::format("# {}: {} repetition{} per strategy (mean ± sd)\n\n", action, repetitions,
                      repetitions == 1 ? "" : "s");
    if (!stopped_during.empty())
      md << fmt::format("**Incomplete:** stopped by {} during {}. The table holds the {} run{} that finished, of {} "
                        "asked; the cut-short run's report is kept in runs/, marked incomplete.\n\n",
                        stoppable.reason(), stopped_during, runs_finished, runs_finished == 1 ? "" : "s",
                        strategies.size() * static_cast<std::size_t>(repetitions));
    md << "| Strategy |";
    csv << "strategy";
    for (std::size_t c = 0; c < columns.size(); ++c)
      md << " " << header_of(c) << " |", csv << "," << columns[c] << "_mean," << columns[c] << "_sd";
    md << "\n| --- |";
    for (std::size_t i = 0; i < columns.size(); ++i) md << " --- |";
    md << "\n";
    csv << "\n";
    for (const auto& strategy : tabulated) {
      std::map<std::string, Stat> stats;
      for (const auto& report : runs[strategy]) {
        const cgda::RitStats rit = cgda::rit_stats(report);
        stats["evaluations"].values.push_back(static_cast<double>(report.evaluations));
        stats["fitness"].values.push_back(report.fitness);
        stats["discrepancy"].add(report.discrepancy);
        stats["rit_s"].values.push_back(rit.mean_s);
        stats["rit_median_s"].values.push_back(rit.median_s);
        stats["goals_reached"].values.push_back(report.goals_reached);
        for (const auto& name : features) {
          const cgda::FinalFeature* f = report.final_feature(name);
          stats["feature:" + name].add(f ? std::optional<double>(f->value) : std::nullopt);
          // Over the goals a move aimed at (the others have no error to give).
          const int i = feature_index(report.feature_names, name);
          double sum = 0, largest = 0;
          int n = 0;
          for (const cgda::GoalRecord& g : report.goals) {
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
                      seeds, first_seed, repetitions, config_file,
                      overrides.empty() ? "" : fmt::format(", with `--set {}`", join(overrides, "`, `--set ")));
    md << "\nRIT: mean (and median) Real Iteration Time of a run's planning gaps (the time before a motor "
          "execution that evaluations were spent on), motion time excluded, averaged over the runs. DTW "
          "discrepancy: DTW of the perceived feature trajectory against the action model. Fitness f: what the "
          "strategy reports as its final fitness. A feature's column: its value perceived after the last motor "
          "execution. Goals reached: the goals whose features, perceived after the last move aimed at them, are "
          "all within the action's tolerance of them (docs/algorithms.md §7). Mean and max \\|error\\|: a "
          "feature's |perceived - goal| over the goals a move aimed at, per run.\n";
    cgda::write_file_atomically(fs::path(out_dir) / "table.md", md.str(), "the table");
    cgda::write_file_atomically(fs::path(out_dir) / "table.csv", csv.str(), "the table");

    // Fig. 4: per feature, the generalized action against what each
    // strategy achieved at each goal: a band of mean ± sd over every run,
    // the first run as a line, its retries as rings.
    std::vector<cgda::plot::Chart> charts;
    for (int f = 0; f < model.m(); ++f) {
      const std::string name = f < static_cast<int>(model.feature_names.size()) ? model.feature_names[f]
                                                                                 : fmt::format("feature {}", f);
      cgda::plot::Chart chart{fmt::format("{}: {}", action, name), "intermediate goal",
                              labelled(name, unit_of(name)), {}};
      cgda::plot::Series x{"generalized action", {}, {}, cgda::plot::color(0), true, true};
      for (int j = 0; j < model.n(); ++j) x.x.push_back(j + 1), x.y.push_back(model.goals(j, f));
      chart.series.push_back(x);
      int k = 1;
      for (const auto& strategy : tabulated) {
        const auto colour = cgda::plot::color(k++);
        const std::string shown = display_name(strategy);
        // The band: at each goal, over the runs that got there.
        cgda::plot::Series band{shown + " mean ± sd", {}, {}, colour, false, false};
        band.line = false;
        std::vector<std::vector<std::optional<double>>> per_run;
        for (const auto& report : runs[strategy]) per_run.push_back(at_goals(report, f, model.n()));
        for (int j = 0; j < model.n(); ++j) {
          Stat s;
          for (const auto& values : per_run)
            if (values[static_cast<std::size_t>(j)]) s.values.push_back(*values[static_cast<std::size_t>(j)]);
          if (s.values.empty()) continue;
          band.x.push_back(j + 1), band.y.push_back(s.mean());
          band.band_low.push_back(s.mean() - s.sd()), band.band_high.push_back(s.mean() + s.sd());
        }
        chart.series.push_back(band);
        const cgda::RunReport& first = runs[strategy].front();
        cgda::plot::Series line{fmt::format("{} seed {}", shown, first.seed), {}, {}, colour, true, false};
        const auto values = per_run.front();
        for (int j = 0; j < model.n(); ++j)
          if (values[static_cast<std::size_t>(j)])
            line.x.push_back(j + 1), line.y.push_back(*values[static_cast<std::size_t>(j)]);
        chart.series.push_back(line);
        cgda::plot::Series rings = retries(first, f, [](std::size_t i, const cgda::StepRecord& step) {
          (void)i;
          return static_cast<double>(step.move.goal + 1);
        });
        if (!rings.x.empty()) {
          rings.name = shown + " retries";
          rings.rgb = colour;
          chart.series.push_back(rings);
        }
      }
      chart.note = fmt::format("Bands: mean ± sd over {} (the feature after the last move aimed at each goal); "
                               "lines: seed {}; rings: its retries.",
                               seeds, first_seed);
      charts.push_back(chart);
    }
    cgda::plot::write_png(charts, fs::path(out_dir) / "goals.png");
    cgda::plot::write_svg(charts, fs::path(out_dir) / "goals.svg");

    // The mind against the world: per feature, every move's prediction
    // (x) against what was perceived after it (y), over every run; on the
    // dashed diagonal the world did what the mind predicted.
    std::vector<cgda::plot::Chart> mind_charts;
    for (int f = 0; f < model.m(); ++f) {
      const std::string name = f < static_cast<int>(model.feature_names.size()) ? model.feature_names[f]
                                                                                 : fmt::format("feature {}", f);
      const std::string unit = unit_of(name);
      cgda::plot::Chart chart{fmt::format("{}: {}, predicted against perceived", action, name),
                              labelled("predicted by the mind", unit), labelled("perceived", unit), {}};
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      int k = 0;
      for (const auto& strategy : tabulated) {
        cgda::plot::Series points{display_name(strategy), {}, {}, cgda::plot::color(++k), true, false};
        points.line = false;
        for (const auto& report : runs[strategy])
          for (const cgda::StepRecord& step : report.steps) {
            if (step.move.predicted.size() <= f || !std::isfinite(step.move.predicted[f])) continue;
            points.x.push_back(step.move.predicted[f]);
            points.y.push_back(step.features[f]);
            lo = std::min({lo, points.x.back(), points.y.back()});
            hi = std::max({hi, points.x.back(), points.y.back()});
          }
        if (!points.x.empty()) chart.series.push_back(std::move(points));
      }
      if (chart.series.empty()) continue;  // no strategy predicted its moves
      cgda::plot::Series diagonal{"perceived = predicted", {lo, hi}, {lo, hi}, cgda::plot::color(0), false, true};
      chart.series.insert(chart.series.begin(), diagonal);
      chart.note = fmt::format("One point per motor execution of every run ({}).", seeds);
      mind_charts.push_back(std::move(chart));
    }
    if (!mind_charts.empty()) {
      cgda::plot::write_png(mind_charts, fs::path(out_dir) / "mind.png");
      cgda::plot::write_svg(mind_charts, fs::path(out_dir) / "mind.svg");
    }

    std::vector<cgda::RunReport> disturbed_runs;
    std::vector<std::string> disturbed_units;  // its [action] units, as its host read them
    std::vector<int> moments;                  // its robot's after_step moments
    // After a stop, no run starts: the intervention's runs neither.
    if (!intervention_file.empty() && stopped_during.empty()) {
      // The disturbed config, once per seed of the table's runs, so that
      // the chart shows the spread, as Fig. 4's bands do.
      for (int r = 0; r < repetitions; ++r) {
        const cgda::HostOptions options = options_for("", r);
        auto disturbed_host = cgda::Host::from_config(intervention_file, options);
        disturbed_units = disturbed_host.units();
        moments = intervention_moments(disturbed_host.config());
        std::cerr << fmt::format("== {} {} with interventions (seed {}, {}/{})\n", disturbed_host.action_name(),
                                 disturbed_host.strategy_name(), *options.seed, r + 1, repetitions);
        auto report = stoppable.run(disturbed_host);
        // The first seed's as intervention.json, as before; the others beside it.
        const fs::path file = fs::path(out_dir) / "runs" /
                              (r == 0 ? std::string("intervention.json") : fmt::format("intervention-{}.json", r + 1));
        cgda::write_report(report ? *report : disturbed_host.report(), file);
        if (!report) {
          stopped_during = fmt::format("intervention run {}/{}", r + 1, repetitions);
          std::cerr << fmt::format("cgda-experiment: {}: {} stopped; its report {} is kept, marked incomplete; "
                                   "no intervention plot written\n",
                                   stoppable.reason(), stopped_during, file.string());
          break;
        }
        disturbed_runs.push_back(std::move(*report));
      }
    }
    // The intervention plot, of every seed's disturbed run.
    if (!intervention_file.empty() && stopped_during.empty()) {
      const cgda::RunReport& disturbed = disturbed_runs.front();
      // One chart per shown feature: its value after each move, disturbed
      // against undisturbed (nothing is assumed of it before the first move):
      // mean ± sd over the runs that made that many moves, and the first
      // seed's run as a line.
      const auto plotted = shown_features(asked_features, disturbed.feature_names, intervention_file);
      const auto undisturbed_it = runs.find(disturbed.strategy);
      std::vector<cgda::plot::Chart> intervention_charts;
      for (const auto& name : plotted) {
        const int u = feature_index(disturbed.feature_names, name);
        const std::string unit = u >= 0 ? disturbed_units[static_cast<std::size_t>(u)] : "";
        cgda::plot::Chart chart{fmt::format("{} over the run", name), "motor execution", labelled(name, unit), {}};
        const auto add = [&](const std::vector<cgda::RunReport>& reports, const std::string& label, int c) {
          const cgda::RunReport& r = reports.front();
          const int g = feature_index(r.feature_names, name);
          if (g < 0) return;
          cgda::plot::Series band{label + " ± sd", {}, {}, cgda::plot::color(c), false, false};
          band.line = false;
          std::size_t longest = 0;
          for (const auto& report : reports) longest = std::max(longest, report.steps.size());
          for (std::size_t i = 0; i < longest; ++i) {
            Stat at;
            for (const auto& report : reports)
              if (i < report.steps.size()) at.values.push_back(report.steps[i].features[g]);
            band.x.push_back(static_cast<double>(i + 1)), band.y.push_back(at.mean());
            band.band_low.push_back(at.mean() - at.sd()), band.band_high.push_back(at.mean() + at.sd());
          }
          chart.series.push_back(band);
          cgda::plot::Series s{fmt::format("{}, seed {}", label, r.seed), {}, {}, cgda::plot::color(c), true, false};
          for (std::size_t i = 0; i < r.steps.size(); ++i)
            s.x.push_back(static_cast<double>(i + 1)), s.y.push_back(r.steps[i].features[g]);
          chart.series.push_back(s);
          cgda::plot::Series rings =
              retries(r, g, [](std::size_t i, const cgda::StepRecord&) { return static_cast<double>(i + 1); });
          if (!rings.x.empty()) {
            rings.name = label + " retries";
            rings.rgb = cgda::plot::color(c);
            chart.series.push_back(rings);
          }
        };
        if (undisturbed_it != runs.end())
          add(undisturbed_it->second, display_name(disturbed.strategy) + " undisturbed", 2);
        add(disturbed_runs, display_name(disturbed.strategy) + " disturbed", 1);
        // The simulated robot applies it after that motor execution, before
        // the perception that follows: that move's point already shows it.
        for (int after : moments)
          chart.marks.push_back({static_cast<double>(after), fmt::format("intervention after move {}", after)});
        chart.note = fmt::format("Bands: mean ± sd over {} (after move k: the runs that made k moves); lines: "
                                 "seed {}; rings: its retries.",
                                 seeds, first_seed);
        intervention_charts.push_back(chart);
      }
      cgda::plot::write_png(intervention_charts, fs::path(out_dir) / "intervention.png");
      cgda::plot::write_svg(intervention_charts, fs::path(out_dir) / "intervention.svg");
    }
    std::cout << md.str();
    if (!stopped_during.empty()) {
      std::cerr << fmt::format("cgda-experiment: stopped by {} during {}: wrote {}/table.md{}, table.csv and the "
                               "plots of the {} run{} finished{}, and runs/*.json\n",
                               stoppable.reason(), stopped_during, out_dir, table_incomplete ? " (marked incomplete)" : "",
                               runs_finished, runs_finished == 1 ? "" : "s",
                               table_incomplete ? "" : " (no intervention plot)");
      return 128 + signals.signal();
    }
    std::cerr << fmt::format("wrote {}/table.md, table.csv, goals.png, goals.svg, mind.png, mind.svg{} and runs/*.json\n", out_dir,
                             intervention_file.empty() ? "" : ", intervention.png, intervention.svg");
    return 0;
  } catch (const cgda::Error& e) {
    std::cerr << "cgda-experiment: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cgda-experiment: error: " << e.what() << "\n";
    return 1;
  }
}
