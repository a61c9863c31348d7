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
#include <fmt/ranges.h>

#include "cgda/checked_optimizer.h"
#include "cgda/error.h"
#include "cgda/options.h"
#include "host_stop.h"

namespace cgda {
namespace {

// The [action] keys that say how distances and the goal count are
// computed, declared once (cgda/options.h): their defaults, choices and
// meanings live here and nowhere else.
struct ActionChoices {
  std::string dtw = "independent";
  std::string point_metric = "l2";
  std::string duration_rounding = "ceil";
  void visit(Keys& k) {
    k("dtw", dtw, "DTW per feature, summed (the paper's), or one DTW over the scaled Euclidean distance",
      {.choices = {"independent", "multivariate"}});
    k("point_metric", point_metric,
      "the fitness of a candidate move towards one goal in IE, IET and OET: l2, the scaled Euclidean distance "
      "(the reference code's), or l1, the scaled sum of |differences|, the recognition of that one point under "
      "independent DTW (the paper's)",
      {.choices = {"l2", "l1"}});
    k("duration_rounding", duration_rounding,
      "with sources: each demonstration's duration rounded up to whole seconds before the mean that gives n "
      "(ceil, the reference code's) or not (none, the paper's plain mean)",
      {.choices = {"ceil", "none"}});
  }
};

// The [optimizer] key the host reads itself, beside the plugin's: how many
// threads evaluate a batch of candidates (cgda/evolution.h). Any optimizer
// gains from it as far as its ask() gives more than one candidate.
struct EvaluationChoices {
  int threads = 1;
  void visit(Keys& k) {
    k("threads", threads,
      "threads that evaluate the candidates of one generation at once, each on a clone of the mental simulator "
      "(DE's whole population, SST's first); the results are the same for every count",
      {.min = 1, .max = 256});
  }
};

// The states a feature's two paths (the simulator's state, the plugin) are
// compared in at assembly: the initial one and kProbeStates - 1 after it.
constexpr int kProbeStates = 8;
// Each probe move is chosen among this many Halton points (see there).
constexpr int kProbeScreen = 32;

// Probe move k (0-based) of that path, in the gene box: its middle first,
// then the Halton sequence (bases 2, 3, 5, 7, 11, 13, ... per gene), which
// spreads the moves over the box without a random number.
Eigen::VectorXd probe_genes(const Bounds& box, int k) {
  static constexpr int kBases[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37};
  Eigen::VectorXd u = (box.lower + box.upper) / 2;
  if (k == 0) return u;
  for (Eigen::Index g = 0; g < u.size(); ++g) {
    const int base = kBases[static_cast<std::size_t>(g) % std::size(kBases)];
    double f = 1, r = 0;
    for (int i = k; i > 0; i /= base) {
      f /= base;
      r += f * (i % base);
    }
    u[g] = box.lower[g] + r * (box.upper[g] - box.lower[g]);
  }
  return u;
}


namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  return fmt::format("{}", fmt::join(items, sep));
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
  const Config own = plugin_table(loader, KindOf<T>::value, table, host_table_keys(KindOf<T>::value));
  const std::string name = table.get_string("plugin");
  std::shared_ptr<T> object = at_key(table, "plugin", [&] { return loader.create<T>(name, own); });
  // Its version and library, for --check and the logs: the library create()
  // used (loaded already), not a scan of every plugin on the path.
  const FoundPlugin found = loader.find(KindOf<T>::value, name);
  loaded.push_back({KindOf<T>::value, name, found.version, found.library, table.prefix()});
  return object;
}

}  // namespace

