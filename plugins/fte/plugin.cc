// Registers Full Trajectory Evolution as strategy plugin "fte".
#include "cgda/plugin.h"
#include "full_trajectory_evolution.h"

CGDA_PLUGIN(Strategy, cgda::fte::FullTrajectoryEvolution, "fte", "0.1.0")
