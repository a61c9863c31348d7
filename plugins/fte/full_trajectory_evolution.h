// Full Trajectory Evolution (FTE, paper Alg. 1, docs/algorithms.md §4): one individual is
// the whole trajectory U (DoF * n genes); its fitness is the DTW discrepancy
// (eq. 3) between the features observed after each U_j, executed in order
// from the initial state in the mental simulator, and the goals X. Offline:
// motor execution of U_0 .. U_{n-1} after planning.
//
// Config keys ([strategy] table): tc (300, max generations), tcf (75, max
// generations without improvement), target_fitness (0).
//
// RunResult: evaluations = passes through mental recognition; fitness = DTW
// discrepancy of the features perceived after each motor execution against
// X (the achieved trajectory; the optimizer's best f is in each Move).
#pragma once

#include "cgda/config.h"
#include "cgda/evolution.h"
#include "cgda/strategy.h"

namespace cgda::fte {

class FullTrajectoryEvolution final : public Strategy {
 public:
  explicit FullTrajectoryEvolution(const Config& config);
  RunResult run(Context& context) override;
  const Termination& termination() const { return termination_; }
  static PluginDescription describe();

 private:
  Termination termination_;
};

}  // namespace cgda::fte
