// cgda/experiment.h: the paper's Tables I and II and Fig. 4 as a library.
// A Plan names the runs (each strategy on one config, seeds first_seed,
// first_seed+1, ..., and optionally an intervention config's); a Runner
// checks the plan, runs it on one core or on `jobs` at once, and can be
// stopped in order; tabulate() and write_plots() make the table and the
// figures of what was run. cgda-experiment is its command line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "cgda/action_model.h"
#include "cgda/host_report.h"

namespace cgda::experiment {

struct Plan {
  std::filesystem::path config;              // the table's runs
  std::vector<std::string> strategies;       // strategy plugins, one row each
  int repetitions = 3;                       // runs per strategy
  std::uint64_t first_seed = 1;              // repetition r has seed first_seed + r
  std::vector<std::string> overrides;        // KEY=VALUE for every run (as --set)
  std::filesystem::path intervention;        // a config disturbed mid-run; empty: none
  std::vector<std::string> features;         // the features to tabulate and plot; empty: all
  std::filesystem::path out;                 // the output folder
  int jobs = 1;                              // runs at once (1: one after another, in order)
  std::ostream* progress = nullptr;          // progress lines; nullptr: silent
};

// What the runs gave. The reports of the runs finished, in seed order; a
// run cut short by a stop has its report written (marked incomplete) but
// is not here.
struct Outcome {
  std::map<std::string, std::vector<RunReport>> runs;  // per strategy
  std::vector<RunReport> disturbed;                    // the intervention config's, in seed order
  ActionModel model;                                   // the table config's action
  std::string action;                                  // its [action] name
  std::vector<std::string> units;                      // its [action] units, as the host read them
  std::vector<std::string> features;                   // the tables' feature columns
  std::vector<std::string> disturbed_units;            // the intervention config's units
  std::vector<int> moments;                            // its robot's after_step interventions
  std::vector<std::string> stopped;                    // the runs a stop cut short: "oet run 2/3"
  std::string stop_reason;                             // "SIGINT", once stopped
  std::size_t asked = 0;                               // table runs asked for

  bool complete() const { return stopped.empty() && stop_reason.empty(); }
  std::size_t finished() const;                        // table runs finished
};

// Every file an experiment of `plan` may write.
std::vector<std::filesystem::path> outputs(const Plan& plan);

class Runner {
 public:
  // Checks the whole plan before any run: every strategy and the
  // intervention config make a host, --features names features of theirs,
  // and no output is one of the files they read. Throws cgda::Error.
  explicit Runner(Plan plan);
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  // Stops the runs in progress in order (each report kept, marked
  // incomplete) and starts no other. Thread-safe; callable before run().
  void request_stop(const std::string& reason);

  // The table's runs, then the intervention config's (once per seed), at
  // most plan.jobs at a time. Each report is written to out/runs/ as its run
  // ends. Throws the first error a run threw that was not a stop.
  Outcome run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct Table {
  std::string markdown;  // table.md
  std::string csv;       // table.csv
};
// Tables I and II: mean ± sd per strategy over its finished runs.
Table tabulate(const Plan& plan, const Outcome& outcome);

// goals.{png,svg}, mind.{png,svg} and, with an intervention config whose
// runs all finished, intervention.{png,svg}; gives the names written.
std::vector<std::string> write_plots(const Plan& plan, const Outcome& outcome);

}  // namespace cgda::experiment
