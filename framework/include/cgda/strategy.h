// Strategy plugin: FTE, IE, IET, OET (docs/algorithms.md §4). A strategy orchestrates the
// others through a Context the host builds: the action model, mental
// execution (in-process simulator), the optimizer, and motor execution /
// sensor perception on the robot.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cgda/action_model.h"
#include "cgda/evolution.h"
#include "cgda/feature.h"
#include "cgda/genes.h"
#include "cgda/optimizer.h"
#include "cgda/options.h"
#include "cgda/plugin.h"
#include "cgda/recognition.h"
#include "cgda/sensors.h"
#include "cgda/simulator.h"

namespace cgda {

// A feature plugin that serves mental execution itself: its extract() runs on
// what the mental simulator senses in its state (Simulator::sense() with the
// plugin's needs()), for the action model's columns [first, first + count).
struct MentalFeature {
  std::shared_ptr<const Feature> feature;
  int first = 0;
  int count = 0;
};

// A mental simulator plus how each of the action model's features is
// computed from it: a column no MentalFeature covers is read from the
// simulator's state by name (the fast path, Simulator::features()), the
// others by their feature plugin from the sensed state (the same code as in
// sensor perception). Cheap to use in a hot loop: the fast path allocates
// nothing per call, the feature path reuses its sensed data.
class MentalExecution {
 public:
  // Throws cgda::Error when a column is left to the fast path and the
  // simulator does not report it, or a plugin column is out of range.
  MentalExecution(std::shared_ptr<Simulator> simulator, const std::vector<std::string>& model_features,
                  std::vector<MentalFeature> plugin_features = {});
  Simulator& simulator() { return *simulator_; }
  const Simulator& simulator() const { return *simulator_; }
  // Moves to the joints of `genes_deg` (through `map`) and returns the features.
  const Eigen::VectorXd& move(const GeneMap& map, std::span<const double> genes_deg);
  const Eigen::VectorXd& move(const GeneMap& map, const Eigen::VectorXd& genes_deg) {
    return move(map, std::span<const double>(genes_deg.data(), static_cast<std::size_t>(genes_deg.size())));
  }
  const Eigen::VectorXd& features();  // current state, action model order
  // The mental execution the next candidate runs on: `slot` put back to
  // `origin`'s state (Simulator::copy_state_from when the simulator can, a
  // clone otherwise), or made as a copy of `origin` with a cloned simulator
  // when empty. `origin` outlives `slot` (it keeps the simulator's library).
  static MentalExecution& restart(std::unique_ptr<MentalExecution>& slot, MentalExecution& origin);

 private:
  std::shared_ptr<Simulator> simulator_;
  std::vector<std::string> names_;  // model columns, for messages
  std::vector<int> index_;          // model feature i = simulator feature index_[i], -1: a plugin's column
  bool any_fast_ = false;
  std::vector<double> raw_;
  std::vector<MentalFeature> plugins_;
  SensorRequest request_;           // what the plugins need sensed
  SensorData sensed_;
  WorldEstimate scratch_world_;     // the plugins' estimates (unused in the mind)
  std::vector<double> joints_;
  Eigen::VectorXd features_;
};

// A candidate whose mental execution took a link of the robot into the
// world (Simulator::collision()) is infeasible: its fitness is
// kInfeasibleFitness times one plus the depth in metres, worse than any
// feasible candidate's, so that it is never chosen while one is found and an
// optimizer is led out of the solid. A strategy passes each candidate's
// fitness through feasible_fitness(); the host sends no infeasible move
// whatever a strategy chose (Host::run).
inline constexpr double kInfeasibleFitness = 1e12;
double feasible_fitness(const MentalExecution& mental, double fitness);

// What sensor perception returns: the raw data and the features in the
// action model's order.
struct Perception {
  SensorData sensors;
  Eigen::VectorXd features;
};

// One motor execution a strategy asks for.
struct Move {
  int goal = 0;                     // index of the intermediate goal it aims at
  std::vector<double> joints_rad;   // full joint vector (GeneMap order)
  long evaluations = 0;             // evaluations spent since the previous move
  double fitness = 0;               // fitness of the chosen candidate
  // What the mind predicts the move leaves the world at: the features of
  // the chosen candidate in mental execution (for an offline plan, after its
  // moves up to this one from the initial state), model order; empty when
  // the strategy makes no prediction. The host checks it against perception.
  Eigen::VectorXd predicted;
};

struct StepRecord {
  Move move;
  Eigen::VectorXd features;  // perceived after the move, model order
  // features - move.predicted, the world against the mind; empty without a prediction.
  Eigen::VectorXd divergence;
  double rit_s = 0;          // Real Iteration Time before this move
};

struct Context {
  const ActionModel* model = nullptr;
  Eigen::VectorXd scales;                    // m feature scales
  DtwMode dtw_mode = DtwMode::independent;
  // The fitness of a candidate move towards one goal X_j: IE, IET and OET's
  // point_distance(O_j, X_j, scales, point_metric) ([action] point_metric).
  PointMetric point_metric = PointMetric::l2;
  const GeneMap* genes = nullptr;
  Optimizer* optimizer = nullptr;
  std::uint64_t seed = 1;
  // A fresh mental simulator in its initial state (one per thread; safe to
  // call from any thread).
  std::function<std::unique_ptr<MentalExecution>()> mental;
  // How many threads evaluate the candidates of one ask() ([optimizer]
  // threads): a strategy gives a BatchEvaluator (cgda/evolution.h) a
  // FitnessFactory whose every worker has a mental execution of its own.
  int threads = 1;
  // Sensor perception P_t (eq. 4).
  std::function<Perception()> perceive;
  // Motor execution, then perception. The host measures RIT (time since the
  // previous motor execution ended), prints progress and records the step.
  std::function<Perception(const Move&)> execute;
};

// What a strategy says of its run. Which goals were reached is the host's
// verdict, the same for every strategy (host_report.h, GoalRecord).
struct RunResult {
  long evaluations = 0;
  double fitness = 0;       // final fitness the strategy achieved
};

// The termination keys every reference strategy takes (paper §V): tc (300,
// most generations), tcf (75, most generations without improvement),
// target_fitness (0), declared once (cgda/options.h): a strategy's options
// struct visits them beside its own keys (OET's otc, window, ...; IE and
// IET's scale_by, reinitialise), so that a key set for one strategy while
// running another is an error, not silently ignored.
void visit_termination(Keys& keys, Termination& termination);
// For a strategy with no other keys: read_keys and declared_keys of them.
Termination read_termination(const Config& strategy_table);
std::vector<KeySpec> termination_keys();

// Throws cgda::Error, naming `who`, unless the context has a model, genes, an
// optimizer, mental execution and motor execution, and scales that fit the
// model.
void check_context(const Context& context, const std::string& who);

class Strategy {
 public:
  virtual ~Strategy() = default;
  virtual RunResult run(Context& context) = 0;
};

}  // namespace cgda
