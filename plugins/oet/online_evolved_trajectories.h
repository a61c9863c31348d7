// Online Evolved Trajectories (OET, paper Alg. 7, docs/algorithms.md §4), the paper's
// contribution: motor execution inside the planning loop. Each step t:
//   1. sensor perception P_t (eq. 4), from the robot; the first one before
//      any move, later ones returned by the previous motor execution;
//   2. localization j = argmin_{j in [j_prev, n-1]} ||P_t - X_j|| (eq. 5,
//      scaled; `window` optionally limits the search to j_prev + window);
//      j == n-1 means the final goal is reached: stop;
//   3. sync the mental simulator to P_t (joints and world estimates);
//   4. evolve U_{j+1}: every candidate runs on a copy of the synced state
//      (MentalExecution::restart), fitness = point distance(O_{j+1}, X_{j+1});
//   5. motor execution of U_{j+1}.
// At most `otc` steps, each a motor execution unless skip_futile_moves skips
// it. The population is initialised at
// the first step and carried over (Optimizer::retarget) unless reinitialise.
// A retry is a step whose localization returns the goal the previous step
// returned (its move did not accomplish X_{j+1}); with reinitialise_on_retry
// the population is drawn anew for it: the carried-over one has converged on
// the move that just failed, and in a deterministic world it finds that same
// move again, so OET would repeat it until otc (measured on iron).

// With skip_futile_moves, a move the mind predicts to end no nearer X_{j+1}
// than staying put is not executed: the next step searches again.
//
// With persist_to_goal, tcf stagnation ends a step only once its best move
// would reach X_{j+1}; a step that has not found one runs its tc / otc
// generations, instead of executing a move that falls short (a retry, and
// one more row of the achieved trajectory).
//
// With max_move_deg, each step searches only genes within +-max_move_deg of
// the perceived pose (a population drawn anew inside that box every step):
// on iron, whose goals lie centimetres apart, the step's 10 generations then
// land on the goal instead of searching the whole joint range.
//
// Because it perceives before every move, OET adapts when the world changes
// between moves: a goal done by someone else is skipped by localization, a
// pushed arm or a moved board is synced into the mental simulator.
//
// Config keys ([strategy], or [strategy.oet] for OET's own, which no other
// strategy takes): otc (30, >= 1), tc (300), tcf (75): per step tc / otc and
// tcf / otc generations (rounded up, at least 1; paper §V, docs/algorithms.md §4),
// target_fitness (0), reinitialise (false), window (optional, >= 1),
// skip_futile_moves (false), reinitialise_on_retry (false), max_move_deg
// (optional, > 0), persist_to_goal (false).
//
// RunResult: evaluations; fitness = DTW discrepancy of the features perceived
// after each motor execution against X (just P_0 when no move was needed).
// Each Move::predicted is the chosen candidate's features in the mind,
// synced with the perception the move was planned from.
#pragma once

#include <optional>

#include "cgda/config.h"
#include "cgda/evolution.h"
#include "cgda/strategy.h"

namespace cgda::oet {

class OnlineEvolvedTrajectories final : public Strategy {
 public:
  explicit OnlineEvolvedTrajectories(const Config& config);
  RunResult run(Context& context) override;
  int otc() const { return options_.otc; }
  Termination termination() const;  // per step
  static PluginDescription describe();

 private:
  // Every key of [strategy] and [strategy.oet], declared once (cgda/options.h).
  struct Options {
    Termination termination;  // tc, tcf, target_fitness (per run; divided by otc per step)
    int otc = 30;
    bool reinitialise = false;
    std::optional<int> window;
    bool skip_futile_moves = false;
    bool reinitialise_on_retry = false;
    bool persist_to_goal = false;
    std::optional<double> max_move_deg;
    void visit(Keys& keys);
  };
  Options options_;
};

}  // namespace cgda::oet
