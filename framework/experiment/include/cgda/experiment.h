// cgda/experiment.h: the paper's Tables I and II and Fig. 4 as a library.
// A Plan names the runs (each strategy on one config, seeds first_seed,
// first_seed+1, ..., and optionally an intervention config's); a Runner
// checks the plan, runs it on one core or on `jobs` at once, and can be
// stopped in order; tabulate() and write_plots() make the table and the
// figures of what was run. cgda-experiment is its command line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "cgda/action_model.h"
#include "cgda/host_report.h"

namespace cgda::experiment {

class Spread;

struct Plan {
  std::filesystem::path config;              // the table's runs
  std::vector<std::string> strategies;       // strategy plugins, one row each
  int repetitions = 3;                       // runs per strategy
  std::uint64_t first_seed = 1;              // repetition r has seed first_seed + r
  std::vector<std::string> overrides;        // KEY=VALUE for every run (as --set)
  // KEY=VALUE for one strategy's runs, after `overrides` (a grid's choice).
  std::map<std::string, std::vector<std::string>> strategy_overrides;
  std::string note;                          // a paragraph the table adds (how its options were chosen)
  std::filesystem::path intervention;        // a config disturbed mid-run; empty: none
  std::vector<std::string> features;         // the features to tabulate and plot; empty: all
  std::filesystem::path out;                 // the output folder
  int jobs = 1;                              // runs at once (1: one after another, in order)
  std::ostream* progress = nullptr;          // progress lines; nullptr: silent
  Spread* spread = nullptr;                  // the runs spread over processes (MPI); nullptr: all here
};

// ---------------------------------------------------------------- processes

// A run's result as it crosses from one process to another.
struct Shipped {
  enum class State : int { finished = 0, cut = 1, failed = 2 };
  std::uint32_t job = 0;  // its index in the plan's runs
  State state = State::finished;
  std::string text;       // the report's JSON (finished, cut) or the error's message (failed)
};

// The runs of a plan spread over `size()` processes that all run the same
// plan (MPI's ranks): this one runs the runs i with i % size() == rank(),
// `jobs` at a time, and gather() brings every process's results to rank 0,
// which writes every report, the table and the plots. The others write
// nothing.
class Spread {
 public:
  virtual ~Spread() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual std::string describe() const = 0;  // "MPI rank 1 of 3 on host"
  // Collective: every process calls it once per plan with its own results;
  // rank 0 gets everyone's (its own first), the others an empty list.
  virtual std::vector<Shipped> gather(std::vector<Shipped> mine) = 0;
};

// The processes of the MPI job this one was started in (mpirun, srun), or
// nullptr when it was started alone. MPI is initialized here and finalized
// when the result goes; throws cgda::Error when started by mpirun but built
// without MPI.
std::unique_ptr<Spread> spread_over_mpi(int* argc, char*** argv);
bool built_with_mpi();

// A report's JSON (cgda::to_json) read back: the same report, numbers to the
// last bit. Throws cgda::Error naming `what` when it is not one.
RunReport parse_report(const std::string& json, const std::string& what);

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
  bool elsewhere = false;                              // spread and not rank 0: rank 0 has the results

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

// The table and the plots written to plan.out: table.md and table.csv
// (atomically), then write_plots(); gives the table and every name written.
struct Written {
  Table table;
  std::vector<std::string> files;
};
Written write_outputs(const Plan& plan, const Outcome& outcome);

// ---------------------------------------------------------------- grids

// One axis of a grid of options, `--grid KEY=V1,V2,...`: the runs take
// KEY=V1, then KEY=V2, ... (each VALUE as --set takes it).
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
  static GridAxis parse(const std::string& text);  // throws cgda::Error naming --grid
};

// Every combination of the axes, the last axis fastest: each a list of
// KEY=VALUE overrides, one per axis.
std::vector<std::vector<std::string>> combinations(const std::vector<GridAxis>& axes);

// A range of seeds, "21-40" (or one seed, "7").
struct Seeds {
  std::uint64_t first = 1;
  int count = 1;
  static Seeds parse(const std::string& text, const std::string& flag);  // throws cgda::Error naming flag
  std::uint64_t last() const { return first + static_cast<std::uint64_t>(count) - 1; }
  bool overlaps(const Seeds& other) const { return first <= other.last() && other.first <= last(); }
};

// What a combination is chosen by, over a strategy's finished runs on the
// selection seeds: the lowest mean DTW discrepancy, the fewest mean
// evaluations, or the most goals reached on average. Ties go to the
// combination that comes first in the grid.
enum class Criterion { discrepancy, evaluations, goals_reached };
Criterion parse_criterion(const std::string& name);  // throws cgda::Error
std::string describe(Criterion criterion);           // "the lowest mean DTW discrepancy"
// The criterion's mean over the strategy's finished runs (NaN: none has it).
double criterion_value(const Outcome& outcome, const std::string& strategy, Criterion criterion);

// The runs of one combination of a grid, as tabulated side by side.
struct GridRow {
  std::vector<std::string> overrides;  // the combination, KEY=VALUE
  const Outcome* outcome = nullptr;
};
// grid.md / selection.md and its CSV: a row per combination and strategy
// (the mean ± sd of evaluations, discrepancy and goals reached), the
// chosen combination of each strategy marked when `chosen` has it.
Table grid_table(const Plan& plan, const std::vector<GridAxis>& axes, const std::vector<GridRow>& rows,
                 const std::map<std::string, std::size_t>& chosen, const std::string& title);

// A grid experiment. Without `select`: every combination on plan's seeds,
// each in out/grid/K/ (its table, plots and reports), and out/grid.md and
// grid.csv side by side. With `select` and `report`: every combination on
// the selection seeds (out/selection/K/, out/selection.md and .csv), one
// chosen per strategy by `criterion`, and that choice run on the report
// seeds alone: out/table.md, table.csv, the plots and runs/, as a plain
// experiment writes them, saying how the options were chosen.
struct GridPlan {
  Plan plan;  // its seeds are the grid's without `select`
  std::vector<GridAxis> axes;
  std::optional<Seeds> select, report;
  Criterion criterion = Criterion::discrepancy;
};

struct GridResult {
  bool complete = true;              // false: a stop cut it short (reports kept, no summary of the cut part)
  std::string stop_reason;
  std::string table;                 // what to print: the final table, or the grid's
  std::vector<std::string> written;  // files and folders written, relative to out
};

// Checks the whole grid first (every combination makes its hosts). Each
// Runner is handed to `current` before it runs and nullptr after, so that
// a signal can stop the one running.
GridResult run_grid(const GridPlan& grid, const std::function<void(Runner*)>& current);

}  // namespace cgda::experiment
