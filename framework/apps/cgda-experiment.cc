// cgda-experiment: reproduces the paper's Tables I and II. Runs each strategy
// R times with different seeds on one config, writes table.md and table.csv
// (mean and standard deviation of each column), one JSON report per run, and
// PNG plots: the generalized action against the goals each strategy achieved
// (the paper's Fig. 4) and, with --intervention, the features over the moves
// of an OET run that a person disturbs against an undisturbed one. The tables
// give each feature's final value in a column headed by its name; the tool
// knows no feature by name.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli.h"
#include "cgda/atomic_file.h"
#include "cgda/error.h"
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

// RIT of one run: the mean of its planning gaps (docs/algorithms.md §7). A gap is the time
// before a motor execution that evaluations were spent on; an offline
// strategy has one (its whole plan), OET one per move.
double run_rit(const cgda::RunReport& report) {
  Stat gaps;
  for (const auto& step : report.steps)
    if (step.move.evaluations > 0) gaps.values.push_back(step.rit_s);
  return gaps.values.empty() ? 0.0 : gaps.mean();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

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
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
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
    fs::create_directories(fs::path(out_dir) / "runs");

    std::map<std::string, std::vector<cgda::RunReport>> runs;
    cgda::ActionModel model;
    std::string action;
    std::vector<std::string> features;  // the tables' feature columns, checked before the first run
    for (const auto& strategy : strategies) {
      for (int r = 0; r < repetitions; ++r) {
        cgda::HostOptions options;
        options.overrides = overrides;
        options.overrides.push_back("strategy.plugin=" + strategy);
        options.seed = first_seed + static_cast<std::uint64_t>(r);
        options.progress = quiet ? nullptr : &std::cerr;
        auto host = cgda::Host::from_config(config_file, options);
        model = host.model();
        action = host.action_name();
        if (features.empty()) features = shown_features(asked_features, model.feature_names, config_file);
        std::cerr << fmt::format("== {} {} run {}/{} (seed {})\n", action, strategy, r + 1, repetitions,
                                 *options.seed);
        auto report = host.run();
        cgda::write_report(report, fs::path(out_dir) / "runs" / fmt::format("{}-{}.json", strategy, r + 1));
        runs[strategy].push_back(std::move(report));
      }
    }

    // Tables I and II: mean ± sd per strategy. A feature's column holds its
    // final value; its stats are keyed apart from the fixed columns, so a
    // feature may be named like one of them.
    const std::vector<std::string> fixed = {"evaluations", "fitness", "discrepancy", "rit_s", "rit_median_s",
                                            "goals_reached"};
    std::vector<std::string> columns = fixed;
    columns.insert(columns.end(), features.begin(), features.end());
    const auto key_of = [&](std::size_t c) { return c < fixed.size() ? columns[c] : "feature:" + columns[c]; };
    std::ostringstream md, csv;
    md << fmt::format("# {}: {} repetitions per strategy (mean ± sd)\n\n| strategy |", action, repetitions);
    csv << "strategy";
    for (const auto& c : columns) md << " " << c << " |", csv << "," << c << "_mean," << c << "_sd";
    md << "\n| --- |";
    for (std::size_t i = 0; i < columns.size(); ++i) md << " --- |";
    md << "\n";
    csv << "\n";
    for (const auto& strategy : strategies) {
      std::map<std::string, Stat> stats;
      for (const auto& report : runs[strategy]) {
        std::vector<double> gaps;
        for (const auto& step : report.steps)
          if (step.move.evaluations > 0) gaps.push_back(step.rit_s);
        stats["evaluations"].values.push_back(static_cast<double>(report.evaluations));
        stats["fitness"].values.push_back(report.fitness);
        stats["discrepancy"].add(report.discrepancy);
        stats["rit_s"].values.push_back(run_rit(report));
        stats["rit_median_s"].values.push_back(median(gaps));
        stats["goals_reached"].values.push_back(report.goals_reached);
        for (const auto& name : features) {
          const cgda::FinalFeature* f = report.final_feature(name);
          stats["feature:" + name].add(f ? std::optional<double>(f->value) : std::nullopt);
        }
      }
      md << "| " << strategy << " |";
      csv << strategy;
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const auto& s = stats[key_of(c)];
        const int digits = c < fixed.size() && columns[c].starts_with("rit") ? 4 : 2;
        // A run without the value (no motor execution, so nothing perceived
        // to compare) is left out and said, never averaged in as NaN.
        if (s.values.empty()) {
          md << " n/a |";
          csv << ",,";
          continue;
        }
        md << fmt::format(" {:.{}f} ± {:.{}f}", s.mean(), digits, s.sd(), digits);
        if (s.missing > 0) md << fmt::format(" ({} of {} runs)", s.values.size(), s.values.size() + s.missing);
        md << " |";
        csv << fmt::format(",{:.9g},{:.9g}", s.mean(), s.sd());
      }
      md << "\n";
      csv << "\n";
    }
    md << "\nRIT: mean Real Iteration Time of a run's planning gaps (the time before a motor execution that "
          "evaluations were spent on), motion time excluded. Discrepancy: DTW of the perceived feature "
          "trajectory against the action model. A feature's column: its value perceived after the last motor "
          "execution.\n";
    cgda::write_file_atomically(fs::path(out_dir) / "table.md", md.str(), "the table");
    cgda::write_file_atomically(fs::path(out_dir) / "table.csv", csv.str(), "the table");

    // Fig. 4: per feature, the generalized action against what the first run
    // of each strategy achieved, at the goal each move aimed at.
    std::vector<cgda::plot::Chart> charts;
    for (int f = 0; f < model.m(); ++f) {
      const std::string name = f < static_cast<int>(model.feature_names.size()) ? model.feature_names[f]
                                                                                 : fmt::format("feature {}", f);
      cgda::plot::Chart chart{fmt::format("{}: {}", action, name), "intermediate goal", name, {}};
      cgda::plot::Series x{"generalized action", {}, {}, cgda::plot::color(0), true, true};
      for (int j = 0; j < model.n(); ++j) x.x.push_back(j + 1), x.y.push_back(model.goals(j, f));
      chart.series.push_back(x);
      int k = 1;
      for (const auto& strategy : strategies) {
        cgda::plot::Series s{strategy, {}, {}, cgda::plot::color(k++), true, false};
        for (const auto& step : runs[strategy].front().steps)
          s.x.push_back(step.move.goal + 1), s.y.push_back(step.features[f]);
        chart.series.push_back(s);
      }
      charts.push_back(chart);
    }
    cgda::plot::write_png(charts, fs::path(out_dir) / "goals.png");

    if (!intervention_file.empty()) {
      cgda::HostOptions options;
      options.overrides = overrides;
      options.seed = first_seed;
      options.progress = quiet ? nullptr : &std::cerr;
      auto disturbed_host = cgda::Host::from_config(intervention_file, options);
      std::cerr << fmt::format("== {} {} with interventions (seed {})\n", disturbed_host.action_name(),
                               disturbed_host.strategy_name(), first_seed);
      const auto disturbed = disturbed_host.run();
      cgda::write_report(disturbed, fs::path(out_dir) / "runs" / "intervention.json");
      // One chart per shown feature: its value after each move, disturbed
      // against undisturbed (nothing is assumed of it before the first move).
      const auto plotted = shown_features(asked_features, disturbed.feature_names, intervention_file);
      const auto undisturbed_it = runs.find(disturbed.strategy);
      std::vector<cgda::plot::Chart> intervention_charts;
      for (const auto& name : plotted) {
        cgda::plot::Chart chart{fmt::format("{} over the run", name), "motor execution", name, {}};
        const auto series = [&](const cgda::RunReport& r, const std::string& label, int c) {
          cgda::plot::Series s{label, {}, {}, cgda::plot::color(c), true, c != 1};
          const int g = feature_index(r.feature_names, name);
          if (g < 0) return s;
          for (std::size_t i = 0; i < r.steps.size(); ++i)
            s.x.push_back(static_cast<double>(i + 1)), s.y.push_back(r.steps[i].features[g]);
          return s;
        };
        if (undisturbed_it != runs.end() && feature_index(undisturbed_it->second.front().feature_names, name) >= 0)
          chart.series.push_back(series(undisturbed_it->second.front(), disturbed.strategy + " undisturbed", 2));
        chart.series.push_back(series(disturbed, disturbed.strategy + " with interventions", 1));
        intervention_charts.push_back(chart);
      }
      cgda::plot::write_png(intervention_charts, fs::path(out_dir) / "intervention.png");
    }
    std::cout << md.str();
    std::cerr << fmt::format("wrote {}/table.md, table.csv, goals.png{} and runs/*.json\n", out_dir,
                             intervention_file.empty() ? "" : ", intervention.png");
    return 0;
  } catch (const cgda::Error& e) {
    std::cerr << "cgda-experiment: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cgda-experiment: error: " << e.what() << "\n";
    return 1;
  }
}
