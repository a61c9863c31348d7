#include "cgda/host.h"
#include "text.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <ostream>
#include <utility>

#include <fmt/format.h>

#include "cgda/checked_optimizer.h"
#include "cgda/error.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

// Runs `f`; a cgda::Error from it is prefixed with where a config key is
// (unless the message already points into the config).
template <class F>
auto at_key(const Config& config, std::string_view key, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.find(config.source() + ":") != std::string::npos || what.find("--set ") != std::string::npos) throw;
    throw Error(fmt::format("{}: {}", config.where(key), what));
  }
}

// The plugin a table names: its `plugin` key (read by the host; the rest of
// the table belongs to the plugin). The table is checked against what the
// plugin declares first, and the plugin gets it merged with its own
// sub-table ([strategy] + [strategy.oet]): see plugin_table().
template <class T>
std::shared_ptr<T> make_plugin(const PluginLoader& loader, const Config& table, std::vector<LoadedPlugin>& loaded) {
  // The host's own keys of a [[features]] table: how the feature serves the mind.
  static const std::vector<std::string> host_keys =
      KindOf<T>::value == PluginKind::feature ? std::vector<std::string>{"mind"} : std::vector<std::string>{};
  const Config own = plugin_table(loader, KindOf<T>::value, table, host_keys);
  const std::string name = table.get_string("plugin");
  std::shared_ptr<T> object = at_key(table, "plugin", [&] { return loader.create<T>(name, own); });
  loaded.push_back({KindOf<T>::value, name, "", {}, table.prefix()});
  return object;
}

}  // namespace

std::vector<fs::path> plugin_search_paths(const Config& config) {
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path config_dir = fs::absolute(fs::path(config.source()), ec).parent_path();
  if (auto plugins = config.optional_section("plugins"))
    if (plugins->has("paths"))
      for (const auto& p : plugins->get_strings("paths")) {
        const fs::path path(p);
        out.push_back(path.is_relative() ? (config_dir / path).lexically_normal() : path);
      }
  return out;
}

Host Host::from_config(const fs::path& file, const HostOptions& options) {
  return from_config(Config::load(file), options);
}

