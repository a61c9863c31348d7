// Registers the Steady State Tournament as optimizer plugin "sst".
#include "cgda/plugin.h"
#include "steady_state_tournament.h"

CGDA_PLUGIN(Optimizer, cgda::sst::SteadyStateTournament, "sst", "0.1.0")
