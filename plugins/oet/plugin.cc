// Registers Online Evolved Trajectories as strategy plugin "oet".
#include "cgda/plugin.h"
#include "online_evolved_trajectories.h"

CGDA_PLUGIN(Strategy, cgda::oet::OnlineEvolvedTrajectories, "oet", "0.1.0")