Host Host::from_config(Config config, const HostOptions& options) {
  Host host;
  host.progress_ = options.progress;
  for (const auto& assignment : options.overrides) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error(fmt::format("--set {}: expected KEY=VALUE (e.g. --set optimizer.population=20), found no '='",
                              internal::excerpt(assignment)));
    config.set(assignment.substr(0, eq), assignment.substr(eq + 1));
  }
  if (options.seed) config.set("run.seed", std::to_string(*options.seed));
  host.config_ = config;

  host.plugin_paths_ = plugin_search_paths(config);
  const PluginLoader loader(host.plugin_paths_);

  // The action model: a file written by cgda-generalize, or demonstrations
  // generalized here (docs/algorithms.md §2).
  const Config action = config.section("action");
  std::error_code ec;
  const fs::path config_dir = fs::absolute(fs::path(config.source()), ec).parent_path();
  host.action_ = action.get_string("name", fs::path(config.source()).stem().string());
  const bool has_model = action.has("model");
  const bool has_sources = action.has("sources");
  if (has_model == has_sources)
    action.fail(has_model ? "sources" : "",
                has_model ? "expected either 'model' or 'sources', found both"
                          : "expected 'model' (an action model file) or 'sources' + 't_min_s' (demonstrations)");
  if (has_model) {
    const fs::path model_file = action.get_path("model");
    host.model_ = at_key(action, "model", [&] { return read_action_model(model_file); });
    host.model_origin_ = model_file.string();
  } else {
    if (!action.has("t_min_s"))
      action.fail("t_min_s", "missing required key (T_min [s], the time between intermediate goals, used with 'sources')");
    const double t_min_s = action.get_number("t_min_s", 1.0, 1e-6, 1e6);
    const fs::path data_dir = action.has("data_dir") ? action.get_path("data_dir") : config_dir;
    if (std::error_code dir_ec; !fs::is_directory(data_dir, dir_ec))
      action.fail("data_dir", fmt::format("'{}': no such folder; it should hold the demonstrations of 'sources' (e.g. "
                                          "the icra2018 dataset, docs/algorithms.md §1)",
                                          data_dir.string()));
    std::vector<DemonstrationSource> sources;
    const auto specs = action.get_strings("sources");
    if (specs.empty()) action.fail("sources", "expected at least one 'GLOB:FIELDS', found an empty list");
    for (const auto& spec : specs) {
      DemonstrationSource s = at_key(action, "sources", [&] { return DemonstrationSource::parse(spec); });
      if (fs::path(s.glob).is_relative()) s.glob = (data_dir / s.glob).string();
      sources.push_back(std::move(s));
    }
    int n = 0, demos = 0;
    host.model_ = at_key(action, "sources", [&] { return generalize_action(sources, t_min_s, &n, nullptr, &demos); });
    host.model_origin_ = fmt::format("generalized from {} demonstrations", demos);
  }
  if (host.model_.n() < 1 || host.model_.m() < 1)
    action.fail(has_model ? "model" : "sources",
                fmt::format("expected an action model with goals and features, found {} x {}", host.model_.n(),
                            host.model_.m()));

  // Features, in the model's column order: each plugin's names() concatenated.
  std::vector<std::string> names;
  const auto feature_tables = config.get_tables("features");
  if (feature_tables.empty()) config.fail("features", "expected at least one [[features]] table, found none");
  for (const auto& table : feature_tables) {
    auto feature = make_plugin<Feature>(loader, table, host.loaded_);
    const auto own = feature->names();
    if (own.empty()) table.fail("plugin", fmt::format("feature plugin '{}' gives no feature names", table.get_string("plugin")));
    names.insert(names.end(), own.begin(), own.end());
    host.feature_width_.push_back(static_cast<int>(own.size()));
    host.features_.push_back(std::move(feature));
  }
  if (static_cast<int>(names.size()) != host.model_.m())
    config.fail("features",
                fmt::format("the feature plugins give {} column{} ({}) but the action model ({}) has m = {}",
                            names.size(), names.size() == 1 ? "" : "s", join(names), host.model_origin_,
                            host.model_.m()));
  if (!host.model_.feature_names.empty() && host.model_.feature_names != names)
    config.fail("features", fmt::format("the feature plugins give ({}) but the action model ({}) names its "
                                        "columns ({})",
                                        join(names), host.model_origin_, join(host.model_.feature_names)));
  host.model_.feature_names = names;

  host.scales_ = Eigen::VectorXd::Ones(host.model_.m());
  if (action.has("scales")) {
    const auto scales = action.get_numbers("scales");
    if (static_cast<int>(scales.size()) != host.model_.m())
      action.fail("scales", fmt::format("expected {} scales (one per feature: {}), found {}", host.model_.m(),
                                        join(names), scales.size()));
    for (std::size_t i = 0; i < scales.size(); ++i) {
      if (!(scales[i] > 0))
        action.fail(fmt::format("scales[{}]", i), fmt::format("expected a scale > 0, found {}", scales[i]));
      host.scales_[static_cast<Eigen::Index>(i)] = scales[i];
    }
  }
  // Units of the features: labels for cgda-experiment's tables and plots,
  // which read them from the config; the host only checks them (one string
  // per feature, "" for none) and computes nothing with them.
  if (action.has("units")) {
    const auto units = action.get_strings("units");
    if (static_cast<int>(units.size()) != host.model_.m())
      action.fail("units", fmt::format("expected {} units (one per feature: {}), found {}", host.model_.m(),
                                       join(names), units.size()));
  }
  host.dtw_mode_ = action.get_choice("dtw", "independent", {"independent", "multivariate"}) == "multivariate"
                       ? DtwMode::multivariate
                       : DtwMode::independent;

  // The mental model (in-process) and the real world (robot).
  const Config sim_table = config.section("simulator");
  host.simulator_ = make_plugin<Simulator>(loader, sim_table, host.loaded_);
  const Config robot_table = config.section("robot");
  host.robot_ = make_plugin<Robot>(loader, robot_table, host.loaded_);

  host.genes_ = at_key(config, "genes", [&] { return GeneMap(config.section("genes"), host.simulator_->joint_names()); });
  if (host.genes_.size() < 1) config.fail("genes", "expected at least one joint driven by a gene, found none");
  // The paper's gene bounds exceed some of TEO's joints: narrow them to the
  // simulator's limits (a warning each), so no candidate is wasted on a
  // clamped, flat region beyond the joint's reach.
  for (auto& w : at_key(config, "genes", [&] { return host.genes_.clamp_to(host.simulator_->joint_limits()); }))
    host.warnings_.push_back(fmt::format("{}: {}", config.where("genes"), w));
  // The robot may order (or name a subset of) the same joints differently.
  const auto& sim_joints = host.simulator_->joint_names();
  for (const auto& joint : host.robot_->joint_names()) {
    auto it = std::find(sim_joints.begin(), sim_joints.end(), joint);
    if (it == sim_joints.end())
      robot_table.fail("plugin", fmt::format("the robot has joint '{}', which the simulator does not know; simulator "
                                             "joints: {}",
                                             joint, join(sim_joints)));
    host.robot_index_.push_back(static_cast<int>(it - sim_joints.begin()));
  }

  // How each feature plugin serves the mind: the simulator's state by name
  // (the fast path) or the plugin's own extract() on what the simulator
  // senses. And the ports: what each feature reads must be there, in the
  // robot's perception and, on the feature path, in the mental simulator.
  const auto sim_names = host.simulator_->feature_names();
  const SensorRequest robot_gives = host.robot_->provides();
  const SensorRequest mind_gives = host.simulator_->provides();
  int first = 0;
  for (std::size_t i = 0; i < feature_tables.size(); ++i) {
    const Config& table = feature_tables[i];
    const auto& feature = host.features_[i];
    FeaturePath path;
    path.table = table.prefix();
    path.plugin = table.get_string("plugin");
    path.names = feature->names();
    path.needs = feature->needs();
    const std::string mind = table.get_choice("mind", "auto", {"auto", "simulator", "plugin"});
    const bool offered = std::all_of(path.names.begin(), path.names.end(), [&](const std::string& n) {
      return std::find(sim_names.begin(), sim_names.end(), n) != sim_names.end();
    });
    if (mind == "simulator" && !offered)
      table.fail("mind", fmt::format("simulator '{}' does not report ({}) from its state (it reports: {}); "
                                     "use mind = \"plugin\" or \"auto\"",
                                     sim_table.get_string("plugin"), join(path.names),
                                     sim_names.empty() ? "none" : join(sim_names)));
    path.mind_by_simulator = mind == "simulator" || (mind == "auto" && offered);
    // A name is a promise, not a proof: a simulator's ee_x is its world's
    // tool, while this plugin may be configured for another point. Both
    // paths compute the feature in two probe states (the initial one, and
    // after a move to the middle of the gene bounds); where they disagree
    // the plugin serves the mind ("auto") or the user is warned ("simulator").
    if (path.mind_by_simulator && mind_gives.covers(path.needs)) {
      const auto mismatch = at_key(table, "plugin", [&] {
        auto probe = adopt<Simulator>(host.simulator_, host.simulator_->clone());
        probe->reset();
        const Bounds b = host.genes_.bounds();
        const Eigen::VectorXd middle = (b.lower + b.upper) / 2;
        std::string found;
        for (int state = 0; state < 2 && found.empty(); ++state) {
          if (state == 1) probe->move(host.genes_.to_joints(middle));
          std::vector<double> raw(sim_names.size());
          probe->features(raw);
          SensorData sensed;
          probe->sense(path.needs, sensed);
          std::vector<double> own(path.names.size());
          WorldEstimate ignored;
          feature->extract(sensed, own, ignored);
          for (std::size_t k = 0; k < own.size() && found.empty(); ++k) {
            const double by_state =
                raw[static_cast<std::size_t>(std::find(sim_names.begin(), sim_names.end(), path.names[k]) -
                                             sim_names.begin())];
            if (!(std::abs(by_state - own[k]) <= 1e-9 * std::max(1.0, std::abs(own[k]))))
              found = fmt::format("'{}' is {} from the simulator's state but {} by the plugin{}", path.names[k],
                                  by_state, own[k], state == 0 ? " in the initial state" : " after a probe move");
          }
        }
        return found;
      });
      if (!mismatch.empty()) {
        host.warnings_.push_back(fmt::format(
            "{}: {}; {}", table.where("plugin"), mismatch,
            mind == "auto" ? "the plugin serves the mind (set mind = \"plugin\" to say so)"
                           : "mind = \"simulator\" keeps the simulator's values"));
        if (mind == "auto") path.mind_by_simulator = false;
      }
    }
    const auto lacking = [](const SensorRequest& gives, const SensorRequest& needs) {
      std::vector<std::string> out;
      if (needs.wrench && !gives.wrench) out.push_back("a wrench");
      if (needs.image && !gives.image) out.push_back("a camera image");
      if (needs.world && !gives.world) out.push_back("world estimates");
      return join(out, " and ");
    };
    SensorRequest perceived = path.needs;
    perceived.world = false;  // perception infers them; only the mind can be asked for them
    if (!robot_gives.covers(perceived))
      table.fail("plugin", fmt::format("feature plugin '{}' reads {}, which robot '{}' does not give",
                                       path.plugin, lacking(robot_gives, perceived),
                                       robot_table.get_string("plugin")));
    if (!path.mind_by_simulator) {
      if (!mind_gives.covers(path.needs))
        table.fail("plugin", fmt::format("feature plugin '{}' serves the mind from {}, which simulator '{}' "
                                         "does not sense in its world{}",
                                         path.plugin, lacking(mind_gives, path.needs), sim_table.get_string("plugin"),
                                         offered ? "" : " (nor does it report the feature from its state)"));
      host.mind_features_.push_back({feature, first, static_cast<int>(path.names.size())});
    }
    first += static_cast<int>(path.names.size());
    host.feature_paths_.push_back(std::move(path));
  }
  // A mental execution must compute every model feature: once here, on a
  // clone in the initial state, so that a feature that fails in the mind
  // fails before the run.
  at_key(sim_table, "plugin", [&] {
    auto probe = adopt<Simulator>(host.simulator_, host.simulator_->clone());
    probe->reset();
    MentalExecution check(probe, host.model_.feature_names, host.mind_features_);
    if (!host.mind_features_.empty()) check.features();
    return 0;
  });

  // Every optimizer plugin behind the one check of its ask/tell contract.
  host.optimizer_ = std::make_shared<CheckedOptimizer>(
      make_plugin<Optimizer>(loader, config.section("optimizer"), host.loaded_),
      fmt::format("optimizer '{}'", config.section("optimizer").get_string("plugin")));
  const Config strategy_table = config.section("strategy");
  host.strategy_name_ = strategy_table.get_string("plugin");
  host.strategy_ = make_plugin<Strategy>(loader, strategy_table, host.loaded_);

  // The progress line shows every feature unless [run] progress names some.
  for (int j = 0; j < host.model_.m(); ++j) host.progress_features_.push_back(j);
  if (auto run = config.optional_section("run")) {
    host.seed_ = static_cast<std::uint64_t>(run->get_int("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
    if (run->has("progress")) {
      host.progress_features_.clear();
      const auto shown = run->get_strings("progress");
      for (std::size_t i = 0; i < shown.size(); ++i) {
        const auto it = std::find(names.begin(), names.end(), shown[i]);
        if (it == names.end())
          run->fail(fmt::format("progress[{}]", i),
                    fmt::format("expected a feature of the action ({}), found '{}'", join(names), shown[i]));
        host.progress_features_.push_back(static_cast<int>(it - names.begin()));
      }
    }
  }

  config.check_all_used();

  // Versions and libraries of what was loaded, for --check and the logs.
  const auto found = loader.list();
  for (auto& l : host.loaded_)
    for (const auto& f : found)
      if (f.name == l.name && f.info.kind == l.kind) {
        l.version = f.version;
        l.library = f.library;
        break;
      }
  return host;
}

Perception Host::perceive() {
  Perception p;
  p.sensors = robot_->perceive();
  p.features.resize(model_.m());
  // Feature plugins write in turn into their slice of the model's columns;
  // their world estimates are gathered into sensors.world afterwards.
  WorldEstimate world;
  Eigen::Index offset = 0;
  for (std::size_t i = 0; i < features_.size(); ++i) {
    std::span<double> out(p.features.data() + offset, static_cast<std::size_t>(feature_width_[i]));
    std::fill(out.begin(), out.end(), std::numeric_limits<double>::quiet_NaN());
    features_[i]->extract(p.sensors, out, world);
    offset += feature_width_[i];
  }
  for (Eigen::Index j = 0; j < p.features.size(); ++j)
    if (!std::isfinite(p.features[j]))
      throw Error(fmt::format("sensor perception: feature '{}' is not finite ({})",
                              model_.feature_names[static_cast<std::size_t>(j)], p.features[j]));
  for (auto& [key, value] : world) p.sensors.world[key] = std::move(value);
  return p;
}

std::string Host::progress_line(const StepRecord& step, long total_evaluations, bool retry) const {
  std::string line = fmt::format("[{}] goal {}/{}{}  evals {}  fitness {:.3g}  RIT {:.1f} ms", strategy_name_,
                                 step.move.goal + 1, model_.n(), retry ? " (retry)" : "", total_evaluations,
                                 step.move.fitness, step.rit_s * 1e3);
  // The features the config asked for ([run] progress; all by default), by
  // name, against the goal this move aimed at.
  for (const int j : progress_features_)
    line += fmt::format("  {} {:.4g} (goal {:.4g})", model_.feature_names[static_cast<std::size_t>(j)],
                        step.features[j], model_.goals(step.move.goal, j));
  return line;
}

RunReport Host::run() {
  RunReport report;
  report.action = action_;
  report.strategy = strategy_name_;
  report.config = config_.source();
  report.seed = seed_;
  report.feature_names = model_.feature_names;
  report.n_goals = model_.n();

  const auto start = Clock::now();
  auto last_motor_end = start;  // RIT of the first step counts from the run start
  long total_evaluations = 0;
  std::mutex clone_mutex;

  Context context;
  context.model = &model_;
  context.scales = scales_;
  context.dtw_mode = dtw_mode_;
  context.genes = &genes_;
  context.optimizer = optimizer_.get();
  context.seed = seed_;
  context.mental = [this, &clone_mutex] {
    std::shared_ptr<Simulator> copy;
    {
      std::lock_guard lock(clone_mutex);
      copy = adopt<Simulator>(simulator_, simulator_->clone());
    }
    copy->reset();
    return std::make_unique<MentalExecution>(std::move(copy), model_.feature_names, mind_features_);
  };
  context.perceive = [this] { return perceive(); };
  std::vector<double> robot_target(robot_index_.size());
  context.execute = [&](const Move& move) {
    const auto now = Clock::now();
    const std::size_t joints = genes_.joint_names().size();
    if (move.joints_rad.size() != joints)
      throw Error(fmt::format("motor execution for goal {}: expected {} joint targets, found {}", move.goal,
                              joints, move.joints_rad.size()));
    for (std::size_t i = 0; i < joints; ++i)
      if (!std::isfinite(move.joints_rad[i]))
        throw Error(fmt::format("motor execution for goal {}: joint '{}' target is not finite", move.goal,
                                genes_.joint_names()[i]));
    if (move.goal < 0 || move.goal >= model_.n())
      throw Error(fmt::format("motor execution: goal {} outside the action model's 0..{}", move.goal, model_.n() - 1));
    for (std::size_t k = 0; k < robot_index_.size(); ++k)
      robot_target[k] = move.joints_rad[static_cast<std::size_t>(robot_index_[k])];
    robot_->execute(robot_target);
    // RIT (docs/algorithms.md §7): from the end of one motor execution to the start of the
    // next; the motion itself is excluded, perception and planning are not.
    const double rit_s = std::chrono::duration<double>(now - last_motor_end).count();
    last_motor_end = Clock::now();
    Perception perception = perceive();
    StepRecord step;
    step.move = move;
    step.features = perception.features;
    step.rit_s = rit_s;
    total_evaluations += move.evaluations;
    report.rit_s.push_back(step.rit_s);
    report.steps.push_back(step);
    const bool retry = report.steps.size() >= 2 && report.steps[report.steps.size() - 2].move.goal == move.goal;
    if (progress_) *progress_ << progress_line(step, total_evaluations, retry) << std::endl;
    for (const auto& observer : observers_) observer(step);
    return perception;
  };

  const RunResult result = strategy_->run(context);
  report.evaluations = result.evaluations;
  report.fitness = result.fitness;
  report.goals_reached = result.goals_reached;
  report.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();

  if (!report.steps.empty()) {
    Eigen::MatrixXd achieved(static_cast<Eigen::Index>(report.steps.size()), model_.m());
    for (std::size_t i = 0; i < report.steps.size(); ++i)
      achieved.row(static_cast<Eigen::Index>(i)) = report.steps[i].features.transpose();
    const double d = discrepancy(achieved, model_.goals, scales_, dtw_mode_);
    if (std::isfinite(d)) report.discrepancy = d;
    const Eigen::VectorXd& last = report.steps.back().features;
    for (int j = 0; j < model_.m(); ++j)
      report.final_features.push_back(
          {model_.feature_names[static_cast<std::size_t>(j)], last[j], model_.goals(model_.n() - 1, j)});
  }

  if (progress_) {
    // RIT as cgda-experiment's table gives it: the mean and the median of
    // the planning gaps.
    double mean_rit = 0, median_rit = 0;
    for (double r : report.rit_s) mean_rit += r;
    if (!report.rit_s.empty()) {
      mean_rit /= static_cast<double>(report.rit_s.size());
      std::vector<double> sorted = report.rit_s;
      std::sort(sorted.begin(), sorted.end());
      const std::size_t h = sorted.size() / 2;
      median_rit = sorted.size() % 2 ? sorted[h] : (sorted[h - 1] + sorted[h]) / 2;
    }
    std::string line = fmt::format("[{}] done: {} motor executions, {} intermediate goals ({} reached), {} evaluations",
                                   strategy_name_, report.steps.size(), report.n_goals, report.goals_reached,
                                   report.evaluations);
    // A strategy whose fitness is the run's discrepancy (OET) prints one number, not two names for it.
    if (!report.discrepancy || *report.discrepancy != report.fitness) line += fmt::format(", fitness {:.3g}", report.fitness);
    if (report.discrepancy) line += fmt::format(", discrepancy {:.4g}", *report.discrepancy);
    if (!report.final_features.empty())
      for (const int j : progress_features_) {
        const FinalFeature& f = report.final_features[static_cast<std::size_t>(j)];
        line += fmt::format(", {} {:.4g} (goal {:.4g})", f.name, f.value, f.goal);
      }
    line += fmt::format(", RIT mean {:.1f} ms, median {:.1f} ms, {:.2f} s", mean_rit * 1e3, median_rit * 1e3,
                        report.wall_time_s);
    *progress_ << line << std::endl;
  }
  return report;
}

}  // namespace cgda
