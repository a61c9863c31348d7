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
// With --jobs N, N runs go side by side, each on its own host: the table,
// the CSV, the plots and the reports are those of --jobs 1, times aside.
// The work is cgda/experiment.h's; this is its command line.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli.h"
#include "signal_stop.h"
#include "cgda/error.h"
#include "cgda/experiment.h"

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

// --grid, with or without --select-seeds and --report-seeds
// (cgda::experiment::run_grid); a signal stops the combination running.
int run_grid(const cgda::experiment::Plan& plan, const std::vector<std::string>& grid_args,
             const std::string& select_arg, const std::string& report_arg, const std::string& select_by,
             const CLI::App& app, cgda::cli::SignalStop& signals) {
  namespace ex = cgda::experiment;
  if (grid_args.empty()) throw cgda::Error("--select-seeds and --report-seeds choose among a --grid; give --grid");
  if (select_arg.empty() != report_arg.empty())
    throw cgda::Error(select_arg.empty() ? "--report-seeds needs --select-seeds: the seeds the choice is made on"
                                         : "--select-seeds needs --report-seeds: the seeds the choice is reported on");
  if (!report_arg.empty() && (app.count("--first-seed") > 0 || app.count("--repetitions") > 0))
    throw cgda::Error("--report-seeds gives the table's seeds; leave out --first-seed and --repetitions");
  if (!plan.intervention.empty() && select_arg.empty())
    throw cgda::Error("--intervention goes with --select-seeds (its runs take the chosen options), not a bare --grid");
  ex::GridPlan grid;
  grid.plan = plan;
  for (const auto& arg : grid_args) grid.axes.push_back(ex::GridAxis::parse(arg));
  if (!select_arg.empty()) {
    grid.select = ex::Seeds::parse(select_arg, "--select-seeds");
    grid.report = ex::Seeds::parse(report_arg, "--report-seeds");
  }
  grid.criterion = ex::parse_criterion(select_by);
  std::mutex mutex;
  ex::Runner* running = nullptr;
  signals.on_stop([&](const std::string& reason) {
    std::lock_guard lock(mutex);
    if (running != nullptr) running->request_stop(reason);
  });
  const auto result = ex::run_grid(grid, [&](ex::Runner* runner) {
    std::lock_guard lock(mutex);
    running = runner;
    if (runner != nullptr && signals.signal() != 0) runner->request_stop(cgda::cli::SignalStop::name(signals.signal()));
  });
  signals.on_stop(nullptr);
  if (!result.complete) {
    std::cerr << fmt::format("cgda-experiment: stopped by {}: the reports of the runs so far are kept in {}; no {} "
                             "written\n",
                             result.stop_reason, plan.out.string(), select_arg.empty() ? "grid.md" : "table.md");
    return 128 + signals.signal();
  }
  std::cout << result.table;
  std::cerr << fmt::format("wrote {}/{}\n", plan.out.string(), fmt::join(result.written, ", "));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun (or srun) the runs are spread over the ranks; rank 0
  // writes what one process would (cgda/experiment.h, Spread).
  std::unique_ptr<cgda::experiment::Spread> spread;
  try {
    spread = cgda::experiment::spread_over_mpi(&argc, &argv);
  } catch (const cgda::Error& e) {
    std::cerr << "cgda-experiment: error: " << e.what() << "\n";
    return 2;
  }
  CLI::App app{"cgda-experiment: run strategies repeatedly on one action and tabulate them (the paper's "
               "Tables I and II, Fig. 4)"};
  cgda::cli::setup(app, "cgda-experiment");
  std::string config_file, strategies_arg = "fte,iet,oet", out_dir, intervention_file, features_arg;
  int repetitions = 3, jobs = 1;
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
  app.add_option("--jobs,-j", jobs,
                 "runs at once, each on its own host (the table and reports are those of --jobs 1, times aside); "
                 "under mpirun, in each rank")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  std::vector<std::string> grid_args;
  std::string select_arg, report_arg, select_by = "discrepancy";
  app.add_option("--grid", grid_args,
                 "KEY=V1,V2,...: run every combination of these values (repeatable; e.g. "
                 "strategy.oet.max_move_deg=4,6,10)");
  app.add_option("--select-seeds", select_arg,
                 "FIRST-LAST: with --grid, run every combination on these seeds and choose one per strategy");
  app.add_option("--report-seeds", report_arg,
                 "FIRST-LAST: with --select-seeds, the seeds the chosen combination is reported on (no overlap)");
  app.add_option("--select-by", select_by,
                 "what --select-seeds chooses by: the lowest mean discrepancy, the fewest evaluations, or the most "
                 "goals reached")
      ->capture_default_str()
      ->check(CLI::IsMember({"discrepancy", "evaluations", "goals_reached"}));
  app.add_flag("--quiet,-q", quiet, "no progress lines, only the table");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;

  try {
    namespace ex = cgda::experiment;
    ex::Plan plan;
    plan.config = config_file;
    plan.strategies = split(strategies_arg, ',');
    plan.repetitions = repetitions;
    plan.first_seed = first_seed;
    plan.overrides = overrides;
    plan.intervention = intervention_file;
    plan.features = split(features_arg, ',');
    plan.out = out_dir;
    plan.jobs = jobs;
    plan.progress = quiet ? nullptr : &std::cerr;
    plan.spread = spread.get();
    if (plan.strategies.empty()) throw cgda::Error("--strategies: expected at least one strategy, found none");
    // A strategy named twice would be two rows of the same runs.
    for (std::size_t i = 0; i < plan.strategies.size(); ++i)
      if (std::find(plan.strategies.begin(), plan.strategies.begin() + static_cast<long>(i), plan.strategies[i]) !=
          plan.strategies.begin() + static_cast<long>(i))
        throw cgda::Error(fmt::format("--strategies {}: '{}' is named twice", strategies_arg, plan.strategies[i]));
    // The seeds are the table's: --set run.seed would be overridden by
    // --first-seed for every run, so it is refused, not silently dropped.
    for (const auto& kv : overrides)
      if (kv.rfind("run.seed=", 0) == 0)
        throw cgda::Error(fmt::format("--set {}: the runs' seeds are --first-seed and --repetitions (seeds "
                                      "first-seed, first-seed+1, ...); give --first-seed instead",
                                      kv));
    // From here on a signal stops the experiment in order (see the top).
    // Made before the first host: the threads that plugins start (OpenCV's
    // pool, DDS) inherit its mask, so the signal comes to its thread only.
    cgda::cli::SignalStop signals("cgda-experiment",
                                  "stopping (the runs in progress end, their reports kept; the table is made of "
                                  "the runs finished; send it again to exit at once)");
    if (spread && spread->size() > 1 && (!grid_args.empty() || !select_arg.empty()))
      throw cgda::Error("--grid over MPI ranks is not supported yet: run it with --jobs N in one process");
    if (!grid_args.empty() || !select_arg.empty() || !report_arg.empty())
      return run_grid(plan, grid_args, select_arg, report_arg, select_by, app, signals);
    ex::Runner runner(plan);  // every strategy, feature and output checked: exit 2 before any run
    signals.on_stop([&runner](const std::string& reason) { runner.request_stop(reason); });
    const ex::Outcome outcome = runner.run();
    signals.on_stop(nullptr);
    if (outcome.elsewhere) return 0;  // another rank's process: rank 0 writes the table
    const std::string reason = cgda::cli::SignalStop::name(signals.signal());
    const std::size_t finished = outcome.finished();
    if (finished == 0) {
      // A stop before any run finished: no table to make.
      std::cerr << fmt::format("cgda-experiment: {}: stopped before the first run finished; no table written\n",
                               reason);
      return 128 + signals.signal();
    }
    const ex::Written written = ex::write_outputs(plan, outcome);
    std::cout << written.table.markdown;
    if (!outcome.complete()) {
      const bool table_cut = finished < outcome.asked;
      std::cerr << fmt::format("cgda-experiment: stopped by {} {}: wrote {}/table.md{}, table.csv and the plots of "
                               "the {} run{} finished{}, and runs/*.json\n",
                               reason,
                               outcome.stopped.empty() ? std::string("between two runs")
                                                       : "during " + fmt::format("{}", fmt::join(outcome.stopped, " and ")),
                               out_dir, table_cut ? " (marked incomplete)" : "", finished, finished == 1 ? "" : "s",
                               table_cut ? "" : " (no intervention plot)");
      return 128 + signals.signal();
    }
    std::cerr << fmt::format("wrote {}/{} and runs/*.json\n", out_dir, fmt::join(written.files, ", "));
    return 0;
  } catch (const cgda::Error& e) {
    std::cerr << "cgda-experiment: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cgda-experiment: error: " << e.what() << "\n";
    return 1;
  }
}
