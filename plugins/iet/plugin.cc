// Registers Incrementally Evolved Trajectories as strategy plugin "iet".
#include "cgda/plugin.h"
#include "incrementally_evolved_trajectories.h"

CGDA_PLUGIN(Strategy, cgda::iet::IncrementallyEvolvedTrajectories, "iet", "0.1.0")