const std::vector<std::string>& host_table_keys(PluginKind kind) {
  // A [[features]] table's `mind` (how the feature serves the mind) and
  // [optimizer]'s `threads` (EvaluationChoices).
  static const std::vector<std::string> feature{"mind"}, optimizer{"threads"}, none;
  return kind == PluginKind::feature ? feature : kind == PluginKind::optimizer ? optimizer : none;
}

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
  // --timings: each phase's time since the previous mark.
  auto last = Clock::now();
  const auto mark = [&host, &last](const char* what) {
    const auto now = Clock::now();
    host.timings_.emplace_back(what, std::chrono::duration<double>(now - last).count());
    last = now;
  };
  host.progress_ = options.progress;
  config.apply_sets(options.overrides);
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
  const auto choices = read_keys<ActionChoices>(action);
  // A model file's n was fixed when cgda-generalize made it (its
  // --duration-rounding): the key would change nothing, so it is refused.
  if (has_model && action.has("duration_rounding"))
    action.fail("duration_rounding", "applies to 'sources' only; the model file's goal count was fixed by "
                                     "cgda-generalize (--duration-rounding) when it was made");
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
    const DurationRounding rounding =
        choices.duration_rounding == "none" ? DurationRounding::none : DurationRounding::ceil;
    host.model_ = at_key(action, "sources",
                         [&] { return generalize_action(sources, t_min_s, &n, nullptr, &demos, rounding); });
    host.model_origin_ = fmt::format("generalized from {} demonstrations", demos);
  }
  // Two goals at least: X_1, where the world starts, and one to go to; with
  // one, no move is asked for and "every goal reached" would mean nothing.
  if (host.model_.n() < 2 || host.model_.m() < 1)
    action.fail(has_model ? "model" : "sources",
                fmt::format("expected an action model of at least 2 goals (where the action starts and where it "
                            "goes) and 1 feature, found {} goal{} x {} feature{}",
                            host.model_.n(), host.model_.n() == 1 ? "" : "s", host.model_.m(),
                            host.model_.m() == 1 ? "" : "s"));

  mark("action model");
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
      if (!(scales[i] > 0 && std::isfinite(scales[i])))
        action.fail(fmt::format("scales[{}]", i), fmt::format("expected a finite scale > 0, found {}", scales[i]));
      // A scale that makes every distance 0 or infinite leaves nothing to
      // search for: the feature's span over the goals, divided by it, must
      // stay within [1e-9, 1e9] (a feature the goals hold constant: its
      // scale within the same bounds).
      const auto j = static_cast<Eigen::Index>(i);
      const double span = host.model_.goals.col(j).maxCoeff() - host.model_.goals.col(j).minCoeff();
      const double scaled = (span > 0 ? span : 1.0) / scales[i];
      if (!(scaled >= 1e-9 && scaled <= 1e9))
        action.fail(fmt::format("scales[{}]", i),
                    fmt::format("a scale of {} makes '{}' (span {} over the goals) {} in every distance; expected "
                                "span / scale within [1e-9, 1e9]",
                                scales[i], names[i], span, scaled < 1e-9 ? "vanish" : "dominate"));
      host.scales_[j] = scales[i];
    }
  }
  // The tolerance a goal is reached within (host_report.h, GoalRecord): by
  // default 5 % of each feature's span over the goals X_1..X_n, or of its
  // scale when the goals hold it constant (a span of 0 would ask for
  // exactness). Shipped configs give it.
  host.tolerance_.resize(host.model_.m());
  for (int i = 0; i < host.model_.m(); ++i) {
    const double span = host.model_.goals.col(i).maxCoeff() - host.model_.goals.col(i).minCoeff();
    host.tolerance_[i] = 0.05 * (span > 0 ? span : host.scales_[i]);
  }
  if (action.has("tolerance")) {
    const auto tolerance = action.get_numbers("tolerance");
    if (static_cast<int>(tolerance.size()) != host.model_.m())
      action.fail("tolerance", fmt::format("expected {} tolerances (one per feature, in its units: {}), found {}",
                                           host.model_.m(), join(names), tolerance.size()));
    for (std::size_t i = 0; i < tolerance.size(); ++i) {
      if (!(tolerance[i] > 0 && std::isfinite(tolerance[i])))
        action.fail(fmt::format("tolerance[{}]", i), fmt::format("expected a finite tolerance > 0, found {}", tolerance[i]));
      host.tolerance_[static_cast<Eigen::Index>(i)] = tolerance[i];
    }
  }
  // Units of the features: labels for tables and plots (cgda-experiment
  // asks the host, units()); one string per feature, "" for none, and
  // nothing is computed with them.
  host.units_.assign(static_cast<std::size_t>(host.model_.m()), "");
  if (action.has("units")) {
    const auto units = action.get_strings("units");
    if (static_cast<int>(units.size()) != host.model_.m())
      action.fail("units", fmt::format("expected {} units (one per feature: {}), found {}", host.model_.m(),
                                       join(names), units.size()));
    host.units_ = units;
  }
  host.dtw_mode_ = choices.dtw == "multivariate" ? DtwMode::multivariate : DtwMode::independent;
  host.point_metric_ = choices.point_metric == "l1" ? PointMetric::l1 : PointMetric::l2;

  mark("features");
  // The mental model (in-process) and the real world (robot).
  const Config sim_table = config.section("simulator");
  host.simulator_ = make_plugin<Simulator>(loader, sim_table, host.loaded_);
  mark("simulator");
  const Config robot_table = config.section("robot");
  if (options.mind_only)
    config.mark_read("robot");
  else
    host.robot_ = make_plugin<Robot>(loader, robot_table, host.loaded_);
  mark("robot");

  host.genes_ = at_key(config, "genes", [&] { return GeneMap(config.section("genes"), host.simulator_->joint_names()); });
  if (host.genes_.size() < 1) config.fail("genes", "expected at least one joint driven by a gene, found none");
  // The paper's gene bounds exceed some of TEO's joints: narrow them to the
  // simulator's limits (a warning each), so no candidate is wasted on a
  // clamped, flat region beyond the joint's reach.
  for (auto& w : at_key(config, "genes", [&] { return host.genes_.clamp_to(host.simulator_->joint_limits()); }))
    host.warnings_.push_back(fmt::format("{}: {}", config.where("genes"), w));
  // The robot may order (or name a subset of) the same joints differently.
  const auto& sim_joints = host.simulator_->joint_names();
  for (const auto& joint : host.robot_ ? host.robot_->joint_names() : sim_joints) {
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
  // Without a robot (mind_only), what a simulated one would give.
  const SensorRequest robot_gives = host.robot_ ? host.robot_->provides() : SensorRequest{true, true, false};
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
    // tool, while this plugin may be configured for another point, and a
    // vision plugin may misread paint it has not seen. Both paths compute
    // the feature in kProbeStates states: the initial one, then after each
    // move of one path through the gene box (the middle, then Halton points
    // in bases 2, 3, 5, ..., each move the first that changes the feature in
    // the simulator's state), so that the world changes along it as in a
    // run (the brush paints, the tool presses); where they disagree the
    // plugin serves the mind ("auto") or the user is warned ("simulator").
    if (path.mind_by_simulator && mind_gives.covers(path.needs)) {
      const auto mismatch = at_key(table, "plugin", [&] {
        auto probe = adopt<Simulator>(host.simulator_, host.simulator_->clone());
        probe->reset();
        const Bounds b = host.genes_.bounds();
        std::vector<std::size_t> own_columns;  // this feature's columns among the simulator's names
        for (const auto& n : path.names)
          own_columns.push_back(static_cast<std::size_t>(std::find(sim_names.begin(), sim_names.end(), n) -
                                                         sim_names.begin()));
        std::vector<double> raw(sim_names.size()), tried(sim_names.size());
        probe->features(raw);
        std::shared_ptr<Simulator> scratch;
        int next = 0;  // the next Halton point of the probe path
        std::string found;
        for (int state = 0; state < kProbeStates && found.empty(); ++state) {
          if (state > 0) {
            // The next move is the first of kProbeScreen Halton points that
            // changes this feature in the simulator's own state (tried on a
            // scratch copy, cheap beside a plugin's rendering): the states
            // then hold what a run makes (paint on the wall, a press), where
            // a plugin misreading it is caught. None does: the first point.
            int chosen = next;
            for (int k = next; k < next + kProbeScreen; ++k) {
              if (!scratch || !scratch->copy_state_from(*probe))
                scratch = adopt<Simulator>(host.simulator_, probe->clone());
              scratch->move(host.genes_.to_joints(probe_genes(b, k)));
              scratch->features(tried);
              if (std::any_of(own_columns.begin(), own_columns.end(),
                              [&](std::size_t c) { return tried[c] != raw[c]; })) {
                chosen = k;
                break;
              }
            }
            probe->move(host.genes_.to_joints(probe_genes(b, chosen)));
            next = chosen + 1;
            probe->features(raw);
          }
          SensorData sensed;
          probe->sense(path.needs, sensed);
          std::vector<double> own(path.names.size());
          WorldEstimate ignored;
          feature->extract(sensed, own, ignored);
          for (std::size_t k = 0; k < own.size() && found.empty(); ++k) {
            const double by_state = raw[own_columns[k]];
            if (!(std::abs(by_state - own[k]) <= 1e-9 * std::max(1.0, std::abs(own[k]))))
              found = fmt::format("'{}' is {} from the simulator's state but {} by the plugin{}", path.names[k],
                                  by_state, own[k],
                                  state == 0 ? std::string(" in the initial state")
                                             : fmt::format(" after probe move {} of {}", state, kProbeStates - 1));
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
  mark("feature paths checked");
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

  mark("the mind checked");
  // Every optimizer plugin behind the one check of its ask/tell contract.
  // And behind the stop token, checked before every generation.
  host.threads_ = read_keys<EvaluationChoices>(config.section("optimizer")).threads;
  host.checked_ = std::make_shared<CheckedOptimizer>(
      make_plugin<Optimizer>(loader, config.section("optimizer"), host.loaded_),
      fmt::format("optimizer '{}'", config.section("optimizer").get_string("plugin")));
  host.stop_ = std::make_shared<StopState>();
  host.optimizer_ = std::make_shared<StoppableOptimizer>(
      host.checked_, [stop = host.stop_] {
        if (!stop->requested.load()) return;
        std::lock_guard lock(stop->mutex);
        throw Error("stopped by " + stop->reason);
      });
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
    if (run->has("divergence_warn")) {
      const auto limits = run->get_numbers("divergence_warn");
      if (static_cast<int>(limits.size()) != host.model_.m())
        run->fail("divergence_warn", fmt::format("expected {} limits (one per feature, in its units: {}), found {}",
                                                 host.model_.m(), join(names), limits.size()));
      host.divergence_warn_.resize(host.model_.m());
      for (std::size_t i = 0; i < limits.size(); ++i) {
        if (!(limits[i] > 0) || std::isnan(limits[i]))
          run->fail(fmt::format("divergence_warn[{}]", i), fmt::format("expected a limit > 0, found {}", limits[i]));
        host.divergence_warn_[static_cast<Eigen::Index>(i)] = limits[i];
      }
    }
  }

  config.check_all_used();
  mark("optimizer, strategy and run keys");
  return host;
}

MentalExecution Host::mind() const {
  auto simulator = adopt<Simulator>(simulator_, simulator_->clone());
  simulator->reset();
  return MentalExecution(simulator, model_.feature_names, mind_features_);
}

}  // namespace cgda
