// Strategy plugin "teststrategy": for each intermediate goal in turn, evolve
// genes in mental execution (from the perceived state) towards the goal,
// then execute the best once. A small OET-like loop to drive the host.
#include "cgda/evolution.h"
#include "cgda/recognition.h"
#include "cgda/strategy.h"
#include "toy_world.h"

namespace cgda::test {
namespace {

class TestStrategy final : public Strategy {
 public:
  explicit TestStrategy(const Config& config) {
    termination_.max_generations = config.get_int_as<int>("tc", 20, 0, 100000);
    termination_.max_stagnation = config.get_int_as<int>("tcf", 5, 1, 100000);
    termination_.target_fitness = config.get_number("target", 0.0);
  }
  static PluginDescription describe() {
    return {"Goal by goal from the perceived state, each best move executed once (test-only)",
            {{"tc", "integer", "20", "", "most generations per goal, 0 to 100000", false},
             {"tcf", "integer", "5", "", "most generations without improvement per goal, 1 to 100000", false},
             {"target", "number", "0", "", "stop evolving once the fitness is at most this", false}},
            {}};
  }
  RunResult run(Context& context) override {
    require(context.model && context.genes && context.optimizer && context.mental && context.execute &&
                context.perceive,
            "teststrategy: incomplete context");
    auto mental = context.mental();
    Perception now = context.perceive();
    context.optimizer->start(context.genes->bounds(), context.seed);
    RunResult result;
    std::vector<double> genes;
    for (int j = 0; j < context.model->n(); ++j) {
      if (j > 0) context.optimizer->retarget();
      const Eigen::VectorXd goal = context.model->goal(j);
      auto fitness = [&](const Eigen::VectorXd& g) {
        mental->simulator().sync(now.sensors);
        genes.assign(g.data(), g.data() + g.size());
        return point_distance(mental->move(*context.genes, genes), goal, context.scales);
      };
      const EvolutionResult evolved = minimize(*context.optimizer, fitness, termination_);
      Move move;
      move.goal = j;
      genes.assign(evolved.best.data(), evolved.best.data() + evolved.best.size());
      move.joints_rad = context.genes->to_joints(genes);
      move.evaluations = evolved.evaluations;
      move.fitness = evolved.fitness;
      now = context.execute(move);
      result.evaluations += evolved.evaluations;
      result.fitness = evolved.fitness;
    }
    return result;
  }

 private:
  Termination termination_;
};

}  // namespace
}  // namespace cgda::test

CGDA_PLUGIN(Strategy, cgda::test::TestStrategy, "teststrategy", "0.1.0")
