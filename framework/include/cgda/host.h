// Host: builds a CGDA run from a config and runs it. from_config() loads and
// constructs every plugin, reads or generalizes the action model, checks
// that the feature plugins give the model's columns and that every config
// key was read; run() builds the strategy's Context (mental execution on
// clones of the simulator, motor execution and sensor perception on the
// robot), measures Real Iteration Time, prints one progress line per motor
// execution and returns the run report.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cgda/action_model.h"
#include "cgda/config.h"
#include "cgda/feature.h"
#include "cgda/genes.h"
#include "cgda/host_report.h"
#include "cgda/optimizer.h"
#include "cgda/plugin.h"
#include "cgda/recognition.h"
#include "cgda/robot.h"
#include "cgda/simulator.h"
#include "cgda/strategy.h"

namespace cgda {

class CheckedOptimizer;

struct HostOptions {
  std::vector<std::string> overrides;  // "a.b=VALUE", as given to --set
  std::optional<std::uint64_t> seed;   // --seed: replaces run.seed
  std::ostream* progress = nullptr;    // progress lines and summary; nullptr: silent
  // Everything but the robot: its table is taken as read and no robot is
  // made (no DDS participant, no command writer), so a tool that reads only
  // the mind (cgda-view, cgda-probe) never joins a robot's link. run()
  // throws.
  bool mind_only = false;
};

// One plugin the host constructed, for --check and logs.
struct LoadedPlugin {
  PluginKind kind;
  std::string name;
  std::string version;
  std::filesystem::path library;
  std::string table;  // its config table, e.g. "features[1]"
};

// How one feature plugin's columns are computed in the mind: from the
// simulator's state by name (the fast path) or by the plugin itself on what
// the mental simulator senses (`mind` in its [[features]] table: "auto",
// the default, takes the fast path when the simulator reports every name).
struct FeaturePath {
  std::string table;               // "features[1]"
  std::string plugin;              // the feature plugin
  std::vector<std::string> names;  // its columns
  SensorRequest needs;             // what its extract() reads besides the joints
  bool mind_by_simulator = true;
};

// The keys of a plugin's table that the host reads itself, besides
// `plugin`: the rest of the table is the plugin's.
const std::vector<std::string>& host_table_keys(PluginKind kind);

// [plugins] paths of a config (relative ones against the config's folder):
// searched before CGDA_PLUGIN_PATH and the built-in folders.
std::vector<std::filesystem::path> plugin_search_paths(const Config& config);

class Host {
 public:
  // Every error here is a problem of the config (or of what it names) and is
  // a cgda::Error whose message names the file, line and key.
  static Host from_config(const std::filesystem::path& file, const HostOptions& options = {});
  static Host from_config(Config config, const HostOptions& options = {});

  // Runs the strategy once. Errors of the run (a robot that fails, a
  // strategy that throws, a stop) propagate as exceptions, after the robot
  // was told to hold() and report() was completed as far as the run got
  // (complete = false, the error's message in it).
  RunReport run();
  // The last run's report: after run() returned, what it returned; after
  // it threw, the incomplete report (cgda-host writes it all the same).
  const RunReport& report() const { return report_; }

  // Asks a run in progress (or the next one) to stop: thread-safe, callable
  // from a signal-handling thread at any time. Tells the robot to hold()
  // at once; run() then throws a cgda::Error "stopped by REASON" at the
  // next check: before every motor execution and before every optimizer
  // ask() (one generation of candidates), so a long evolution stops within
  // one generation. `reason` words it, e.g. "SIGINT".
  void request_stop(const std::string& reason) noexcept;
  bool stop_requested() const;

  // Called after every motor execution, in order (e.g. a DDS progress publisher).
  std::vector<std::function<void(const StepRecord&)>>& observers() { return observers_; }
  // Called with the move number (1-based) and the chosen move before each
  // motor execution starts (cgda/target: a viewer's ghost arm). The move's
  // joints are in genes().joint_names() order.
  std::vector<std::function<void(std::uint32_t, const Move&)>>& move_observers() { return move_observers_; }

  const ActionModel& model() const { return model_; }
  // [action] scales (1 where none is given) and units ("" where none is
  // given), one per feature in the model's order: what tools show beside
  // the model, read once here.
  const Eigen::VectorXd& scales() const { return scales_; }
  const std::vector<std::string>& units() const { return units_; }
  // [action] tolerance, per feature in the model's order (a goal is reached within it).
  const Eigen::VectorXd& tolerance() const { return tolerance_; }
  // The config the host was made from, --set applied (what a tool needs of
  // a plugin's own tables, read from there rather than from the file again).
  const Config& config() const { return config_; }
  const std::string& action_name() const { return action_; }
  const std::string& strategy_name() const { return strategy_name_; }
  std::uint64_t seed() const { return seed_; }
  int threads() const { return threads_; }  // [optimizer] threads
  const std::vector<LoadedPlugin>& loaded() const { return loaded_; }
  // One per [[features]] table, in order: which path serves the mind.
  const std::vector<FeaturePath>& feature_paths() const { return feature_paths_; }
  const std::vector<std::filesystem::path>& plugin_paths() const { return plugin_paths_; }
  // What the config asked for but was adjusted (e.g. gene bounds narrowed
  // to the joint limits), one message each, naming the config position.
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Where from_config()'s time went, phase by phase in order (cgda-host
  // --timings): {what, seconds}.
  const std::vector<std::pair<std::string, double>>& timings() const { return timings_; }
  // What the action model was made from ("models/paint.txt" or "generalized
  // from N demonstrations").
  const std::string& model_origin() const { return model_origin_; }
  // The mind as the run computes it, for tools that probe it (cgda-probe):
  // a mental execution on a clone of the simulator in its initial state,
  // giving the action's features by the same paths as every candidate's.
  MentalExecution mind() const;
  const GeneMap& genes() const { return genes_; }

 private:
  Host() = default;
  Perception perceive();
  void check_stop() const;  // throws "stopped by REASON" once request_stop() was called
  void finish_report();  // report_'s summary figures (discrepancy, final features) from its steps
  // `retry`: the move aims at the goal the previous one aimed at.
  std::string progress_line(const StepRecord& step, long total_evaluations, bool retry) const;

  Config config_;
  std::string action_;
  std::string model_origin_;
  ActionModel model_;
  Eigen::VectorXd scales_;
  std::vector<std::string> units_;
  // [action] tolerance: goal j is reached within it (GoalRecord), per feature, in its units.
  Eigen::VectorXd tolerance_;
  // [run] divergence_warn: |perceived - predicted| beyond it warns once a
  // run per feature; empty: never.
  Eigen::VectorXd divergence_warn_;
  DtwMode dtw_mode_ = DtwMode::independent;
  PointMetric point_metric_ = PointMetric::l2;
  std::vector<std::shared_ptr<Feature>> features_;
  std::vector<int> feature_width_;  // names().size() of each feature plugin
  std::vector<MentalFeature> mind_features_;  // the feature plugins that serve the mind themselves
  std::vector<FeaturePath> feature_paths_;
  std::shared_ptr<Simulator> simulator_;
  std::shared_ptr<Robot> robot_;
  std::shared_ptr<Optimizer> optimizer_;
  std::shared_ptr<Strategy> strategy_;
  std::string strategy_name_;
  GeneMap genes_;
  std::vector<int> robot_index_;  // robot joint k = gene-map joint robot_index_[k]
  std::uint64_t seed_ = 1;
  int threads_ = 1;  // [optimizer] threads: Context::threads
  std::ostream* progress_ = nullptr;
  std::vector<int> progress_features_;  // model columns the progress line shows ([run] progress)
  std::vector<LoadedPlugin> loaded_;
  std::vector<std::filesystem::path> plugin_paths_;
  std::vector<std::string> warnings_;
  std::vector<std::pair<std::string, double>> timings_;
  std::vector<std::function<void(const StepRecord&)>> observers_;
  std::vector<std::function<void(std::uint32_t, const Move&)>> move_observers_;
  RunReport report_;
  struct StopState;  // shared with the thread that asks to stop (atomic flag, reason)
  std::shared_ptr<StopState> stop_;
  std::shared_ptr<CheckedOptimizer> checked_;  // the optimizer's contract check; counts evaluations
};

}  // namespace cgda
